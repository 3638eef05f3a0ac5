"""The robot's answer: the thesis's behaviour state machine (Fig. 4.6) and
the ``Robot`` interface it drives.

States: ``rest`` -> ``intent`` (a person is engaged) -> ``do_gesture`` (the
engaged person made a greeting, or has just engaged and ``engaged`` has an
answer) -> back to ``rest``. The answers are ``behaviour.answers`` (see
:class:`~hri_intent.config.BehaviourConfig` for their grammar); by default
(the thesis's Fig. 4.6):

* handshake_right / handshake_left: raise the robot's arm on the same side
  (right-to-right handshake), wait for the touch sensor (``touch_timeout_s``;
  no touch: lower the arms and go back to rest), shake, lower the arms;
* wave_right / wave_left: raise that arm, say "Hi", lower after ``hold_s``;
* bow: raise both arms, say "Hi", lower after ``hold_s``;
* pray: show the image on the tablet for ``hold_s``;
* engaged: nothing (a reception robot sets ``engaged = ["say Hello"]``).

The machine never blocks: :meth:`Behaviour.step` is called once per frame
with the current time and acts when a deadline passes, so the perception
loop keeps running while the robot waits for a touch. A person who leaves
(or disengages) returns the robot to rest from any state.

The robot itself runs beside perception (:class:`RobotThread`, as the live
system uses it): its calls are queued to a thread of their own, so a robot
that is slow or blocks delays only its own actions, and a call that raises is
logged (with its traceback, once per action), counted, and sends the machine
back to rest; perception, events and the next greetings go on.
"""

from __future__ import annotations

import collections
import logging
import sys
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol, TextIO

from ..config import BehaviourConfig

__all__ = ["Robot", "ConsoleRobot", "CallbackRobot", "RecordingRobot", "RobotThread", "BehaviourConfig", "Behaviour"]

log = logging.getLogger("hri_intent")


class Robot(Protocol):
    """What the behaviour needs from a robot. ``side`` is "right", "left" or "both"."""

    def raise_arm(self, side: str) -> None: ...
    def lower_arms(self) -> None: ...
    def shake(self, side: str) -> None: ...
    def say(self, text: str) -> None: ...
    def show_image(self, name: str) -> None: ...
    def touched(self) -> bool: ...


class ConsoleRobot:
    """The default robot: logs every action as a line (no hardware)."""

    def __init__(self, stream: TextIO | None = None, touch: bool = True):
        self.stream = stream if stream is not None else sys.stderr
        self._touch = touch  # a console has no sensor: report a touch at once (or never)

    def _log(self, text: str) -> None:
        print(f"[robot] {text}", file=self.stream)

    def raise_arm(self, side: str) -> None:
        self._log("raise both arms" if side == "both" else f"raise {side} arm")

    def lower_arms(self) -> None:
        self._log("lower arms")

    def shake(self, side: str) -> None:
        self._log(f"shake {side} hand")

    def say(self, text: str) -> None:
        self._log(f"say {text!r}")

    def show_image(self, name: str) -> None:
        self._log(f"show image {name!r} on the tablet")

    def touched(self) -> bool:
        return self._touch


class CallbackRobot:
    """A user's own robot from Python: pass the callables you have; the rest do nothing.

    >>> robot = CallbackRobot(say=my_tts, touched=lambda: my_sensor.read() > 0.5)
    """

    def __init__(
        self,
        raise_arm: Callable[[str], Any] | None = None,
        lower_arms: Callable[[], Any] | None = None,
        shake: Callable[[str], Any] | None = None,
        say: Callable[[str], Any] | None = None,
        show_image: Callable[[str], Any] | None = None,
        touched: Callable[[], bool] | None = None,
    ):
        self._cb = {
            "raise_arm": raise_arm,
            "lower_arms": lower_arms,
            "shake": shake,
            "say": say,
            "show_image": show_image,
        }
        self._touched = touched

    def _call(self, name: str, *args: Any) -> None:
        fn = self._cb[name]
        if fn is not None:
            fn(*args)

    def raise_arm(self, side: str) -> None:
        self._call("raise_arm", side)

    def lower_arms(self) -> None:
        self._call("lower_arms")

    def shake(self, side: str) -> None:
        self._call("shake", side)

    def say(self, text: str) -> None:
        self._call("say", text)

    def show_image(self, name: str) -> None:
        self._call("show_image", name)

    def touched(self) -> bool:
        return bool(self._touched()) if self._touched is not None else False


@dataclass
class RecordingRobot:
    """Keeps the actions in a list (tests, dry runs); ``touch`` answers the sensor."""

    touch: bool = True
    actions: list[tuple[str, tuple]] = field(default_factory=list)

    def raise_arm(self, side: str) -> None:
        self.actions.append(("raise_arm", (side,)))

    def lower_arms(self) -> None:
        self.actions.append(("lower_arms", ()))

    def shake(self, side: str) -> None:
        self.actions.append(("shake", (side,)))

    def say(self, text: str) -> None:
        self.actions.append(("say", (text,)))

    def show_image(self, name: str) -> None:
        self.actions.append(("show_image", (name,)))

    def touched(self) -> bool:
        return self.touch


@dataclass(frozen=True)
class _Call:
    """A plain call queued on the robot's thread (equal by name: logged once per name)."""

    name: str
    fn: Callable[..., Any] = field(compare=False)

    def __str__(self) -> str:
        return self.name


class RobotThread:
    """A robot whose calls run on a thread of their own (the :class:`Robot` interface, never blocking).

    An action is queued and returns at once; at most ``max_queued`` wait (a robot that blocks falls behind:
    the oldest waiting action is dropped, with a warning once per outage). A call that raises is logged with
    its traceback (once per action name), counted in ``errors`` and reported by :meth:`take_failure`.
    :meth:`touched` asks the sensor on the robot's thread after the actions queued before it, and waits at
    most ``touch_wait_s`` for the answer; while an earlier question is still unanswered it does not wait
    (the robot is busy: no touch yet).
    """

    def __init__(self, robot: Robot, max_queued: int = 16, touch_wait_s: float = 0.1):
        self.robot, self.max_queued, self.touch_wait_s = robot, max_queued, touch_wait_s
        self.errors = 0  # calls that raised
        self.dropped = 0  # actions dropped because the robot fell behind
        self._queue: collections.deque[tuple[str | _Call, tuple]] = collections.deque()
        self._cond = threading.Condition()
        self._busy = False  # a call is running
        self._failed = False
        self._logged: set[str | _Call] = set()
        self._touch_asked = self._touch_answered = False
        self._touch = False
        self._closed = False
        self._warned_full = False
        self._thread = threading.Thread(target=self._serve, name="hri-intent robot", daemon=True)
        self._thread.start()

    def _submit(self, action: str | _Call, args: tuple) -> None:
        with self._cond:
            if len(self._queue) >= self.max_queued:
                dropped = self._queue.popleft()
                self.dropped += 1
                if not self._warned_full:
                    self._warned_full = True
                    log.warning(f"the robot is {self.max_queued} actions behind: dropped {dropped[0]} (and later ones)")
            else:
                self._warned_full = False
            self._queue.append((action, args))
            self._cond.notify_all()

    def call(self, name: str, fn: Callable[..., Any], *args: Any) -> None:
        """Queue a plain call ``fn(*args)`` (a user's hook) after the actions queued before it, on the
        robot's thread. One that raises is logged with its traceback (once per ``name``) and counted in
        ``errors``; it does not void the behaviour's answer (:meth:`take_failure` stays False)."""
        self._submit(_Call(name, fn), args)

    def _serve(self) -> None:
        while True:
            with self._cond:
                while not self._queue and not self._closed:
                    self._cond.wait()
                if not self._queue:
                    return
                action, args = self._queue.popleft()
                self._busy = True
            hook = isinstance(action, _Call)
            try:
                result = action.fn(*args) if isinstance(action, _Call) else getattr(self.robot, action)(*args)
            except Exception:
                result = False
                with self._cond:
                    self.errors += 1
                    self._failed = self._failed or not hook
                if action not in self._logged:
                    self._logged.add(action)
                    who, why = (
                        ("the hook", "the run goes on") if hook else ("the robot's", "the behaviour returns to rest")
                    )
                    log.error(f"{who} {action} raised ({why})", exc_info=True)
            with self._cond:
                self._busy = False
                if action == "touched":
                    self._touch, self._touch_answered = bool(result), True
                self._cond.notify_all()

    def take_failure(self) -> bool:
        """Whether a call raised since the last time this was asked."""
        with self._cond:
            failed, self._failed = self._failed, False
        return failed

    def drain(self, timeout_s: float = 2.0) -> bool:
        """Wait until every queued action ran (at most ``timeout_s``); False if the robot is still busy."""
        with self._cond:
            return self._cond.wait_for(lambda: not self._queue and not self._busy, timeout_s)

    def close(self, timeout_s: float = 2.0) -> None:
        """Run what is queued (at most ``timeout_s``), then end the thread; a robot still blocked is left to it."""
        if not self.drain(timeout_s):
            log.warning(f"the robot did not finish its actions in {timeout_s:.0f} s; left running")
        with self._cond:
            self._closed = True
            self._cond.notify_all()

    def raise_arm(self, side: str) -> None:
        self._submit("raise_arm", (side,))

    def lower_arms(self) -> None:
        self._submit("lower_arms", ())

    def shake(self, side: str) -> None:
        self._submit("shake", (side,))

    def say(self, text: str) -> None:
        self._submit("say", (text,))

    def show_image(self, name: str) -> None:
        self._submit("show_image", (name,))

    def touched(self) -> bool:
        with self._cond:
            if not self._touch_asked:
                self._touch_asked, self._touch_answered = True, False
                self._queue.append(("touched", ()))
                self._cond.notify_all()
                self._cond.wait_for(lambda: self._touch_answered, self.touch_wait_s)
            if self._touch_answered:
                self._touch_asked = False  # the next call asks again
                return self._touch
            return False


class Behaviour:
    """Fig. 4.6 as a non-blocking state machine, its answers ``config.answers``.

    Call :meth:`step` every frame with the engaged person (or None) and the
    gesture that person just made (or None). Every robot action is also
    returned as ``(action, args)`` so the caller can log it as an event.
    """

    REST, INTENT, DO_GESTURE = "rest", "intent", "do_gesture"

    def __init__(self, robot: Robot, config: BehaviourConfig | None = None):
        self.robot = robot
        self.config = (config or BehaviourConfig()).validate()
        self.state = self.REST
        self.person: int | None = None
        self.gesture: str | None = None  # the answer running: a gesture label or "engaged"
        self.phase: str | None = None  # within do_gesture: "await_touch" or "holding" (a wait), None: acting
        self._deadline = 0.0
        self._arms_up = False
        self._todo: list[tuple[str, str]] = []  # the answer's actions still to come
        self._greeted: int | None = None  # the partner the engaged answer was given to

    def _act(self, out: list, action: str, *args: Any) -> None:
        getattr(self.robot, action)(*args)
        self._arms_up = action == "raise_arm" or (self._arms_up and action != "lower_arms")
        out.append((action, args))

    def _rest(self, out: list) -> None:
        if self._arms_up:
            self._act(out, "lower_arms")
        self.state, self.gesture, self.phase, self._todo = self.REST, None, None, []

    def abort(self) -> list[tuple[str, tuple]]:
        """Back to rest at once (the robot failed): arms down, the partner forgotten."""
        out: list[tuple[str, tuple]] = []
        if self.state != self.REST:
            self._rest(out)
        self.person = None
        return out

    def _start(self, t: float, key: str, out: list) -> None:
        self.state, self.gesture, self._todo = self.DO_GESTURE, key, self.config.answer(key)
        self._run(t, out)

    def _run(self, t: float, out: list) -> None:
        """The answer's actions up to its next wait; at its end, back to rest."""
        self.phase = None
        while self._todo:
            verb, arg = self._todo.pop(0)
            if verb == "wait_touch":
                self.phase, self._deadline = "await_touch", t + self.config.touch_timeout_s
                return
            if verb == "wait":
                seconds = getattr(self.config, arg) if arg.endswith("_s") else float(arg)
                self.phase, self._deadline = "holding", t + seconds
                return
            self._act(out, verb, *((arg,) if arg else ()))
        self._rest(out)  # still engaged: the next step goes to intent and waits for a greeting

    def step(self, t: float, engaged: int | None, gesture: str | None = None) -> list[tuple[str, tuple]]:
        out: list[tuple[str, tuple]] = []
        if self.state != self.REST and engaged != self.person:  # the partner left or disengaged
            self._rest(out)
            self.person = None
        if engaged is None:
            self._greeted = None
        if self.state == self.REST and engaged is not None:
            self.state, self.person = self.INTENT, engaged
            if self._greeted != engaged:
                self._greeted = engaged
                if self.config.answers["engaged"]:
                    self._start(t, "engaged", out)
                    return out
        if self.state == self.INTENT and gesture is not None:
            self._start(t, gesture, out)
            return out
        if self.state == self.DO_GESTURE:
            if self.phase == "await_touch":
                if self.robot.touched():
                    self._run(t, out)
                elif t >= self._deadline:  # nobody took the hand: the answer stops there
                    self._rest(out)
            elif t >= self._deadline:
                self._run(t, out)
        return out
