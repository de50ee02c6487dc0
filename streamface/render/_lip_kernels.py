"""The lips' per-frame moves in numba kernels: `lip_carry.CornerCarry.apply` and
`lip_smooth.LipSmooth.apply`, the same element-wise numbers in the same order as their
NumPy expressions (`CornerCarry.apply_reference`, `LipSmooth.apply_reference`: the
oracles in tests/test_lip_kernels.py), without a dozen or more NumPy calls on small
arrays each, three times a frame."""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def carry_corners(deformed, vertices, rest_carried, s, weights, toward_r, toward_l, corner_r, corner_l,
                  rest_r, rest_l, vertical, down, moved):
    """Move the carried vertices (K,) of deformed (N, 3) in place: rest_carried (K, 2)
    their rest, s (K,) their place across the mouth, weights, toward_r, toward_l (K,)
    their shares; corner_r, corner_l the corners' vertex indices, rest_r, rest_l (2,)
    their rest; vertical: move y too (else x only); down: the share of a falling corner's
    drop (y < 0) carried, a rising corner's rise carried whole; moved (K, 2) a scratch buffer (all
    are computed before any is written, as NumPy's gather then scatter)."""
    dr0, dr1 = deformed[corner_r, 0] - rest_r[0], deformed[corner_r, 1] - rest_r[1]
    dl0, dl1 = deformed[corner_l, 0] - rest_l[0], deformed[corner_l, 1] - rest_l[1]
    dr1 = dr1 if dr1 >= 0.0 else down * dr1
    dl1 = dl1 if dl1 >= 0.0 else down * dl1
    for k in range(vertices.shape[0]):
        across = ((1.0 - s[k]) * dr0 + s[k] * dl0) * weights[k]
        up = toward_r[k] * dr1 + toward_l[k] * dl1
        for a in range(2):
            carried = across if a == 0 else up
            own = deformed[vertices[k], a] - rest_carried[k, a]
            further = own if abs(own) > abs(carried) else carried
            moved[k, a] = rest_carried[k, a] + (further if own * carried >= 0.0 else own + carried)
    axes = 2 if vertical else 1
    for k in range(vertices.shape[0]):
        for a in range(axes):
            deformed[vertices[k], a] = moved[k, a]


@njit(cache=True)
def smooth_rows(deformed, idx, rest, free, passes, d, tmp):
    """`lip_smooth.LipSmooth.apply` for one block of rows, in place: idx (R, C) the rows'
    vertices of deformed (N, 3), rest (R, C) their rest heights, free (R, C - 2) which
    inner ones move; `passes` times each free inner vertex's height change becomes
    0.25, 0.5, 0.25 of its own and its neighbours' (all from the pass before); d, tmp
    (R, C) scratch. The rows are written back in order (a vertex in two rows: the last)."""
    R, C = idx.shape
    for i in range(R):
        for j in range(C):
            d[i, j] = deformed[idx[i, j], 1] - rest[i, j]
    for _ in range(passes):
        for i in range(R):
            for j in range(1, C - 1):
                tmp[i, j] = 0.25 * d[i, j - 1] + 0.5 * d[i, j] + 0.25 * d[i, j + 1] if free[i, j - 1] else d[i, j]
        for i in range(R):
            for j in range(1, C - 1):
                d[i, j] = tmp[i, j]
    for i in range(R):
        for j in range(C):
            deformed[idx[i, j], 1] = rest[i, j] + d[i, j]
