import io

from streamface import progress as progress_module
from streamface.progress import Progress


def test_progress_bar_shows_the_time_left(monkeypatch):
    now = [100.0]
    monkeypatch.setattr(progress_module.time, "monotonic", lambda: now[0])
    out = io.StringIO()
    with Progress(100, "retarget", stream=out, enabled=True) as bar:
        for _ in range(25):                  # 25 frames in 5 s: 5 fps, 75 left -> 15 s
            now[0] += 0.2
            bar.update()
        assert "25/100" in out.getvalue().split("\r")[-1] and "ETA 0:15" in out.getvalue().split("\r")[-1]
        now[0] += 3600
        bar.update()                         # 26 frames in 3605 s: 74 left at 0.0072 fps
        assert "ETA 2:51:0" in out.getvalue().split("\r")[-1]
    assert out.getvalue().endswith("\n")


def test_silent_when_not_a_terminal():
    out = io.StringIO()                       # StringIO.isatty() is False
    with Progress(10, "x", stream=out) as bar:
        bar.update()
    assert out.getvalue() == ""
