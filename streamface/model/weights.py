"""Muscle weights in plain NumPy (eq. 2.1 and 2.2): where each muscle acts, how strongly.

The influence zones are computed from these (`streamface.model.zones`), and the
test oracle of the numba kernels (`_reference.py`) deforms with them.

Sign convention: a POSITIVE parameter contracts the muscle and moves skin TOWARD
its fixed end (linear muscles), toward the horizontal centre line (the eyes'
vertical-line sphincters: +1 closes the eye) or toward the centre (the mouth's
radial model: +1 puckers). This is the anatomical direction; the thesis's eq. 2.1,
with V measured from the fixed end, has the opposite sign, so there streamface's c
equals minus the thesis's c. The one exception is the mouth's vertical-line channel,
whose +1 OPENS the mouth (away from the line), as in eq. 2.2. No sphincter step
toward the centre line or centre goes past it (the lids meet, they do not cross).

Shapes: vertices (N, 3) in model units; parameters (22,) normalised as in
`streamface.params`, times each muscle's ``scale`` (linear) or gain (sphincter),
which is the displacement, in model units, of the muscle feature point at 1.
"""
from __future__ import annotations

import numpy as np


def falloff(dist: np.ndarray, r1: np.ndarray, r2: np.ndarray) -> np.ndarray:
    """Radial influence r of eq. 2.1: 0 at dist 0, 1 at R1, 0 at R2 and beyond."""
    dist, r1, r2 = np.broadcast_arrays(np.asarray(dist, float), np.asarray(r1, float),
                                       np.asarray(r2, float))
    out = np.zeros(dist.shape)
    ok1 = (r1 > 0) & (dist <= r1)
    out[ok1] = np.cos((1.0 - dist[ok1] / r1[ok1]) * np.pi / 2)
    ok2 = (dist > r1) & (dist <= r2) & (r2 > r1)
    out[ok2] = np.cos((dist[ok2] - r1[ok2]) / (r2[ok2] - r1[ok2]) * np.pi / 2)
    return out


def linear_weights(p, fixed, skin, beta, r1, r2):
    """Linear muscle: weight r*cos(alpha) (0 outside the zone) and unit vector to the fixed end.

    p (N, 3); fixed, skin (3,); beta in radians. Returns w (N,), u (N, 3).
    """
    v = p - fixed
    d = np.linalg.norm(v, axis=1)
    m = skin - fixed
    cos_a = (v @ m) / np.maximum(d * np.linalg.norm(m), 1e-12)
    inside = (d > 1e-12) & (d < r2) & (cos_a >= np.cos(beta))
    w = np.where(inside, falloff(d, r1, r2) * cos_a, 0.0)
    u = -v / np.maximum(d, 1e-12)[:, None]
    return w, u


def _half_axes(dy, axes):
    """Per-vertex (a, b) of a pair of half-ellipses: axes = (a, b_up, b_down)."""
    return axes[0], np.where(dy > 0, axes[1], axes[2])


def centre_offsets(p, centre, slope):
    """(dx, dy) of vertices from a sphincter centre, dy measured vertically from the
    centre line y = centre_y + slope * dx (the line through the opening's corners)."""
    dx = p[:, 0] - centre[0]
    return dx, p[:, 1] - centre[1] - slope * dx


def vertical_weights(p, centre, inner, outer, slope=0.0):
    """Vertical-line sphincter: weight and unit vector toward the centre line.

    Each column x has its own vertical muscle from the horizontal line through the
    centre: R1, R2 are where the column meets the inner and outer (half-)ellipse,
    and the weight is scaled by R1(x) / R1(centre column), so that one parameter
    moves a whole lid or lip row evenly and the row's ends (the corners) stay.
    Returns w (N,), u (N, 3), limit (N,) = distance to the line.
    """
    dx, dy = centre_offsets(p, centre, slope)
    a1, b1 = _half_axes(dy, inner)
    a2, b2 = _half_axes(dy, outer)
    q1 = np.clip(1 - (dx / a1) ** 2, 0, None)
    q2 = np.clip(1 - (dx / a2) ** 2, 0, None)
    r1x = b1 * np.sqrt(q1)
    r2x = b2 * np.sqrt(q2)
    d = np.abs(dy)
    inside = (q1 > 0) & (d > 1e-12) & (d <= r2x)
    w = np.where(inside, falloff(d, r1x, r2x) * (r1x / b1), 0.0)
    u = np.zeros_like(p)
    u[:, 1] = -np.sign(dy)
    return w, u, d


def radial_weights(p, centre, inner, outer, slope=0.0):
    """Radial sphincter: weight r (R1, R2 along the ray from the centre) and unit vector to it.

    Returns w (N,), u (N, 3), limit (N,) = distance to the centre.
    """
    dx, dy = centre_offsets(p, centre, slope)
    d = np.hypot(dx, dy)
    a1, b1 = _half_axes(dy, inner)
    a2, b2 = _half_axes(dy, outer)
    c = dx / np.maximum(d, 1e-12)
    s = dy / np.maximum(d, 1e-12)
    r1 = 1 / np.sqrt((c / a1) ** 2 + (s / b1) ** 2)
    r2 = 1 / np.sqrt((c / a2) ** 2 + (s / b2) ** 2)
    inside = (d > 1e-12) & (d <= r2)
    w = np.where(inside, falloff(d, r1, r2), 0.0)
    u = np.zeros_like(p)
    u[:, 0] = -c
    u[:, 1] = -s
    return w, u, d


def radial_scale(p, centre, inner, slope=0.0):
    """Share of the radial gain along each vertex's ray: R1(ray) / a1, where R1(ray) is
    the inner ellipse's radius along it. The inner ellipse then shrinks or grows evenly
    (a pucker narrows the mouth by its full gain at the corners, and its flat rays
    toward the lips' midpoints move the lips hardly at all). Returns (N,)."""
    dx, dy = centre_offsets(p, centre, slope)
    d = np.maximum(np.hypot(dx, dy), 1e-12)
    a1, b1 = _half_axes(dy, inner)
    return 1 / np.sqrt((dx / d / a1) ** 2 + (dy / d / b1) ** 2) / a1
