"""The read-ahead thread decodes while the frame renders, not while it is extracted."""
import time

import numpy as np

from streamface.io import decode_gate
from streamface.io.decode_gate import DECODING, DecodeGate
from streamface.io.sources import Frame, FrameSource, read_ahead
from streamface.pipeline.retargeter import Retargeter
from streamface.render.target_renderer import TargetRenderer


class TimedSource(FrameSource):
    """Six tiny frames; when each one's decoding began (perf_counter seconds)."""

    def __init__(self):
        self.name, self.skipped, self.started = "timed", [], []

    def __iter__(self):
        for i in range(6):
            self.started.append(time.perf_counter())
            yield Frame(i, i / 25, np.full((4, 4, 3), i, np.uint8))


def _decode_start_during_a_hold(gate: DecodeGate) -> tuple[float, float]:
    """(when frame 2's decoding began, when the gate was released), frame 2 being the
    one the reader reached while the gate was held for 0.3 s."""
    src = TimedSource()
    it = read_ahead(src, 1, gate)
    assert next(it).index == 0
    time.sleep(0.05)                 # the reader has frame 1 decoded and waits for room
    gate.hold()
    assert next(it).index == 1       # room: it goes on to frame 2 (or waits at the gate)
    time.sleep(0.3)
    released = time.perf_counter()
    gate.release()
    assert [f.index for f in it] == [2, 3, 4, 5]
    return src.started[2], released


def test_a_held_gate_keeps_the_reader_from_decoding_until_released(monkeypatch):
    monkeypatch.setattr(decode_gate, "MAX_HOLD_S", 5.0)          # no lapse in this test
    started, released = _decode_start_during_a_hold(DecodeGate())
    assert started >= released
    started, released = _decode_start_during_a_hold(DecodeGate(enabled=False))   # the earlier way
    assert started < released - 0.1


def test_a_hold_never_released_lapses(monkeypatch):
    monkeypatch.setattr(decode_gate, "MAX_HOLD_S", 0.01)
    gate = DecodeGate()
    gate.hold()
    t0 = time.perf_counter()
    assert [f.index for f in read_ahead(TimedSource(), 2, gate)] == list(range(6))
    assert time.perf_counter() - t0 < 2.0


def test_the_retargeter_holds_decoding_while_it_extracts_and_releases_it_to_render():
    renderer = TargetRenderer((96, 96), samples=0)
    frame = TargetRenderer((320, 320), samples=0).render(np.zeros(22))[:, :, ::-1].copy()
    rt = Retargeter(renderer, calibration_frames=1)
    seen = {"extract": [], "render": []}
    process, render = rt.extractor.process, renderer.render

    def extracting(*a, **k):
        seen["extract"].append(DECODING.held)
        return process(*a, **k)

    def rendering(*a, **k):
        seen["render"].append(DECODING.held)
        return render(*a, **k)

    rt.extractor.process, renderer.render = extracting, rendering
    results = []
    for i in range(6):
        results += rt.push(i, i / 25, frame)
        assert not DECODING.held                     # released between frames
    results += rt.flush()                            # the last frame waits for the next's pose
    assert len(results) == 6 and all(r.found for r in results)
    assert seen["extract"] == [False] + [True] * 5   # calibrating: nothing rendered, nothing held
    assert seen["render"] == [False] * 6
