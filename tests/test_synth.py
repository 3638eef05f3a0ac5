"""Properties of the synthetic BODY_25 generator (hri_intent.evaluation.synth)."""

from __future__ import annotations

import numpy as np
import pytest

from hri_intent import read_thesis_recording
from hri_intent.body25 import present
from hri_intent.evaluation import perturb, synth

LIMBS = {
    "upper arm": [(2, 3), (5, 6)],
    "forearm": [(3, 4), (6, 7)],
    "thigh": [(9, 10), (12, 13)],
    "shank": [(10, 11), (13, 14)],
}
LENGTH_S = {"upper arm": synth.UPPER_ARM, "forearm": synth.FOREARM, "thigh": synth.THIGH, "shank": synth.SHANK}


@pytest.mark.parametrize(
    "make",
    [lambda g=g: synth.gesture(g, 2) for g in synth.GESTURES]
    + [lambda n=n: synth.scene(n, 20.0) for n in synth.NON_GESTURES],
    ids=[*synth.GESTURES, *synth.NON_GESTURES],
)
def test_limb_lengths_stay_constant_in_3d(make):
    seq = make()
    for limb, pairs in LIMBS.items():
        for a, b in pairs:
            length = np.linalg.norm(seq.world_m[:, a] - seq.world_m[:, b], axis=1)
            np.testing.assert_allclose(length, LENGTH_S[limb] * synth.SHOULDER_WIDTH_M, rtol=1e-9, err_msg=limb)


def test_the_scripts_really_move_the_body():
    # constant limb lengths would also hold for a figure that never moves
    wave = synth.gesture("wave_right", 1)
    rise = wave.world_m[:, 2, 1] - wave.world_m[:, 4, 1]  # wrist above the shoulder (m, y is down)
    assert rise.min() < -0.4 and rise.max() > 0.1
    walk = synth.scene("walk", 20.0)
    assert np.ptp(walk.world_m[:, 8, 0]) > 2.0  # metres walked across
    turn = synth.scene("turn", 20.0)
    width = np.abs(turn.world_m[:, 2, 0] - turn.world_m[:, 5, 0])
    assert width.min() < 0.5 * width.max()  # shoulders overlap when side-on


def test_body_size_and_placement_in_pixels():
    seq = synth.gesture("bow", 1, shoulder_width_px=150.0, position_px=(400.0, 200.0), sway_m=0.0)
    j0 = seq.joints[0]
    assert np.hypot(*(j0[2, :2] - j0[5, :2])) == pytest.approx(150.0)
    assert j0[1, :2] == pytest.approx([400.0, 200.0])
    assert seq.shoulder_width_px == pytest.approx(150.0)


@pytest.mark.parametrize("pair", [("wave_right", "wave_left"), ("handshake_right", "handshake_left")])
def test_left_gestures_are_the_mirror_images_of_the_right(pair):
    # The left arm's script is built by reflecting the right arm's targets in
    # the body's midplane, not by mirroring the image: this checks the figure.
    right = synth.gesture(pair[0], 2, position_px=(250.0, 190.0), sway_m=0.0)
    left = synth.gesture(pair[1], 2, position_px=(640.0 - 250.0, 190.0), sway_m=0.0)
    m = perturb.mirror(right.joints)
    np.testing.assert_allclose(m[..., :2], left.joints[..., :2], atol=1e-9)
    assert [r.label for r in synth.gesture(pair[0], 2, capture=synth.Capture(mirror=True)).repetitions] == [pair[1]] * 2


def test_the_trajectory_does_not_depend_on_the_frame_rate():
    a = synth.gesture("wave_left", 2, capture=synth.Capture(fps=10))
    b = synth.gesture("wave_left", 2, capture=synth.Capture(fps=30))
    assert a.repetitions == b.repetitions
    np.testing.assert_allclose(b.time_s[::3], a.time_s, atol=1e-12)
    np.testing.assert_allclose(b.world_m[::3], a.world_m, atol=1e-9)
    walk10, walk30 = (
        synth.scene("walk", 15.0, capture=synth.Capture(fps=10)),
        synth.scene("walk", 15.0, capture=synth.Capture(fps=30)),
    )
    np.testing.assert_allclose(walk30.world_m[::3], walk10.world_m, atol=1e-9)


def test_motion_is_smooth():
    # minimum-jerk moves: no frame-to-frame jump of the wrist above its peak speed's frame step
    seq = synth.gesture("handshake_right", 1, capture=synth.Capture(fps=100))
    v = np.linalg.norm(np.diff(seq.world_m[:, 4], axis=0), axis=1) * 100  # m/s
    a = np.abs(np.diff(v)) * 100  # m/s^2
    assert v.max() < 3.0 and a.max() < 40.0


def test_jitter_statistics():
    clean = synth.gesture("pray", 3, capture=synth.Capture(seed=5))
    noisy = synth.gesture("pray", 3, capture=synth.Capture(jitter_px=3.0, seed=5))
    both = present(clean.joints) & present(noisy.joints)
    d = (noisy.joints - clean.joints)[both][:, :2]
    assert len(d) > 2000
    assert np.abs(d.mean(axis=0)).max() < 0.15
    assert d.std(axis=0) == pytest.approx([3.0, 3.0], rel=0.05)
    assert abs(np.corrcoef(d.T)[0, 1]) < 0.05
    assert np.array_equal(present(clean.joints), present(noisy.joints))


def test_missing_joints_and_hips_out_of_view():
    clean = synth.gesture("bow", 2, capture=synth.Capture(seed=3))
    dropped = synth.gesture("bow", 2, capture=synth.Capture(missing=0.2, seed=3))
    was = present(clean.joints)
    lost = was & ~present(dropped.joints)
    assert lost.sum() / was.sum() == pytest.approx(0.2, abs=0.02)
    cropped = synth.gesture("bow", 2, capture=synth.Capture(crop_hips=True))
    seen = present(cropped.joints)
    assert not seen[:, [8, 9, 12]].any()  # hips never in view
    assert seen[:, [0, 1, 2, 5]].all()  # head and shoulders always
    neck = np.median(clean.joints[:, 1, 1])
    limit = neck + 0.9 * clean.shoulder_width_px
    assert np.all(cropped.joints[seen][:, 1] <= limit + 1e-9)


def test_a_turned_away_face_is_not_seen():
    seq = synth.scene("turn", 30.0)
    yaw = np.arctan2(seq.world_m[:, 5, 2] - seq.world_m[:, 2, 2], seq.world_m[:, 5, 0] - seq.world_m[:, 2, 0])
    nose = present(seq.joints)[:, 0]
    assert nose[np.abs(yaw) < np.radians(30)].all()
    assert not nose[np.abs(yaw) > np.radians(85)].any()


def test_amplitudes_match_the_thesis_recordings(thesis_dir):
    # wrist height over the shoulder at the wave (shoulder widths), the
    # sideways swing of the raised wrist, and the nose's drop at a bow.
    def wave_stats(j):
        sw = np.median(np.abs(j[:, 2, 0] - j[:, 5, 0]))
        ok = present(j)[:, 4]
        rel = (j[ok, 4, :2] - j[ok, 2, :2]) / sw
        up = rel[:, 1] < -0.3
        return -np.median(rel[up, 1]), np.ptp(rel[up, 0])

    real = [wave_stats(read_thesis_recording(thesis_dir / f"hi_rigth_gesture/hi_r{i}.csv").joints) for i in (1, 2, 5)]
    syn = wave_stats(synth.gesture("wave_right", 3, position_px=(460.0, 270.0)).joints)
    lo, hi = np.min(real, axis=0), np.max(real, axis=0)
    assert lo[0] - 0.2 <= syn[0] <= hi[0] + 0.2, (syn, real)
    assert lo[1] * 0.7 <= syn[1] <= hi[1] * 1.3, (syn, real)

    # the rest pose: the hanging wrist below its shoulder (shoulder widths)
    def hanging(j):
        sw = np.median(np.abs(j[:, 2, 0] - j[:, 5, 0]))
        ok = present(j)[:, 4] & present(j)[:, 2]
        return np.percentile((j[ok, 4, 1] - j[ok, 2, 1]) / sw, 90)

    real_rest = [
        hanging(read_thesis_recording(thesis_dir / f).joints)
        for f in ("hi_rigth_gesture/hi_r1.csv", "bow_gesture/bow.csv")
    ]
    assert min(real_rest) - 0.1 <= hanging(synth.gesture("wave_right", 1).joints) <= max(real_rest) + 0.1, real_rest

    bow = read_thesis_recording(thesis_dir / "bow_gesture/bow.csv").joints
    sw = np.median(np.abs(bow[:, 2, 0] - bow[:, 5, 0]))
    real_drop = (np.percentile(bow[:, 0, 1], 99) - np.percentile(bow[:, 0, 1], 30)) / sw
    s = synth.gesture("bow", 3)
    syn_drop = (s.joints[:, 0, 1].max() - s.joints[0, 0, 1]) / s.shoulder_width_px
    assert syn_drop == pytest.approx(real_drop, rel=0.25)


def test_a_longer_wave_swings_longer_and_is_recognisable_as_early():
    short, long = synth.gesture("wave_right", 1, sway_m=0.0), synth.gesture("wave_right", 1, wave_cycles=5, sway_m=0.0)
    (a,), (b,) = short.repetitions, long.repetitions
    assert a.recognisable_s == pytest.approx(b.recognisable_s)  # same seed, same raise and first cycle
    # three more cycles; one cycle = recognisable - start - the raise (1.2 s +-10 %)
    assert (b.end_s - b.start_s) - (a.end_s - a.start_s) == pytest.approx(
        3 * (a.recognisable_s - a.start_s - 1.2), rel=0.3
    )
    # the forearm keeps swinging: the wrist crosses its mean sideways position at least twice per cycle
    x = long.world_m[:, 4, 0] - long.world_m[:, 3, 0]
    up = (long.time_s > b.recognisable_s - 1.0) & (long.time_s < b.end_s - 1.0)
    crossings = np.sum(np.diff(np.sign(x[up] - np.mean(x[up]))) != 0)
    assert crossings >= 2 * 3


def test_bad_parameters_are_one_line_errors():
    with pytest.raises(ValueError, match="unknown gesture"):
        synth.gesture("salute")
    with pytest.raises(ValueError, match="unknown activity"):
        synth.scene("juggle", 5.0)
    with pytest.raises(ValueError, match="fps"):
        synth.gesture("bow", capture=synth.Capture(fps=0))


def test_the_old_module_name_still_works_with_a_deprecation_warning():
    with pytest.deprecated_call(match="use hri_intent.evaluation.synth"):
        from hri_intent import synth as old
    assert old is synth
