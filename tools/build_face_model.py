#!/usr/bin/env python3
"""Build streamface's generic face model and write it as a versioned JSON file.

Everything here is authored by this project: the face proportions come from the
average of the reference landmark tracks (in units of the outer-eye-corner
distance), the surface depth from a sum of smooth analytic bumps, and the
muscles are placed by hand on that surface. No other face mesh is used.

Coordinates: right-handed, x toward the SUBJECT's left (image right), y up,
z toward the viewer; unit = outer-eye-corner distance; origin = midpoint of the
outer eye corners.

    python tools/build_face_model.py            # rewrites the shipped model
    python tools/build_face_model.py --out F    # writes elsewhere
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from streamface.model.face import FORMAT_NAME, FORMAT_VERSION  # noqa: E402
from streamface.model.zones import assign_zones  # noqa: E402
from streamface.params import CHANNELS  # noqa: E402
from streamface.points import POINT_NAMES  # noqa: E402
from streamface.vision.shape import MEAN_HALF_FACE, MEAN_MIDLINE_Y  # noqa: E402

DEFAULT_OUT = ROOT / "streamface" / "model" / "data" / "generic_face.json"

# ---------------------------------------------------------------- proportions
# The feature points' positions are the tracker's mean face (vision/shape.py, the one
# source of these numbers), left side (x > 0).
EYE = {k: MEAN_HALF_FACE[f"eye_{k}"]  # EAR points of the left eye
       for k in ("outer", "upper_outer", "upper_inner", "inner", "lower_inner", "lower_outer")}
BROW = {k: MEAN_HALF_FACE[f"brow_{k}"] for k in ("inner", "mid", "outer")}
NOSTRIL = MEAN_HALF_FACE["nostril"]
NOSE_TIP = (0.0, -0.45)
MOUTH_CORNER = MEAN_HALF_FACE["mouth_corner"]
LIP_UPPER_OUTER, LIP_LOWER_OUTER = MEAN_MIDLINE_Y["lip_upper_outer"], MEAN_MIDLINE_Y["lip_lower_outer"]
# Deliberately NOT the mean face's inner lips (-0.801, -0.867: the tracked subjects'
# mouths are a little open on average): the model's mouth is closed and relaxed at rest.
LIP_UPPER_INNER, LIP_LOWER_INNER = -0.810, -0.840
CHIN = (0.0, -1.33)
# Face oval (x >= 0 half), from forehead top to chin; the forehead is raised above the
# tracker's hairline so the frontalis muscles have room.
OVAL = [(0.0, 0.635), (0.21, 0.627), (0.386, 0.593), (0.55, 0.51), (0.66, 0.39),
        (0.727, 0.248), (0.762, 0.095), (0.778, -0.092), (0.773, -0.264), (0.76, -0.44),
        (0.73, -0.633), (0.677, -0.833), (0.606, -0.982), (0.53, -1.08), (0.423, -1.168),
        (0.333, -1.229), (0.243, -1.281), (0.138, -1.317), (0.0, -1.33)]

FILL_SPACING = 0.068


def face_depth(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Surface depth z of the face at (x, y), model units; z = 0 near the cheeks' front."""
    ax = np.abs(x)
    z = 0.85 * np.sqrt(np.clip(1.0 - (x / 0.97) ** 2, 0.02, None)) - 0.85
    z -= 0.16 * (y + 0.3) ** 2
    # nose: a ridge from the bridge to the tip, then a quick fall to the upper lip; above
    # the bridge the ridge fades out between the brows (it ran up the whole forehead, a
    # seam in the shading)
    s = np.clip((0.05 - y) / 0.49, 0.0, 1.0) ** 1.4
    bridge = 0.05 * np.exp(-(np.clip(y - 0.05, 0.0, None) / 0.12) ** 2)
    prof = np.where(y > -0.44, bridge + 0.27 * s, 0.32 * np.exp(-((y + 0.44) / 0.075) ** 2))
    width = 0.06 + 0.045 * s
    z += prof * np.exp(-0.5 * (x / width) ** 2)
    z += 0.05 * np.exp(-(((ax - 0.14) / 0.06) ** 2 + ((y + 0.47) / 0.06) ** 2))      # alae
    z -= 0.07 * np.exp(-(((ax - 0.35) / 0.17) ** 2 + (y / 0.12) ** 2))               # sockets
    z += 0.035 * np.exp(-((y - 0.2 + 0.1 * (ax - 0.4) ** 2) / 0.07) ** 2)            # brow ridge
    z += 0.05 * np.exp(-(((ax - 0.45) / 0.18) ** 2 + ((y + 0.42) / 0.18) ** 2))      # cheeks
    z += 0.06 * np.exp(-((x / 0.26) ** 2 + ((y + 0.86) / 0.11) ** 2))               # lips
    z += 0.05 * np.exp(-((x / 0.22) ** 2 + ((y + 1.2) / 0.12) ** 2))                # chin
    z -= 0.02 * np.exp(-((x / 0.2) ** 2 + ((y + 1.06) / 0.05) ** 2))                # mentolabial groove
    return z


# ---------------------------------------------------------------- curves
def cubic_through(pts: list[tuple[float, float]], xs: np.ndarray) -> np.ndarray:
    """y(x) of the cubic through four points."""
    px, py = np.array(pts).T
    return np.polyval(np.polyfit(px, py, 3), xs)


def sample_between(a: float, b: float, n_inner: int) -> list[float]:
    return [a + (b - a) * k / (n_inner + 1) for k in range(1, n_inner + 1)]


def eye_rows() -> tuple[np.ndarray, np.ndarray, dict[str, int], dict[str, int]]:
    """Upper and lower lid rows of the left eye, outer corner to inner corner.

    Both rows include both corners; returns the rows (9, 2) each and, for each row,
    the row position of the EAR points on it.
    """
    o, uo, ui, i = EYE["outer"], EYE["upper_outer"], EYE["upper_inner"], EYE["inner"]
    lo, li = EYE["lower_outer"], EYE["lower_inner"]
    upper_x = [o[0], *sample_between(o[0], uo[0], 1), uo[0], *sample_between(uo[0], ui[0], 2),
               ui[0], *sample_between(ui[0], i[0], 2), i[0]]
    lower_x = [o[0], *sample_between(o[0], lo[0], 1), lo[0], *sample_between(lo[0], li[0], 2),
               li[0], *sample_between(li[0], i[0], 2), i[0]]
    ux, lx = np.array(upper_x), np.array(lower_x)
    upper = np.c_[ux, cubic_through([o, uo, ui, i], ux)]
    lower = np.c_[lx, cubic_through([o, lo, li, i], lx)]
    upper[[0, 2, 5, 8]] = [o, uo, ui, i]
    lower[[0, 2, 5, 8]] = [o, lo, li, i]
    return upper, lower, {"outer": 0, "upper_outer": 2, "upper_inner": 5, "inner": 8}, \
        {"lower_outer": 2, "lower_inner": 5}


def lip_curve(x: np.ndarray, corner: tuple[float, float], centre_y: float, bow: float = 0.0) -> np.ndarray:
    """A lip contour y(x) from corner to corner through centre_y; `bow` adds a cupid's bow."""
    t = np.clip(np.abs(x) / corner[0], 0.0, 1.0)
    y = corner[1] + (centre_y - corner[1]) * (1.0 - t ** 2) ** 0.7
    return y + bow * np.exp(-((np.abs(x) - 0.075) / 0.045) ** 2) - bow * 0.8 * np.exp(-(x / 0.03) ** 2)


# ---------------------------------------------------------------- mesh
class MeshBuilder:
    def __init__(self) -> None:
        self.xy: list[tuple[float, float]] = []

    def add(self, x: float, y: float) -> int:
        self.xy.append((float(x), float(y)))
        return len(self.xy) - 1

    def add_mirrored(self, x: float, y: float) -> tuple[int, int]:
        """Add (x, y) for the left side and (-x, y) for the right; returns (right, left)."""
        if abs(x) < 1e-9:
            i = self.add(0.0, y)
            return i, i
        left = self.add(abs(x), y)
        right = self.add(-abs(x), y)
        return right, left


def polygon_contains(poly: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Point-in-polygon for many points (even-odd rule)."""
    x, y = pts[:, 0:1], pts[:, 1:2]
    px, py = poly[:, 0], poly[:, 1]
    qx, qy = np.roll(px, -1), np.roll(py, -1)
    cond = (py > y) != (qy > y)
    xint = px + (y - py) * (qx - px) / np.where(qy - py == 0, 1e-30, qy - py)
    return (cond & (x < xint)).sum(axis=1) % 2 == 1


def distance_to_polyline(poly: np.ndarray, pts: np.ndarray, closed: bool = True) -> np.ndarray:
    a = poly
    b = np.roll(poly, -1, axis=0) if closed else poly[1:]
    a = a if closed else poly[:-1]
    ab = b - a
    ap = pts[:, None, :] - a[None]
    t = np.clip((ap * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-30), 0, 1)
    d = ap - t[..., None] * ab
    return np.sqrt((d * d).sum(-1)).min(axis=1)


def oval_outline(n: int = 72) -> np.ndarray:
    """The face outline, closed, counter-clockwise, n points."""
    half = np.array(OVAL, dtype=float)
    half = half.copy()
    up = half[:, 1] > 0.1
    half[up, 1] = 0.1 + (half[up, 1] - 0.1) * 1.35          # full forehead
    half[:, 0] *= 1.04                                        # ear to ear
    # arc-length resample of the left half (top -> chin), then mirror
    seg = np.r_[0, np.cumsum(np.linalg.norm(np.diff(half, axis=0), axis=1))]
    m = n // 2
    s = np.linspace(0, seg[-1], m + 1)
    left = np.c_[np.interp(s, seg, half[:, 0]), np.interp(s, seg, half[:, 1])]
    right = left[1:-1][::-1] * [-1, 1]
    # counter-clockwise seen from +z: top -> right side (x<0) -> chin -> left side
    ring = np.r_[left[:1], right[::-1], left[-1:], left[1:-1][::-1]]
    return ring


def build() -> dict:
    mb = MeshBuilder()
    fp: dict[str, int] = {}
    rows: dict[str, list[int]] = {}
    region_polys: list[np.ndarray] = []
    openings: dict[str, np.ndarray] = {}

    # --- eyes: lid rows plus three rings, per side
    upper, lower, up_pos, lo_pos = eye_rows()
    # the lids meet on the line through the two corners
    eye_centre = np.array([(EYE["outer"][0] + EYE["inner"][0]) / 2, (EYE["outer"][1] + EYE["inner"][1]) / 2])
    eye_slope = (EYE["inner"][1] - EYE["outer"][1]) / (EYE["inner"][0] - EYE["outer"][0])
    eye_meta = {}
    for side, sx in (("r", -1.0), ("l", 1.0)):
        u = [mb.add(sx * x, y) for x, y in upper]
        lo = [u[0]] + [mb.add(sx * x, y) for x, y in lower[1:-1]] + [u[-1]]
        rows[f"lid_upper_{side}"] = u
        rows[f"lid_lower_{side}"] = lo
        for name, k in up_pos.items():
            fp[f"eye_{side}_{name}"] = u[k]
        for name, k in lo_pos.items():
            fp[f"eye_{side}_{name}"] = lo[k]
        contour = np.r_[upper, lower[1:-1][::-1]] * [sx, 1]       # closed loop
        openings[f"eye_{side}"] = contour
        c = eye_centre * [sx, 1]
        ring_ids = []
        for k, (gx, gy) in enumerate(((1.30, 1.75), (1.62, 2.55), (1.95, 3.35)), start=1):
            ring = c + (contour - c) * [gx, gy]
            ring[:, 1] += 0.004 * k
            ring_ids.append([mb.add(x, y) for x, y in ring])
            if k == 3:
                region_polys.append(ring)
        eye_meta[side] = {"centre": c, "contour": contour, "rings": ring_ids, "slope": sx * eye_slope}

    # --- mouth: inner lip rows (the opening), lip body rows, outer lip rows, skin rings
    corner = MOUTH_CORNER
    n_cols = 13                                   # interior columns per lip row
    ts = np.linspace(-1, 1, n_cols + 2)[1:-1]
    mouth_ids = {}
    lip_rows = {}
    for lip, inner_y, outer_y, bow in (("upper", LIP_UPPER_INNER, LIP_UPPER_OUTER, 0.012),
                                       ("lower", LIP_LOWER_INNER, LIP_LOWER_OUTER, 0.0)):
        for f_name, f in (("inner", 0.0), ("mid", 0.5), ("outer", 1.0)):
            xend = corner[0] + 0.035 * f
            xs = ts * xend
            yin = lip_curve(xs * corner[0] / xend, corner, inner_y)
            yout = lip_curve(xs * corner[0] / xend, corner, outer_y, bow)
            ys = (1 - f) * yin + f * yout
            lip_rows[(lip, f_name)] = np.c_[xs, ys]
    corners = {"r": mb.add(-corner[0], corner[1]), "l": mb.add(corner[0], corner[1])}
    fp["mouth_r_corner"], fp["mouth_l_corner"] = corners["r"], corners["l"]
    centre_col = n_cols // 2
    for (lip, f_name), pts in lip_rows.items():
        ids = [mb.add(x, y) for x, y in pts]
        if f_name == "inner":
            ids = [corners["r"]] + ids + [corners["l"]]
        else:
            xend = corner[0] + 0.035 * (0.5 if f_name == "mid" else 1.0)
            ids = [mb.add(-xend, corner[1])] + ids + [mb.add(xend, corner[1])] \
                if lip == "upper" else [mouth_ids[("upper", f_name)][0]] + ids + [mouth_ids[("upper", f_name)][-1]]
        mouth_ids[(lip, f_name)] = ids
        rows[f"lip_{lip}_{f_name}"] = ids
    fp["lip_upper_inner"] = mouth_ids[("upper", "inner")][1 + centre_col]
    fp["lip_lower_inner"] = mouth_ids[("lower", "inner")][1 + centre_col]
    fp["lip_upper_outer"] = mouth_ids[("upper", "outer")][1 + centre_col]
    fp["lip_lower_outer"] = mouth_ids[("lower", "outer")][1 + centre_col]
    mouth_centre = np.array([0.0, corner[1]])
    outer_loop = np.array([mb.xy[i] for i in mouth_ids[("upper", "outer")]]
                          + [mb.xy[i] for i in mouth_ids[("lower", "outer")][1:-1][::-1]])
    inner_loop = np.array([mb.xy[i] for i in mouth_ids[("upper", "inner")]]
                          + [mb.xy[i] for i in mouth_ids[("lower", "inner")][1:-1][::-1]])
    openings["mouth"] = inner_loop
    for k, (gx, gy_up, gy_down) in enumerate(((1.18, 1.45, 1.22), (1.36, 1.95, 1.48),
                                                (1.55, 2.45, 1.75)), start=1):
        d = outer_loop - mouth_centre
        ring = mouth_centre + d * np.c_[np.full(len(d), gx), np.where(d[:, 1] > 0, gy_up, gy_down)]
        for x, y in ring:
            mb.add(x, y)
        if k == 3:
            region_polys.append(ring)

    # --- brows: a row along each brow's centre line through its three points
    for side, sx in (("r", -1.0), ("l", 1.0)):
        bx = [BROW["inner"][0], BROW["mid"][0], BROW["outer"][0]]
        by = [BROW["inner"][1], BROW["mid"][1], BROW["outer"][1]]
        coef = np.polyfit(bx, by, 2)
        ids = []
        for x in np.linspace(bx[0] - 0.06, bx[2] + 0.05, 10):
            ids.append(mb.add(sx * x, np.polyval(coef, x)))
        for name, (x, y) in BROW.items():
            ids.append(mb.add(sx * x, y))
            fp[f"brow_{side}_{name}"] = ids[-1]
        rows[f"brow_{side}"] = ids

    # --- nose: nostrils, tip, ridge
    r, l = mb.add_mirrored(*NOSTRIL)
    fp["nostril_r"], fp["nostril_l"] = r, l
    mb.add(*NOSE_TIP)
    for y in (-0.33, -0.2, -0.07, 0.06):
        mb.add(0.0, y)
    mb.add_mirrored(0.085, -0.47)
    mb.add_mirrored(0.1, -0.53)
    mb.add(0.0, -0.56)
    mb.add(*CHIN)

    # --- outline and fill
    outline = oval_outline()
    outline_ids = [mb.add(x, y) for x, y in outline]
    rows["outline"] = outline_ids
    special = np.array(mb.xy)
    grid = []
    h = FILL_SPACING * math.sqrt(3) / 2
    for j in range(-30, 31):
        y = j * h
        off = 0.5 * FILL_SPACING if j % 2 else 0.0
        for i in range(-20, 21):
            grid.append((i * FILL_SPACING + off, y))
    grid = np.array(grid)
    keep = polygon_contains(outline, grid)
    keep &= distance_to_polyline(outline, grid) > 0.55 * FILL_SPACING
    for poly in region_polys:
        keep &= ~polygon_contains(poly, grid)
        keep &= distance_to_polyline(poly, grid) > 0.6 * FILL_SPACING
    d_special = np.sqrt(((grid[:, None] - special[None]) ** 2).sum(-1)).min(axis=1)
    keep &= d_special > 0.55 * FILL_SPACING
    for x, y in grid[keep]:
        mb.add(x, y)

    xy = np.array(mb.xy)
    tris = delaunay(xy)
    tris = [t for t in tris if keep_triangle(xy, t, outline, openings)]
    tris = np.array([orient_ccw(xy, t) for t in tris], dtype=np.int64)
    check_openings(xy, tris, openings, rows)

    # --- depth
    z = face_depth(xy[:, 0], xy[:, 1])
    eyeballs = {}
    for side, meta in eye_meta.items():
        c = meta["centre"]
        front = float(face_depth(np.array([c[0]]), np.array([c[1]]))[0]) + 0.012
        axes = np.array([0.185, 0.15, 0.09])
        centre = np.array([c[0], c[1] + 0.01, front - axes[2]])
        eyeballs[side] = (centre, axes)

        def ball_z(px: np.ndarray, py: np.ndarray) -> np.ndarray:
            q = 1 - ((px - centre[0]) / axes[0]) ** 2 - ((py - centre[1]) / axes[1]) ** 2
            return centre[2] + axes[2] * np.sqrt(np.clip(q, 0, None))

        lid = rows[f"lid_upper_{side}"] + rows[f"lid_lower_{side}"]
        z[lid] = ball_z(xy[lid, 0], xy[lid, 1]) + 0.04
        for k, ids in enumerate(meta["rings"], start=1):
            w = [0.9, 0.6, 0.25][k - 1]
            z[ids] = w * (ball_z(xy[ids, 0], xy[ids, 1]) + 0.04) + (1 - w) * z[ids]
    vertices = np.c_[xy, z]

    colors = np.tile([0.80, 0.70, 0.62], (len(xy), 1))
    lip_ids = sorted({i for k, v in rows.items() if k.startswith("lip_") for i in v})
    colors[lip_ids] = [0.72, 0.42, 0.40]
    colors[[i for s in "rl" for i in rows[f"brow_{s}"]]] = [0.45, 0.35, 0.30]
    # lashes: a dark upper lid margin and a lighter lower one, as real eyes show them
    colors[[i for s in "rl" for i in rows[f"lid_upper_{s}"]]] = [0.16, 0.12, 0.10]
    colors[[i for s in "rl" for i in rows[f"lid_lower_{s}"][1:-1]]] = [0.58, 0.47, 0.42]

    model = {
        "format": FORMAT_NAME,
        "version": FORMAT_VERSION,
        "units": "outer-eye-corner distance; x toward the subject's left, y up, z toward the viewer",
        "vertices": vertices,
        "triangles": tris,
        "colors": colors,
        "feature_points": {name: int(fp[name]) for name in POINT_NAMES},
        "rows": rows,
        "openings": {k: v for k, v in openings.items()},
    }
    model["linear_muscles"] = linear_muscles(vertices)
    model["sphincters"] = sphincters(eye_meta, upper, lower, inner_loop, outer_loop, mouth_centre, vertices)
    model["parts"] = parts(eyeballs, vertices, xy, tris)
    # the lips belong to the mouth sphincter, but for their ends at the corners, which
    # follow the zygomatic major (a smile lifts the corner and the lips beside it)
    a1 = model["sphincters"][2]["inner"][0]
    forced = {i: "orbicularis_oris" if abs(xy[i, 0]) < 0.8 * a1 else
              f"zygomatic_major_{'l' if xy[i, 0] > 0 else 'r'}"
              for k, ids in rows.items() if k.startswith("lip_") for i in ids}
    forced.update(eye_zones(eye_meta, xy))
    zones, mps = assign_zones(vertices, model["linear_muscles"], model["sphincters"], forced)
    model["zones"] = zones
    model["muscle_points"] = mps
    return model


def eye_zones(eye_meta: dict, xy: np.ndarray) -> dict[int, str]:
    """Every vertex on or inside an eye's second ring belongs to its orbicularis oculi:
    split between it and the brow muscles, the skin above a closing lid tore into a
    spike (one vertex pulled down, its neighbours left in place)."""
    out = {}
    for side, meta in eye_meta.items():
        ring = np.array([xy[i] for i in meta["rings"][1]])
        inside = polygon_contains(ring, xy) | np.isin(np.arange(len(xy)), meta["rings"][1])
        out.update({int(i): f"orbicularis_oculi_{side}" for i in np.flatnonzero(inside)})
    return out


def delaunay(xy: np.ndarray) -> list[tuple[int, int, int]]:
    scale = 1000.0
    pts = (xy * scale).astype(np.float32)
    lo, hi = pts.min(0) - 10, pts.max(0) + 10
    sub = cv2.Subdiv2D((int(lo[0]), int(lo[1]), int(hi[0] - lo[0]) + 1, int(hi[1] - lo[1]) + 1))
    index = {}
    for i, p in enumerate(pts):
        index[(float(p[0]), float(p[1]))] = i
        sub.insert((float(p[0]), float(p[1])))
    out = []
    for t in sub.getTriangleList():
        ids = []
        for k in range(3):
            key = (float(np.float32(t[2 * k])), float(np.float32(t[2 * k + 1])))
            if key not in index:
                break
            ids.append(index[key])
        if len(ids) == 3:
            out.append(tuple(ids))
    return out


def cross2(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def keep_triangle(xy, t, outline, openings) -> bool:
    p = xy[list(t)]
    c = p.mean(axis=0, keepdims=True)
    if not polygon_contains(outline, c)[0]:
        return False
    area = 0.5 * abs(cross2(p[1] - p[0], p[2] - p[0]))
    if area < 1e-7:
        return False
    mids = np.r_[c, (p + c) / 2, (p + np.roll(p, -1, axis=0) + 2 * c) / 4]  # interior samples
    for poly in openings.values():
        if polygon_contains(poly, mids).any():
            return False
    return True


def orient_ccw(xy, t):
    a, b, c = t
    if cross2(xy[b] - xy[a], xy[c] - xy[a]) < 0:
        return (a, c, b)
    return (a, b, c)


def check_openings(xy, tris, openings, rows) -> None:
    edges = {}
    for t in tris:
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            key = (min(a, b), max(a, b))
            edges[key] = edges.get(key, 0) + 1
    bad = []
    for name in ("lid_upper_r", "lid_lower_r", "lid_upper_l", "lid_lower_l",
                 "lip_upper_inner", "lip_lower_inner"):
        r = rows[name]
        for a, b in zip(r[:-1], r[1:]):
            if edges.get((min(a, b), max(a, b)), 0) != 1:
                bad.append(f"{name}:{a}-{b}")
    if bad:
        raise SystemExit(f"mesh build failed: opening edges not on the boundary: {' '.join(bad)}")


def _muscle(name, fixed_xy, skin_xy, vertices, beta_deg, r1_frac, r2_extra, scale, depth=0.04):
    xy = vertices[:, :2]
    z = vertices[:, 2]

    def surf_z(p):
        d = np.linalg.norm(xy - np.asarray(p), axis=1)
        w = np.exp(-(d / 0.05) ** 2)
        return float((w * z).sum() / w.sum()) if w.sum() > 1e-9 else float(z[np.argmin(d)])

    fixed = np.array([*fixed_xy, surf_z(fixed_xy) - depth])
    skin = np.array([*skin_xy, surf_z(skin_xy)])
    length = float(np.linalg.norm(skin - fixed))
    r1 = length * r1_frac
    return {"name": name, "fixed": fixed, "skin": skin, "beta_deg": beta_deg,
            "r1": r1, "r2": r1 + r2_extra, "scale": scale}


def linear_muscles(vertices) -> list[dict]:
    """The 18 linear muscles, left-side geometry mirrored to the right."""
    spec = [  # name, fixed (bone) end, skin end, beta, R1/length, R2 - R1, full-contraction displacement
        ("zygomatic_major", (0.70, -0.30), MOUTH_CORNER, 17, 1.0, 0.22, 0.11),
        ("angular_depressor", (0.52, -1.22), (0.300, -0.905), 22, 1.0, 0.16, 0.09),
        ("frontalis_inner", (0.17, 0.86), BROW["inner"], 13, 1.0, 0.13, 0.10),
        ("frontalis_major", (0.44, 0.88), BROW["mid"], 11, 1.0, 0.13, 0.10),
        ("frontalis_outer", (0.66, 0.76), BROW["outer"], 12, 1.0, 0.12, 0.09),
        ("levator_labii", (0.33, -0.30), (0.17, -0.745), 14, 1.0, 0.05, 0.085),
        ("levator_labii_inner", (0.12, -0.16), (0.095, -0.735), 9, 1.0, 0.05, 0.075),
        ("corrugator", (0.035, 0.06), (0.30, 0.225), 26, 1.0, 0.08, 0.09),
        ("frontalis_secondary", (0.31, 0.87), (0.31, 0.235), 6, 1.0, 0.10, 0.09),
    ]
    out = []
    for name, fixed, skin, beta, r1f, r2x, scale in spec:
        for side, sx in (("r", -1.0), ("l", 1.0)):
            out.append(_muscle(f"{name}_{side}", (sx * fixed[0], fixed[1]), (sx * skin[0], skin[1]),
                               vertices, beta, r1f, r2x, scale))
    order = {name: i for i, name in enumerate(CHANNELS)}
    return sorted(out, key=lambda m: order[m["name"]])


def _inner_axes(contour: np.ndarray, centre: np.ndarray, slope: float = 0.0) -> tuple[float, float, float]:
    """Smallest half-ellipses (shared width a) around centre containing the contour."""
    d = contour - centre
    d[:, 1] -= slope * d[:, 0]
    a = float(np.abs(d[:, 0]).max()) * 1.02
    q = np.sqrt(np.clip(1 - (d[:, 0] / a) ** 2, 1e-6, None))
    up = d[:, 1] > 0
    b_up = float((d[up, 1] / q[up]).max()) if up.any() else 0.01
    b_down = float((-d[~up, 1] / q[~up]).max()) if (~up).any() else 0.01
    return a, max(b_up, 0.01), max(b_down, 0.01)


def sphincters(eye_meta, upper, lower, inner_loop, outer_loop, mouth_centre, vertices) -> list[dict]:
    out = []
    for side in ("r", "l"):
        c = eye_meta[side]["centre"]
        contour = eye_meta[side]["contour"]
        slope = eye_meta[side]["slope"]
        a1, b1u, b1d = _inner_axes(contour, c, slope)
        out.append({
            "name": f"orbicularis_oculi_{side}", "kind": "eye",
            "centre": [float(c[0]), float(c[1])], "slope": float(slope),
            "inner": [a1, b1u, b1d],
            "outer": [a1 + 0.15, 0.172 - float(c[1]) - 0.0, 0.165],
            # vertical-line gains (upper, lower half) = the inner half-heights: the lids meet
            # on the centre line at +1 (2% spare covers rounding) and open as much at -1
            "vertical_gain": [1.02 * b1u, 1.02 * b1d],
            "radial_gain": 0.0,
        })
    a1, b1u, b1d = _inner_axes(inner_loop, mouth_centre)
    out.append({
        "name": "orbicularis_oris", "kind": "mouth",
        "centre": [float(mouth_centre[0]), float(mouth_centre[1])], "slope": 0.0,
        "inner": [a1, b1u, b1d],
        "outer": [a1 + 0.26, 0.235, 0.56],
        "vertical_gain": [0.045, 0.21],
        "radial_gain": 0.075,
    })
    return out


def ellipsoid_mesh(centre, axes, n_lat=10, n_lon=16, z_min_frac=-0.2, inward=False):
    """Front part of an ellipsoid (z >= centre + z_min_frac * axes z): vertices (N,3), triangles."""
    verts = [(centre[0], centre[1], centre[2] + axes[2])]
    phis = np.linspace(0, math.acos(z_min_frac), n_lat + 1)[1:]
    for phi in phis:
        for k in range(n_lon):
            th = 2 * math.pi * k / n_lon
            verts.append((centre[0] + axes[0] * math.sin(phi) * math.cos(th),
                          centre[1] + axes[1] * math.sin(phi) * math.sin(th),
                          centre[2] + axes[2] * math.cos(phi)))
    tris = []
    for k in range(n_lon):
        tris.append((0, 1 + k, 1 + (k + 1) % n_lon))
    for i in range(n_lat - 1):
        a0, b0 = 1 + i * n_lon, 1 + (i + 1) * n_lon
        for k in range(n_lon):
            k1 = (k + 1) % n_lon
            tris.append((a0 + k, b0 + k, b0 + k1))
            tris.append((a0 + k, b0 + k1, a0 + k1))
    tris = np.array(tris)
    if inward:
        tris = tris[:, [0, 2, 1]]
    return np.array(verts), tris


def parts(eyeballs, vertices, xy, tris) -> dict:
    out = {}
    for side, (centre, axes) in eyeballs.items():
        v, t = ellipsoid_mesh(centre, axes, n_lat=12, n_lon=24)
        # iris and pupil by the angle from the eyeball's forward axis
        d = (v - centre) / axes
        ang = np.degrees(np.arccos(np.clip(d[:, 2], -1, 1)))
        col = np.tile([0.93, 0.92, 0.90], (len(v), 1))
        col[ang < 36] = [0.36, 0.25, 0.17]
        col[ang < 16] = [0.05, 0.05, 0.06]
        out[f"eyeball_{side}"] = {"vertices": v, "triangles": t, "colors": col}
    # mouth cavity: a dark bowl behind the lips, its rim behind the skin around it
    centre_xy = np.array([0.0, -0.93])
    axes = np.array([0.34, 0.30, 0.13])
    inside = (((xy - centre_xy) / axes[:2]) ** 2).sum(1) <= 1.0
    rim_z = float(vertices[inside, 2].min()) - 0.015
    v, t = ellipsoid_mesh(np.array([*centre_xy, rim_z]), axes * [1, 1, -1], n_lat=8, n_lon=24,
                          z_min_frac=0.0)
    depth = np.clip((rim_z - v[:, 2]) / axes[2], 0, 1)
    col = np.c_[0.30 - 0.2 * depth, 0.07 - 0.05 * depth, 0.08 - 0.05 * depth]
    out["mouth_cavity"] = {"vertices": v, "triangles": t, "colors": col}
    return out


def to_json(model: dict) -> str:
    def conv(o, nd=5):
        if isinstance(o, np.ndarray):
            return conv(o.tolist(), nd)
        if isinstance(o, float):
            return round(o, nd)
        if isinstance(o, (list, tuple)):
            return [conv(x, nd) for x in o]
        if isinstance(o, dict):
            return {k: conv(v, nd) for k, v in o.items()}
        if isinstance(o, (np.integer,)):
            return int(o)
        if isinstance(o, (np.floating,)):
            return round(float(o), nd)
        return o
    return json.dumps(conv(model), separators=(",", ":"))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT)
    args = ap.parse_args(argv)
    text = to_json(build())
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text + "\n")
    print(f"wrote {args.out} ({len(text) // 1024} KiB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
