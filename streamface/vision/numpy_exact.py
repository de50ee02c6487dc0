"""NumPy's results on a few numbers, computed without its per-call overhead.

The finders ask for many small NumPy operations a frame, each costing microseconds
of bookkeeping around nanoseconds of arithmetic; these give the same numbers (the
same cases, the same IEEE operations in the same order) on plain floats. Each is
tested against the NumPy call it replaces (tests/test_finder_kernels.py).
"""
from __future__ import annotations


def interp2(x: float, xs, ys) -> float:
    """`np.interp(x, xs, ys)` for two points xs[0] <= xs[1] (plain floats), in NumPy's
    own arithmetic and cases (compiled_base.c: beyond the ends the end values, at a
    point its value, else slope * (x - xs[0]) + ys[0], from the other end if that is NaN)."""
    x0, x1 = xs
    y0, y1 = ys
    if x != x:
        return x
    if x > x1:
        return y1
    if x < x0:
        return y0
    if x >= x1:
        return y1
    if x0 == x:
        return y0
    slope = (y1 - y0) / (x1 - x0)
    y = slope * (x - x0) + y0
    if y != y:
        y = slope * (x - x1) + y1
        if y != y and y0 == y1:
            y = y0
    return y
