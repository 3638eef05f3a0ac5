"""The repository's thesis data (data/thesis, each CSV gzip'ed) and the readers
that take a thesis CSV plain or gzip'ed."""

from __future__ import annotations

import gzip
import shutil

import numpy as np
import pytest

from hri_intent.cli import main
from hri_intent.io.recordings import csv_files, open_text, read_thesis_recording
from hri_intent.observations import RecordingError
from hri_intent.training.thesis_data import extract_feature_tables


def plain_copy(src, dst):
    """The thesis folder with every .csv.gz decompressed to its .csv (stdlib gzip)."""
    for f in src.rglob("*.csv.gz"):
        out = dst / f.relative_to(src).with_suffix("")
        out.parent.mkdir(parents=True, exist_ok=True)
        with gzip.open(f, "rb") as a, out.open("wb") as b:
            shutil.copyfileobj(a, b)
    return dst


def test_data_folder_holds_only_gzipped_csvs_and_its_readme(thesis_dir):
    files = sorted(p.relative_to(thesis_dir).as_posix() for p in thesis_dir.rglob("*") if p.is_file())
    assert "README.md" in files
    csvs = [f for f in files if f != "README.md"]
    assert len(csvs) == 63 and all(f.endswith(".csv.gz") for f in csvs)
    # The held-out recordings stay out of the repository.
    assert not [
        f for f in csvs if f.endswith("30.csv.gz") or f.split("/")[-1] in ("seq_conf.csv.gz", "gest_conf.csv.gz")
    ]


def test_csv_files_names_plain_and_gzipped_files_alike(tmp_path):
    (tmp_path / "a1.csv").write_text("x\n1\n")
    with gzip.open(tmp_path / "a2.csv.gz", "wt") as f:
        f.write("x\n2\n")
    (tmp_path / "a3.csv").write_text("x\n3\n")  # both forms of one file: listed once
    with gzip.open(tmp_path / "a3.csv.gz", "wt") as f:
        f.write("x\n3\n")
    (tmp_path / "b.txt").write_text("")
    assert csv_files(tmp_path, "a*.csv") == [tmp_path / "a1.csv", tmp_path / "a2.csv", tmp_path / "a3.csv"]
    texts = []
    for p in csv_files(tmp_path, "*.csv"):
        with open_text(p) as f:
            texts.append(f.read())
    assert texts == ["x\n1\n", "x\n2\n", "x\n3\n"]


def test_a_recording_reads_the_same_plain_gzipped_and_by_its_plain_name(tmp_path, thesis_dir):
    gz = thesis_dir / "hi_rigth_gesture" / "hi_r1.csv.gz"
    plain = tmp_path / "hi_r1.csv"
    plain.write_bytes(gzip.decompress(gz.read_bytes()))
    a, b, c = (read_thesis_recording(p) for p in (plain, gz, gz.with_suffix("")))
    assert len(a) == len(plain.read_text().splitlines()) - 1  # a frame per line after the header
    for r in (b, c):
        np.testing.assert_array_equal(r.joints, a.joints)
        np.testing.assert_array_equal(r.time_s, a.time_s)


def test_feature_tables_from_plain_csvs_equal_those_from_the_gzipped_folder(tmp_path, thesis_dir, tables):
    plain = extract_feature_tables(plain_copy(thesis_dir, tmp_path / "thesis"))
    assert sorted(plain) == sorted(tables)
    for k in tables:
        np.testing.assert_array_equal(plain[k], tables[k], err_msg=k)
    assert "hi_rigth_gesture/hi_r1.csv" in set(tables["segment_geometric_source"])  # named as published


@pytest.mark.parametrize(
    "data", [b"not gzip at all", gzip.compress(b"x,y\n1,2\n")[:-9], gzip.compress(b"\xff\xfe\x00x")]
)
def test_a_damaged_gzip_recording_is_an_error_naming_it(tmp_path, capsys, data):
    p = tmp_path / "rec.csv.gz"
    p.write_bytes(data)
    with pytest.raises(RecordingError, match="rec.csv.gz: (damaged gzip file|not a text file)"):
        read_thesis_recording(p)
    assert main(["run", "--source", str(p), "--no-progress"]) == 2
    assert "rec.csv.gz" in capsys.readouterr().err
