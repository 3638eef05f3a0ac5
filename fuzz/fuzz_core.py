"""atheris target: the hri_intent._core entry points with fuzzed numbers
(NaN, inf, huge, negative, wrong shapes). Only ValueError is accepted."""

import sys

import atheris

with atheris.instrument_imports():
    import numpy as np

    from hri_intent import _core
    from hri_intent.detector import PotentialIntentDetector
    from hri_intent.gestures import GestureDetector

DET = PotentialIntentDetector()
GEST = GestureDetector()
SPECIAL = [0.0, -0.0, 1.0, -1.0, np.nan, np.inf, -np.inf, 1e308, -1e308, 5e-324, 640.0, 1e6]


def batch(fdp, n, rot):
    bools = lambda: np.array([fdp.ConsumeBool() for _ in range(n)], bool)  # noqa: E731
    return _core.PeopleBatch(
        face_present=bools(),
        head_position_m=floats(fdp, n * 3).reshape(n, 3),
        head_rotation=rot,
        gaze_left=floats(fdp, n * 3).reshape(n, 3),
        gaze_right=floats(fdp, n * 3).reshape(n, 3),
        eyes_valid=bools(),
        joints=floats(fdp, n * 75).reshape(n, 25, 3),
        body_present=bools(),
    )


def floats(fdp, n):
    out = np.empty(n)
    for i in range(n):
        out[i] = SPECIAL[fdp.ConsumeIntInRange(0, len(SPECIAL) - 1)] if fdp.ConsumeBool() else fdp.ConsumeFloat()
    return out


def one_input(data: bytes) -> None:
    fdp = atheris.FuzzedDataProvider(data)
    which = fdp.ConsumeIntInRange(0, 9)
    try:
        if which == 0:
            _core.segment_angles(
                floats(fdp, 75).reshape(25, 3),
                floats(fdp, 75).reshape(25, 3),
                fdp.ConsumeIntInRange(0, 8),
                ["published", "geometric"][fdp.ConsumeIntInRange(0, 1)],
            )
        elif which == 1:
            n = fdp.ConsumeIntInRange(0, 300)
            _core.smooth_centered(
                floats(fdp, n),
                fdp.ConsumeIntInRange(-3, 400),
                ["flat", "hanning", "hamming", "bartlett", "blackman", "x"][fdp.ConsumeIntInRange(0, 5)],
            )
        elif which == 2:
            x = floats(fdp, fdp.ConsumeIntInRange(0, 200))
            _core.segments_from_extrema(x, fdp.ConsumeBool())
            _core.local_maxima(x)
        elif which == 3:
            m = GEST.classifier
            labels = [fdp.ConsumeIntInRange(-2, 14) for _ in range(fdp.ConsumeIntInRange(0, 80))]
            m.classify_labels(labels)
        elif which == 4:
            n = fdp.ConsumeIntInRange(0, 120)
            t = np.sort(floats(fdp, n)) if fdp.ConsumeBool() else floats(fdp, n)
            GEST.classifier.classify_all(t, floats(fdp, n * 75).reshape(n, 25, 3))
        elif which == 5:
            s = _core.GestureStream(GEST.classifier)
            for _ in range(fdp.ConsumeIntInRange(0, 60)):
                s.feed(float(floats(fdp, 1)[0]), floats(fdp, 75).reshape(25, 3))
            s.flush()
        elif which == 6:
            n = fdp.ConsumeIntInRange(0, 6)
            rot = floats(fdp, n * 9).reshape(n, 3, 3)
            DET.score_arrays(batch(fdp, n, rot))
        elif which == 7:
            DET.score_features(floats(fdp, 3).reshape(1, 3), floats(fdp, 1), floats(fdp, 1))
        elif which == 8:
            p = _core.Pipeline(
                DET.model, GEST.classifier, _core.PipelineConfig(gate_open=fdp.ConsumeBool(), max_people=4)
            )
            for _ in range(fdp.ConsumeIntInRange(0, 40)):
                n = fdp.ConsumeIntInRange(0, 6)
                ids = np.array([fdp.ConsumeIntInRange(-1, 8) for _ in range(n)], np.int32)
                p.step(float(floats(fdp, 1)[0]), ids, batch(fdp, n, floats(fdp, n * 9).reshape(n, 3, 3)))
            p.finish()
        else:
            _core.gaze_point(floats(fdp, 3), floats(fdp, 3))
            _core.face_direction_angles(floats(fdp, 3), floats(fdp, 9).reshape(3, 3))
            _core.thesis_head_angles(floats(fdp, 3), floats(fdp, 9).reshape(3, 3))
    except ValueError:
        pass


if __name__ == "__main__":
    atheris.instrument_all()  # the editable / installed package is not caught by instrument_imports
    atheris.Setup(sys.argv, one_input)
    atheris.Fuzz()
