"""The gesture evaluation's synthetic test sets (:mod:`.synth`, seeds from
EVALUATION_SEED, never trained on): non-gesture scenes, held-out gestures with
the hips out of view, continuing waves, and noise-free recordings of every
gesture to evaluate like real ones."""

from __future__ import annotations

from pathlib import Path

from . import synth
from .labels import GESTURE_NAMES, LabelledRecording
from .matching import run_detector, score_matches
from .tables import summarise_gestures

__all__ = [
    "NEGATIVE_SCENES",
    "EVALUATION_SEED",
    "SCENE_SEEDS",
    "synthetic_negatives",
    "synthetic_held_out",
    "synthetic_long_waves",
    "synthetic_recordings",
]

# The three scenes first (standing, walking, turning), then the other everyday movements.
NEGATIVE_SCENES = (
    "stand",
    "walk",
    "walk_towards",
    "turn",
    "scratch_head",
    "point",
    "cross_arms",
    "drink",
    "phone",
    "sit_down",
)
EVALUATION_SEED = 2000  # synthetic test data use seeds from here on; never train on them


def _synthetic_seed(label: str, k: int) -> int:
    """The k-th evaluation seed of a gesture or scene: each its own timings and noise."""
    names = (*GESTURE_NAMES, *NEGATIVE_SCENES)
    return EVALUATION_SEED + 10 * names.index(label) + k


# Seeds 0 and 1 of every scene were looked at while the gesture structure
# checks (GestureClassifier::check_structure) were chosen, seeds 2-5 when the
# bow's neck-rise check was added: the scenes' figures come from the next four.
SCENE_SEEDS = (6, 7, 8, 9)


def synthetic_negatives(
    scenes=NEGATIVE_SCENES,
    minutes: float = 2.0,
    jitter_px: float = 3.0,
    seeds=SCENE_SEEDS,
    bundle_path: str | Path | None = None,
    settings=None,
) -> dict:
    """False gestures per minute on non-gesture scenes (every event is false)."""
    from ..gestures import GestureConfig, GestureDetector

    settings = settings or GestureConfig()
    out = {}
    for name in scenes:
        events, total_min = [], 0.0
        for s in seeds:
            seq = synth.scene(
                name, minutes * 60.0, capture=synth.Capture(jitter_px=jitter_px, seed=_synthetic_seed(name, s))
            )
            ev = run_detector(GestureDetector(bundle_path, settings), seq.time_s, seq.joints)
            events += [e.label for e in ev]
            total_min += (seq.time_s[-1] - seq.time_s[0]) / 60.0
        out[name] = {
            "minutes": round(total_min, 2),
            "false_gestures": len(events),
            "per_minute": len(events) / total_min,
            "labels": sorted(set(events)),
        }
    return out


def synthetic_held_out(
    labels=("pray", "bow"),
    repetitions: int = 10,
    jitter_px: float = 3.0,
    crop_hips: bool = True,
    seeds=(0, 1),
    bundle_path: str | Path | None = None,
    settings=None,
) -> dict:
    """Recall / precision on synthetic gestures (seeds from EVALUATION_SEED)
    with the hips out of view and jitter."""
    from ..gestures import GestureConfig, GestureDetector

    settings = settings or GestureConfig()
    results = []
    for lab in labels:
        for s in seeds:
            seed = _synthetic_seed(lab, s)
            seq = synth.gesture(
                lab, repetitions, capture=synth.Capture(jitter_px=jitter_px, crop_hips=crop_hips, seed=seed)
            )
            ev = run_detector(GestureDetector(bundle_path, settings), seq.time_s, seq.joints)
            results.append({"recording": f"synthetic {lab} seed {seed}", "matches": score_matches(seq.repetitions, ev)})
    return summarise_gestures(results)


def synthetic_long_waves(
    repetitions: int = 5,
    cycles: int = 6,
    jitter_px: float = 3.0,
    seeds=(0, 1),
    bundle_path: str | Path | None = None,
    settings=None,
) -> dict:
    """Waves that go on (``cycles`` full swings, ~1.4 s each): how soon after
    the raise and two swings they are reported (the issue's target: 2 s)."""
    from ..gestures import GestureConfig, GestureDetector

    settings = settings or GestureConfig()
    results = []
    for lab in ("wave_right", "wave_left"):
        for s in seeds:
            seed = _synthetic_seed(lab, s) + 5
            seq = synth.gesture(
                lab, repetitions, wave_cycles=cycles, capture=synth.Capture(jitter_px=jitter_px, seed=seed)
            )
            ev = run_detector(GestureDetector(bundle_path, settings), seq.time_s, seq.joints)
            results.append(
                {"recording": f"synthetic long {lab} seed {seed}", "matches": score_matches(seq.repetitions, ev)}
            )
    return summarise_gestures(results)


def synthetic_recordings(labels=GESTURE_NAMES, repetitions: int = 10, seeds=(0, 1)) -> list[LabelledRecording]:
    """Noise-free synthetic recordings of every gesture (seeds from
    EVALUATION_SEED; the generator's own repetitions as ground truth), to
    evaluate like real ones (:func:`.gestures.evaluate_recordings` adds the perturbations)."""
    out = []
    for lab in labels:
        for s in seeds:
            seed = _synthetic_seed(lab, s)
            seq = synth.gesture(lab, repetitions, capture=synth.Capture(seed=seed))
            out.append(
                LabelledRecording(
                    Path("synthetic") / f"{lab}_seed{seed}.csv",
                    lab,
                    seq.time_s,
                    seq.joints,
                    list(seq.repetitions),
                    located=False,
                )
            )
    return out
