"""--framing face: a steady head-and-shoulders crop of the target photo (the shipped sample)."""
import numpy as np
import pytest

from streamface import expressions as E
from streamface import params as P
from streamface.points import POINT_INDEX
from streamface.render.framing import face_crop
from streamface.samples import PHOTO
from streamface.render.target_renderer import TargetRenderer
from streamface.target import load_target
from streamface.vision.extract import Extractor


@pytest.fixture(scope="module")
def astronaut():
    return load_target(PHOTO)


def eye_fraction(rgb):
    """Outer-eye-corner distance over the frame width, as our extractor sees the frame."""
    fp = Extractor(smooth=False).process(np.ascontiguousarray(rgb[:, :, ::-1]))
    assert fp.found
    r, l = fp.points[POINT_INDEX["eye_r_outer"]], fp.points[POINT_INDEX["eye_l_outer"]]
    return np.hypot(*(l - r)) / rgb.shape[1]


@pytest.mark.parametrize("size", [(512, 512), (640, 360), (800, 450), (360, 480)])
def test_face_framing_shows_the_eyes_a_quarter_of_the_width_apart(astronaut, size):
    """Measured by the extractor on the rendered frame. (At 640x360 the eye finder misplaced
    the corners on this frame, 0.18 of the width, until a large face was area-averaged
    before the patch was warped.)"""
    frame = TargetRenderer(size, astronaut, samples=0, framing="face").render(P.zeros())
    assert frame.shape == (size[1], size[0], 3)
    assert eye_fraction(frame) >= 0.25


@pytest.mark.parametrize("size", [(512, 512), (640, 360), (360, 480), (1280, 720)])
def test_the_models_eye_corners_land_a_quarter_of_the_width_apart(astronaut, size):
    """The drawn model's outer eye corners (model units: x = -0.5 and 0.5 at y = 0) through the view."""
    view = TargetRenderer(size, astronaut, samples=0, framing="face").renderer.view
    a = np.asarray(view.affine)
    corners = np.array([[-0.5, 0.0], [0.5, 0.0]]) @ a[:, :2].T + a[:, 2]
    assert np.hypot(*(corners[1] - corners[0])) / size[0] >= 0.25
    assert ((corners >= 0) & (corners <= size)).all()                # both inside the frame


def test_photo_framing_keeps_the_whole_photo(astronaut):
    synth = TargetRenderer(None, astronaut, samples=0, framing="photo")
    frame = synth.render(P.zeros())
    assert frame.shape == astronaut.image.shape and synth.crop == (0.0, 0.0, 512, 512)
    assert eye_fraction(frame) < 0.2                 # the astronaut's face is small in her photo


def test_the_crop_is_steady(astronaut):
    """The crop is fixed from the neutral model: far from the face, an expression changes no pixel."""
    synth = TargetRenderer((256, 256), astronaut, samples=0, framing="face")
    crop = synth.crop
    rest = synth.render(P.zeros()).astype(int)
    for name in ("happiness", "surprise", "blink"):
        moved = synth.render(E.preset(name)).astype(int)
        assert synth.crop == crop
        assert np.abs(moved - rest).mean() > 0.05                # the face moved ...
        for corner in (np.s_[:24, :24], np.s_[:24, -24:], np.s_[-24:, :24], np.s_[-24:, -24:]):
            assert np.array_equal(moved[corner], rest[corner])   # ... the frame did not


@pytest.mark.parametrize("eye,photo,expect", [((100, 100), (1000, 1000), (0, 0)),       # shifted inside
                                              ((500, 500), (300, 300), None)])          # shrunk to the photo
def test_crop_stays_inside_the_photo(eye, photo, expect):
    x0, y0, x1, y1 = face_crop(eye, 150.0, photo, (512, 512))
    assert 0 <= x0 and 0 <= y0 and x1 <= photo[0] + 1e-9 and y1 <= photo[1] + 1e-9
    assert x1 - x0 == pytest.approx(y1 - y0)
    if expect is not None:
        assert (x0, y0) == expect and x1 - x0 == pytest.approx(500.0)
