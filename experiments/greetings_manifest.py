"""An ``evaluate-footage`` manifest for a folder of greeting clips described by a
``manifest.json`` of the greetings development set (per clip: ``file``,
``people_facing``, ``gestures`` [{``label``, ``arm``, ``start_s``, ``end_s``,
``borderline``}]). The clips are not in the repository (their licences are not
ours): the manifest written points at them where they are.

    python experiments/greetings_manifest.py ../shared/data/greetings/manifest.json /tmp/greetings.json
    hri-intent evaluate-footage /tmp/greetings.json

Each clip becomes one item with one person and no boxes (the person is whoever
the system tracks in the clip): facing throughout when the clip's
``people_facing`` is at least 1, never otherwise; the gestures keep their
spans, arm and borderline flag.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path


def convert(source_manifest: Path, out: Path) -> int:
    clips = json.loads(source_manifest.read_text(encoding="utf-8"))
    items = []
    for c in clips:
        clip = (source_manifest.parent / c["file"]).resolve()
        person = {
            "name": Path(c["file"]).stem,
            "facing": "all" if c.get("people_facing", 0) > 0 else [],
            "gestures": [
                {
                    "label": g["label"],
                    "arm": g["arm"],
                    "start_s": g["start_s"],
                    "end_s": g["end_s"],
                    "borderline": bool(g.get("borderline", False)),
                }
                for g in c.get("gestures", [])
            ],
        }
        items.append({"source": os.path.relpath(clip, out.resolve().parent), "persons": [person]})
    out.write_text(json.dumps({"items": items}, indent=1) + "\n", encoding="utf-8")
    return len(items)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    print(f"{convert(Path(sys.argv[1]), Path(sys.argv[2]))} clips -> {sys.argv[2]}")
