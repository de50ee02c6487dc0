"""A one-line notice when numba compiles streamface's kernels (a cold cache: first
run, or after an upgrade), which takes tens of seconds and was otherwise silent.

numba fires its "numba:compile" event only for a real compilation, not for a kernel
loaded from its cache, so a warm start prints nothing.
"""
from __future__ import annotations

import sys

from numba.core import event

MESSAGE = "streamface: compiling kernels (once; numba caches them)..."


class CompileNotice(event.Listener):
    """A numba event listener that prints `MESSAGE` once, at the first compilation of
    a function from the streamface package, to `stream` (default stderr)."""

    def __init__(self, stream=None):
        self.stream = stream
        self.printed = False

    def on_start(self, event) -> None:
        """Print the notice if `event` (a numba "numba:compile" event) is streamface's first."""
        if self.printed:
            return
        dispatcher = (event.data or {}).get("dispatcher")
        module = getattr(getattr(dispatcher, "py_func", None), "__module__", "") or ""
        if module.split(".")[0] == "streamface":
            self.printed = True
            print(MESSAGE, file=self.stream or sys.stderr, flush=True)

    def on_end(self, event) -> None:
        """Nothing to do when a compilation ends."""


_installed: CompileNotice | None = None


def install(stream=None) -> CompileNotice:
    """Register the notice with numba (once per process); returns the listener."""
    global _installed
    if _installed is None:
        _installed = CompileNotice(stream)
        event.register("numba:compile", _installed)
    return _installed
