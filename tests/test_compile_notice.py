"""The one-line notice printed when numba compiles streamface's kernels."""
import io

import numba

from streamface import compile_notice


def _jitted_in(module: str):
    """A fresh (uncached) numba function whose module is `module`."""
    scope = {"__name__": module}
    exec("def probe(x):\n    return x + 1\n", scope)
    return numba.njit(scope["probe"])


def test_the_notice_is_printed_once_at_streamfaces_first_compilation():
    out = io.StringIO()
    listener = compile_notice.CompileNotice(out)
    numba.core.event.register("numba:compile", listener)
    try:
        _jitted_in("not_streamface.elsewhere")(1)
        assert out.getvalue() == ""                     # another package's compilation says nothing
        assert _jitted_in("streamface.probe_a")(1) == 2
        assert _jitted_in("streamface.probe_b")(2.0) == 3.0
    finally:
        numba.core.event.unregister("numba:compile", listener)
    assert out.getvalue() == compile_notice.MESSAGE + "\n"


def test_a_kernel_already_compiled_prints_nothing():
    f = _jitted_in("streamface.probe_c")
    f(1)
    out = io.StringIO()
    listener = compile_notice.CompileNotice(out)
    numba.core.event.register("numba:compile", listener)
    try:
        f(5)                                            # the same signature: no compilation
    finally:
        numba.core.event.unregister("numba:compile", listener)
    assert out.getvalue() == ""
