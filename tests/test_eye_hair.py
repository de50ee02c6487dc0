"""The eye finder's outer corner where a strand of hair joins the eye's dark blob at
the temple (`eyes.hair_end`): synthetic canonical patches."""
import cv2
import numpy as np

from streamface.vision import eyes, parts

MEAN_R = parts.MEAN_UV[eyes._EYE_IDX["r"]]


def patch_with_eye(strand: bool, wing: bool = True) -> np.ndarray:
    """A canonical patch (PATCH_H, PATCH_W) uint8: skin, the right eye's lids as a dark loop
    about a dark iris between the mean corners, optionally an eyeliner wing out of the
    loop's outer end and a vertical strand of hair at the temple joined to it."""
    gray = np.full((parts.PATCH_H, parts.PATCH_W), 170, np.uint8)
    (ou, ov), (iu, iv) = MEAN_R[0], MEAN_R[3]
    cu, cv = 0.5 * (ou + iu), 0.5 * (ov + iv)
    axes = (int(round(0.5 * (iu - ou))), 4)
    cv2.ellipse(gray, (int(round(cu)), int(round(cv))), axes, 0, 0, 360, 210, -1)      # the sclera
    cv2.ellipse(gray, (int(round(cu)), int(round(cv))), axes, 0, 0, 360, 40, 1)        # the lids' loop
    cv2.circle(gray, (int(round(cu)), int(round(cv))), 3, 30, -1)                       # the iris
    strand_u = int(round(ou)) - 5
    if wing:
        cv2.line(gray, (strand_u, int(round(ov)) - 2), (int(round(ou)), int(round(ov))), 40, 1)
    if strand:
        gray[:, strand_u - 1:strand_u + 1] = 40
    return cv2.GaussianBlur(gray, (3, 3), 0)


def test_a_strand_joined_to_the_eye_ends_it_at_the_lids_loop():
    gray = patch_with_eye(strand=True)
    at_loop, _ = eyes.find_eye(gray, "r", parts.MEAN_UV, hair=True)
    at_strand, _ = eyes.find_eye(gray, "r", parts.MEAN_UV, hair=False)
    outer = MEAN_R[0, 0]
    assert at_strand[0, 0] < outer - 4                 # the earlier way: out at the strand
    assert abs(at_loop[0, 0] - outer) < 2.5            # at the loop's end, the wing left out
    assert abs(at_loop[3, 0] - at_strand[3, 0]) < 1e-9  # the inner corner is not touched


def test_an_eye_without_a_strand_is_found_as_before():
    for wing in (True, False):
        gray = patch_with_eye(strand=False, wing=wing)
        on, c_on = eyes.find_eye(gray, "r", parts.MEAN_UV, hair=True)
        off, c_off = eyes.find_eye(gray, "r", parts.MEAN_UV, hair=False)
        np.testing.assert_array_equal(on, off)
        np.testing.assert_array_equal(c_on, c_off)
        assert np.isfinite(on).all()


def test_the_left_eye_is_the_mirror_image():
    gray = patch_with_eye(strand=True)[:, ::-1].copy()
    at_loop, _ = eyes.find_eye(gray, "l", parts.MEAN_UV, hair=True)
    at_strand, _ = eyes.find_eye(gray, "l", parts.MEAN_UV, hair=False)
    mirrored = parts.PATCH_W - MEAN_R[0, 0]
    assert at_strand[0, 0] > mirrored + 4
    assert abs(at_loop[0, 0] - mirrored) < 2.5
