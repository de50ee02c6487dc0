"""Numba kernels of `render.unfold`'s passes; `Unfold.folded_reference` and
`Unfold.apply_reference` (NumPy) are their oracles, equal to the bit.

A frame's unfolding tests every skin triangle's orientation up to seven times (once,
then after each smoothing pass): in NumPy each test built eight (T,) temporaries for
1542 triangles, 25 us a call, 60% of a folded frame's unfolding.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def folded_triangles(v, tris, sign, out):
    """Count and list the triangles turned over: their signed area times `sign` < 0.

    v (N, 3) float64 vertices; tris (T, 3) int64; sign (T,) float64, each triangle's
    orientation at rest; out (T,) int64 receives the indices, ascending. The area is
    (x[b] - x[a]) * (y[c] - y[a]) - (x[c] - x[a]) * (y[b] - y[a]), as the oracle's.
    Returns the count K (out[:K] holds them).
    """
    k = 0
    for t in range(tris.shape[0]):
        a, b, c = tris[t, 0], tris[t, 1], tris[t, 2]
        xa, ya = v[a, 0], v[a, 1]
        area = (v[b, 0] - xa) * (v[c, 1] - ya) - (v[c, 0] - xa) * (v[b, 1] - ya)
        if area * sign[t] < 0.0:
            out[k] = t
            k += 1
    return k


@njit(cache=True)
def free_vertices(tris, bad, n_bad, fixed, mark, out):
    """The vertices of triangles bad[:n_bad] (ascending, each once) that are not `fixed`.

    tris (T, 3) int64; bad (T,) int64; fixed (N,) bool; mark (N,) bool scratch, all
    False on entry and on return; out (N,) int64 receives them. Returns their count.
    """
    for i in range(n_bad):
        for j in range(3):
            mark[tris[bad[i], j]] = True
    k = 0
    for vtx in range(mark.shape[0]):
        if mark[vtx]:
            mark[vtx] = False
            if not fixed[vtx]:
                out[k] = vtx
                k += 1
    return k
