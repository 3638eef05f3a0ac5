"""Synthetic BODY_25 motion: greeting gestures and everyday non-gestures.

A 3D stick figure (limb lengths fixed, in units of the shoulder width S)
moves by scripted key poses joined by minimum-jerk interpolation
(s = 10 u^3 - 15 u^4 + 6 u^5), plus smooth oscillations (a wave's forearm
swings, the arm swing of walking) with minimum-jerk envelopes. The arms
follow wrist targets through two-link inverse kinematics (elbow towards a
fixed pole: down, out and back), so upper arm and forearm keep their length
in 3D whatever the script asks. A pinhole camera projects the figure.

Frames and units:
* world / camera frame: metres, x to the image's right, y down, z forward
  from the camera; the person faces the camera (their right arm on the
  image's left), the mid-hip at depth ``distance_m``;
* trunk frame: the camera frame turned by the body's yaw (about y) and the
  trunk's forward pitch (about x, positive = towards the camera, a bow);
  wrist targets are given in it relative to their shoulder, in S;
* output: pixels (x right, y down) and an OpenPose-like confidence; a joint
  not seen (outside the image, the face turned away, cropped, dropped) is
  (0, 0, 0), as OpenPose writes it.

The trajectory is a function of continuous time; frames sample it at
``fps``, so the motion does not depend on the frame rate. Proportions,
amplitudes and durations follow the thesis recordings (``hi_r*``,
``handshake_r*``, ``bow.csv``, 10 FPS, shoulders 165-200 px apart; default 170): upper arm
0.71 S, forearm 0.68 S, neck to mid-hip 1.38 S, nose 0.6 S above the neck;
a wave raises the elbow to shoulder height and swings the forearm about
+-34 degrees around the vertical (full swing ~1.4 s); a handshake holds the
hand out ~2 s; a bow drops the nose ~1 S in ~1 s and comes back in ~1 s.

Only numpy; no training dependencies.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..body25 import Joint
from . import perturb

__all__ = ["GESTURES", "NON_GESTURES", "Camera", "Capture", "Repetition", "Sequence", "gesture", "scene"]

GESTURES = ("handshake_right", "handshake_left", "wave_right", "wave_left", "bow", "pray")
NON_GESTURES = (
    "stand",
    "walk",
    "walk_towards",
    "scratch_head",
    "point",
    "cross_arms",
    "drink",
    "phone",
    "turn",
    "sit_down",
)

SHOULDER_WIDTH_M = 0.36  # S in metres (OpenPose shoulder keypoints, an adult)
# Body proportions in S (measured on the thesis recordings where they show, anthropometric otherwise).
UPPER_ARM = 0.71
FOREARM = 0.68
NECK_TO_HIP = 1.38
HIP_HALF_WIDTH = 0.29
THIGH = 1.25
SHANK = 1.2
REACH = UPPER_ARM + FOREARM
# Head points relative to the neck (trunk frame, S): right side is -x.
HEAD = {
    Joint.NOSE: (0.0, -0.6, -0.3),
    Joint.R_EYE: (-0.1, -0.68, -0.25),
    Joint.L_EYE: (0.1, -0.68, -0.25),
    Joint.R_EAR: (-0.22, -0.56, 0.05),
    Joint.L_EAR: (0.22, -0.56, 0.05),
}
# Typical OpenPose confidences per joint (face high, hips low).
CONFIDENCE = np.array(
    [
        0.88,
        0.75,
        0.62,
        0.7,
        0.68,
        0.62,
        0.7,
        0.68,
        0.45,
        0.4,
        0.55,
        0.55,
        0.4,
        0.55,
        0.55,
        0.9,
        0.9,
        0.85,
        0.85,
        0.5,
        0.5,
        0.5,
        0.5,
        0.5,
        0.5,
    ]
)

# Wrist targets of the right arm relative to the right shoulder (trunk frame, S).
# The left arm uses the same targets reflected (x -> -x).
REST = (-0.14, 1.36, -0.1)  # arm hanging, nearly straight
WAVE = (-0.85, -0.8, -0.1)  # forearm up, elbow out near shoulder height
HANDSHAKE = (-0.4, -0.15, -1.25)  # arm held out towards the camera at shoulder height, as in handshake_r*
PRAY = (0.45, 0.55, -0.55)  # wrists at the chest's midline, in front
SCRATCH = (0.25, -0.95, -0.05)
POINT = (-0.9, -0.1, -0.9)
CROSS = (0.75, 0.6, -0.45)
MOUTH = (0.45, -0.45, -0.45)
EAR = (0.25, -0.55, 0.0)
# The neck's pixel at rest: centred, so a wave of either arm stays in view
# (the thesis recordings have the neck at x ~470, where a left wave would
# leave the image), and 30-80 px higher than theirs so the hips stay inside a
# 480 px high image (the recordings' y reach 537: their images were taller).
NECK_PX = (320.0, 200.0)
POLE = np.array([-0.6, 1.0, 0.4]) / np.linalg.norm([-0.6, 1.0, 0.4])  # right elbow direction hint (out, down, back)


@dataclass(frozen=True)
class Camera:
    width_px: int = 640
    height_px: int = 480
    focal_px: float = 500.0  # used only when no shoulder width in px is given (~65 degree field of view at 640 px)


@dataclass(frozen=True)
class Capture:
    """How the figure is seen: frame rate and the pose estimator's faults."""

    fps: float = 10.0
    jitter_px: float = 0.0  # Gaussian noise on x, y of every present joint
    missing: float = 0.0  # probability of each joint entry being dropped
    crop_hips: bool = False  # joints below neck + 0.9 S out of view (perturb.crop_hips)
    mirror: bool = False  # x -> width - x, left/right swapped (as perturb.mirror)
    seed: int = 0


@dataclass(frozen=True)
class Repetition:
    label: str
    start_s: float  # the body starts to leave the rest pose
    end_s: float  # back at rest (or the last movement ended)
    # the gesture can be told: a wave's raise and two swings, the hand held out, the bow's bottom, hands joined
    recognisable_s: float


@dataclass(frozen=True)
class Sequence:
    name: str
    time_s: np.ndarray  # (n,)
    joints: np.ndarray  # (n, 25, 3) x_px, y_px, confidence; missing = (0, 0, 0)
    world_m: np.ndarray  # (n, 25, 3) the figure before projection and capture faults (camera frame, m)
    repetitions: list[Repetition] = field(default_factory=list)
    shoulder_width_px: float = 0.0  # at rest, at the person's distance


def minimum_jerk(u: np.ndarray) -> np.ndarray:
    u = np.clip(u, 0.0, 1.0)
    return u * u * u * (10 - 15 * u + 6 * u * u)


class _Script:
    """Channels (vectors) with key values in time; between keys the value moves
    by minimum jerk. ``move`` sets targets for some channels over a duration,
    ``hold`` waits, ``osc`` adds a sine with minimum-jerk onset and offset."""

    def __init__(self, **rest):
        self.t = 0.0
        self.keys = {k: [(0.0, np.asarray(v, float))] for k, v in rest.items()}
        self.oscillations: list[tuple] = []

    def move(self, duration_s: float, **targets) -> _Script:
        for k, v in targets.items():
            keys = self.keys[k]
            if keys[-1][0] < self.t:
                keys.append((self.t, keys[-1][1]))
            keys.append((self.t + duration_s, np.asarray(v, float)))
        self.t += duration_s
        return self

    def hold(self, duration_s: float) -> _Script:
        self.t += duration_s
        return self

    def osc(self, channel: str, duration_s: float, period_s: float, amplitude, ramp_s: float) -> None:
        """A sine on ``channel`` from now for ``duration_s`` (does not advance the clock)."""
        self.oscillations.append((channel, self.t, self.t + duration_s, period_s, np.asarray(amplitude, float), ramp_s))

    def value(self, channel: str, t: np.ndarray) -> np.ndarray:
        keys = self.keys[channel]
        kt = np.array([k[0] for k in keys])
        kv = np.stack([k[1] for k in keys]).reshape(len(keys), -1)
        i = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, len(kt) - 1)
        j = np.minimum(i + 1, len(kt) - 1)
        span = np.where(kt[j] > kt[i], kt[j] - kt[i], 1.0)
        s = minimum_jerk((t - kt[i]) / span)[:, None]
        out = kv[i] + s * (kv[j] - kv[i])
        for ch, a, b, period, amp, ramp in self.oscillations:
            if ch != channel:
                continue
            env = minimum_jerk((t - a) / ramp) * minimum_jerk((b - t) / ramp)
            out = out + (env * np.sin(2 * np.pi * (t - a) / period))[:, None] * amp.reshape(1, -1)
        return out


def _rot_x(a: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotations about x; a > 0 tilts 'up' (-y) towards the camera (-z)."""
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def _rot_y(a: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotations about the vertical; a > 0 turns the person's front (-z) towards +x."""
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, z, -s], -1), np.stack([z, o, z], -1), np.stack([s, z, c], -1)], -2)


def _apply(R: np.ndarray, v) -> np.ndarray:
    v = np.asarray(v, float)
    return np.einsum("nij,nj->ni", R, np.broadcast_to(v, (R.shape[0], 3)) if v.ndim == 1 else v)


def two_link_ik(shoulder: np.ndarray, target: np.ndarray, pole: np.ndarray, upper: float, fore: float):
    """Elbow and wrist (n, 3) reaching for ``target`` with the elbow bent towards
    ``pole``; a target out of reach is approached along the same line."""
    d = target - shoulder
    dist = np.linalg.norm(d, axis=1, keepdims=True)
    u = d / np.maximum(dist, 1e-12)
    r = np.clip(dist, abs(upper - fore) + 1e-6, (upper + fore) * (1 - 1e-6))
    cos_a = (upper**2 + r**2 - fore**2) / (2 * upper * r)
    w = pole - np.sum(pole * u, axis=1, keepdims=True) * u
    w /= np.maximum(np.linalg.norm(w, axis=1, keepdims=True), 1e-12)
    elbow = shoulder + upper * (cos_a * u + np.sqrt(1 - cos_a**2) * w)
    return elbow, shoulder + r * u


def _pose(script: _Script, t: np.ndarray, S: float) -> np.ndarray:
    """(n, 25, 3) joints in the camera frame (m)."""
    n = len(t)
    v = {k: script.value(k, t) for k in script.keys}
    root = v["root"]
    yaw, pitch = v["yaw"][:, 0], v["pitch"][:, 0]
    sit = v["sit"][:, 0]
    R_body = _rot_y(yaw)
    R_trunk = R_body @ _rot_x(pitch)
    J = np.zeros((n, 25, 3))
    hip = root + np.array([0.0, 0.45, 0.0]) * sit[:, None]  # sitting lowers the pelvis by 0.45 m
    J[:, Joint.MID_HIP] = hip
    J[:, Joint.NECK] = hip + _apply(R_trunk, [0.0, -NECK_TO_HIP * S, 0.0])
    R_head = R_trunk @ _rot_x(v["head"][:, 0])
    for k, p in HEAD.items():
        J[:, k] = J[:, Joint.NECK] + _apply(R_head, np.asarray(p) * S)
    arms = (
        (Joint.R_SHOULDER, Joint.R_ELBOW, Joint.R_WRIST, "rw", "rsw"),
        (Joint.L_SHOULDER, Joint.L_ELBOW, Joint.L_WRIST, "lw", "lsw"),
    )
    for side, (sh, el, wr, ch, sw) in enumerate(arms):
        sign = -1.0 if side == 0 else 1.0  # the right arm is on -x
        J[:, sh] = J[:, Joint.NECK] + _apply(R_trunk, [sign * 0.5 * S, 0.0, 0.0])
        local = v[ch] * S
        # forearm swing (rad, positive towards the midline) about a point a forearm below the wrist
        a = v[sw][:, 0]
        local = local + np.stack([-sign * FOREARM * S * np.sin(a), FOREARM * S * (1 - np.cos(a)), 0 * a], -1)
        pole = _apply(R_trunk, POLE * [-sign, 1, 1])
        J[:, el], J[:, wr] = two_link_ik(J[:, sh], J[:, sh] + _apply(R_trunk, local), pole, UPPER_ARM * S, FOREARM * S)
    legs = (
        (Joint.R_HIP, Joint.R_KNEE, Joint.R_ANKLE, Joint.R_BIG_TOE, Joint.R_SMALL_TOE, Joint.R_HEEL, "rleg"),
        (Joint.L_HIP, Joint.L_KNEE, Joint.L_ANKLE, Joint.L_BIG_TOE, Joint.L_SMALL_TOE, Joint.L_HEEL, "lleg"),
    )
    for side, (hp, kn, an, big, small, heel, ch) in enumerate(legs):
        sign = -1.0 if side == 0 else 1.0
        J[:, hp] = hip + _apply(R_body, [sign * HIP_HALF_WIDTH * S, 0.0, 0.0])
        thigh = v[ch][:, 0] + sit * np.pi / 2  # hip flexion (rad, forward)
        knee = v[ch][:, 1] + sit * np.pi / 2  # knee flexion (rad, the shank back)
        J[:, kn] = J[:, hp] + _apply(R_body, THIGH * S * np.stack([0 * thigh, np.cos(thigh), -np.sin(thigh)], -1))
        shank = thigh - knee
        J[:, an] = J[:, kn] + _apply(R_body, SHANK * S * np.stack([0 * shank, np.cos(shank), -np.sin(shank)], -1))
        J[:, heel] = J[:, an] + _apply(R_body, [0.0, 0.08 * S, 0.12 * S])
        J[:, big] = J[:, an] + _apply(R_body, [-sign * 0.05 * S, 0.15 * S, -0.55 * S])
        J[:, small] = J[:, an] + _apply(R_body, [sign * 0.1 * S, 0.15 * S, -0.45 * S])
    return J


def _mirror_target(p) -> tuple:
    return (-p[0], p[1], p[2])


class _Figure:
    """A script with the figure's channels at rest, and the repetitions it performs."""

    def __init__(self, root_m, speed: float, amplitude: float, rng: np.random.Generator):
        self.s = _Script(
            root=root_m,
            yaw=[0.0],
            pitch=[0.0],
            head=[0.0],
            sit=[0.0],
            rw=REST,
            lw=_mirror_target(REST),
            rsw=[0.0],
            lsw=[0.0],
            rleg=[0.0, 0.0],
            lleg=[0.0, 0.0],
        )
        self.speed, self.amp, self.rng = speed, amplitude, rng
        self.reps: list[Repetition] = []

    def d(self, seconds: float) -> float:
        """A duration at this speed, varied +-10 % as a person does."""
        return seconds / self.speed * float(self.rng.uniform(0.9, 1.1))

    def gesture(self, label: str, lower: bool = True, wave_cycles: int = 2) -> None:
        s, a = self.s, self.amp
        start = s.t
        side = "l" if label.endswith("_left") else "r"
        tgt = (lambda p: _mirror_target(p)) if side == "l" else (lambda p: p)
        if label.startswith("wave"):
            s.move(self.d(1.2), **{f"{side}w": tgt(WAVE)})
            period = self.d(1.4)
            s.osc(f"{side}sw", wave_cycles * period, period, [np.radians(34) * a], min(0.3, period / 3))
            s.hold(wave_cycles * period)
            recognisable = s.t - period * (wave_cycles - 1)  # after the raise and two swings (one full cycle)
        elif label.startswith("handshake"):
            s.move(self.d(0.9), **{f"{side}w": tgt(HANDSHAKE)})
            recognisable = s.t
            hold = self.d(2.0)
            # a slight shake, ~2.5 Hz (no partner to shake with)
            s.osc(f"{side}w", hold, 0.4, [0.0, 0.02 * a, 0.0], 0.2)
            s.hold(hold)
        elif label == "bow":
            s.move(self.d(1.0), pitch=[np.radians(45) * a], head=[np.radians(10) * a])
            recognisable = s.t
            s.hold(self.d(0.3))
            s.move(self.d(1.0), pitch=[0.0], head=[0.0])
        elif label == "pray":
            s.move(self.d(0.9), rw=PRAY, lw=_mirror_target(PRAY), head=[np.radians(10) * a])
            recognisable = s.t
            s.hold(self.d(1.5))
        else:
            raise ValueError(f"unknown gesture {label!r}; expected one of {', '.join(GESTURES)}")
        if lower and label != "bow":
            s.move(self.d(0.9), rw=REST, lw=_mirror_target(REST), head=[0.0])
        self.reps.append(Repetition(label, start, s.t, recognisable))

    def activity(self, name: str) -> None:
        """One bout of a non-gesture (a few seconds)."""
        s = self.s
        if name == "stand":
            s.hold(self.d(5.0))
        elif name in ("scratch_head", "point", "drink", "phone"):
            target = {"scratch_head": SCRATCH, "point": POINT, "drink": MOUTH, "phone": EAR}[name]
            s.move(self.d(0.9), rw=target, head=[np.radians(-15)] if name == "drink" else [0.0])
            hold = self.d({"scratch_head": 2.0, "point": 2.0, "drink": 1.5, "phone": 4.0}[name])
            if name == "scratch_head":
                s.osc("rw", hold, 0.33, [0.0, 0.05 * self.amp, 0.0], 0.2)
            s.hold(hold)
            s.move(self.d(0.9), rw=REST, head=[0.0])
        elif name == "cross_arms":
            s.move(self.d(1.2), rw=CROSS, lw=_mirror_target(CROSS)).hold(self.d(4.0))
            s.move(self.d(1.2), rw=REST, lw=_mirror_target(REST))
        elif name == "turn":
            yaw = float(self.rng.choice([-1, 1])) * np.radians(self.rng.uniform(60, 120)) * self.amp
            s.move(self.d(1.5), yaw=[yaw]).hold(self.d(2.0)).move(self.d(1.5), yaw=[0.0])
        elif name == "sit_down":
            s.move(self.d(1.0), pitch=[np.radians(30)]).move(self.d(1.0), sit=[1.0], pitch=[np.radians(10)])
            s.hold(self.d(3.0)).move(self.d(1.0), pitch=[np.radians(30)]).move(self.d(1.0), sit=[0.0], pitch=[0.0])
        else:
            raise ValueError(f"unknown activity {name!r}; expected one of {', '.join(NON_GESTURES)}")

    def walk(self, duration_s: float, towards: bool, root_m: np.ndarray) -> None:
        """Walking back and forth (across the view or towards the camera and
        back), 1.1 m/s, step period 1 s, arms swinging +-20 degrees in
        counter-phase to the legs, 180-degree turns at each end."""
        s = self.s
        speed_m_s, step_s = 1.1 * self.speed, 1.0 / self.speed
        leg = [np.radians(25) * self.amp, np.radians(20) * self.amp]
        arm_swing = REACH * np.sin(np.radians(20) * self.amp)
        half = 1.2  # metres either side of root_m
        axis = np.array([1.0, 0.0, 0.0]) if not towards else np.array([0.0, 0.0, 1.0])
        direction, pos = 1.0, -half
        # start at one end, facing the way to go (yaw 90 deg: to the image's right; 180: away from the camera)
        s.keys["root"] = [(0.0, root_m + axis * pos)]
        s.keys["yaw"] = [(0.0, np.array([np.pi / 2 if not towards else np.pi]))]
        # knees bent by half the swing: flexion stays >= 0
        s.move(self.d(0.5), rleg=[0.0, leg[1] / 2], lleg=[0.0, leg[1] / 2])
        while s.t < duration_s:
            leg_s = 2 * half / speed_m_s
            for ch, ph in (("rleg", 1), ("lleg", -1)):
                s.osc(ch, leg_s, step_s, [ph * leg[0], leg[1] / 2], 0.4)
            s.osc("rw", leg_s, step_s, [0.0, 0.0, arm_swing], 0.4)  # right arm forward while the right leg is back
            s.osc("lw", leg_s, step_s, [0.0, 0.0, -arm_swing], 0.4)
            pos = -pos
            s.move(leg_s, root=root_m + axis * pos)
            direction = -direction
            yaw = (np.pi / 2 if direction > 0 else -np.pi / 2) if not towards else (np.pi if direction > 0 else 0.0)
            s.move(self.d(1.0), yaw=[yaw])


def _sway(s: _Script, duration_s: float, sway_m: float) -> None:
    """Postural sway of a standing person: ``sway_m`` sideways (a third of it
    up and down) at 0.2 Hz over the whole script."""
    if sway_m:
        now, s.t = s.t, 0.0
        s.osc("root", duration_s + 1.0, 5.0, [sway_m, sway_m / 3, 0.0], 0.5)
        s.t = now


def _figure_setup(camera: Camera, shoulder_width_px: float | None, distance_m: float, position_px, scale: float):
    """Focal length (px) and the mid-hip's world position (m) for a neck at ``position_px``."""
    if distance_m <= 0:
        raise ValueError(f"distance_m must be > 0, not {distance_m}")
    f = camera.focal_px * scale if shoulder_width_px is None else shoulder_width_px * distance_m / SHOULDER_WIDTH_M
    S = SHOULDER_WIDTH_M
    cx, cy = camera.width_px / 2, camera.height_px / 2
    u, v = NECK_PX if position_px is None else position_px
    neck = np.array([(u - cx) * distance_m / f, (v - cy) * distance_m / f, distance_m])
    return f, neck + np.array([0.0, NECK_TO_HIP * S, 0.0])


def _capture(name: str, fig: _Figure, duration_s: float, camera: Camera, f: float, capture: Capture) -> Sequence:
    if capture.fps <= 0:
        raise ValueError(f"fps must be > 0, not {capture.fps}")
    t = np.arange(0.0, duration_s + 1e-9, 1.0 / capture.fps)
    W = _pose(fig.s, t, SHOULDER_WIDTH_M)
    cx, cy = camera.width_px / 2, camera.height_px / 2
    z = np.maximum(W[..., 2], 0.05)
    px = np.stack([cx + f * W[..., 0] / z, cy + f * W[..., 1] / z], -1)
    rng = np.random.default_rng([capture.seed, 1])
    conf = np.clip(CONFIDENCE + rng.normal(0.0, 0.05, size=(len(t), 25)), 0.05, 1.0)
    seen = (px[..., 0] >= 0) & (px[..., 0] < camera.width_px) & (px[..., 1] >= 0) & (px[..., 1] < camera.height_px)
    # The face is found only while it is turned towards the camera: nose and
    # eyes within ~80 degrees of frontal; an ear while its outward normal
    # points no more than 30 degrees away from the camera (yaw > 0 turns the
    # right ear towards it).
    yaw = fig.s.value("yaw", t)[:, 0]
    seen[:, [Joint.NOSE, Joint.R_EYE, Joint.L_EYE]] &= (np.cos(yaw) > 0.17)[:, None]
    seen[:, Joint.R_EAR] &= np.sin(yaw) > -0.5
    seen[:, Joint.L_EAR] &= np.sin(yaw) < 0.5
    J = np.where(seen[..., None], np.concatenate([px, conf[..., None]], -1), 0.0)
    if capture.mirror:
        J = perturb.mirror(J, camera.width_px)
    if capture.crop_hips:
        J = perturb.crop_hips(J)
    if capture.missing:
        J = perturb.drop_joints(J, capture.missing, np.random.default_rng([capture.seed, 2]))
    if capture.jitter_px:
        J = perturb.jitter(J, capture.jitter_px, np.random.default_rng([capture.seed, 3]))
    reps = fig.reps
    if capture.mirror:
        swap = {"right": "left", "left": "right"}
        reps = [
            replace(r, label=r.label.rsplit("_", 1)[0] + "_" + swap[r.label.rsplit("_", 1)[1]]) if "_" in r.label else r
            for r in reps
        ]
    return Sequence(name, t, J, W, reps, f * SHOULDER_WIDTH_M / W[0, Joint.MID_HIP, 2])


def gesture(
    label: str,
    repetitions: int = 1,
    *,
    rest_s: float = 2.5,
    lead_s: float = 2.0,
    tail_s: float = 2.0,
    speed: float = 1.0,
    amplitude: float = 1.0,
    shoulder_width_px: float | None = 170.0,
    distance_m: float = 1.5,
    position_px: tuple[float, float] | None = None,
    scale: float = 1.0,
    lower: bool = True,
    sway_m: float = 0.01,
    wave_cycles: int = 2,
    camera: Camera = Camera(),
    capture: Capture = Capture(),
) -> Sequence:
    """``repetitions`` of one gesture with rests (``rest_s`` +-30 %) between them.

    ``shoulder_width_px`` is the body's size in the image at ``distance_m``
    (None: from ``camera.focal_px * scale``); ``position_px`` is the neck's
    pixel at rest (default: ``NECK_PX``); ``speed`` divides
    every duration, ``amplitude`` scales swings, bow depth and shake;
    ``lower=False`` keeps the last repetition's arm up (as ``hi_r1.csv``
    ends); ``sway_m`` is the postural sway (m, 0.2 Hz); ``wave_cycles`` the
    forearm's full swings (out and back, ~1.4 s each) of a wave.
    """
    if repetitions < 1 or wave_cycles < 1:
        raise ValueError("repetitions and wave_cycles must be >= 1")
    rng = np.random.default_rng([capture.seed, 0])
    f, root = _figure_setup(camera, shoulder_width_px, distance_m, position_px, scale)
    fig = _Figure(root, speed, amplitude, rng)
    fig.s.hold(lead_s)
    for k in range(repetitions):
        if k:
            fig.s.hold(rest_s * float(rng.uniform(0.7, 1.3)))
        fig.gesture(label, lower=lower or k < repetitions - 1, wave_cycles=wave_cycles)
    fig.s.hold(tail_s)
    _sway(fig.s, fig.s.t, sway_m)
    return _capture(label, fig, fig.s.t, camera, f, capture)


def scene(
    name: str,
    duration_s: float = 60.0,
    *,
    speed: float = 1.0,
    amplitude: float = 1.0,
    shoulder_width_px: float | None = 170.0,
    distance_m: float = 1.5,
    position_px: tuple[float, float] | None = None,
    scale: float = 1.0,
    sway_m: float = 0.01,
    walk_distance_m: float = 3.0,
    camera: Camera = Camera(),
    capture: Capture = Capture(),
) -> Sequence:
    """A non-gesture scene lasting ``duration_s``: the activity repeated with
    standing pauses (1-3 s) between bouts. The camera and the person's height
    relative to it are those of a person standing at ``distance_m`` with
    their neck at ``position_px``; ``walk`` goes back and forth across the
    view centre at ``walk_distance_m``, ``walk_towards`` towards the camera
    and back (``walk_distance_m`` +-1.2 m)."""
    rng = np.random.default_rng([capture.seed, 0])
    f, root = _figure_setup(camera, shoulder_width_px, distance_m, position_px, scale)
    if name in ("walk", "walk_towards"):
        root = np.array([0.0, root[1], walk_distance_m])  # same height over the floor, further away, centred
        fig = _Figure(root, speed, amplitude, rng)
        fig.walk(duration_s, name == "walk_towards", root)
    else:
        fig = _Figure(root, speed, amplitude, rng)
        fig.s.hold(1.0)
        while fig.s.t < duration_s:
            fig.activity(name)
            fig.s.hold(float(rng.uniform(1.0, 3.0)))
    _sway(fig.s, duration_s, sway_m)
    return _capture(name, fig, duration_s, camera, f, capture)
