"""Filling a photo's eye with skin for its shut-eye image: a brow close above does not
hang into the fill (as it did with cv2.inpaint), and the skin's texture is kept."""
import cv2
import numpy as np
import pytest

from streamface.render.closed_lids import shut_eye_image
from streamface.render.skin_fill import skin_fill

SKIN = 180.0


def browed_eye(seed=0):
    """A 160x240 grey-skin image (level SKIN, fine noise of sd 6) with a dark brow band
    (rows 34-43) just above an eye (rows 50-70), and the mask of rows 45-74 over the eye."""
    rng = np.random.default_rng(seed)
    g = SKIN + rng.normal(0, 6, (160, 240))
    g[34:44, 40:200] = 40.0                                    # the brow
    cv2.ellipse(g, (120, 60), (60, 10), 0, 0, 360, 60.0, -1)   # the eye
    img = np.repeat(np.clip(g, 0, 255).astype(np.uint8)[..., None], 3, axis=2)
    mask = np.zeros((160, 240), np.uint8)
    mask[45:75, 50:190] = 255
    return img, mask


def test_a_brow_close_above_does_not_hang_into_the_fill():
    img, mask = browed_eye()
    inside = mask > 0
    ours = skin_fill(img, mask, eye_px=150.0)[..., 0].astype(float)
    telea = cv2.inpaint(img, mask, 7, cv2.INPAINT_TELEA)[..., 0].astype(float)
    top = np.zeros_like(inside)
    top[45:52] = inside[45:52]                                  # the fill's top rows, under the brow
    assert abs(ours[top].mean() - SKIN) < 8.0
    assert telea[top].mean() < SKIN - 15.0                      # the old fill: pulled toward the brow
    assert abs(ours[inside].mean() - SKIN) < 5.0 and (ours[inside] > 120).all()   # no eye left


def test_the_fill_keeps_the_skins_texture_and_the_rest_of_the_image():
    img, mask = browed_eye()
    out = skin_fill(img, mask, eye_px=150.0)
    inside = mask > 0
    assert (out[~inside] == img[~inside]).all()
    skin_sd = img[90:120, 60:180, 0].astype(float).std()
    fill_sd = out[50:70, 60:180, 0].astype(float).std()
    assert 0.7 * skin_sd < fill_sd < 1.3 * skin_sd                     # textured like the skin, no edges


def test_an_empty_mask_changes_nothing_and_a_bad_fill_name_is_refused():
    img, _ = browed_eye()
    assert (skin_fill(img, np.zeros(img.shape[:2], np.uint8), 150.0) == img).all()
    with pytest.raises(ValueError, match="fill must be one of"):
        shut_eye_image(img, [np.array([[60.0, 60], [180, 60], [120, 70]])], [np.array([[60.0, 62], [180, 62]])],
                       150.0, fill="blur")


def test_a_shaded_socket_above_fills_the_lid_as_light_as_the_skin_below():
    """Lid skin above the eye darker than the skin below it (a shaded socket): the lit
    fill's top is as light as the skin below; the flat one (as before) keeps it dark."""
    rng = np.random.default_rng(1)
    g = SKIN + rng.normal(0, 3, (160, 240))
    g[20:45] = SKIN - 30.0                                     # the shaded socket above the eye
    cv2.ellipse(g, (120, 60), (60, 10), 0, 0, 360, 60.0, -1)
    img = np.repeat(np.clip(g, 0, 255).astype(np.uint8)[..., None], 3, axis=2)
    mask = np.zeros((160, 240), np.uint8)
    mask[45:75, 50:190] = 255
    top = (slice(45, 50), slice(70, 170))
    lit = skin_fill(img, mask, eye_px=150.0)[..., 0].astype(float)
    flat = skin_fill(img, mask, eye_px=150.0, lit=False)[..., 0].astype(float)
    assert abs(lit[top].mean() - SKIN) < 6.0
    assert flat[top].mean() < SKIN - 20.0
