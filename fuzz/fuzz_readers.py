"""atheris target: the file readers (thesis CSV, OpenPose JSON, OpenFace CSV)."""

import sys
import tempfile
from pathlib import Path

import atheris

with atheris.instrument_imports():
    import numpy as np

    from hri_intent.io.openface import read_openface_csv
    from hri_intent.io.openpose import read_openpose_folder
    from hri_intent.io.recordings import read_thesis_recording
    from hri_intent.observations import RecordingError

TMP = Path(tempfile.mkdtemp(prefix="hri-fuzz-"))
(TMP / "op").mkdir()


def one_input(data: bytes) -> None:
    if not data:
        return
    kind, body = data[0] % 3, data[1:]
    try:
        if kind == 0:
            p = TMP / "rec.csv"
            p.write_bytes(body)
            rec = read_thesis_recording(p)
            assert rec.joints.shape[1:] == (25, 3) and len(rec.time_s) == len(rec.joints)
        elif kind == 1:
            p = TMP / "op" / "f_000000000000_keypoints.json"
            p.write_bytes(body)
            frames, errors = read_openpose_folder(TMP / "op", fps=10, on_error="skip")
            for f in frames:
                for j in f.people:
                    assert j.shape == (25, 3) and np.all(np.isfinite(j))
        else:
            p = TMP / "of.csv"
            p.write_bytes(body)
            read_openface_csv(p)
    except RecordingError:
        pass


if __name__ == "__main__":
    atheris.instrument_all()  # the editable / installed package is not caught by instrument_imports
    atheris.Setup(sys.argv, one_input)
    atheris.Fuzz()
