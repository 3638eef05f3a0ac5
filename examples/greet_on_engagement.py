"""A robot that greets whoever engages, and answers their gestures.

The hooks run on the robot's thread (never inside ``step``): a slow speech
call does not hold up perception. Here the robot is a few print calls; on a
real robot put your text-to-speech and motion calls in them.

    python examples/greet_on_engagement.py [SOURCE]   (default: the bundled demo recording;
                                                       "0" is webcam 0, with the vision extra)
"""

import sys
from pathlib import Path

import hri_intent
from hri_intent import InteractionSystem, RecordingRobot, open_source

DEMO = Path(hri_intent.__file__).parent / "data" / "demo_recording.csv"


def greet(person: int, t_s: float) -> None:
    print(f"{t_s:5.1f} s  person {person} engaged: say 'Hello, can I help you?'", flush=True)


def goodbye(person: int, t_s: float) -> None:
    print(f"{t_s:5.1f} s  person {person} disengaged: say 'Goodbye'", flush=True)


def answer(person: int, label: str, event) -> None:
    print(f"{event['t']:5.1f} s  person {person} greeted with {label}", flush=True)


def main() -> None:
    source = sys.argv[1] if len(sys.argv) > 1 else str(DEMO)
    # RecordingRobot keeps the built-in behaviour's actions quiet; pass CallbackRobot(...) to drive real arms.
    system = InteractionSystem(robot=RecordingRobot(), on_engaged=greet, on_disengaged=goodbye, on_gesture=answer)
    with system, open_source(source) as frames:
        for _ in system.run(frames):
            pass


if __name__ == "__main__":
    main()
