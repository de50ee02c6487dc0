"""A closed-lipped photo's mouth corners at the dark line's ends (`target.closed_lip_corners`,
`target.CLOSED_LIP_CORNERS`), a parted one's as the lips' colour finds them."""
from types import SimpleNamespace

import numpy as np
import pytest

from streamface.points import POINT_INDEX
from streamface.target import PARTED_LIPS, closed_lip_corners, load_target
from streamface.vision.shape import MEAN_SHAPE

import shared_data as D

needs_data = pytest.mark.skipif(not D.available(), reason="needs ../shared/data")
CORNERS = [POINT_INDEX["mouth_r_corner"], POINT_INDEX["mouth_l_corner"]]


def _pixels(shape: np.ndarray) -> np.ndarray:
    """Normalised points (eye distance 1, y up) as a photo's pixels (60 px between the eyes, y down)."""
    return np.c_[200 + 60 * shape[:, 0], 200 - 60 * shape[:, 1]]


def _parted(shape: np.ndarray, gap: float) -> np.ndarray:
    """The shape with its inner lips `gap` eye distances apart about their middle."""
    out = shape.copy()
    upper, lower = POINT_INDEX["lip_upper_inner"], POINT_INDEX["lip_lower_inner"]
    mid = 0.5 * (out[upper, 1] + out[lower, 1])
    out[upper, 1], out[lower, 1] = mid + gap / 2, mid - gap / 2
    return out


def test_closed_lips_take_the_lines_corners_and_nothing_else():
    closed = _pixels(_parted(MEAN_SHAPE, 0.0))
    line_points = closed.copy()
    line_points[CORNERS, 0] += [4.0, -4.0]                # the line ends 4 px further in on each side
    line_points[POINT_INDEX["lip_upper_outer"], 1] -= 3.0   # its other points are not taken
    out = closed_lip_corners(closed, SimpleNamespace(found=True, points=line_points))
    assert np.array_equal(out[CORNERS], line_points[CORNERS])
    rest = np.setdiff1d(np.arange(len(out)), CORNERS)
    assert np.array_equal(out[rest], closed[rest])
    assert out is not closed


def test_parted_lips_or_a_line_without_both_corners_keep_the_colours_corners():
    parted = _pixels(_parted(MEAN_SHAPE, 2 * PARTED_LIPS))
    line_points = parted.copy()
    line_points[CORNERS, 0] += [4.0, -4.0]
    assert np.array_equal(closed_lip_corners(parted, SimpleNamespace(found=True, points=line_points)), parted)
    closed = _pixels(_parted(MEAN_SHAPE, 0.0))
    half = closed.copy()
    half[CORNERS[0]] = np.nan
    assert np.array_equal(closed_lip_corners(closed, SimpleNamespace(found=True, points=half)), closed)
    assert np.array_equal(closed_lip_corners(closed, SimpleNamespace(found=False, points=closed + 4)), closed)


@needs_data
def test_franck_neutral_corners_move_in_to_his_lips_and_a_smile_with_teeth_keeps_its_own():
    """franck_neutral.png's colour corners lay at the ends of the crease beyond his lips
    (0.043 eye distances outside MediaPipe's on each side); the line's lie inside them.
    The astronaut shows her teeth: her fit is the colour's either way."""
    photos = D.DATA / "photos"
    fp = lambda t, n: t.model.vertices[t.model.feature_points[POINT_INDEX[n]]]   # noqa: E731
    colour, line = (load_target(photos / "franck_neutral.png", closed_corners=c) for c in ("colour", "line"))
    width = lambda t: fp(t, "mouth_l_corner")[0] - fp(t, "mouth_r_corner")[0]   # noqa: E731
    assert 0.03 < width(colour) - width(line) < 0.12
    assert np.allclose(fp(colour, "lip_upper_outer"), fp(line, "lip_upper_outer"), atol=1e-3)   # (the fit, to rounding)
    a, b = (load_target(photos / "astronaut.png", closed_corners=c) for c in ("colour", "line"))
    assert np.array_equal(a.model.vertices, b.model.vertices)
    with pytest.raises(ValueError, match="closed_corners"):
        load_target(photos / "astronaut.png", closed_corners="edge")
