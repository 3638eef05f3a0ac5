"""The robot's answer: the thesis's behaviour state machine (Fig. 4.6) and
the ``Robot`` interface it drives.

States: ``rest`` -> ``intent`` (a person is engaged) -> ``do_gesture`` (the
engaged person made a greeting) -> back to ``rest``. The answer per gesture:

* handshake_right / handshake_left: raise the robot's arm on the same side
  (right-to-right handshake), wait for the touch sensor (``touch_timeout_s``;
  no touch: lower the arms and go back to rest), shake, lower the arms;
* wave_right / wave_left: raise that arm, say "Hi", lower after ``hold_s``;
* bow: raise both arms, say "Hi", lower after ``hold_s``;
* pray: show the image on the tablet for ``hold_s``.

The machine never blocks: :meth:`Behaviour.step` is called once per frame
with the current time and acts when a deadline passes, so the perception
loop keeps running while the robot waits for a touch. A person who leaves
(or disengages) returns the robot to rest from any state.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol, TextIO

from ..config import BehaviourConfig

__all__ = ["Robot", "ConsoleRobot", "CallbackRobot", "RecordingRobot", "BehaviourConfig", "Behaviour"]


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
        self._log(f"raise {side} arm")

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


ARMS = {"handshake_right": "right", "handshake_left": "left", "wave_right": "right", "wave_left": "left"}


class Behaviour:
    """Fig. 4.6 as a non-blocking state machine.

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
        self.gesture: str | None = None
        self.phase: str | None = None  # within do_gesture: "await_touch", "shaking", "holding"
        self._deadline = 0.0
        self._arms_up = False

    def _act(self, out: list, action: str, *args: Any) -> None:
        getattr(self.robot, action)(*args)
        self._arms_up = action == "raise_arm" or (self._arms_up and action != "lower_arms")
        out.append((action, args))

    def _rest(self, out: list) -> None:
        if self._arms_up:
            self._act(out, "lower_arms")
        self.state, self.gesture, self.phase = self.REST, None, None

    def step(self, t: float, engaged: int | None, gesture: str | None = None) -> list[tuple[str, tuple]]:
        out: list[tuple[str, tuple]] = []
        c = self.config
        if self.state != self.REST and engaged != self.person:  # the partner left or disengaged
            self._rest(out)
            self.person = None
        if self.state == self.REST and engaged is not None:
            self.state, self.person = self.INTENT, engaged
        if self.state == self.INTENT and gesture is not None:
            self.state, self.gesture = self.DO_GESTURE, gesture
            if gesture in ("handshake_right", "handshake_left"):
                self._act(out, "raise_arm", ARMS[gesture])
                self.phase, self._deadline = "await_touch", t + c.touch_timeout_s
            elif gesture in ("wave_right", "wave_left"):
                self._act(out, "raise_arm", ARMS[gesture])
                self._act(out, "say", c.greeting)
                self.phase, self._deadline = "holding", t + c.hold_s
            elif gesture == "bow":
                self._act(out, "raise_arm", "both")
                self._act(out, "say", c.greeting)
                self.phase, self._deadline = "holding", t + c.hold_s
            elif gesture == "pray":
                self._act(out, "show_image", c.image)
                self.phase, self._deadline = "holding", t + c.hold_s
            else:
                raise ValueError(f"unknown gesture {gesture!r}")
            return out
        if self.state == self.DO_GESTURE:
            if self.phase == "await_touch":
                if self.robot.touched():
                    self._act(out, "shake", ARMS[self.gesture])
                    self.phase, self._deadline = "shaking", t + c.shake_s
                elif t >= self._deadline:  # nobody took the hand
                    self._rest(out)
            elif t >= self._deadline:
                self._rest(out)  # still engaged: the next step goes to intent and waits for a greeting
        return out
