"""Expression measures of the 26 named points, the independent observer's measures.

The same quantities as `../shared/tools/fidelity.py` takes from its own landmarks, in
units of the outer-eye-corner distance, on points normalised by `normalize_points`
(model units: eye-corner midpoint at the origin, eye line horizontal, y up):

| measure | what |
|---|---|
| `mouth_open` | inner lips apart (upper inner lip above the lower) |
| `mouth_width` | corner to corner |
| `corner_lift` | the corners' mean height above the outer lips' midline |
| `brow_r`, `brow_l` | each brow's mean height above the eye line |
| `eye_open_r`, `eye_open_l` | each eye's aspect ratio |
"""
from __future__ import annotations

import numpy as np

from streamface.points import EYE_L, EYE_R, POINT_INDEX

MEASURES: tuple[str, ...] = ("mouth_open", "mouth_width", "corner_lift", "brow_r", "brow_l",
                             "eye_open_r", "eye_open_l")
_I = POINT_INDEX
_BROW_R = [_I[f"brow_r_{s}"] for s in ("inner", "mid", "outer")]
_BROW_L = [_I[f"brow_l_{s}"] for s in ("inner", "mid", "outer")]


def _ear(q: np.ndarray, eye: tuple[int, ...]) -> np.ndarray:
    p = q[:, list(eye)]
    d = np.linalg.norm(p[:, [1, 2, 0]] - p[:, [5, 4, 3]], axis=2)           # (K, 3)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (d[:, 0] + d[:, 1]) / (2.0 * d[:, 2])


def expression_measures(q: np.ndarray) -> np.ndarray:
    """The measures of each frame's normalised points.

    Parameters
    ----------
    q : (K, 26, 2) or (26, 2) float
        Normalised points (model units, y up); NaN rows give NaN measures.

    Returns
    -------
    (K, 7) or (7,) float
        Columns in the order of `MEASURES`, units of the eye distance (the eye
        openings are aspect ratios).
    """
    q = np.asarray(q, float)
    single = q.ndim == 2
    q = q[None] if single else q
    y = q[:, :, 1]
    corners = (y[:, _I["mouth_r_corner"]] + y[:, _I["mouth_l_corner"]]) / 2
    midline = (y[:, _I["lip_upper_outer"]] + y[:, _I["lip_lower_outer"]]) / 2
    out = np.stack([
        y[:, _I["lip_upper_inner"]] - y[:, _I["lip_lower_inner"]],
        np.linalg.norm(q[:, _I["mouth_l_corner"]] - q[:, _I["mouth_r_corner"]], axis=1),
        corners - midline,
        y[:, _BROW_R].mean(axis=1),
        y[:, _BROW_L].mean(axis=1),
        _ear(q, EYE_R),
        _ear(q, EYE_L),
    ], axis=1)
    return out[0] if single else out


def agreement(reference: np.ndarray, follower: np.ndarray) -> dict[str, dict[str, float]]:
    """Per measure: Pearson r of the follower's series against the reference's, and the
    slope (follower per unit of reference), over the frames where both are finite.

    Parameters
    ----------
    reference, follower : (K, 7) float
        Measure series (`expression_measures`) of the same K frames.

    Returns
    -------
    dict
        measure name -> {"r", "slope", "ref_sd", "sd", "n"}; NaN where a series is flat.
    """
    out = {}
    for j, name in enumerate(MEASURES):
        a, b = reference[:, j], follower[:, j]
        ok = np.isfinite(a) & np.isfinite(b)
        if ok.sum() < 3:
            out[name] = {"r": float("nan"), "slope": float("nan"), "ref_sd": 0.0, "sd": 0.0, "n": int(ok.sum())}
            continue
        a, b = a[ok] - a[ok].mean(), b[ok] - b[ok].mean()
        sa, sb = float(a.std()), float(b.std())
        r = float((a * b).mean() / (sa * sb)) if sa > 0 and sb > 0 else float("nan")
        slope = float((a * b).sum() / (a * a).sum()) if sa > 0 else float("nan")
        out[name] = {"r": r, "slope": slope, "ref_sd": sa, "sd": sb, "n": int(ok.sum())}
    return out
