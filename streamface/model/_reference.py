"""Plain NumPy muscle model (eq. 2.1 and 2.2): the test oracle of the numba kernels.

The weights are `streamface.model.weights` (the sign convention is there); this
module adds the displacement of every vertex of a zone, one muscle at a time.
"""
from __future__ import annotations

import numpy as np

from streamface.model.weights import (centre_offsets, falloff, linear_weights, radial_scale, radial_weights,
                                      vertical_weights)

# the oracle's surface: its own deformation and the NumPy weights it deforms with
__all__ = ["centre_offsets", "deform", "displacement", "falloff", "linear_weights", "radial_scale",
           "radial_weights", "sphincter_gain", "vertical_weights"]


def sphincter_gain(dy, gains):
    """Per-vertex gain of a vertical-line model: gains = (upper half, lower half)."""
    return np.where(dy > 0, gains[0], gains[1])


def displacement(c, gain, w, u, limit=None):
    """c * gain * w * u; a step along +u (toward the centre) never goes past `limit`."""
    mag = c * gain * w
    if limit is not None:
        mag = np.where(mag > 0, np.minimum(mag, limit), mag)
    return mag[:, None] * u


def deform(model, params: np.ndarray) -> np.ndarray:
    """Deformed skin vertices (N, 3) of `model` (a FaceModel) under `params` (22,).

    Parameters are clamped to their ranges first; non-finite values count as 0.
    """
    from streamface import params as P

    from streamface.model.brows import SHEET_CHANNELS, brow_sheet

    c = P.clamp(params)
    v0 = model.vertices
    out = v0.copy()
    sheet = model.zones == "shared"
    for m in range(model.n_muscles):
        idx = np.flatnonzero(model.owner == m)
        if idx.size == 0 or (sheet and m < P.N_LINEAR and SHEET_CHANNELS[m]):
            continue
        p = v0[idx]
        if m < P.N_LINEAR:
            lm = model.linear
            w, u = linear_weights(p, lm.fixed[m], lm.skin[m], lm.beta[m], lm.r1[m], lm.r2[m])
            out[idx] += displacement(c[m], lm.scale[m], w, u)
            continue
        s = m - P.N_LINEAR
        sp = model.sphincters
        _, dy = centre_offsets(p, sp.centre[s], sp.slope[s])
        w, u, lim = vertical_weights(p, sp.centre[s], sp.inner[s], sp.outer[s], sp.slope[s])
        # eyes: +1 closes (toward the line); the mouth: +1 opens (away from it)
        toward = 1.0 if s < 2 else -1.0
        out[idx] += displacement(toward * c[P.N_LINEAR + s], sphincter_gain(dy, sp.vertical_gain[s]),
                                 w, u, lim)
    from streamface.model.zones import shared_zones

    sp, lm = model.sphincters, model.linear
    shared = dict(shared_zones(model))
    for m, extra in shared.items():               # linear muscles beyond their own zone
        if m < P.N_LINEAR and not (sheet and SHEET_CHANNELS[m]):
            w, u = linear_weights(v0[extra], lm.fixed[m], lm.skin[m], lm.beta[m], lm.r1[m], lm.r2[m])
            out[extra] += displacement(c[m], lm.scale[m], w, u)
    for ch, ids, vec in (brow_sheet(model) if sheet else []):   # the frontalis' brow sheet
        out[ids] += c[ch] * vec
    for s in range(len(sp.centre)):               # radial models: own zone and beyond
        if sp.radial_gain[s] == 0.0:
            continue
        idx = np.r_[np.flatnonzero(model.owner == P.N_LINEAR + s), shared.get(P.N_LINEAR + s, [])].astype(int)
        p = v0[idx]
        w, u, lim = radial_weights(p, sp.centre[s], sp.inner[s], sp.outer[s], sp.slope[s])
        if model.zones != "exclusive":
            w = w * radial_scale(p, sp.centre[s], sp.inner[s], sp.slope[s])
        out[idx] += displacement(c[P.N_CHANNELS - 1], sp.radial_gain[s], w, u, lim)
    return out
