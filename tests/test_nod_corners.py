"""The eye finder's outer corners with a brow nodded down onto the eye (`eyes.find_eye(brow_v=)`,
`Extractor(eye_below_brow=)`), and its lash trace (`eye_trace`), on a drawn patch."""
import cv2
import numpy as np
import pytest

from streamface.points import POINT_INDEX as I
from streamface.vision import eyes, parts
from streamface.vision.parts import MEAN_UV, S

BROW_DY = 0.12          # the brow this far above the eye's line (model units): inside the old window


def nodded_patch():
    """A canonical patch (H, W) uint8: each eye a faint opening with a dark iris and lashes toward
    the nose, the brow a dark band BROW_DY above it, joined to the eye near the inner corner."""
    g = np.full((parts.PATCH_H, parts.PATCH_W), 170, np.uint8)
    for side in "rl":
        o, n = MEAN_UV[I[f"eye_{side}_outer"]], MEAN_UV[I[f"eye_{side}_inner"]]
        c, half = 0.5 * (o + n), abs(n[0] - o[0]) / 2
        cv2.ellipse(g, (int(c[0]), int(c[1])), (int(half), int(0.05 * S)), 0, 0, 360, 95, -1)
        cv2.ellipse(g, (int(c[0] + 0.15 * (n[0] - o[0])), int(c[1])), (int(0.55 * half), int(0.05 * S)), 0, 0, 360,
                    50, -1)
        top = int(c[1] - BROW_DY * S)
        inward = 1 if side == "r" else -1
        x0, x1 = sorted((int(o[0] - inward * 0.05 * S), int(n[0] + inward * 0.02 * S)))
        g[top - 3:top + 3, x0:x1] = 40
        xi = int(n[0] - inward * 0.08 * S)
        g[top:int(c[1]), xi:xi + 3] = 60
    return g


@pytest.mark.parametrize("side", "rl")
def test_a_brow_joined_above_the_eye_no_longer_shortens_its_outer_corner(side):
    g = nodded_patch()
    o = MEAN_UV[I[f"eye_{side}_outer"]]
    c = 0.5 * (o + MEAN_UV[I[f"eye_{side}_inner"]])
    drawn = c[0] - (1 if side == "r" else -1) * int(abs(c[0] - o[0]))        # the opening's outer end
    old, _ = eyes.find_eye(g, side)
    new, _ = eyes.find_eye(g, side, brow_v=float(int(c[1] - BROW_DY * S) + 3))
    assert abs(old[0, 0] - drawn) > 0.1 * S            # the earlier window: the corner 0.1 eye distances in
    assert abs(new[0, 0] - drawn) < 0.03 * S
