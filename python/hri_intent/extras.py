"""The optional extras and the one-line error a command gives without them.

``pip install "hri_intent[NAME]"``: ``train`` (scikit-learn, hmmlearn: the
``train`` command), ``plots`` (matplotlib: ``train --plots``), ``vision``
(MediaPipe and OpenCV: cameras, videos, image folders, ``--save-video``,
``--show``). The runtime itself needs only numpy and the compiled core.
"""

from __future__ import annotations

import importlib
from types import ModuleType

__all__ = ["EXTRAS", "ExtraUnavailable", "require"]

EXTRAS = {
    "train": "scikit-learn, hmmlearn",
    "plots": "matplotlib",
    "vision": "mediapipe 0.10.21, OpenCV",
}


class ExtraUnavailable(RuntimeError):
    """An optional extra that a command needs is not installed."""


def require(extra: str, *modules: str, what: str) -> list[ModuleType]:
    """Import ``modules`` (the extra's) or raise ExtraUnavailable naming the pip command."""
    try:
        return [importlib.import_module(m) for m in modules]
    except ImportError as e:
        raise ExtraUnavailable(
            f"{what} needs the {extra} extra ({EXTRAS[extra]}; {e.name or e} is missing): "
            f'pip install "hri_intent[{extra}]"'
        ) from None
