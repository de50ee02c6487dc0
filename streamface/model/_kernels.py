"""Numba kernels of the muscle model (eq. 2.1, 2.2); `_reference.py` is their oracle.

The model is linear in the parameters apart from the no-crossing limit of the
sphincters, so it is split in two: `build_basis` evaluates, once per neutral
model, every owned vertex's displacement at parameter 1 (r, cos(alpha) and the
direction depend on the neutral geometry only, §2.3); `apply_basis` then applies a
whole parameter vector in one pass. See `_reference.py` for the sign convention.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

N_LINEAR = 18


@njit(cache=True)
def falloff(d, r1, r2):
    """Radial influence r: 0 at d = 0, 1 at d = R1, 0 at d >= R2."""
    if r1 > 0.0 and d <= r1:
        return math.cos((1.0 - d / r1) * math.pi / 2.0)
    if d > r1 and d <= r2 and r2 > r1:
        return math.cos((d - r1) / (r2 - r1) * math.pi / 2.0)
    return 0.0


@njit(cache=True)
def build_basis(v, owner, fixed, skin, cos_beta, r1, r2, scale,
                centre, slope, inner, outer, vgain, rgain, ev, ech, evec, elim, even_radial=False):
    """Fill the displacement basis; returns the number of entries E.

    v (N, 3) neutral vertices; owner (N,) muscle index or -1; linear muscles:
    fixed, skin (18, 3), cos_beta, r1, r2, scale (18,); sphincters: centre (3, 2),
    slope (3,) of the centre line (it runs through the opening's corners), inner,
    outer (3, 3) as (a, b_up, b_down), vgain (3, 2), rgain (3,). dy is measured
    vertically from the centre line.
    Outputs (capacity 2N): ev vertex, ech channel, evec (E, 3) displacement at
    parameter 1, elim the largest step toward the sphincter's centre line or centre,
    signed: > 0 if a positive parameter moves toward it, < 0 if a negative one
    does (the mouth's vertical channel, +1 = open); inf for linear muscles.
    even_radial: the radial model's step along a ray is its falloff times
    R1(ray) / a1 (see `_reference.radial_scale`), else the falloff alone (eq. 2.2).
    """
    e = 0
    for i in range(v.shape[0]):
        m = owner[i]
        if m < 0:
            continue
        if m < N_LINEAR:
            e = _linear_entry(v, i, m, fixed, skin, cos_beta, r1, r2, scale, ev, ech, evec, elim, e)
            continue
        s = m - N_LINEAR
        dx = v[i, 0] - centre[s, 0]
        dy = v[i, 1] - centre[s, 1] - slope[s] * dx
        half = 1 if dy > 0.0 else 2
        a1, b1 = inner[s, 0], inner[s, half]
        a2, b2 = outer[s, 0], outer[s, half]
        e = _vertical_entry(i, s, dx, dy, a1, b1, a2, b2, vgain, ev, ech, evec, elim, e)
        if rgain[s] > 0.0:
            e = _radial_entry(i, s, dx, dy, a1, b1, a2, b2, rgain[s], even_radial, ev, ech, evec, elim, e)
    return e


@njit(cache=True)
def _linear_entry(v, i, m, fixed, skin, cos_beta, r1, r2, scale, ev, ech, evec, elim, e):
    """Eq. 2.1's entry of vertex i under linear muscle m at slot e; returns the next slot."""
    vx = v[i, 0] - fixed[m, 0]
    vy = v[i, 1] - fixed[m, 1]
    vz = v[i, 2] - fixed[m, 2]
    mx = skin[m, 0] - fixed[m, 0]
    my = skin[m, 1] - fixed[m, 1]
    mz = skin[m, 2] - fixed[m, 2]
    d = math.sqrt(vx * vx + vy * vy + vz * vz)
    ml = math.sqrt(mx * mx + my * my + mz * mz)
    if d <= 1e-12 or d >= r2[m]:
        return e
    cos_a = (vx * mx + vy * my + vz * mz) / (d * ml)
    if cos_a < cos_beta[m]:
        return e
    k = -scale[m] * falloff(d, r1[m], r2[m]) * cos_a / d
    ev[e] = i
    ech[e] = m
    evec[e, 0] = k * vx
    evec[e, 1] = k * vy
    evec[e, 2] = k * vz
    elim[e] = np.inf
    return e + 1


@njit(cache=True)
def _vertical_entry(i, s, dx, dy, a1, b1, a2, b2, vgain, ev, ech, evec, elim, e):
    """The vertical-line model's entry (eq. 2.2) of vertex i at (dx, dy) from sphincter s's
    centre line: this column's R1, R2 where it meets the ellipses. Returns the next slot."""
    q1 = 1.0 - (dx / a1) ** 2
    q2 = 1.0 - (dx / a2) ** 2
    ady = abs(dy)
    if q1 <= 0.0 or ady <= 1e-12:
        return e
    r1x = b1 * math.sqrt(q1)
    r2x = b2 * math.sqrt(max(q2, 0.0))
    if ady > r2x:
        return e
    g = vgain[s, 0] if dy > 0.0 else vgain[s, 1]
    w = falloff(ady, r1x, r2x) * r1x / b1
    # eyes: +1 closes (toward the line); mouth: +1 opens (away from it)
    toward = 1.0 if s < 2 else -1.0
    ev[e] = i
    ech[e] = N_LINEAR + s
    evec[e, 0] = 0.0
    evec[e, 1] = -toward * g * w if dy > 0.0 else toward * g * w
    evec[e, 2] = 0.0
    elim[e] = toward * ady
    return e + 1


@njit(cache=True)
def _radial_entry(i, s, dx, dy, a1, b1, a2, b2, gain, even_radial, ev, ech, evec, elim, e):
    """The radial model's entry (eq. 2.2) of vertex i: R1, R2 along the ray from the
    centre. Returns the next slot."""
    d = math.sqrt(dx * dx + dy * dy)
    if d <= 1e-12:
        return e
    c = dx / d
    sn = dy / d
    rr1 = 1.0 / math.sqrt((c / a1) ** 2 + (sn / b1) ** 2)
    rr2 = 1.0 / math.sqrt((c / a2) ** 2 + (sn / b2) ** 2)
    if d > rr2:
        return e
    w = gain * falloff(d, rr1, rr2)
    if even_radial:
        # each ray's step scales with its inner radius: the inner ellipse shrinks
        # (pucker) or grows (stretch) evenly, so the corners move the full gain and
        # the lips' midpoints hardly at all
        w *= rr1 / a1
    ev[e] = i
    ech[e] = 21
    evec[e, 0] = -w * c
    evec[e, 1] = -w * sn
    evec[e, 2] = 0.0
    elim[e] = d
    return e + 1


@njit(cache=True)
def apply_basis(base, ev, ech, evec, elim, lower, upper, params, out):
    """out = base + sum of basis entries times their (clamped) parameter.

    base, out (N, 3); params (22,) — non-finite values count as 0, the rest is
    clipped to [lower, upper]. A sphincter never carries a vertex past its centre
    line or centre (elim).
    """
    n_ch = params.shape[0]
    c = np.empty(n_ch)
    for k in range(n_ch):
        x = params[k]
        if not math.isfinite(x):
            x = 0.0
        c[k] = min(max(x, lower[k]), upper[k])
    out[:, :] = base
    for j in range(ev.shape[0]):
        s = c[ech[j]]
        if s == 0.0:
            continue
        dx = s * evec[j, 0]
        dy = s * evec[j, 1]
        dz = s * evec[j, 2]
        lim = elim[j]
        if lim < np.inf and s * lim > 0.0:
            mag = math.sqrt(dx * dx + dy * dy + dz * dz)
            if mag > abs(lim):
                f = abs(lim) / mag
                dx *= f
                dy *= f
                dz *= f
        i = ev[j]
        out[i, 0] += dx
        out[i, 1] += dy
        out[i, 2] += dz


@njit(cache=True)
def vertex_normals(v, tris, out):
    """Area-weighted unit vertex normals of a triangle mesh: v (N, 3), tris (T, 3) -> out (N, 3)."""
    out[:, :] = 0.0
    for t in range(tris.shape[0]):
        a, b, c = tris[t, 0], tris[t, 1], tris[t, 2]
        ux = v[b, 0] - v[a, 0]
        uy = v[b, 1] - v[a, 1]
        uz = v[b, 2] - v[a, 2]
        wx = v[c, 0] - v[a, 0]
        wy = v[c, 1] - v[a, 1]
        wz = v[c, 2] - v[a, 2]
        nx = uy * wz - uz * wy
        ny = uz * wx - ux * wz
        nz = ux * wy - uy * wx
        for k in (a, b, c):
            out[k, 0] += nx
            out[k, 1] += ny
            out[k, 2] += nz
    for i in range(v.shape[0]):
        n = math.sqrt(out[i, 0] ** 2 + out[i, 1] ** 2 + out[i, 2] ** 2)
        if n > 0.0:
            out[i, 0] /= n
            out[i, 1] /= n
            out[i, 2] /= n
        else:
            out[i, 2] = 1.0
