"""The configuration reference: every TOML key with its default and meaning,
read from the dataclasses of :mod:`hri_intent.config` (the sections of
:class:`~hri_intent.config.SystemConfig`) and the comments beside their fields
(so the code is the one place they are written).

``python -m hri_intent.config_reference`` prints the Markdown table
docs/configuration.md holds; a test keeps the two equal.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from ._config_base import field_comments
from .config import SECTIONS, IntentConfig, SystemConfig

__all__ = ["field_comments", "reference_rows", "reference_table"]


def _value(v: Any) -> str:
    if isinstance(v, float) and math.isinf(v):
        return "inf"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, bool):
        return str(v).lower()
    return "(none)" if v is None else repr(v)


def reference_rows() -> list[tuple[str, str, str]]:
    """(TOML key, default, meaning) for every key of every section."""
    rows: list[tuple[str, str, str]] = []
    base = SystemConfig()
    for section, (attr, cls) in SECTIONS.items():
        if section == "intent":
            intent = IntentConfig()
            rows.append(("intent.mode", _value(intent.mode), field_comments(IntentConfig)["mode"]))
            for f in dataclasses.fields(IntentConfig):
                if f.name == "mode":
                    continue
                sub = getattr(intent, f.name)
                doc = field_comments(type(sub))
                for g in dataclasses.fields(sub):
                    rows.append((f"intent.{f.name}.{g.name}", _value(getattr(sub, g.name)), doc.get(g.name, "")))
            continue
        obj = base if attr is None else getattr(base, attr)
        doc = field_comments(cls)
        for f in dataclasses.fields(cls):
            if attr is None and not isinstance(f.default, (str, int, float)):
                continue  # SystemConfig's section fields, not keys of [system]
            rows.append((f"{section}.{f.name}", _value(getattr(obj, f.name)), doc.get(f.name, "")))
    return rows


def reference_table() -> str:
    lines = ["| key | default | meaning (unit) |", "|---|---|---|"]
    lines += [f"| `{k}` | {d} | {m.replace('|', '/')} |" for k, d, m in reference_rows()]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(reference_table(), end="")
