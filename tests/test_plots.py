"""`hri-intent train --plots`: the thesis's figures from the training report."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from hri_intent.training.plots import FIGURES, write_plots  # noqa: E402


def test_report_has_the_fold_spread_of_every_grid_cell(trained):
    _, r = trained
    for part in (
        r["head_pose"]["thesis_euler"],
        r["head_pose"]["face_direction"],
        r["posture"]["shoulder_width_px"],
        r["posture"]["shoulder_width_ratio"],
        r["segments"],
        r["segments"]["geometric"],
    ):
        # the thesis grid (25 SVC + 10 KNN); the default head model's own calibration grid (9 SVC + 3 KNN)
        assert len(part["table"]) == (12 if part is r["head_pose"]["face_direction"] else 35)
        for row in part["table"]:
            folds = np.asarray(row["fold_accuracy"])
            assert len(folds) == 5
            if (
                part is r["head_pose"]["face_direction"]
            ):  # accuracy over all out-of-fold predictions (folds differ in size)
                assert folds.min() <= row["cv_accuracy"] <= folds.max()
            else:  # scikit-learn's cross_val_score: the mean over folds
                assert row["cv_accuracy"] == pytest.approx(folds.mean(), abs=1e-12)
            assert row["cv_accuracy_std"] == pytest.approx(folds.std(), abs=1e-12)
        chosen = next(row for row in part["table"] if all(row.get(k) == v for k, v in part["chosen"].items()))
        assert part["cv_accuracy_std"] == chosen["cv_accuracy_std"]
    assert any(row["cv_accuracy_std"] > 0.01 for row in r["head_pose"]["thesis_euler"]["table"])


def test_report_has_histograms_and_confusions(trained):
    _, r = trained
    g = r["gaze"]["histogram"]
    assert len(g["edges"]) == 101 and len(g["positive"]) == len(g["negative"]) == 100
    assert sum(g["positive"]) > 100 and sum(g["negative"]) > 100
    assert len(r["intent"]["histogram"]["positive"]) == 20
    for part in (r["segments"], r["segments"]["geometric"]):
        m = np.asarray(part["confusion"]["matrix"])
        assert m.sum() == part["n_segments"]
        assert np.trace(m) / m.sum() == pytest.approx(part["cv_accuracy"], abs=0.01)  # the same 5 folds
    h = np.asarray(r["hmm"]["confusion"]["matrix"])
    assert r["hmm"]["confusion"]["labels"][-1] == "none"
    assert np.trace(h) / h.sum() == pytest.approx(r["hmm"]["cv_accuracy"])


def test_write_plots(trained, tmp_path):
    paths = write_plots(trained[1], tmp_path / "figs")
    assert [p.name for p in paths] == list(FIGURES)
    for p in paths:
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and 20_000 < len(data) < 400_000, (p.name, len(data))
