"""The configuration reference: every TOML key with its default and meaning,
read from the dataclasses of :mod:`hri_intent.config` and the comments beside
their fields (so the code is the one place they are written).

``python -m hri_intent.config_reference`` prints the Markdown table the README
holds; a test keeps the two equal.
"""

from __future__ import annotations

import dataclasses
import inspect
import io
import math
import tokenize
from typing import Any

from .config import SECTIONS, IntentConfig, SystemConfig

__all__ = ["field_comments", "reference_rows", "reference_table"]


def field_comments(cls: type) -> dict[str, str]:
    """Field name -> its comment: the trailing ``# ...`` on its line, else the comment lines just above it."""
    out: dict[str, str] = {}
    pending: list[str] = []
    source = inspect.getsource(cls)
    lines = source.splitlines()
    comments = {tok.start[0]: tok.string for tok in tokenize.generate_tokens(io.StringIO(source).readline)
                if tok.type == tokenize.COMMENT}
    names = {f.name for f in dataclasses.fields(cls)}
    for no, line in enumerate(lines, start=1):
        stripped = line.strip()
        if stripped.startswith("#"):
            pending.append(stripped.lstrip("# ").strip())
            continue
        name = stripped.split(":", 1)[0].strip() if ":" in stripped else ""
        if name in names and name not in out:
            trailing = comments.get(no, "").lstrip("# ").strip()
            out[name] = trailing or " ".join(pending)
        pending = []
    return out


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
