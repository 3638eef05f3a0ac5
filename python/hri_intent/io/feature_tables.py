"""The thesis feature tables as one ``.npz`` (no pickle): written by training
(:func:`hri_intent.training.thesis_data.extract_feature_tables`), read by the
demos and benchmarks; the package ships one (``data/thesis_features.npz``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["save_feature_tables", "load_feature_tables", "bundled_feature_tables_path"]


def save_feature_tables(tables: dict[str, np.ndarray], path: str | Path) -> None:
    np.savez_compressed(path, **tables)


def load_feature_tables(path: str | Path) -> dict[str, np.ndarray]:
    """Load tables written by :func:`save_feature_tables` (``allow_pickle=False``)."""
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def bundled_feature_tables_path() -> Path:
    return Path(__file__).resolve().parents[1] / "data" / "thesis_features.npz"
