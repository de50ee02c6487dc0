"""The video extractor's brows below a fringe of hair (`parts.find_brow`'s fringe)."""
import cv2
import numpy as np
import pytest
import shared_data as D

from streamface.vision import parts
from streamface.vision.extract import Extractor

ASTRONAUT = D.DATA / "photos" / "astronaut.png"


def brows_in_patch(fringe: bool):
    """The six brow points of the astronaut photo (her fringe hangs to her brows), as
    the extractor reads them after its brow template is built, in its patch."""
    img = cv2.imread(str(ASTRONAUT))
    ex = Extractor(fringe_brows=fringe)
    for i in range(55):
        fp = ex.process(img, i / 25)
    assert fp.found
    gray, m, _ = ex._patch
    inv = cv2.invertAffineTransform(m)
    return gray, fp.points[:6] @ inv[:, :2].T + inv[:, 2]


@pytest.fixture(scope="module")
def astronaut_brows():
    if not ASTRONAUT.is_file():
        pytest.skip("shared data not available")
    return brows_in_patch(True), brows_in_patch(False)


def test_the_brows_leave_the_fringes_edge(astronaut_brows):
    (gray, uv), (gray_off, uv_off) = astronaut_brows
    on_edge = [parts.on_a_fringe_edge(gray, u, v) for u, v in uv]
    on_edge_off = [parts.on_a_fringe_edge(gray_off, u, v) for u, v in uv_off]
    # without the check the darkest band is the fringe's lower edge (5 of the 6 points);
    # with it her right brow is off it (her left lies right under the hair, whose
    # strip above stays darker)
    assert sum(on_edge_off) >= 5
    assert not any(on_edge[:3]) and sum(on_edge) < sum(on_edge_off)


def test_the_brows_found_below_the_fringe_are_level_and_above_the_eyes(astronaut_brows):
    (_, uv), (_, uv_off) = astronaut_brows
    drop = uv[:, 1] - uv_off[:, 1]
    assert np.median(drop) > 0.1 * parts.S           # lower than the fringe's edge, each brow
    assert drop[:3].mean() > 0.1 * parts.S and drop[3:].mean() > 0.05 * parts.S
    mean_v = parts.MEAN_UV[:6, 1]
    # both brows about as high as each other, and where a brow is, not in the lids
    assert abs(np.mean(uv[:3, 1]) - np.mean(uv[3:, 1])) < 0.1 * parts.S
    assert np.all(np.abs(uv[:, 1] - mean_v) < 0.12 * parts.S)


def test_a_brow_on_plain_skin_is_found_as_before():
    """A synthetic patch: a dark brow band on skin, no hair: both ways find the same."""
    gray = np.full((parts.PATCH_H, parts.PATCH_W), 170, np.uint8)
    for side in "rl":
        for u, v in parts.MEAN_UV[parts._idx(*[f"brow_{side}_{s}" for s in ("inner", "mid", "outer")])]:
            gray[int(v) - 3:int(v) + 3, int(u) - 8:int(u) + 9] = 90
    for side in "rl":
        a, ca = parts.find_brow(gray, side, parts.MEAN_UV, fringe=True)
        b, cb = parts.find_brow(gray, side, parts.MEAN_UV, fringe=False)
        assert np.array_equal(a, b) and np.array_equal(ca, cb) and np.isfinite(a).all()


def test_a_fringe_above_a_faint_brow_gives_the_brow():
    """A synthetic patch: hair from the top down to a row inside the brow window, its
    edge darkest, a faint brow band below it: the fringe's edge without the check, the
    brow with it."""
    gray = np.full((parts.PATCH_H, parts.PATCH_W), 175, np.uint8)
    names = [f"brow_r_{s}" for s in ("inner", "mid", "outer")]
    brow = parts.MEAN_UV[parts._idx(*names)]
    band = np.round(brow[:, 1] + 0.03 * parts.S).astype(int)
    for (u, v), b in zip(brow, band):
        cols = slice(int(u) - 6, int(u) + 7)
        edge = int(v - 0.06 * parts.S)
        gray[:edge, cols] = 60                         # the fringe
        gray[edge - 3:edge, cols] = 30                 # its shadowed lower edge
        gray[b - 2:b + 3, cols] = 140                  # a faint brow along the mean shape
    with_check, _ = parts.find_brow(gray, "r", parts.MEAN_UV, fringe=True)
    without, _ = parts.find_brow(gray, "r", parts.MEAN_UV, fringe=False)
    assert np.all(np.abs(with_check[:, 1] - (band + 0.5)) <= 1.0)
    assert np.all(without[:, 1] < band - 0.03 * parts.S)


def test_of_two_points_far_apart_by_the_brows_shape_the_fainter_is_dropped():
    """A synthetic patch: the inner brow point's column dark at its place, the middle
    one's only on a faint band well above where the mean brow puts it, the outer's
    skin: the middle point is dropped, the inner kept."""
    gray = np.full((parts.PATCH_H, parts.PATCH_W), 170, np.uint8)
    names = [f"brow_l_{s}" for s in ("inner", "mid", "outer")]
    (ui, vi), (um, vm), _ = parts.MEAN_UV[parts._idx(*names)]
    gray[int(vi) - 2:int(vi) + 3, int(ui) - 5:int(ui) + 6] = 80           # the inner brow
    high = int(vm - 0.09 * parts.S)
    gray[high - 2:high + 3, int(um) - 5:int(um) + 6] = 140                # a faint band above
    pts, conf = parts.find_brow(gray, "l", parts.MEAN_UV)
    assert np.isfinite(pts[0]).all() and abs(pts[0, 1] - (int(vi) + 0.5)) <= 1.0 and conf[0] > 0.5
    assert np.isnan(pts[1:]).all() and (conf[1:] == 0).all()
    # at its place (no more than 0.07 eye distances off the brow's shape) it is kept
    gray[high - 2:high + 3, int(um) - 5:int(um) + 6] = 170
    gray[int(vm) - 2:int(vm) + 3, int(um) - 5:int(um) + 6] = 140
    pts, conf = parts.find_brow(gray, "l", parts.MEAN_UV)
    assert np.isfinite(pts[:2]).all() and abs(pts[1, 1] - (int(vm) + 0.5)) <= 1.0
