#!/usr/bin/env bash
# Build the documentation site with warnings as errors (mkdocs build --strict):
# a broken link, a page missing from the nav or an API reference that no longer
# resolves fails. Usage: bash tools/build_docs.sh [SITE_DIR]   (default: site/)
#
# The docs extra is installed into a venv of its own, .venv-docs (reused while
# pyproject.toml is unchanged; with CI set it is made from scratch). mkdocstrings
# reads the package's source statically, so the package itself is not installed.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
venv=${DOCS_VENV:-.venv-docs}
stamp_file="$venv/docs_install.stamp"
stamp=$({ "$PY" -VV; sha256sum pyproject.toml; } | sha256sum | cut -d' ' -f1)
if [[ -n "${CI:-}" && "${CI}" != false ]]; then
  rm -rf "$venv"
fi
if [[ ! -f "$stamp_file" || "$(cat "$stamp_file")" != "$stamp" ]]; then
  rm -rf "$venv"
  "$PY" -m venv "$venv"
  # Only the docs extra's pins, not the package (no C++ build): read them from pyproject.toml.
  mapfile -t reqs < <("$venv/bin/python" - <<'PYEOF'
import sys
try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    sys.exit("tools/build_docs.sh needs Python >= 3.11 (tomllib)")
print("\n".join(tomllib.load(open("pyproject.toml", "rb"))["project"]["optional-dependencies"]["docs"]))
PYEOF
  )
  "$venv/bin/python" -m pip install --quiet "${reqs[@]}"
  echo "$stamp" >"$stamp_file"
fi
start=$(date +%s)
NO_MKDOCS_2_WARNING=1 "$venv/bin/mkdocs" build --strict --site-dir "${1:-site}"
echo "build_docs: site built with --strict in $(($(date +%s) - start)) s"
