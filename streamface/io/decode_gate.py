"""When a read-ahead thread may decode: while the frame loop's thread waits anyway.

    DECODING.hold()       # the loop's thread: a frame's extraction and solve begin
    DECODING.release()    # its render begins (the wait for llvmpipe), or the frame is done
    DECODING.wait()       # the read-ahead thread, before it decodes each frame

On two cores, a file decoded two frames ahead in a thread beside the extractor
slowed the extractor by about 0.8 ms a frame (its CPU time unchanged: it waited),
decoding in another process by about 0.3 ms (`benchmarks/read_ahead_interference.py`);
the thread started each decode the moment the loop took a frame, that is, as the
extraction began. Held, the reader decodes while the frame is rendered and read
back. A hold lapses after `MAX_HOLD_S`, so a reader never waits long on a loop that
did not release it.
"""
from __future__ import annotations

import threading

#: the longest a hold keeps a reader waiting (seconds)
MAX_HOLD_S = 0.05


class DecodeGate:
    """A flag the frame loop's thread sets while the work whose latency counts runs.

    Attributes
    ----------
    enabled : bool
        False: `hold` does nothing; readers decode whenever they have room.
    """

    def __init__(self, enabled: bool = True):
        self.enabled = enabled
        self._open = threading.Event()
        self._open.set()

    def hold(self) -> None:
        """Hold decoding back from now (if `enabled`) until `release`."""
        if self.enabled:
            self._open.clear()

    def release(self) -> None:
        """Let decoding go on."""
        self._open.set()

    @property
    def held(self) -> bool:
        """Whether decoding is held back now."""
        return not self._open.is_set()

    def wait(self, timeout: float | None = None) -> bool:
        """The reader's side: block while held, at most `timeout` seconds (default
        `MAX_HOLD_S`); True if released by then."""
        return self._open.wait(MAX_HOLD_S if timeout is None else timeout)


#: the gate of the process's read-ahead threads and retargeters
DECODING = DecodeGate()
