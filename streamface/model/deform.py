"""Apply muscle parameter vectors to a face model (the per-frame deformation step).

    d = Deformer(model)          # evaluates the muscle basis once (eq. 2.1, 2.2)
    verts = d.apply(params)      # (N, 3) float64, one numba call per frame

Parameters outside their ranges are clipped and non-finite ones count as 0
(neutral), so a bad frame upstream cannot tear the mesh; use
`streamface.params.clamp` to see the values that were applied.
"""
from __future__ import annotations

import numpy as np

from streamface import params as P
from streamface.model import _kernels as K
from streamface.model.brows import SHEET_CHANNELS, brow_sheet
from streamface.model.face import FaceModel
from streamface.model.zones import shared_zones


class Deformer:
    """The displacement basis of one neutral model, and its application."""

    def __init__(self, model: FaceModel):
        """For a personal model (model.generic set), the basis is the generic model's:
        as it is (`model.reach` "eye", eye distances) or scaled by the pre-alignment
        ("prealign": x by s_x, y by s_y, z by their mean); the sphincters' limits
        follow the personal geometry (scaled) and the eye sphincters its lids either
        way. The generic model's `zones` decide which muscles move which vertices."""
        self.model = model
        source = model.generic if model.generic is not None else model
        v = np.ascontiguousarray(source.vertices, dtype=np.float64)
        n = len(v)
        lm, sp = source.linear, source.sphincters
        if source.zones == "overlap":           # one pass per muscle over its members
            owners = [np.where(source.members[:, m], m, -1) for m in range(source.members.shape[1])]
        else:
            owners = [model.owner]
        chunks = []

        def add(owner, vertical_gain):
            ev = np.empty(2 * n, np.int32)
            ech = np.empty(2 * n, np.int32)
            evec = np.empty((2 * n, 3))
            elim = np.empty(2 * n)
            e = K.build_basis(v, owner.astype(np.int32), lm.fixed, lm.skin, np.cos(lm.beta),
                              lm.r1, lm.r2, lm.scale, sp.centre, sp.slope, sp.inner, sp.outer,
                              vertical_gain, sp.radial_gain, ev, ech, evec, elim, source.zones != "exclusive")
            keep = np.flatnonzero(np.abs(evec[:e]).sum(axis=1) > 0.0)
            chunks.append((ev[keep], ech[keep], evec[keep], elim[keep]))

        for owner in owners:
            add(owner, sp.vertical_gain)
        # muscles that also act beyond their exclusive zone (see `shared_zones`); a
        # sphincter there with its radial model only
        for m, ids in shared_zones(source):
            extra = np.full(n, -1, np.int32)
            extra[ids] = m
            add(extra, np.zeros_like(sp.vertical_gain) if m >= P.N_LINEAR else sp.vertical_gain)
        if source.zones == "shared":           # the frontalis lift the brow as one sheet
            chunks = [tuple(a[~SHEET_CHANNELS[c[1]]] for a in c) for c in chunks]
            for ch, ids, vec in brow_sheet(source):
                chunks.append((ids.astype(np.int32), np.full(len(ids), ch, np.int32), vec, np.full(len(ids), np.inf)))
        self._base = np.ascontiguousarray(model.vertices, dtype=np.float64)
        self._ev = np.concatenate([c[0] for c in chunks])
        self._ech = np.concatenate([c[1] for c in chunks])
        self._evec = np.ascontiguousarray(np.concatenate([c[2] for c in chunks]))
        self._elim = np.concatenate([c[3] for c in chunks])
        if model.generic is not None:
            sx, sy = (abs(s) for s in model.prealign)
            # the reach: the generic's displacements (eye distances) or scaled by the
            # pre-alignment; the eye sphincters' are scaled and then fitted to the lids
            eye = (self._ech == P.N_LINEAR) | (self._ech == P.N_LINEAR + 1)
            scaled = slice(None) if model.reach == "prealign" else eye
            self._evec[scaled] *= [sx, sy, 0.5 * (sx + sy)]
            radial = self._ech == P.N_CHANNELS - 1
            finite = np.isfinite(self._elim)
            self._elim[finite & ~radial] *= sy            # vertical steps scale with y
            self._elim[finite & radial] *= 0.5 * (sx + sy)
            self._fit_lids(model, eye)
        self._lower = np.ascontiguousarray(P.LOWER, dtype=np.float64)
        self._upper = np.ascontiguousarray(P.UPPER, dtype=np.float64)

    def _fit_lids(self, model: FaceModel, eye: np.ndarray) -> None:
        """A personal model's eye sphincters close its own lids: each entry's step and
        limit follow the vertex's distance to the personal centre line (the generic
        basis, scaled by s_y, left a wide-open target's closed lids a slit apart); eye:
        the entries (E,) bool of the two eye sphincters."""
        if not eye.any():
            return
        k = self._ech[eye] - P.N_LINEAR
        sp = model.sphincters
        p = model.vertices[self._ev[eye]]
        dist = np.abs(p[:, 1] - sp.centre[k, 1] - sp.slope[k] * (p[:, 0] - sp.centre[k, 0]))
        ratio = np.clip(dist / np.maximum(self._elim[eye], 1e-9), 0.5, 2.0)
        self._evec[eye] *= ratio[:, None]
        self._elim[eye] = dist

    def moved_by(self, channel: int) -> np.ndarray:
        """The vertices (sorted, int) that `channel` moves (its nonzero basis entries)."""
        return np.unique(self._ev[self._ech == channel])

    @property
    def n_entries(self) -> int:
        """The number of nonzero (vertex, channel) entries of the deformation basis."""
        return len(self._ev)

    def jacobian(self) -> np.ndarray:
        """Displacement of every vertex per unit of every channel, (N, 3, 22),
        exact for the linear muscles and for sphincters away from their limit."""
        J = np.zeros((len(self._base), 3, P.N_CHANNELS))
        np.add.at(J, (self._ev, slice(None), self._ech), self._evec)
        return J

    def restricted(self, vertices: np.ndarray) -> "Deformer":
        """The same deformation of only some vertices: its `apply` gives (K, 3), row k
        equal (bit for bit: the same sums in the same order) to row vertices[k] of the
        whole model's, at the cost of the K vertices' basis entries alone.

        Parameters
        ----------
        vertices : (K,) int
            Distinct vertex indices.
        """
        ids = np.asarray(vertices, np.int64)
        local = np.full(len(self._base), -1, np.int64)
        local[ids] = np.arange(len(ids))
        if len(np.unique(ids)) != len(ids):
            raise ValueError("restricted() takes distinct vertex indices")
        keep = np.flatnonzero(local[self._ev] >= 0)
        sub = object.__new__(Deformer)
        sub.model = self.model
        sub._base = np.ascontiguousarray(self._base[ids])
        sub._ev = local[self._ev[keep]].astype(self._ev.dtype)
        sub._ech, sub._elim = self._ech[keep], self._elim[keep]
        sub._evec = np.ascontiguousarray(self._evec[keep])
        sub._lower, sub._upper = self._lower, self._upper
        return sub

    def apply(self, params: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Deformed vertices (N, 3) float64 for a parameter vector (22,)."""
        if out is None:
            out = np.empty_like(self._base)
        p = np.ascontiguousarray(params, dtype=np.float64)
        if p.shape != (P.N_CHANNELS,):
            raise ValueError(f"a parameter vector has {P.N_CHANNELS} channels, got shape {p.shape}")
        K.apply_basis(self._base, self._ev, self._ech, self._evec, self._elim,
                      self._lower, self._upper, p, out)
        return out
