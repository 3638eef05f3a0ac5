# The documentation site: bash tools/build_docs.sh (mkdocs build --strict: a
# broken link, a missing page or an unresolved API reference fails the build).
site_name: hri_intent
site_description: Visual intention of interaction for HRI from gaze, head pose, posture and greeting gestures
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Concepts: concepts.md
  - Gestures: gestures.md
  - The live system: live.md
  - Evaluation: evaluation.md
  - Configuration: configuration.md
  - Performance: performance.md
  - Reliability: reliability.md
  - ROS: ros.md
  - Event schema: events.md
  - API reference: api.md
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            members_order: source
            docstring_style: sphinx
            merge_init_into_class: true
            filters: ["!^_"]
