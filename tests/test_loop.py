"""The frame loop (pipeline/loop.py) on a fake clock: what it times, skips, stops and paces."""
import threading

import numpy as np
import pytest

import streamface.pipeline.loop as loop_module
from streamface.io.live import LatestFrameSource
from streamface.io.sources import Frame, FrameSource
from streamface.pipeline.loop import Lane, file_arrivals, live_arrivals, run_loop
from streamface.pipeline.retargeter import FrameResult
from streamface.pipeline.timing import Timings

DECODE_S, PUSH_S, SINK_S = 0.001, 0.003, 0.002


class FakeClock:
    """time.perf_counter / monotonic / sleep that only move when told to."""

    def __init__(self):
        self.now = 100.0
        self.slept = []

    def perf_counter(self):
        return self.now

    monotonic = perf_counter

    def sleep(self, s):
        self.slept.append(s)
        self.now += s

    def advance(self, s):
        self.now += s


@pytest.fixture
def clock(monkeypatch):
    c = FakeClock()
    monkeypatch.setattr(loop_module, "time", c)
    return c


class ClipSource(FrameSource):
    """n frames at 25 fps; each takes DECODE_S of the clock to read; optionally fails after them."""

    def __init__(self, clock, n, fail=False):
        self.clock, self.n, self.fail, self.fps, self.skipped = clock, n, fail, 25.0, []

    def __iter__(self):
        for i in range(self.n):
            self.clock.advance(DECODE_S)
            yield Frame(i, i / 25, np.zeros((4, 4, 3), np.uint8))
        if self.fail:
            raise OSError("the file is cut here")


def result(i):
    return FrameResult(i, i / 25, True, np.zeros(22), np.zeros(2), np.zeros(2, bool), None, None)


class FakeRetargeter:
    """Takes PUSH_S per frame; holds the first `calibrate` frames back until then (or flush)."""

    def __init__(self, clock, calibrate=0, bad=()):
        self.clock, self.calibrate, self.bad = clock, calibrate, set(bad)
        self.timings = Timings(100)
        self.held, self.pushed = [], []

    def push(self, index, time_s, image):
        self.clock.advance(PUSH_S)
        self.pushed.append(index)
        if index in self.bad:
            raise ValueError("a bad frame")
        self.held.append(result(index))
        if len(self.pushed) <= self.calibrate:
            return []
        out, self.held = self.held, []
        return out

    def flush(self):
        out, self.held = self.held, []
        return out


def sink_into(clock, got, stop_at=None):
    def sink(results, arrival):
        clock.advance(SINK_S)
        got.extend(r.index for r in results)
        return stop_at is not None and any(r.index == stop_at for r in results)
    return sink


def test_decode_encode_and_end_to_end_are_attributed_to_their_stages(clock):
    rt, got = FakeRetargeter(clock), []
    report = run_loop(file_arrivals(ClipSource(clock, 6)), [Lane(rt, sink_into(clock, got))])
    assert report.frames == 6 and got == list(range(6)) and not report.interrupted
    assert np.allclose(rt.timings.values("decode"), DECODE_S)
    assert np.allclose(rt.timings.values("encode"), SINK_S)
    assert np.allclose(rt.timings.values("end_to_end"), DECODE_S + PUSH_S + SINK_S)
    assert np.allclose(report.latencies_s, DECODE_S + PUSH_S + SINK_S)


def test_warm_up_frames_are_not_measured_and_frames_held_back_are_flushed(clock):
    rt, got = FakeRetargeter(clock, calibrate=3), []
    report = run_loop(file_arrivals(ClipSource(clock, 8)), [Lane(rt, sink_into(clock, got))],
                      warmup_frames=5, flush=True)
    assert got == list(range(8))
    assert rt.timings.values("end_to_end").size == 3 and len(report.latencies_s) == 3

    rt, got = FakeRetargeter(clock, calibrate=3), []
    run_loop(file_arrivals(ClipSource(clock, 2)), [Lane(rt, sink_into(clock, got))], flush=True)
    assert got == [0, 1]                               # the source ended during calibration: flushed


def test_a_bad_frame_is_counted_and_skipped_and_the_stream_goes_on(clock):
    rt, got = FakeRetargeter(clock, bad={2}), []
    report = run_loop(file_arrivals(ClipSource(clock, 5)), [Lane(rt, sink_into(clock, got))])
    assert got == [0, 1, 3, 4] and report.frame_errors == 1 and "frame 2" in report.last_error


def test_a_source_cut_mid_way_ends_the_loop_and_keeps_what_came_before(clock):
    src, rt, got = ClipSource(clock, 4, fail=True), FakeRetargeter(clock), []
    report = run_loop(file_arrivals(src), [Lane(rt, sink_into(clock, got))])
    assert got == [0, 1, 2, 3] and report.frames == 4 and "cut" in src.failure


def test_limits_and_a_sink_that_asks_to_stop(clock):
    rt, got = FakeRetargeter(clock), []
    assert run_loop(file_arrivals(ClipSource(clock, 9)), [Lane(rt, sink_into(clock, got))], max_frames=4).frames == 4
    rt, got = FakeRetargeter(clock), []
    report = run_loop(file_arrivals(ClipSource(clock, 9)), [Lane(rt, sink_into(clock, got, stop_at=2))])
    assert report.frames == 3 and got == [0, 1, 2]
    rt, got = FakeRetargeter(clock), []
    per_frame = DECODE_S + PUSH_S + SINK_S
    report = run_loop(file_arrivals(ClipSource(clock, 9)), [Lane(rt, sink_into(clock, got))],
                      max_seconds=2.5 * per_frame)
    assert report.frames == 3                          # the third frame starts before 2.5 frames' time


def test_two_lanes_take_turns_going_first(clock):
    order = []

    def tagged(name):
        def sink(results, arrival):
            order.append(name)
        return sink

    lanes = [Lane(FakeRetargeter(clock), tagged("A")), Lane(FakeRetargeter(clock), tagged("B"))]
    run_loop(file_arrivals(ClipSource(clock, 4)), lanes)
    assert order == ["A", "B", "B", "A", "A", "B", "B", "A"]


def test_realtime_waits_for_each_frames_timestamp(clock):
    t0 = clock.now
    seen = [(clock.now - t0, a.frame.time_s, a.decode_s)
            for a in file_arrivals(ClipSource(clock, 5), realtime=True)]
    assert all(elapsed >= time_s - 1e-9 for elapsed, time_s, _ in seen)
    assert len(clock.slept) == 4                       # frames 1..4 came early and were waited for
    assert [d for *_, d in seen] == pytest.approx([DECODE_S, 0, 0, 0, 0])   # the wait is not decoding


class GatedSource(FrameSource):
    """n frames as fast as possible; `done` is set once all are handed over."""

    def __init__(self, n):
        self.n, self.fps, self.skipped, self.done = n, 25.0, [], threading.Event()

    def __iter__(self):
        for i in range(self.n):
            yield Frame(i, i / 25, np.zeros((4, 4, 3), np.uint8))
        self.done.set()


def test_a_consumer_slower_than_the_source_gets_the_newest_frame_and_the_rest_are_dropped():
    src = GatedSource(12)
    live = LatestFrameSource(src)
    assert src.done.wait(10)                           # nothing read yet: eleven frames were overtaken
    item = live.read()
    assert item.frame.index == 11 and live.dropped == 11
    assert live.read(timeout=1) is None                # the source has ended
    live.close()


def test_live_arrivals_close_the_grabber_and_keep_a_failure():
    class Failing(GatedSource):
        def __iter__(self):
            yield from super().__iter__()
            raise OSError("camera unplugged")

    src = Failing(1)
    frames = [a.frame.index for a in live_arrivals(LatestFrameSource(src))]
    assert frames == [0] and "unplugged" in src.failure


def test_frames_go_through_with_cv2_single_threaded_and_its_setting_comes_back(clock):
    import cv2
    seen = []

    class Counting(FakeRetargeter):
        def push(self, index, time_s, image):
            seen.append(cv2.getNumThreads())
            return super().push(index, time_s, image)

    before = cv2.getNumThreads()
    cv2.setNumThreads(2)
    try:
        run_loop(file_arrivals(ClipSource(clock, 3)), [Lane(Counting(clock), sink_into(clock, []))])
        assert seen == [1, 1, 1] and cv2.getNumThreads() == 2
        seen.clear()
        run_loop(file_arrivals(ClipSource(clock, 2)), [Lane(Counting(clock), sink_into(clock, []))], threads=None)
        assert seen == [2, 2]                          # None: cv2's own setting
    finally:
        cv2.setNumThreads(before)
