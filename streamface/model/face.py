"""The face model: a skin mesh with muscles, feature points and separate render parts.

A model is loaded from a versioned JSON file (the generic one ships in
``streamface/model/data`` and is rebuilt by ``tools/build_face_model.py``) and
validated on load. Coordinates: right-handed, x toward the SUBJECT's left (image
right), y up, z toward the viewer; unit = outer-eye-corner distance.

Muscle index m: 0..17 the linear muscles in channel order, 18 and 19 the eye
sphincters (right, left), 20 the mouth sphincter (channels 20 vertical and 21
radial). Zones are exclusive: ``owner[v]`` is the one muscle that moves vertex v,
or -1.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path

import numpy as np

from streamface import params as P
from streamface.errors import ModelFileError
from streamface.points import POINT_NAMES

FORMAT_NAME = "streamface-face-model"
FORMAT_VERSION = 1
SPHINCTERS = ("orbicularis_oculi_r", "orbicularis_oculi_l", "orbicularis_oris")
MUSCLES: tuple[str, ...] = P.CHANNELS[: P.N_LINEAR] + SPHINCTERS
N_MUSCLES = len(MUSCLES)


@dataclass(frozen=True)
class LinearMuscles:
    """The 18 linear muscles in channel order: ends (18, 3), beta (18,) radians,
    falloff radii r1 < r2 (18,) and full-contraction displacement `scale` (18,)."""
    fixed: np.ndarray
    skin: np.ndarray
    beta: np.ndarray
    r1: np.ndarray
    r2: np.ndarray
    scale: np.ndarray


@dataclass(frozen=True)
class Sphincters:
    """The 3 sphincters (eye r, eye l, mouth): centre (3, 2); slope (3,) of the
    centre line through the opening's corners; inner and outer half-ellipses (3, 3)
    as (a, b_up, b_down); vertical-line gains (3, 2) for the upper and lower half
    and radial gain (3,), in model units at parameter 1."""
    centre: np.ndarray
    slope: np.ndarray
    inner: np.ndarray
    outer: np.ndarray
    vertical_gain: np.ndarray
    radial_gain: np.ndarray


@dataclass(frozen=True)
class Part:
    """A separate render part (eyeball, mouth cavity): vertices (K, 3), triangles, colours."""
    vertices: np.ndarray
    triangles: np.ndarray
    colors: np.ndarray


@dataclass(frozen=True)
class FaceModel:
    """A face model. vertices (N, 3) float64; triangles (T, 3) int32, counter-clockwise
    seen from +z; colors (N, 3) float32 in [0, 1]; feature_points (26,) vertex indices
    in `POINT_NAMES` order; muscle_points (22,) vertex indices in channel order;
    owner (N,) int32 muscle index or -1; rows: named vertex rows (lids, lips, outline)."""
    vertices: np.ndarray
    triangles: np.ndarray
    colors: np.ndarray
    feature_points: np.ndarray
    muscle_points: np.ndarray
    owner: np.ndarray
    linear: LinearMuscles
    sphincters: Sphincters
    rows: dict[str, np.ndarray]
    parts: dict[str, Part] = field(default_factory=dict)
    source: str = ""
    #: For a personal model fitted from `generic`: the generic model and the
    #: pre-alignment scales (s_x, s_y) that carry its muscle basis over (see Deformer).
    generic: "FaceModel | None" = None
    prealign: tuple[float, float] = (1.0, 1.0)
    #: How a personal model's muscles reach (see `fitting.REACHES`): "eye" (the generic
    #: model's displacements, in eye distances: a unit of a channel moves every face as
    #: far) or "prealign" (scaled by `prealign`, as before).
    reach: str = "eye"
    #: "exclusive" (thesis §2.3: each vertex moves with its owner only), "shared" (the
    #: exclusive zones, and the muscles of `shared_zones` also beyond them; the mouth's
    #: radial model scales its ellipse evenly) or "overlap" (Waters: every muscle moves
    #: every vertex of its sector; the radial model as in "shared"); members (N, 21)
    #: bool says which muscles move which vertex in the overlap variant.
    zones: str = "exclusive"
    members: np.ndarray | None = None

    @property
    def n_vertices(self) -> int:
        """The number of skin vertices N."""
        return len(self.vertices)

    @property
    def n_muscles(self) -> int:
        """The number of muscles (21: 18 linear, 3 sphincters; 22 channels)."""
        return N_MUSCLES


def default_model_path() -> Path:
    """The path of the shipped generic model file (model/data/generic_face.json)."""
    return Path(str(resources.files("streamface.model") / "data" / "generic_face.json"))


_CACHE: dict[str, FaceModel] = {}


ZONES = ("shared", "exclusive", "overlap")
DEFAULT_ZONES = "shared"


def load_generic(zones: str = DEFAULT_ZONES) -> FaceModel:
    """The generic face model shipped with streamface, loaded once per process.

    Parameters
    ----------
    zones : str
        "shared" (default: the thesis's exclusive zones with a few muscles acting
        beyond them, see `model.zones.shared_zones`), "exclusive" (the thesis's, one
        muscle per vertex) or "overlap" (Waters' overlapping sectors, see
        `model.zones.with_overlapping_zones`).

    Returns
    -------
    FaceModel
        Shared between callers: do not modify it.
    """
    if zones not in ZONES:
        raise ValueError(f"zones must be one of {ZONES}, got {zones!r}")
    path = str(default_model_path())
    if path not in _CACHE:
        _CACHE[path] = load(path)
    key = f"{path}:{zones}"
    if key not in _CACHE:
        from streamface.model.zones import with_overlapping_zones

        base = _CACHE[path]
        _CACHE[key] = base if zones == "exclusive" else (
            replace(base, zones="shared", source=f"{base.source} (shared zones)") if zones == "shared"
            else with_overlapping_zones(base))
    return _CACHE[key]


def load(path: str | Path) -> FaceModel:
    """Load and validate a face model file.

    Parameters
    ----------
    path : str or Path
        A streamface face model JSON file.

    Returns
    -------
    FaceModel

    Raises
    ------
    ModelFileError
        Missing, unreadable or invalid, with the reason (one line).
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise ModelFileError(f"face model file not found: {path}") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ModelFileError(f"damaged face model file {path}: not readable JSON ({e})") from None
    try:
        return from_dict(data, source=str(path))
    except ModelFileError as e:
        raise ModelFileError(f"damaged face model file {path}: {e}") from None


def _array(data: dict, key: str, dtype, shape_tail: tuple[int, ...]) -> np.ndarray:
    if key not in data:
        raise ModelFileError(f"missing '{key}'")
    try:
        a = np.asarray(data[key], dtype=dtype)
    except (TypeError, ValueError):
        raise ModelFileError(f"'{key}' is not a numeric array") from None
    if a.ndim != 1 + len(shape_tail) or a.shape[1:] != shape_tail or len(a) == 0:
        raise ModelFileError(f"'{key}' has shape {a.shape}, expected (n, {', '.join(map(str, shape_tail))})")
    if a.dtype.kind == "f" and not np.isfinite(a).all():
        raise ModelFileError(f"'{key}' holds non-finite numbers")
    return a


def _indices(values, n: int, what: str) -> np.ndarray:
    try:
        a = np.asarray(values, dtype=np.int64).reshape(-1)
    except (TypeError, ValueError):
        raise ModelFileError(f"{what}: not integer indices") from None
    if a.size and (a.min() < 0 or a.max() >= n):
        raise ModelFileError(f"{what}: vertex index out of range 0..{n - 1}")
    return a


def _check_triangles(tris: np.ndarray, verts: np.ndarray, what: str) -> None:
    if tris.min() < 0 or tris.max() >= len(verts):
        raise ModelFileError(f"{what}: triangle index out of range 0..{len(verts) - 1}")
    a, b, c = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    bad = np.flatnonzero(area < 1e-9)
    if bad.size:
        raise ModelFileError(f"{what}: degenerate triangle {int(bad[0])} (zero area)")


def from_dict(data: dict, source: str = "") -> FaceModel:
    """Build and validate a FaceModel from the parsed JSON document."""
    if not isinstance(data, dict) or data.get("format") != FORMAT_NAME:
        raise ModelFileError(f"not a {FORMAT_NAME} file")
    if data.get("version") != FORMAT_VERSION:
        raise ModelFileError(f"format version {data.get('version')!r}, this streamface reads {FORMAT_VERSION}")
    verts = _array(data, "vertices", np.float64, (3,))
    n = len(verts)
    tris = _array(data, "triangles", np.int64, (3,))
    _check_triangles(tris, verts, "skin")
    colors = _array(data, "colors", np.float32, (3,))
    if len(colors) != n:
        raise ModelFileError("'colors' must have one row per vertex")

    fp_map = data.get("feature_points", {})
    missing = [k for k in POINT_NAMES if k not in fp_map]
    if missing:
        raise ModelFileError(f"feature point '{missing[0]}' missing")
    fps = _indices([fp_map[k] for k in POINT_NAMES], n, "feature_points")
    mp_map = data.get("muscle_points", {})
    missing = [k for k in P.CHANNELS if k not in mp_map]
    if missing:
        raise ModelFileError(f"muscle point '{missing[0]}' missing")
    mps = _indices([mp_map[k] for k in P.CHANNELS], n, "muscle_points")

    linear = _linear(data.get("linear_muscles"))
    sph = _sphincters(data.get("sphincters"))

    owner = np.full(n, -1, dtype=np.int32)
    zones = data.get("zones")
    if not isinstance(zones, dict):
        raise ModelFileError("missing 'zones'")
    for name, ids in zones.items():
        if name not in MUSCLES:
            raise ModelFileError(f"zone of unknown muscle '{name}'")
        idx = _indices(ids, n, f"zone {name}")
        taken = idx[owner[idx] >= 0]
        if taken.size:
            raise ModelFileError(f"zones not exclusive: vertex {int(taken[0])} is in the zones of "
                                 f"'{MUSCLES[owner[taken[0]]]}' and '{name}'")
        if np.unique(idx).size != idx.size:
            raise ModelFileError(f"zone {name} lists a vertex twice")
        owner[idx] = MUSCLES.index(name)

    rows = {str(k): _indices(v, n, f"row {k}") for k, v in data.get("rows", {}).items()}
    parts = {}
    for name, pd in data.get("parts", {}).items():
        if not isinstance(pd, dict):
            raise ModelFileError(f"part {name} is not an object")
        pv = _array(pd, "vertices", np.float64, (3,))
        pt = _array(pd, "triangles", np.int64, (3,))
        _check_triangles(pt, pv, f"part {name}")
        pc = _array(pd, "colors", np.float32, (3,))
        if len(pc) != len(pv):
            raise ModelFileError(f"part {name}: one colour per vertex expected")
        parts[str(name)] = Part(pv, pt.astype(np.int32), pc)

    return FaceModel(vertices=verts, triangles=tris.astype(np.int32), colors=colors,
                     feature_points=fps, muscle_points=mps, owner=owner, linear=linear,
                     sphincters=sph, rows=rows, parts=parts, source=source)


def _linear(items) -> LinearMuscles:
    if not isinstance(items, list) or len(items) != P.N_LINEAR:
        raise ModelFileError(f"'linear_muscles' must list {P.N_LINEAR} muscles")
    by_name = {m.get("name"): m for m in items if isinstance(m, dict)}
    rows = []
    for name in P.CHANNELS[: P.N_LINEAR]:
        m = by_name.get(name)
        if m is None:
            raise ModelFileError(f"linear muscle '{name}' missing")
        try:
            fixed = np.asarray(m["fixed"], float).reshape(3)
            skin = np.asarray(m["skin"], float).reshape(3)
            vals = [float(m[k]) for k in ("beta_deg", "r1", "r2", "scale")]
        except (KeyError, TypeError, ValueError):
            raise ModelFileError(f"linear muscle '{name}' is incomplete") from None
        beta, r1, r2, scale = vals
        if not (np.isfinite([*fixed, *skin, *vals]).all() and 0 < beta < 90 and 0 < r1 < r2 and scale > 0):
            raise ModelFileError(f"linear muscle '{name}' has invalid geometry (need 0<beta<90, 0<r1<r2, scale>0)")
        if np.linalg.norm(skin - fixed) < 1e-6:
            raise ModelFileError(f"linear muscle '{name}' has coincident ends")
        rows.append((fixed, skin, np.radians(beta), r1, r2, scale))
    f, s, b, r1, r2, sc = zip(*rows)
    return LinearMuscles(np.array(f), np.array(s), np.array(b), np.array(r1), np.array(r2), np.array(sc))


def _sphincters(items) -> Sphincters:
    if not isinstance(items, list) or len(items) != len(SPHINCTERS):
        raise ModelFileError(f"'sphincters' must list {len(SPHINCTERS)} sphincters")
    by_name = {m.get("name"): m for m in items if isinstance(m, dict)}
    rows = []
    for name in SPHINCTERS:
        m = by_name.get(name)
        if m is None:
            raise ModelFileError(f"sphincter '{name}' missing")
        try:
            c = np.asarray(m["centre"], float).reshape(2)
            slope = float(m.get("slope", 0.0))
            inner = np.asarray(m["inner"], float).reshape(3)
            outer = np.asarray(m["outer"], float).reshape(3)
            vg = np.asarray(m["vertical_gain"], float).reshape(2)
            rg = float(m["radial_gain"])
        except (KeyError, TypeError, ValueError):
            raise ModelFileError(f"sphincter '{name}' is incomplete") from None
        if not (np.isfinite([*c, slope, *inner, *outer, *vg, rg]).all() and (inner > 0).all()
                and (outer > inner).all() and (vg >= 0).all() and rg >= 0):
            raise ModelFileError(f"sphincter '{name}' has invalid ellipses or gains (need 0 < inner < outer)")
        rows.append((c, slope, inner, outer, vg, rg))
    c, sl, i, o, vg, rg = zip(*rows)
    return Sphincters(np.array(c), np.array(sl), np.array(i), np.array(o), np.array(vg), np.array(rg))
