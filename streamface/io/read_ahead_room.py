"""A read-ahead thread's room for decoded frames, waited for with its `DecodeGate`.

The reader decodes when its queue has room and the gate is open (or held longer than
`decode_gate.MAX_HOLD_S`): one wait on the gate's condition, so a frame taken while the
loop holds the gate for each frame wakes the reader only at the next release.
"""
from __future__ import annotations

import time

from streamface.io import decode_gate
from streamface.io.decode_gate import DecodeGate


class ReadAheadRoom:
    """Frames a reader may still decode ahead, and its stop flag, under its gate's lock.

    Parameters
    ----------
    depth : int
        Frames decoded, or being decoded, and not yet taken, at most (at least 1).
    gate : DecodeGate
        Waited on with the room.
    """

    def __init__(self, depth: int, gate: DecodeGate):
        self.gate = gate
        self.stopped = False
        self._free = max(1, int(depth))
        self._holds_seen = gate.holds           # the gate's holds when the last frame was taken
        self._pre_held = False                  # the gate held by `free`, for the loop

    def wait(self) -> bool:
        """The reader's side: block until there is room and the gate is open (a hold
        lapses after `MAX_HOLD_S` with room), take the room; False once stopped."""
        cond = self.gate.changed
        with cond:
            held_since = None
            while not self.stopped:
                if self._free > 0:
                    if not self.gate.held:
                        break
                    now = time.perf_counter()
                    held_since = now if held_since is None else held_since
                    left = decode_gate.MAX_HOLD_S - (now - held_since)
                    if left <= 0:
                        break                                  # the hold lapsed
                    cond.wait(left)
                else:
                    cond.wait(decode_gate.MAX_HOLD_S)          # room may come unannounced: see `free`
            if self.stopped:
                return False
            self._free -= 1
            return True

    def free(self) -> None:
        """The loop's side, as it takes a frame: one more frame of room. If the loop held
        the gate since it took the previous frame (it holds it for each frame), the gate
        is held from now and the reader is not woken: the loop's release wakes it.
        Otherwise the reader wakes now."""
        gate, cond = self.gate, self.gate.changed
        with cond:
            self._free += 1
            self._pre_held = gate.holds != self._holds_seen
            if self._pre_held:
                gate.hold_for_loop()                  # until the loop's own release
            self._holds_seen = gate.holds
            if not gate.held:
                cond.notify_all()

    def stop(self) -> None:
        """Stop the reader: its `wait` returns False. A hold `free` made that the loop
        neither held again nor released (it left after taking a frame) is released."""
        with self.gate.changed:
            self.stopped = True
            if self._pre_held and self.gate.holds == self._holds_seen:
                self.gate.release()
            self.gate.changed.notify_all()
