"""The progress bar: drawn on a terminal only, with total and time left when known."""

from __future__ import annotations

import io

from hri_intent.progress import ProgressBar


class Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_not_drawn_into_a_pipe_or_file():
    out = io.StringIO()
    bar = ProgressBar(10, "frames", stream=out)
    for _ in range(10):
        bar.advance()
    bar.close()
    assert out.getvalue() == "" and bar.done == 10


def test_total_rate_and_eta():
    bar = ProgressBar(200, "frames", stream=Tty())
    bar.done = 50
    line = bar.line(10.0)  # 50 frames in 10 s: 5 frames/s, 150 left -> 30 s
    assert "50/200 frames" in line and " 25%" in line and "5.0 frames/s" in line
    assert "0:10 elapsed" in line and "ETA 0:30" in line
    assert line.startswith("[" + "#" * 6 + "." * 18 + "]")
    bar.done = 200
    assert "ETA 0:00" in bar.line(3700.0) and "1:01:40 elapsed" in bar.line(3700.0)


def test_total_learnt_late_and_unknown():
    total = {"n": None}
    bar = ProgressBar(lambda: total["n"], "frames", stream=Tty())
    bar.done = 30
    assert bar.line(2.0) == "30 frames, 15.0 frames/s, 0:02"  # a camera: no total
    total["n"] = 60
    assert "30/60 frames" in bar.line(2.0) and "ETA 0:02" in bar.line(2.0)


def test_drawn_on_a_terminal_one_line_then_newline():
    out = Tty()
    bar = ProgressBar(3, "steps", stream=out, every_s=0.0)
    for _ in range(3):
        bar.advance(note="source time 1.0 s")
    bar.close()
    text = out.getvalue()
    assert text.count("\r") == 4 and text.endswith("\n") and text.count("\n") == 1
    assert "3/3 steps 100%" in text and "source time 1.0 s" in text


def test_file_sources_know_their_length():
    from pathlib import Path

    from hri_intent.io.sources import open_source
    from hri_intent.observations import SourceStats

    demo = Path(__file__).resolve().parents[1] / "python" / "hri_intent" / "data" / "demo_recording.csv"
    stats = SourceStats()
    frames = open_source(demo, stats=stats)
    next(frames)
    n_rows = len(demo.read_text().splitlines()) - 1
    assert stats.total_frames == n_rows
    assert sum(1 for _ in frames) + 1 == n_rows
