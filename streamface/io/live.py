"""Live sources: only the newest frame counts.

A background thread reads the source (a camera, or a file paced at its own frame
rate standing in for one) and keeps just the latest frame; a consumer that is
slower than the source gets the newest frame and the older ones are dropped and
counted, so the latency stays about one frame instead of growing into a backlog.
Each frame carries its arrival time (time.monotonic) for latency measurement.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass

from streamface.io.sources import Frame, FrameSource, frames_until_failure


@dataclass(frozen=True)
class LiveFrame:
    """A frame with the time it was read.

    Attributes
    ----------
    frame : Frame
    arrived : float
        `time.monotonic()` seconds when the grabber thread read it.
    """
    frame: Frame
    arrived: float          # time.monotonic() when the frame was read


class LatestFrameSource:
    """A source read by a background thread that keeps only the newest frame.

    A consumer slower than the source gets the newest frame; the older ones are
    dropped and counted in `dropped`, so the latency stays about one frame.

    Parameters
    ----------
    source : FrameSource
        Read through `frames_until_failure`: a failure ends the stream and is kept
        in `source.failure`.
    pace : bool
        Deliver a file's frames at their timestamps (a stand-in for a camera).
    """

    def __init__(self, source: FrameSource, pace: bool = False):
        self.source = source
        self.pace = pace
        self.dropped = 0
        self._latest: LiveFrame | None = None
        self._done = False
        self._cond = threading.Condition()
        self._stop = False
        self._thread = threading.Thread(target=self._run, name="frame-grabber", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        t0 = time.monotonic()
        try:
            for frame in frames_until_failure(self.source):     # a failure lands in source.failure
                if self._stop:
                    break
                if self.pace:
                    wait = frame.time_s - (time.monotonic() - t0)
                    if wait > 0:
                        time.sleep(wait)
                with self._cond:
                    if self._latest is not None:
                        self.dropped += 1            # the consumer did not take it in time
                    self._latest = LiveFrame(frame, time.monotonic())
                    self._cond.notify()
        finally:
            with self._cond:
                self._done = True
                self._cond.notify()

    def read(self, timeout: float = 5.0) -> LiveFrame | None:
        """The newest frame not yet read; None when the source has ended (or stalled past timeout)."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while self._latest is None and not self._done:
                left = deadline - time.monotonic()
                if left <= 0:
                    return None
                self._cond.wait(left)
            item, self._latest = self._latest, None
        return item

    def close(self) -> None:
        """Stop the grabber thread and close the source."""
        self._stop = True
        self._thread.join(timeout=2.0)
        self.source.close()
