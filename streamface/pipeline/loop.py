"""The one frame loop of retarget, live and bench: source -> Retargeter -> sink, timed.

    arrivals (file_arrivals | live_arrivals) ─► Lane.retargeter.push ─► Lane.sink

Per frame it records, in each retargeter's `Timings`, the stages the retargeter
cannot see itself: "decode" (reading the frame, in this thread), "encode" (the
sink) and "end_to_end" (decode + push + sink). Ctrl-C ends the loop after the
current frame. A frame that makes `push` raise is counted and skipped; the stream
goes on. A source that fails mid-way ends the loop with `source.failure` set (see
`frames_until_failure`); what the sinks took stays written.
"""
from __future__ import annotations

import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Callable, Iterable, Iterator

import cv2

from streamface.interrupt import StopOnSigint
from streamface.io.live import LatestFrameSource
from streamface.io.sources import Frame, FrameSource, frames_until_failure, read_ahead
from streamface.pipeline.retargeter import FrameResult, Retargeter


@dataclass(frozen=True)
class Arrival:
    """A frame as the loop receives it.

    Attributes
    ----------
    frame : Frame
        The frame.
    arrived : float
        `time.perf_counter()` seconds when its reading began (file) or when the
        grabber thread captured it (live).
    decode_s : float
        Seconds spent reading and decoding it in the loop's thread (0 for live).
    """
    frame: Frame
    arrived: float
    decode_s: float


#: Frames a file is decoded ahead of the loop by retarget, solve and bench (`file_arrivals`).
READ_AHEAD = 2


def file_arrivals(source: FrameSource, realtime: bool = False, ahead: int = 0) -> Iterator[Arrival]:
    """A source's frames as fast as they decode, or paced at their timestamps.

    Parameters
    ----------
    source : FrameSource
        Read until it ends or fails (`source.failure` then says why).
    realtime : bool
        Wait until each frame's `time_s` (since the first read) before yielding it;
        the wait does not count as decoding.
    ahead : int
        Decode up to this many frames ahead in a thread (`io.sources.read_ahead`; not
        with `realtime`): "decode" is then the wait for the next decoded frame.

    Yields
    ------
    Arrival
    """
    clock0 = time.monotonic()
    t_arrival = time.perf_counter()
    frames = read_ahead(source, ahead) if ahead > 0 and not realtime else frames_until_failure(source)
    try:
        for frame in frames:
            t_decoded = time.perf_counter()
            if realtime:
                wait = frame.time_s - (time.monotonic() - clock0)
                if wait > 0:
                    time.sleep(wait)
                    t_arrival = t_decoded = time.perf_counter()
            yield Arrival(frame, t_arrival, t_decoded - t_arrival)
            t_arrival = time.perf_counter()
    finally:
        frames.close()


def live_arrivals(live: LatestFrameSource) -> Iterator[Arrival]:
    """The newest frames of a grabber thread (older ones are dropped and counted).

    Ends when the source ends, fails or stalls; closes `live` at the end.

    Parameters
    ----------
    live : LatestFrameSource

    Yields
    ------
    Arrival
        Its `arrived` is the capture time, on the `time.perf_counter()` clock.
    """
    try:
        while (item := live.read()) is not None:
            yield Arrival(item.frame, item.arrived - time.monotonic() + time.perf_counter(), 0.0)
    finally:
        live.close()


Sink = Callable[[list[FrameResult], "Arrival | None"], "bool | None"]


@dataclass
class Lane:
    """One retargeter and where its results go.

    Attributes
    ----------
    retargeter : Retargeter
    sink : callable
        `sink(results, arrival)` after each pushed frame (`results` may be empty
        while calibrating; `arrival` is None for the results of the final flush).
        Returning True ends the loop (a window's quit key).
    """
    retargeter: Retargeter
    sink: Sink


@dataclass
class LoopReport:
    """What a run of the loop did.

    Attributes
    ----------
    frames : int
        Frames read from the source.
    interrupted : bool
        Ctrl-C ended the loop.
    frame_errors : int
        Frames whose `push` raised (skipped); `last_error` describes the last one.
    latencies_s : list of float
        First lane, measured frames with results: seconds from arrival to the sink's end.
    first_output_at : float or None
        `time.perf_counter()` when the first results had been sunk.
    first_frame_s : float or None
        Seconds the first frame took through all lanes (numba kernels compile there).
    wall_s : float
        Seconds of the whole run.
    """
    frames: int = 0
    interrupted: bool = False
    frame_errors: int = 0
    last_error: str = ""
    latencies_s: list[float] = field(default_factory=list)
    first_output_at: float | None = None
    first_frame_s: float | None = None
    wall_s: float = 0.0


#: cv2's worker threads while frames go through the loop (1: none; None: cv2's own
#: default, a thread per core). Its parallel loops split each small image (the 168x147
#: face patch, the 44x40 eye windows) across the cores and wait for the slowest part:
#: on a shared 2-core machine the other core is often busy and the frame waits for
#: it. Outputs are the same either way. Extract + solve wall p50 (franck640, 540
#: frames alternating between the two settings in one process, /tmp harness, at
#: load 20): 3.46 against 7.73 ms and 6.35 against 8.81 ms; quiet (load 4-7): 2.49
#: against 2.55 and 3.61 against 3.68 ms, p90 3.45 against 5.43 and 7.47 against 7.86.
CV2_THREADS = 1


@contextmanager
def cv2_threads(n: int | None):
    """cv2.setNumThreads(n) for the block (None: left as it is), then back as it was."""
    if n is None:
        yield
        return
    old = cv2.getNumThreads()
    cv2.setNumThreads(n)
    try:
        yield
    finally:
        cv2.setNumThreads(old)


def run_loop(arrivals: Iterable[Arrival], lanes: list[Lane], *, max_frames: int | None = None,
             max_seconds: float | None = None, warmup_frames: int = 0, warmup_s: float = 0.0,
             flush: bool = False, threads: int | None = CV2_THREADS,
             on_interrupt: Callable[[], None] | None = None) -> LoopReport:
    """Push every arriving frame through each lane's retargeter into its sink.

    Parameters
    ----------
    arrivals : iterable of Arrival
        From `file_arrivals` or `live_arrivals`; closed at the end.
    lanes : list of Lane
        Each frame goes through every lane; with several (bench --compare) the order
        alternates frame by frame, so neither always runs on a warm cache.
    max_frames, max_seconds : int or float, optional
        Stop before reading more frames, or after this long.
    warmup_frames, warmup_s : int, float
        Frames, and seconds, not measured: the retargeters' timings are reset and
        latencies start when both have passed.
    flush : bool
        At the end, sink the frames the retargeters still hold (a file source's
        frames before calibration ended).
    threads : int or None
        cv2's worker threads meanwhile (`CV2_THREADS`; None: cv2's own setting).
    on_interrupt : callable, optional
        Called once when Ctrl-C stopped the loop, before the flush (which can take
        seconds: a file's frames held for calibration are solved and drawn then).

    Returns
    -------
    LoopReport
    """
    report = LoopReport()
    t_start = time.perf_counter()
    it = iter(arrivals)
    measuring = warmup_frames <= 0 and warmup_s <= 0
    try:
        with StopOnSigint() as stop, cv2_threads(threads):
            while not stop.requested:
                if max_frames is not None and report.frames >= max_frames:
                    break
                if max_seconds is not None and time.perf_counter() - t_start > max_seconds:
                    break
                arrival = next(it, None)
                if arrival is None:
                    break
                if not measuring and report.frames >= warmup_frames and \
                        time.perf_counter() - t_start >= warmup_s:
                    measuring = True
                    for lane in lanes:
                        lane.retargeter.timings.reset()
                t_frame = time.perf_counter()
                order = lanes if report.frames % 2 == 0 else lanes[::-1]
                quit_requested = False
                for lane in order:
                    quit_requested |= _through_lane(lane, arrival, report, measuring, lane is lanes[0])
                if report.first_frame_s is None:
                    report.first_frame_s = time.perf_counter() - t_frame
                report.frames += 1
                if quit_requested:
                    break
            report.interrupted = stop.requested
            if report.interrupted and on_interrupt is not None:
                on_interrupt()
            if flush:
                for lane in lanes:
                    lane.sink(lane.retargeter.flush(), None)
    finally:
        close = getattr(it, "close", None)
        if close is not None:
            close()
    report.wall_s = time.perf_counter() - t_start
    return report


def _through_lane(lane: Lane, arrival: Arrival, report: LoopReport, measuring: bool, first: bool) -> bool:
    """One frame through one lane; True if its sink asks to stop."""
    rt = lane.retargeter
    frame = arrival.frame
    t0 = time.perf_counter()
    try:
        results = rt.push(frame.index, frame.time_s, frame.image)
    except Exception as e:  # one bad frame must not end the stream
        report.frame_errors += 1
        report.last_error = f"frame {frame.index}: {type(e).__name__}: {e}"
        results = []
    t1 = time.perf_counter()
    stop = bool(lane.sink(results, arrival))
    t2 = time.perf_counter()
    if results:
        if report.first_output_at is None:
            report.first_output_at = t2
        if measuring:
            rt.timings.add("decode", arrival.decode_s)
            rt.timings.add("encode", t2 - t1)
            rt.timings.add("end_to_end", arrival.decode_s + (t2 - t0))
            if first:
                report.latencies_s.append(t2 - arrival.arrived)
    return stop
