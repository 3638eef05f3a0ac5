"""What every section of the configuration uses, below every layer (the vision
layer's :class:`~hri_intent.vision.config.VisionConfig` too): :class:`ConfigError`,
the value checks that give a bad key one message (``section.key must be ...,
got ...``), and the comments beside the fields, where each key's meaning is
written once (:mod:`hri_intent.config_reference` makes docs/configuration.md's table of them).
"""

from __future__ import annotations

import dataclasses
import inspect
import io
import math
import numbers
import os
import tokenize
import warnings
from collections.abc import Callable
from typing import Any

__all__ = [
    "ConfigError",
    "number",
    "choice",
    "flag",
    "text",
    "path",
    "field_comments",
    "documented",
    "deprecated_aliases",
]


class ConfigError(ValueError):
    """A configuration value or file is invalid."""


def _fmt(x: float) -> str:
    """A bound as written: 86400, 0.7, 1e+300 (not 300 digits)."""
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e16 else repr(float(x))


def _range(lo: float | None, hi: float | None, lo_open: bool, hi_open: bool, integer: bool) -> str:
    if lo is not None and hi is not None:
        if integer:
            return f" in {_fmt(lo)}..{_fmt(hi)}"
        return f" in {'(' if lo_open else '['}{_fmt(lo)}, {_fmt(hi)}{')' if hi_open else ']'}"
    if lo is not None:
        return f" {'>' if lo_open else '>='} {_fmt(lo)}"
    if hi is not None:
        return f" {'<' if hi_open else '<='} {_fmt(hi)}"
    return ""


def number(
    name: str,
    value: object,
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
    integer: bool = False,
    inf: bool = False,
    unit: str = "",
    note: str = "",
) -> None:
    """Refuse ``value`` unless it is a real number (never a bool, never NaN) within the bounds: ``lo`` /
    ``hi`` included, or excluded with ``lo_open`` / ``hi_open``; finite, or +inf with ``inf`` (whatever
    ``hi``); an integer with ``integer``. ``unit`` and ``note`` only word the message."""
    ok = isinstance(value, numbers.Integral if integer else numbers.Real) and not isinstance(value, bool)
    if ok:
        try:
            v = float(value)  # type: ignore[arg-type]
        except OverflowError:  # an integer past any float (TOML reads integers of any length)
            v = math.nan
        ok = (inf and v == math.inf) or (
            math.isfinite(v)
            and (lo is None or (v > lo if lo_open else v >= lo))
            and (hi is None or (v < hi if hi_open else v <= hi))
        )
    if ok:
        return
    bounds = _range(lo, hi, lo_open, hi_open, integer)
    if integer:
        what = "an integer" + bounds + (f" {unit}" if unit else "")
    else:
        what = ("a number" if bounds else "a finite number") + (f" of {unit}" if unit else "") + bounds
    what += " or inf" if inf else ""
    what += f" ({note})" if note else ""
    got = repr(value)
    raise ConfigError(f"{name} must be {what}, got {got if len(got) <= 60 else got[:40] + '...'}")


def choice(name: str, value: object, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        raise ConfigError(f"{name} must be one of {allowed}, got {value!r}")


def flag(name: str, value: object) -> None:
    if not isinstance(value, bool):
        raise ConfigError(f"{name} must be true or false, got {value!r}")


def text(name: str, value: object) -> None:
    if not isinstance(value, str):
        raise ConfigError(f"{name} must be a string, got {value!r}")


def path(name: str, value: object) -> None:
    """A file name, or None (absent)."""
    if value is not None and not isinstance(value, (str, os.PathLike)):
        raise ConfigError(f"{name} must be a file name (a string) or absent, got {value!r}")


def field_comments(cls: type) -> dict[str, str]:
    """Field name -> its comment: the trailing ``# ...`` on its line, else the comment lines just above it."""
    out: dict[str, str] = {}
    pending: list[str] = []
    source = inspect.getsource(cls)
    lines = source.splitlines()
    comments = {
        tok.start[0]: tok.string
        for tok in tokenize.generate_tokens(io.StringIO(source).readline)
        if tok.type == tokenize.COMMENT
    }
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


def documented(cls: type) -> type:
    """A dataclass decorator: the docstring gains a numpydoc ``Parameters`` section made of the field comments
    (no section where the source cannot be read, as in a byte-code-only install)."""
    try:
        comments = field_comments(cls)
    except (OSError, TypeError):
        return cls
    lines = ["", "", "Parameters", "----------"]
    for f in dataclasses.fields(cls):
        default = "" if f.default is dataclasses.MISSING else f", default {f.default!r}"
        lines += [f"{f.name} : {f.type}{default}", f"    {comments.get(f.name, '')}"]
    cls.__doc__ = inspect.cleandoc(cls.__doc__ or "") + "\n".join(lines)
    return cls


def deprecated_aliases(module: str, aliases: dict[str, Any]) -> Callable[[str], Any]:
    """A module ``__getattr__`` that gives each old name of ``aliases`` its new object with a DeprecationWarning."""

    def __getattr__(name: str) -> Any:
        if name in aliases:
            new = aliases[name]
            warnings.warn(f"{module}.{name} is deprecated: use {new.__name__}", DeprecationWarning, stacklevel=2)
            return new
        raise AttributeError(f"module {module!r} has no attribute {name!r}")

    return __getattr__
