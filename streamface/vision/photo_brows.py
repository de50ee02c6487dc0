"""A still photo's brows, where a fringe of hair hides the band the brow finder takes.

The brow finder (`parts.find_brow`) takes the darkest band of each brow column in a
window about the expected row. On a photo whose fringe hangs into that window above
faint brows (the astronaut: a thin light-brown line, a dip of about 60 grey levels at
the middle column, none at the inner one) the band found is the fringe's lower edge,
0.12-0.21 eye distances above the brows (against MediaPipe's brow centre line of the
photo): the target's brow channels then move her fringe, and her own brows sit in the
model's upper lids. A brow lies on the forehead's skin: the strip above it is at
least about as bright as the strip below it, over the eye's socket (on the six other
shared photos above >= below - 8 grey levels at every point found). A point whose
strip above is darker than the one below by `parts.FRINGE_CONTRAST` lies on the edge of
something dark above (hair), and its brow is looked for again below it, down to
above the upper lid; a point with no band there moves as its brow's re-found points
moved (else as the other brow's). Points on skin are left as found.

    points = photo_brows(bgr, points)         # (26, 2) photo pixels, brows refitted
"""
from __future__ import annotations

import cv2
import numpy as np

from streamface.points import POINT_INDEX
from streamface.vision import parts
from streamface.vision.photo_patch import canonical_patch
from streamface.vision.shape import eye_similarity

#: The fringe test and the search below it are the video brow finder's
#: (`parts.on_a_fringe_edge`: the strip 0.05-0.14 eye distances above a point 25 grey
#: levels darker than the one below; `parts.below_a_fringe`, a band within its
#: FRINGE_EDGE of either end refused: the fringe, or the lid's crease), and a band found
#: there must stand this far (grey levels) above its surround.
MIN_CONTRAST = 4


def photo_brows(bgr: np.ndarray, points: np.ndarray) -> np.ndarray:
    """The photo's points with the brows moved off a fringe (see the module's docstring).

    Parameters
    ----------
    bgr : ndarray, shape (H, W, 3)
        The photo, BGR uint8.
    points : ndarray, shape (26, 2)
        Its feature points, photo pixels (NaN where not found); the outer eye corners
        are needed.

    Returns
    -------
    ndarray, shape (26, 2)
        A copy, the brow points on a fringe's edge moved down to the brow below it
        (unchanged without both outer eye corners).
    """
    corners = points[[POINT_INDEX["eye_r_outer"], POINT_INDEX["eye_l_outer"]]]
    if not np.isfinite(corners).all() or np.ptp(corners, axis=0).max() < 1e-6:
        return np.array(points, float)
    sim = eye_similarity(points)
    gray = np.ascontiguousarray(cv2.cvtColor(canonical_patch(bgr, sim), cv2.COLOR_BGR2GRAY))
    uv = parts.to_patch(sim.to_model(points))
    S = parts.S
    new = uv.copy()
    on_fringe, refound = np.zeros(6, bool), np.zeros(6, bool)
    for side, idx in parts.BROW_IDX.items():
        lid = np.nanmin(uv[parts.UPPER_LID_IDX[side], 1])
        for i in idx:
            u, v = uv[i]
            if not np.isfinite(v) or not parts.on_a_fringe_edge(gray, u, v):
                continue
            on_fringe[i] = True
            row, contrast = parts.below_a_fringe(gray, u, v, lid, whole_below=False)
            if row >= 0 and contrast > MIN_CONTRAST:
                new[i, 1], refound[i] = row, True
    for i in np.flatnonzero(on_fringe & ~refound):
        own = [j for j in parts.BROW_IDX["r" if i < 3 else "l"] if refound[j]]
        pool = own or list(np.flatnonzero(refound))
        if pool:
            new[i, 1] = uv[i, 1] + np.mean([new[j, 1] - uv[j, 1] for j in pool])
    out = np.array(points, float)
    moved = np.flatnonzero(on_fringe)
    if moved.size:
        model = np.c_[(new[moved, 0] - parts.U0) / S, (parts.V0 - new[moved, 1]) / S]
        out[moved] = sim.to_image(model)
    return out
