"""The nostril finder (`vision.parts.find_nostrils`): a turned head's faint far nostril."""
import numpy as np

from streamface.points import POINT_INDEX
from streamface.vision import parts

NOSTRILS = [POINT_INDEX["nostril_r"], POINT_INDEX["nostril_l"]]


def patch_with_nostrils(near: int, far: int | None, radius: float = 2.5):
    """A canonical patch of skin (180, a faint gradient) with the right nostril's dark
    opening at `near` grey and the left one's at `far`, where the finder expects them;
    and the alar points those openings stand for (2, 2) patch pixels."""
    h, w = parts.PATCH_H, parts.PATCH_W
    v, u = np.mgrid[0:h, 0:w]
    gray = 180.0 + 0.2 * (u - w / 2) + 0.1 * (v - h / 2)
    dx, dy = parts.NOSTRIL_TO_ALA[0] * parts.S, parts.NOSTRIL_TO_ALA[1] * parts.S
    alar = parts.MEAN_UV[NOSTRILS]
    centres = alar + [[dx, -dy], [-dx, -dy]]
    for (cu, cv), level, r in zip(centres, (near, far), (radius, 3.0)):
        if level is not None:
            gray[(u - cu) ** 2 + (v - cv) ** 2 <= r ** 2] = level
    return np.clip(gray, 0, 255).astype(np.uint8), alar


def test_both_nostrils_are_found_where_they_are():
    gray, alar = patch_with_nostrils(40, 40)
    for own_half in (False, True):
        out, conf = parts.find_nostrils(gray, own_half=own_half)
        assert np.abs(out - alar).max() < 1.0 and (conf > 0).all()


def test_a_faint_far_nostril_is_found_in_its_own_half():
    # the near nostril's opening fills the window's darkest share: one threshold over
    # both leaves the far one out; its own half's finds it
    gray, alar = patch_with_nostrils(30, 120, radius=3.0)
    out, _ = parts.find_nostrils(gray, own_half=False)
    assert np.isfinite(out[0]).all() and np.isnan(out[1]).all()
    out, conf = parts.find_nostrils(gray, own_half=True)
    assert np.abs(out - alar).max() < 1.0
    assert conf[0] > 0 and conf[1] == 0          # found, but not steering the tracking


def test_no_far_nostril_is_made_up_on_plain_skin():
    # the half's darkest share of smooth skin is shading, barely below its median
    gray, alar = patch_with_nostrils(30, None, radius=3.0)
    out, _ = parts.find_nostrils(gray)
    assert np.isfinite(out[0]).all()
    assert np.isnan(out[1]).all()
