"""A photo target's brows looked for below a fringe of hair (`vision.photo_brows`)."""
import cv2
import numpy as np
import pytest

import shared_data as D
from streamface.points import POINT_INDEX
from streamface.vision import parts
from streamface.vision.shape import MEAN_SHAPE, Similarity

needs_data = pytest.mark.skipif(not D.available(), reason="no ../shared/data")

# MediaPipe's brow centre line on the astronaut (static mode, refined landmarks; the
# means of 107&55, 105&52, 70&46, 336&285, 334&282, 300&276, as in the reference
# tracks), photo pixels, measured once in the observer's venv; its eye distance 60.7 px
ASTRONAUT_BROWS = [(216.3, 92.2), (199.3, 88.3), (189.2, 92.0), (235.0, 93.8), (252.4, 92.0), (261.7, 96.7)]


def face(fringe: bool, scale=100.0):
    """A synthetic face (BGR), its points (26, 2 pixels) with the brows found at the
    fringe's edge when there is one, and the brows' true row (pixels)."""
    sim = Similarity(scale, 0.0, 200.0, 150.0)
    img = np.full((400, 400, 3), (150, 170, 210), np.uint8)               # skin
    pts = sim.to_image(MEAN_SHAPE)
    brow_y = float(np.mean(pts[:6, 1]))
    img[int(brow_y) - 2:int(brow_y) + 3] = (110, 120, 150)                 # faint brows, one row
    for n in ("eye_r", "eye_l"):                                          # dark eyes
        c = pts[POINT_INDEX[f"{n}_outer"]] * 0.5 + pts[POINT_INDEX[f"{n}_inner"]] * 0.5
        cv2.ellipse(img, (int(c[0]), int(c[1])), (14, 6), 0, 0, 360, (40, 40, 50), -1)
    found = pts.copy()
    if fringe:
        edge = brow_y - 0.15 * scale
        img[:int(edge)] = (60, 90, 120)                                    # hair down to here
        found[:6, 1] = edge
    return img, found, brow_y


def test_a_brow_on_a_fringes_edge_moves_down_to_the_brow():
    from streamface.vision.photo_brows import photo_brows
    img, found, brow_y = face(fringe=True)
    out = photo_brows(img, found)
    assert np.abs(out[:6, 1] - brow_y).max() < 0.03 * 100                  # within 0.03 eye distances
    assert np.array_equal(out[6:], found[6:])                             # nothing else moves


def test_brows_on_skin_are_left_where_found():
    from streamface.vision.photo_brows import photo_brows
    img, found, _ = face(fringe=False)
    assert np.array_equal(photo_brows(img, found), found)
    assert np.isnan(photo_brows(img, np.full((26, 2), np.nan))).all()     # no eyes: unchanged


@needs_data
def test_the_astronauts_brows_are_fitted_on_her_brows_not_her_fringe():
    from streamface.target import target_from_image
    photo = cv2.imread(str(D.DATA / "photos" / "astronaut.png"))
    ref = np.array(ASTRONAUT_BROWS)

    def above_mediapipe(fringe_brows):
        t = target_from_image(photo, fringe_brows=fringe_brows)
        brows = t.to_image.to_image(t.model.vertices[t.model.feature_points[:6], :2])
        return (ref[:, 1] - brows[:, 1]) / t.to_image.scale               # eye distances, + = ours higher

    assert above_mediapipe(False).min() > 0.1                             # the finder's: in her fringe
    assert np.abs(above_mediapipe(True)).max() < 0.06
