"""``hri-intent config``: the configuration as a TOML file.

``--defaults`` prints every section and every key with its default (each key's
meaning as a comment above it); ``--config FILE --print`` the configuration
that FILE gives (its keys over the defaults), in the same form. Either output
is a file :func:`~hri_intent.config.load_system_config` reads back to the same
configuration: start your own from ``hri-intent config --defaults > robot.toml``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import textwrap
from pathlib import Path
from typing import Any

from .._config_base import field_comments
from ..config import SECTIONS, SystemConfig, load_system_config

__all__ = ["config_toml", "add_parser"]


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return ("inf" if v > 0 else "-inf") if math.isinf(v) else "nan" if math.isnan(v) else repr(v)
    if isinstance(v, (str, Path)):
        return json.dumps(str(v), ensure_ascii=False)  # a TOML basic string
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"no TOML form for {v!r}")


def _comment(text: str) -> list[str]:
    return [f"# {line}" for line in textwrap.wrap(text, 98)] if text else []


def _table(name: str, obj: Any, comments: bool, skip: tuple[str, ...] = ()) -> list[str]:
    """``[name]`` with the dataclass fields of ``obj`` (sub-tables after the keys); an absent value (None)
    is a comment: TOML has no null."""
    doc = field_comments(type(obj)) if comments else {}
    lines: list[str] = [f"[{name}]"]
    subs: list[tuple[str, Any]] = []
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if f.name in skip:
            continue
        if dataclasses.is_dataclass(v) or isinstance(v, dict):
            subs.append((f.name, v))
            continue
        lines += _comment(doc.get(f.name, ""))
        lines.append(f"# {f.name} = (absent)" if v is None else f"{f.name} = {_toml_value(v)}")
    for sub, v in subs:
        lines.append("")
        if isinstance(v, dict):
            lines.append(f"[{name}.{sub}]")
            lines += _comment(doc.get(sub, ""))
            lines += [f"{k} = {_toml_value(x)}" for k, x in v.items()]
        else:
            lines += _table(f"{name}.{sub}", v, comments)
    return lines


def config_toml(config: SystemConfig | None = None, comments: bool = True) -> str:
    """``config`` (default: the defaults) as a TOML file of every section and every key."""
    cfg = config if config is not None else SystemConfig()
    out: list[str] = []
    for section, (attr, _cls) in SECTIONS.items():
        if out:
            out.append("")
        if attr is None:  # [system]: SystemConfig's own scalar fields
            sections = tuple(a for a, _ in SECTIONS.values() if a is not None)
            out += _table(section, cfg, comments, skip=sections)
        else:
            out += _table(section, getattr(cfg, attr), comments)
    return "\n".join(out) + "\n"


def _cmd_config(args: argparse.Namespace) -> int:
    if args.defaults == bool(args.print):
        raise ValueError("hri-intent config: give --defaults, or --config FILE --print")
    if args.print and args.config is None:
        raise ValueError("hri-intent config --print: which file? (--config FILE)")
    cfg = SystemConfig() if args.defaults else load_system_config(args.config)
    print(config_toml(cfg), end="")
    return 0


def add_parser(sub: argparse._SubParsersAction) -> dict[str, argparse.ArgumentParser]:
    c = sub.add_parser(
        "config",
        help="print the configuration as TOML: the defaults, or the one a file gives",
        description="Print every section and key of the configuration as a TOML file that --config reads.",
    )
    c.add_argument("--defaults", action="store_true", help="the built-in defaults")
    c.add_argument("--config", type=Path, help="TOML configuration file")
    c.add_argument("--print", action="store_true", help="with --config: the effective configuration")
    c.set_defaults(fn=_cmd_config)
    return {"config": c}
