from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
# The repository's copy of the thesis datasets (data/thesis/README.md), each CSV
# gzip'ed: the readers find "x.csv" as "x.csv.gz", so tests name the plain files.
THESIS = ROOT / "data" / "thesis"


def pytest_report_header(config):
    return f"thesis data: {THESIS}"


@pytest.fixture(scope="session")
def thesis_dir() -> Path:
    assert (THESIS / "README.md").is_file(), f"the repository's thesis data are missing: {THESIS}"
    return THESIS


@pytest.fixture(scope="session")
def tables(thesis_dir):
    from hri_intent.training.thesis_data import extract_feature_tables

    return extract_feature_tables(thesis_dir)


@pytest.fixture(scope="session")
def trained(tmp_path_factory, thesis_dir):
    """Run the training CLI once on the thesis folder; (bundle path, report dict)."""
    from hri_intent.cli import main

    out = tmp_path_factory.mktemp("train")
    bundle, report = out / "bundle.json", out / "report.json"
    assert main(["train", "--data", str(thesis_dir), "--out", str(bundle), "--report", str(report), "--jobs", "2"]) == 0
    return bundle, json.loads(report.read_text())


def random_rotations(n: int, seed: int) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.random(n, random_state=seed).as_matrix()
