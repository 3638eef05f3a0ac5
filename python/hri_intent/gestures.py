"""The dynamic gesture detector (thesis Sec. 3.4), streaming per person.

Default mode: every joint is smoothed (One Euro filter, confidence weighted;
one-frame jumps dropped; gaps up to ``max_gap_s`` bridged). A movement opens
when an elbow or wrist (relative to its shoulder) or the head's height over
the shoulders moves faster than its gate, stays open down to
``gate_close_fraction`` of it, counts once a joint has moved ``min_move_bw``
from the start pose, and ends after ``still_end_s`` without movement. It is
segmented (extrema of the smoothed speed per body part), each segment is
described by the five segment angles from its valid frames and labelled by
the segment classifier (two-arm segments by rule), and the labels are scored
by the HMM bank (one model per gesture plus a no-gesture model; the best wins
unless it is the no-gesture model or the evidence is too weak), then checked
against the gesture's structure (a greeting's hand not at the face, a
handshake's arm not stretched sideways, a prayer's wrists not crossed, a bow
or prayer facing the camera, a bow's neck staying put). A wave is reported
once it has ``wave_swings`` swings, a handshake once the hand has been held
out ``hold_s``, a bow or prayer once its pose has been held ``hold_s``, any
gesture once the body is back at rest (or when the movement ends); one
report per gesture.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _core
from ._config_base import choice, deprecated_aliases, flag, number
from .body25 import MAX_COORDINATE_PX
from .bundle import BundleError, load_bundle

# The HMM alphabet: segment labels 0..10 (Table 5.1; 3 unused) and an end
# symbol. An HMM has no end state, so a prefix ([1] of a wave [1 4 5 4 0])
# scores as well as the whole; the published bank therefore took handshakes
# for waves. Every sequence gets the end symbol appended, so the models also
# score where a gesture stops.
END_SYMBOL = 11
N_SYMBOLS = 12

__all__ = ["GestureEvent", "GestureConfig", "GestureDetector"]

# The defaults are the core's (cpp/include/hri_intent/gesture.hpp), written there only.
_CORE = _core.GestureConfig()
WINDOWS = ("flat", "hanning", "hamming", "bartlett", "blackman")  # the core's smoothing windows
ANGLES = ("geometric", "published")  # the core's segment-angle formulas
# Bounds of the [gestures] keys by unit (GestureConfig.validate)
MAX_S = 3600.0  # durations (s)
MAX_HZ = 1000.0  # filter cutoffs (Hz)
MAX_BW = 100.0  # distances (shoulder widths)
MAX_BW_PER_S = 1000.0  # speeds (shoulder widths / s)
MAX_NATS = 1e6  # log-likelihood margins and penalties (nats)
MAX_FRAMES = 16384  # frames buffered per person (10 MB; 9 minutes at 30 FPS)


# [gestures] keys the live system applies to the core's answers (it has the front end's hands)
_LIVE_ONLY = frozenset({"wave_min_open_hand_fraction"})


@dataclass(frozen=True)
class GestureConfig:
    """The ``[gestures]`` section: the core's GestureConfig (``core()``), each field checked by ``validate()``."""

    thesis_compatible: bool = _CORE.thesis_compatible  # thesis pixel gates / 10 FPS instead of body widths per second
    # Default mode's landmark filter (One Euro: cutoff = min_cutoff + beta * speed in shoulder widths / s)
    filter_min_cutoff_hz: float = _CORE.filter_min_cutoff_hz
    filter_beta: float = _CORE.filter_beta
    filter_d_cutoff_hz: float = _CORE.filter_d_cutoff_hz
    # joint confidence from which a measurement counts fully
    filter_full_confidence: float = _CORE.filter_full_confidence
    jump_bw: float = _CORE.jump_bw  # a jump beyond jump_bw + jump_bw_per_s * dt waits for the next frame to confirm it
    jump_bw_per_s: float = _CORE.jump_bw_per_s
    max_gap_s: float = _CORE.max_gap_s  # joint gaps up to this long are bridged linearly (s)
    speed_span_s: float = _CORE.speed_span_s  # speeds are displacements of the filtered joints over this span (s)
    # elbow / wrist speed relative to its shoulder that opens a movement (shoulder widths / s)
    gate_bw_per_s: float = _CORE.gate_bw_per_s
    trunk_gate_bw_per_s: float = _CORE.trunk_gate_bw_per_s  # the same for the head's height over the shoulders
    gate_close_fraction: float = _CORE.gate_close_fraction  # a movement stays open down to this fraction of the gates
    min_move_bw: float = _CORE.min_move_bw  # a movement counts once a watched joint moved this far from its start pose
    # a handshake is reported once its hand is held out this long, a bow or prayer once held (s)
    hold_s: float = _CORE.hold_s
    wave_swings: int = _CORE.wave_swings  # a wave is reported once this many forearm swings are recognised
    gate_px: float = _CORE.gate_px  # thesis mode: per-frame move (px)
    trunk_gate_px: float = _CORE.trunk_gate_px
    # A gesture ends after this long without movement (s). The thesis used 2 s
    # (it merges bow.csv's bows); 0.7 s is the shortest that, leave-one-recording-
    # out, keeps every thesis and synthetic gesture whole under the perturbations
    # (0.5 splits synthetic bows) and answers a gesture not seen back at rest
    # within 1.5 s of its end (1.0 s: up to 2.5 s).
    still_end_s: float = _CORE.still_end_s
    # the same while an arm is raised (a wave pausing, a hand held out) or the trunk bent
    still_end_raised_s: float = _CORE.still_end_raised_s
    # a movement from an arm raised to both arms down ends an earlier gesture
    ignore_lowering: bool = _CORE.ignore_lowering
    max_gesture_s: float = _CORE.max_gesture_s  # longer movements are cut and classified (s)
    max_frames: int = _CORE.max_frames  # per-person frame buffer bound
    window: str = _CORE.window
    window_s: float = _CORE.window_s  # smoothing window (s)
    window_frames: int = _CORE.window_frames  # thesis mode: smoothing window (frames)
    min_segment_bw: float = _CORE.min_segment_bw  # minimum joint travel of a segment (shoulder widths)
    angles: str = _CORE.angles  # segment-angle formulas: "geometric" (default) or "published" (thesis mode)
    # log-likelihood margin over the runner-up below which nothing is reported
    reject_margin: float = _CORE.reject_margin
    min_loglik_per_symbol: float = _CORE.min_loglik_per_symbol
    split_penalty: float = _CORE.split_penalty  # nats per extra gesture to split one movement's labels (inf: never)
    # The hand height tells an arm's wave from its handshake: a handshake
    # whose hand rose this far above its shoulder (shoulder widths) is that
    # arm's wave (a fast wave swings during the raise and segments like a
    # handshake; thesis Fig. 5.11), a wave whose hand never did is that arm's
    # handshake (the shaking segments like a forearm swing). Waves in the
    # thesis recordings reach 0.8-1.0, handshakes at most 0.25. inf disables (thesis mode).
    wave_hand_above_shoulder_bw: float = _CORE.wave_hand_above_shoulder_bw
    # The greeting cues (docs: Gestures, the greeting cues). A wave: the raised wrist turns back sideways
    # by at least wave_min_swing_bw (shoulder widths; a still wrist jitters 0.02-0.05), wave_min_turns
    # times in a row, each wave_min_half_period_s..wave_max_half_period_s after the last (0.5-3.3 Hz)
    wave_min_swing_bw: float = _CORE.wave_min_swing_bw
    wave_min_turns: int = _CORE.wave_min_turns
    wave_min_half_period_s: float = _CORE.wave_min_half_period_s
    wave_max_half_period_s: float = _CORE.wave_max_half_period_s
    pray_hold_s: float = _CORE.pray_hold_s  # a prayer once the hands are held joined at the chest this long (s)
    # no handshake while the other wrist is up less than this far below its shoulder (shoulder widths:
    # both hands up in front of the chest is signing or talking with the hands); inf: never
    handshake_other_hand_below_shoulder_bw: float = _CORE.handshake_other_hand_below_shoulder_bw
    # A wave is made with an open hand: a wave whose hand was seen (vision.hand_every) but open in
    # less than this fraction of its frames is dropped (signing and talking hands swing fists and
    # pointing fingers; a waving hand is open in 0.5-1 of its frames, one flapping its fingers in about
    # half, a blurred one in a third); 0: the hand's shape is not used. Read by the live system, which
    # has the hands (hri_intent.hand_shape), not by the core.
    wave_min_open_hand_fraction: float = 0.34

    def validate(self) -> GestureConfig:
        """Every key (the core checks only part of them, with a message that names none). The upper bounds
        lie orders of magnitude past the defaults, where a value stops meaning anything (a gesture an hour
        long, a person a hundred shoulder widths wide) or exhausts memory (max_frames: 616 bytes a frame,
        reserved per person)."""
        for name in ("thesis_compatible", "ignore_lowering"):
            flag(f"gestures.{name}", getattr(self, name))
        for name in ("filter_min_cutoff_hz", "filter_d_cutoff_hz"):
            number(f"gestures.{name}", getattr(self, name), 0, MAX_HZ, lo_open=True)
        for name in ("speed_span_s", "still_end_s"):
            number(f"gestures.{name}", getattr(self, name), 0, MAX_S, lo_open=True)
        for name in ("max_gap_s", "hold_s", "still_end_raised_s", "window_s"):
            number(f"gestures.{name}", getattr(self, name), 0, MAX_S)
        for name in ("filter_beta", "jump_bw_per_s", "gate_bw_per_s", "trunk_gate_bw_per_s"):
            number(f"gestures.{name}", getattr(self, name), 0, MAX_BW_PER_S)
        for name in ("jump_bw", "min_move_bw", "min_segment_bw"):
            number(f"gestures.{name}", getattr(self, name), 0, MAX_BW)
        for name in ("gate_px", "trunk_gate_px"):
            number(f"gestures.{name}", getattr(self, name), 0, MAX_COORDINATE_PX)
        for name in ("filter_full_confidence", "gate_close_fraction"):
            number(f"gestures.{name}", getattr(self, name), 0, 1, lo_open=True)
        number(
            "gestures.max_gesture_s",
            self.max_gesture_s,
            self.still_end_s,
            MAX_S,
            lo_open=True,
            note="more than still_end_s",
        )
        number("gestures.wave_swings", self.wave_swings, 1, 1000, integer=True)
        number("gestures.max_frames", self.max_frames, 8, MAX_FRAMES, integer=True)
        number("gestures.window_frames", self.window_frames, 1, 1000, integer=True)
        choice("gestures.window", self.window, WINDOWS)
        choice("gestures.angles", self.angles, ANGLES)
        number("gestures.reject_margin", self.reject_margin, 0, MAX_NATS)
        # a mean log-probability per symbol is at most 0: a floor above it rejects every gesture
        number("gestures.min_loglik_per_symbol", self.min_loglik_per_symbol, -MAX_NATS, 0)
        number("gestures.split_penalty", self.split_penalty, 0, MAX_NATS, inf=True)
        number("gestures.wave_hand_above_shoulder_bw", self.wave_hand_above_shoulder_bw, -MAX_BW, MAX_BW, inf=True)
        number("gestures.wave_min_open_hand_fraction", self.wave_min_open_hand_fraction, 0, 1)
        number("gestures.wave_min_swing_bw", self.wave_min_swing_bw, 0, MAX_BW, lo_open=True)
        number("gestures.wave_min_turns", self.wave_min_turns, 2, 1000, integer=True)
        number("gestures.wave_min_half_period_s", self.wave_min_half_period_s, 0, MAX_S)
        number(
            "gestures.wave_max_half_period_s",
            self.wave_max_half_period_s,
            self.wave_min_half_period_s,
            MAX_S,
            lo_open=True,
            note="more than wave_min_half_period_s",
        )
        number("gestures.pray_hold_s", self.pray_hold_s, 0, MAX_S)
        number(
            "gestures.handshake_other_hand_below_shoulder_bw",
            self.handshake_other_hand_below_shoulder_bw,
            -MAX_BW,
            MAX_BW,
            inf=True,
        )
        return self

    def core(self) -> Any:
        c = _core.GestureConfig()
        for name, value in self.__dict__.items():
            if name not in _LIVE_ONLY:
                setattr(c, name, value)
        return c

    @staticmethod
    def thesis() -> GestureConfig:
        """Thesis-compatible: pixel gates per frame, 10 FPS timing, published angles and segment table."""
        return GestureConfig(
            thesis_compatible=True,
            angles="published",
            still_end_s=2.0,
            ignore_lowering=False,
            wave_hand_above_shoulder_bw=float("inf"),
        )


__getattr__ = deprecated_aliases(__name__, {"GestureSettings": GestureConfig})


@dataclass(frozen=True)
class GestureEvent:
    person: int
    label: str  # handshake_right, handshake_left, wave_right, wave_left, bow, pray ("right" = subject's right arm)
    start_s: float
    end_s: float
    score: float  # posterior of the winning model among all models (equal priors), in [0, 1]
    log_likelihoods: dict[str, float] = field(default_factory=dict)
    segment_labels: tuple[int, ...] = ()
    margin: float = float("inf")  # log-likelihood of the winner minus the runner-up
    # "hand_above_shoulder": the bank said handshake, the hand height (or an upright forearm beside the
    # head, the elbow low) says wave;
    # "hand_below_shoulder": the bank said wave, the hand never rose above the shoulder;
    # "wave_swing": the arm swung sideways in rhythm (a wave, whatever the bank said, or before it decided);
    # "hands_joined": the hands were held joined at the chest (a prayer); None: the bank's own answer
    # (score: the bank's posterior; 1.0 when a cue decided alone)
    rule: str | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "person": self.person,
            "start_s": round(self.start_s, 3),
            "end_s": round(self.end_s, 3),
            "label": self.label,
            "score": round(self.score, 4),
            "margin": round(self.margin, 4) if np.isfinite(self.margin) else None,
            "segment_labels": list(self.segment_labels),
            "rule": self.rule,
            "log_likelihoods": {k: (round(v, 4) if np.isfinite(v) else None) for k, v in self.log_likelihoods.items()},
        }


class GestureDetector:
    """One streaming detector per person id, sharing one classifier.

    Parameters
    ----------
    bundle : path, dict or None
        A model bundle with gesture models; None: the shipped one.
    settings : GestureConfig or None
        The ``[gestures]`` section (validated here); None: the defaults.
    """

    def __init__(self, bundle: str | Path | dict | None = None, settings: GestureConfig | None = None):
        b = bundle if isinstance(bundle, dict) else load_bundle(bundle)
        g = b.get("gestures")
        if g is None:
            raise BundleError("the bundle has no gesture models; retrain with `hri-intent train`")
        self.settings = (settings or GestureConfig()).validate()
        self.names = list(g["labels"]) + [g["no_gesture"]]
        models = [g["hmm"][n] for n in self.names]
        # Models with one symbol beyond the segment labels were trained with the end symbol.
        end_symbol = END_SYMBOL if models[0].n_symbols == END_SYMBOL + 1 else -1
        if self.settings.angles not in g["segment_classifier"]:
            raise BundleError(f"the bundle has no segment classifier for {self.settings.angles!r} angles")
        rules = [
            (self.names.index(f"handshake_{side}"), self.names.index(f"wave_{side}"), arm)
            for arm, side in enumerate(("right", "left"))
            if f"handshake_{side}" in self.names and f"wave_{side}" in self.names
        ]
        # Sequences were collapsed (immediate repeats dropped) for training unless the bundle says otherwise;
        # bundles without an end symbol (the thesis's design) were not.
        collapse = g.get("collapse_repeats")
        collapse = end_symbol >= 0 if collapse is None else collapse
        self.classifier = _core.GestureClassifier(
            g["segment_classifier"][self.settings.angles],
            models,
            len(self.names) - 1,
            end_symbol,
            self.settings.core(),
            rules,
            self.names,
            collapse,
        )
        self._streams: dict[int, Any] = {}

    def _stream(self, person: int):
        s = self._streams.get(person)
        if s is None:
            s = self._streams[person] = _core.GestureStream(self.classifier)
        return s

    def event_from_result(self, person: int, r: dict) -> GestureEvent:
        """A GestureEvent from a core result dict (GestureStream / Pipeline)."""
        ll = np.asarray(r["log_likelihoods"], float)
        finite = ll[np.isfinite(ll)]
        rule = r.get("cue")
        if finite.size and r["hmm_model"] >= 0:
            # Score: the bank's posterior of its own winner (equal priors); after a
            # relabel that is the evidence for "a greeting with this arm".
            top = finite.max()
            posterior = float(np.exp(ll[r["hmm_model"]] - top) / np.exp(finite - top).sum())
        else:  # decided by a greeting cue alone (no movement scored by the bank)
            posterior = 1.0
        if rule is None and r["hmm_model"] != r["model"]:  # the hand height overruled the bank
            rule = "hand_above_shoulder" if self.names[r["model"]].startswith("wave") else "hand_below_shoulder"
        return GestureEvent(
            person,
            self.names[r["model"]],
            r["start_s"],
            r["end_s"],
            posterior,
            dict(zip(self.names, ll.tolist())),
            tuple(s["label"] for s in r["segments"]),
            float(r["margin"]),
            rule,
        )

    def feed(self, person: int, t: float, joints: np.ndarray) -> list[GestureEvent]:
        """Feed one frame of one person; returns the gestures decided on it (usually none)."""
        return [
            self.event_from_result(person, r) for r in self._stream(person).feed(float(t), np.asarray(joints, float))
        ]

    def feed_recording(
        self, t: np.ndarray, joints: np.ndarray, person: int = 0, flush: bool = True
    ) -> list[GestureEvent]:
        s = self._stream(person)
        out = [self.event_from_result(person, r) for r in s.feed_many(np.asarray(t, float), np.asarray(joints, float))]
        if flush:
            out.extend(self.event_from_result(person, r) for r in s.flush())
        return out

    def flush(self, person: int) -> list[GestureEvent]:
        """End the movement in progress of one person now (end of a source)."""
        s = self._streams.get(person)
        return [] if s is None else [self.event_from_result(person, r) for r in s.flush()]

    def classify_labels(self, labels: list[int]) -> str | None:
        r = self.classifier.classify_labels(list(labels))
        return None if r["model"] < 0 else self.names[r["model"]]
