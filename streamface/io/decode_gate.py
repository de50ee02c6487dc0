"""When a read-ahead thread may decode: while the frame loop's thread waits anyway.

    DECODING.hold()       # the loop's thread: a frame's extraction and solve begin
    DECODING.release()    # its render begins (the wait for llvmpipe), or the frame is done
    room.wait()           # the read-ahead thread, before it decodes each frame (io.read_ahead_room)
    room.free()           # the loop's thread, as it takes a decoded frame

On two cores, a file decoded two frames ahead in a thread beside the extractor
slowed the extractor by about 0.8 ms a frame (its CPU time unchanged: it waited),
decoding in another process by about 0.3 ms (`benchmarks/read_ahead_interference.py`);
the thread started each decode the moment the loop took a frame, that is, as the
extraction began. Held, the reader decodes while the frame is rendered and read
back. A hold lapses after `MAX_HOLD_S`, so a reader never waits long on a loop that
did not release it.

The reader waits for room in its queue and for the gate as one event (`ReadAheadRoom`),
so it wakes once a frame, at the release: the room a taken frame frees does not wake it
while the loop holds the gate for each frame (the frame is taken, then its extraction
holds the gate: a wake for the room fell inside the extraction, where the reader's
few Python lines took the interpreter's lock from it).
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
    holds : int
        How many times `hold` took effect (a reader's room tells from it whether
        its loop holds the gate for each frame).
    """

    def __init__(self, enabled: bool = True):
        self.enabled = enabled
        self.holds = 0
        self.changed = threading.Condition()     # notified when released (readers wait on it)
        self._held = False

    def hold(self) -> None:
        """Hold decoding back from now (if `enabled`) until `release`."""
        if self.enabled:
            with self.changed:
                self._held = True
                self.holds += 1

    def release(self) -> None:
        """Let decoding go on."""
        with self.changed:
            if self._held:
                self._held = False
                self.changed.notify_all()

    @property
    def held(self) -> bool:
        """Whether decoding is held back now."""
        return self._held

    def hold_for_loop(self) -> None:
        """Hold decoding back (if `enabled`) for a loop that holds it each frame and
        will release it; not counted in `holds`."""
        if self.enabled:
            with self.changed:
                self._held = True


#: the gate of the process's read-ahead threads and retargeters
DECODING = DecodeGate()
