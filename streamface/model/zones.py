"""Muscle influence zones: which vertices each muscle moves.

`assign_zones` computes the thesis's exclusive zones and the muscle feature points
from the muscle definitions; the model builder (`tools/build_face_model.py`) stores
them in the model file. `with_overlapping_zones` derives Waters-style overlapping
zones from a loaded model (`load_generic("overlap")`).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from streamface import params as P
from streamface.errors import ModelFileError
from streamface.model import weights as W
from streamface.model.face import (MUSCLES, N_MUSCLES, SPHINCTERS, FaceModel, LinearMuscles, Sphincters,
                                   _linear, _sphincters)

#: Muscles with a side (_r, _l): they leave the midline's vertices alone, so that
#: mirrored muscles move mirrored vertex sets.
SIDED = np.array([name.endswith(("_r", "_l")) for name in MUSCLES])


def on_midline(vertices: np.ndarray) -> np.ndarray:
    """(N,) bool: the vertices on the face's midline (x = 0)."""
    return np.abs(np.asarray(vertices)[:, 0]) < 1e-9


def influence(vertices: np.ndarray, linear: LinearMuscles, sph: Sphincters) -> np.ndarray:
    """The weight of every muscle on every vertex.

    Parameters
    ----------
    vertices : ndarray, shape (N, 3)
        Model units.
    linear, sph : LinearMuscles, Sphincters
        The muscle definitions.

    Returns
    -------
    ndarray, shape (N, 21)
        r cos(alpha) for the 18 linear muscles; for the 3 sphincters the
        vertical-line (or, if larger, radial) weight, at least 1e-3 inside the outer
        ellipse, so that a sphincter owns its whole zone.
    """
    w = np.zeros((len(vertices), N_MUSCLES))
    for m in range(P.N_LINEAR):
        w[:, m], _ = W.linear_weights(vertices, linear.fixed[m], linear.skin[m], linear.beta[m],
                                        linear.r1[m], linear.r2[m])
    for s in range(len(SPHINCTERS)):
        args = (vertices, sph.centre[s], sph.inner[s], sph.outer[s], sph.slope[s])
        wv, _, _ = W.vertical_weights(*args)
        wr = np.zeros_like(wv)
        if sph.radial_gain[s] > 0:
            wr, _, _ = W.radial_weights(*args)
        # a sphincter owns its whole zone: inside the outer ellipse even where the
        # vertical weight is 0 (on the centre line), so rows never change owner
        dx, dy = W.centre_offsets(vertices, sph.centre[s], sph.slope[s])
        b2 = np.where(dy > 0, sph.outer[s, 1], sph.outer[s, 2])
        inside = (dx / sph.outer[s, 0]) ** 2 + (dy / b2) ** 2 <= 1.0
        w[:, P.N_LINEAR + s] = np.where(inside, np.maximum(np.maximum(wv, wr), 1e-3), 0.0)
    return w


def assign_zones(vertices, linear_items: list[dict], sphincter_items: list[dict],
                 forced: dict[int, str] | None = None):
    """Exclusive zones and muscle feature points from muscle definitions (build time).

    Each vertex goes to the muscle of largest influence (ties: the earlier channel),
    except the vertices in `forced`; midline vertices are left to no sided muscle,
    so that mirrored muscles move mirrored vertex sets.

    Parameters
    ----------
    vertices : array_like, shape (N, 3)
        The skin, model units.
    linear_items, sphincter_items : list of dict
        The muscles as in the model file.
    forced : dict, optional
        {vertex: muscle name} assignments that override the influence.

    Returns
    -------
    zones : dict
        {muscle: [vertex, ...]}.
    muscle_points : dict
        {channel: vertex}, each channel's muscle feature point.

    Raises
    ------
    ModelFileError
        A muscle's zone is empty.
    """
    vertices = np.asarray(vertices, float)
    linear = _linear(_plain(linear_items))
    sph = _sphincters(_plain(sphincter_items))
    w = influence(vertices, linear, sph)
    owner = np.where(w.max(axis=1) > 1e-4, w.argmax(axis=1), -1)
    for v, name in (forced or {}).items():
        owner[v] = MUSCLES.index(name)
    owner[on_midline(vertices) & (owner >= 0) & SIDED[np.maximum(owner, 0)]] = -1
    zones = {name: np.flatnonzero(owner == m).tolist() for m, name in enumerate(MUSCLES)}

    def nearest(m, target):
        ids = np.flatnonzero(owner == m)
        if ids.size == 0:
            raise ModelFileError(f"muscle {MUSCLES[m]} has an empty zone")
        d = np.linalg.norm(vertices[ids, :2] - np.asarray(target)[:2], axis=1)
        return int(ids[np.argmin(d)])

    mps = {}
    for m in range(P.N_LINEAR):
        axis = linear.skin[m] - linear.fixed[m]
        mps[P.CHANNELS[m]] = nearest(m, linear.fixed[m] + linear.r1[m] * axis / np.linalg.norm(axis))
    for s in range(len(SPHINCTERS)):
        c = sph.centre[s]
        mps[P.CHANNELS[P.N_LINEAR + s]] = nearest(P.N_LINEAR + s, c + [0.0, sph.inner[s, 1]])
    mps["orbicularis_oris_radial"] = nearest(N_MUSCLES - 1, sph.centre[2] + [sph.inner[2, 0], 0.0])
    return zones, mps


def _plain(items):
    """JSON-like copy (numpy arrays to lists) of a list of muscle dicts."""
    return [{k: (np.asarray(v).tolist() if isinstance(v, np.ndarray) else v) for k, v in d.items()}
            for d in items]


def with_overlapping_zones(model: FaceModel) -> FaceModel:
    """The model with Waters-style overlapping zones.

    A linear muscle moves every vertex where its weight r cos(alpha) is positive
    (sided muscles stop at the midline, as in the exclusive zones), adding to what
    the other muscles do there; the sphincters keep their own zones. The exclusive
    zones leave 10 of the 22 channels without any effect on the 26 feature points;
    overlapping ones leave 6.

    Parameters
    ----------
    model : FaceModel
        A model with exclusive zones.

    Returns
    -------
    FaceModel
        A copy with `zones` "overlap" and the new `members` (N, 21) bool.
    """
    v = np.asarray(model.vertices, float)
    w = influence(v, model.linear, model.sphincters)
    members = w > 1e-4
    members[np.ix_(on_midline(v), SIDED)] = False
    for s in range(len(SPHINCTERS)):
        members[:, P.N_LINEAR + s] = model.owner == P.N_LINEAR + s
    return replace(model, zones="overlap", members=members, source=f"{model.source} (overlapping zones)")


#: Linear muscles that own no feature point in the exclusive zones but move the face's
#: features in every real face (the angular depressor lowers the mouth's corners, the
#: corrugator the brows): with "shared" zones they act over their whole sector, adding
#: to the owner's pull (in the overlap variant every linear muscle does).
SHARED_LINEAR = ("angular_depressor_r", "angular_depressor_l", "corrugator_r", "corrugator_l")


def shared_zones(model: FaceModel) -> list[tuple[int, np.ndarray]]:
    """(muscle index, vertex indices) that a muscle moves beyond its exclusive zone:
    none with the thesis's exclusive zones; with "shared" ones, `SHARED_LINEAR` over
    the vertices of their sector that another muscle owns (sided muscles stop at the
    midline), and the mouth's radial model over the rest of its elliptical zone, so
    that the mouth's corners, which follow the zygomatic major, narrow in a pucker and
    widen in a stretch. The overlap variant's members already hold the linear
    muscles' sectors, so only the radial model's share is added there.
    """
    out = []
    if model.zones == "exclusive":
        return out
    v = np.asarray(model.vertices, float)
    if model.zones == "shared":
        w = influence(v, model.linear, model.sphincters)
        for name in SHARED_LINEAR:
            m = MUSCLES.index(name)
            out.append((m, np.flatnonzero((w[:, m] > 1e-4) & (model.owner != m) & ~on_midline(v))))
    for s in range(len(SPHINCTERS)):
        if model.sphincters.radial_gain[s] != 0.0:
            out.append((P.N_LINEAR + s, np.flatnonzero(model.owner != P.N_LINEAR + s)))
    return out
