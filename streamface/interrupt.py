"""Ctrl-C as a request: the current frame finishes, then the loop stops and outputs close."""
from __future__ import annotations

import signal
import sys
import threading


class StopOnSigint:
    """`with StopOnSigint() as stop: for ...: if stop.requested: break`.

    In the main thread, SIGINT sets `requested` instead of raising; a second
    Ctrl-C raises KeyboardInterrupt as usual. Elsewhere it does nothing.
    """

    def __init__(self) -> None:
        self.requested = False
        self._previous = None

    def _handler(self, signum, frame) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True

    def __enter__(self) -> "StopOnSigint":
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._handler)
        return self

    def __exit__(self, *exc) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)


def say_finishing() -> None:
    """After Ctrl-C, before a file's held frames are drawn (seconds): tell the user, on stderr."""
    print("\nstreamface: stopping: finishing the frames already read (Ctrl-C again to drop them)",
          file=sys.stderr, flush=True)
