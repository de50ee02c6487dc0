"""A photo target's open mouth: its inner lips fitted along the mouth, its opening hung
from the lips (`model.teeth`), the cavity carried with the corners (`render.cavity`)."""
import cv2
import numpy as np
import pytest

import shared_data as D
from streamface import params as P
from streamface.points import POINT_INDEX
from streamface.vision.shape import MEAN_SHAPE, Similarity

needs_data = pytest.mark.skipif(not D.available(), reason="no ../shared/data")

# a synthetic smile, model units (eye distance 1, y up): corners at (+-0.28, -0.76), the
# opening between yu(x) and yl(x), closed at the corners
HALF = 0.28


def upper_inner(x):
    return -0.76 - 0.03 * (1 - (x / HALF) ** 2)


def lower_inner(x):
    return -0.76 - 0.10 * (1 - (x / HALF) ** 2)


def synthetic_smile(scale=100.0):
    """(BGR image, Similarity model -> image, the photo's normalised points (26, 2))."""
    sim = Similarity(scale, 0.0, 250.0, 100.0)
    h, w = 320, 500
    ys, xs = np.mgrid[0:h, 0:w].astype(float)
    mx, my = (xs - 250.0) / scale, -(ys - 100.0) / scale          # model units of each pixel
    img = np.empty((h, w, 3), np.uint8)
    img[:] = (140, 160, 200)                                      # skin
    inside = np.abs(mx) < HALF
    lips = inside & (my < -0.72 + 0.03 * (mx / HALF) ** 2) & (my > -0.95 + 0.17 * (mx / HALF) ** 2)
    img[lips] = (90, 80, 190)                                     # red lips
    img[lips & (my < upper_inner(mx) + 0.015)] = (60, 50, 130)    # the upper lip's shadowed edge
    img[inside & (my < upper_inner(mx)) & (my > lower_inner(mx))] = (235, 235, 235)    # teeth
    pts = MEAN_SHAPE.copy()
    for name, xy in {"mouth_r_corner": (-HALF, -0.76), "mouth_l_corner": (HALF, -0.76),
                     "lip_upper_outer": (0.0, -0.72), "lip_lower_outer": (0.0, -0.95),
                     "lip_upper_inner": (0.0, upper_inner(0.0)), "lip_lower_inner": (0.0, lower_inner(0.0))}.items():
        pts[POINT_INDEX[name]] = xy
    return img, sim, pts


def test_a_photos_inner_lips_are_found_along_the_whole_mouth():
    from streamface.vision.photo_mouth import inner_lip_rows
    img, sim, pts = synthetic_smile()
    xs = np.linspace(-0.22, 0.22, 9)
    lines = 0.5 * (upper_inner(xs) + lower_inner(xs))
    found = inner_lip_rows(img, sim, pts, xs, lines)
    # one patch pixel is 1/80 of the eye distance
    assert np.abs(found[:, 0] - upper_inner(xs)).max() < 0.02
    assert np.abs(found[:, 1] - lower_inner(xs)).max() < 0.02
    # the opening narrows toward the corners as drawn
    gap = found[:, 0] - found[:, 1]
    assert gap[4] - gap[0] > 0.015 and gap[4] - gap[8] > 0.015


def test_closed_lips_give_no_opening():
    from streamface.vision.photo_mouth import inner_lip_rows
    img, sim, pts = synthetic_smile()
    closed = img.copy()
    closed[(img == 235).all(axis=2)] = (90, 80, 190)              # lips where the teeth were
    xs = np.linspace(-0.2, 0.2, 5)
    found = inner_lip_rows(closed, sim, pts, xs, 0.5 * (upper_inner(xs) + lower_inner(xs)))
    assert np.abs(found[:, 0] - found[:, 1]).max() < 0.02


# MediaPipe's inner lip contour on the photos (static mode, refined landmarks; upper 80,
# 81, 82, 312, 311, 310 and lower 88, 178, 87, 317, 402, 318), photo pixels, measured once
# in the observer's venv
MEDIAPIPE_INNER_LIPS = {
    "astronaut.png": ([(209.1, 140.7), (212.9, 141.5), (217.6, 142.4), (229.4, 142.9), (234.1, 142.3), (237.8, 141.8)],
                      [(209.0, 145.5), (212.6, 147.7), (217.3, 149.3), (228.6, 149.7), (233.3, 148.5), (237.1, 146.6)]),
    "obama.jpg": ([(454.4, 319.0), (465.3, 318.7), (479.1, 319.5), (511.7, 318.5), (524.6, 316.6), (534.5, 316.1)],
                  [(455.4, 337.4), (466.4, 341.5), (479.7, 344.4), (510.7, 343.3), (523.2, 339.4), (533.1, 334.4)]),
}


def _row_errors(target, reference):
    """Heights (eye distances) of the target's inner lip rows above MediaPipe's contour."""
    m, errors = target.model, []
    for row, ref in zip(("lip_upper_inner", "lip_lower_inner"), reference):
        q = target.to_image.to_image(m.vertices[m.rows[row], :2])
        o = np.argsort(q[:, 0])
        ref = np.array(ref)
        errors.append((np.interp(ref[:, 0], q[o, 0], q[o, 1]) - ref[:, 1]) / target.to_image.scale)
    return np.concatenate(errors)


@needs_data
@pytest.mark.parametrize("photo", sorted(MEDIAPIPE_INNER_LIPS))
def test_a_smiling_photos_fitted_inner_lips_follow_its_opening(photo):
    from streamface.target import load_target
    along = _row_errors(load_target(D.DATA / "photos" / photo), MEDIAPIPE_INNER_LIPS[photo])
    middle_only = _row_errors(load_target(D.DATA / "photos" / photo, mouth="squeezed"), MEDIAPIPE_INNER_LIPS[photo])
    assert np.abs(along).max() < 0.045, along
    assert np.abs(along).mean() < 0.6 * np.abs(middle_only).mean(), (along, middle_only)


def test_the_teeth_bands_hang_from_the_lips_and_meet_at_rest():
    from streamface.model.face import load_generic
    from streamface.model.teeth import teeth_bands
    from streamface.model.fitting import fit_neutral
    model = fit_neutral(load_generic(), MEAN_SHAPE)
    up, lo = (np.asarray(model.rows[n]) for n in ("lip_upper_inner", "lip_lower_inner"))
    bands = teeth_bands(model, np.full(len(up), 0.7))
    rest = bands.vertices(model.vertices)[:6 * len(up)].reshape(len(up), 6, 3)
    assert np.allclose(rest[:, 2, :2], rest[:, 3, :2])             # the two bands meet at the cut
    assert np.allclose(rest[:, 1, :2], model.vertices[up, :2]) and np.allclose(rest[:, 4, :2], model.vertices[lo, :2])
    moved = model.vertices.copy()
    inner = slice(1, -1)                                           # the rows share their end vertices, the corners
    moved[lo[inner], 1] -= 0.1                                     # the lower lip drops
    moved[up[inner], 0] += 0.02                                    # the upper lip shifts
    now = bands.vertices(moved)[:6 * len(up)].reshape(len(up), 6, 3)
    assert np.allclose(now[inner, :3, :2] - rest[inner, :3, :2], [0.02, 0.0])
    assert np.allclose(now[inner, 3:, :2] - rest[inner, 3:, :2], [0.0, -0.1])
    assert (rest[:, :, 2] < model.vertices[np.r_[up, lo], 2].min()).all()   # behind the lips


def test_the_cavity_follows_the_corners():
    from streamface.model.face import load_generic
    from streamface.render.cavity import BOWL_BACK, FollowingCavity
    model = load_generic()
    cavity = FollowingCavity(model, margin=None)                  # as built (the margin: test_target_mesh)
    rest = cavity.vertices(model.vertices).copy()
    r, l = (model.feature_points[POINT_INDEX[n]] for n in ("mouth_r_corner", "mouth_l_corner"))
    moved = model.vertices.copy()
    moved[r, :2] += (-0.05, 0.04)                                  # a smile on the right corner only
    moved[l, :2] += (0.05, 0.0)
    now = cavity.vertices(moved)
    u = (rest[:, 0] - model.vertices[r, 0]) / (model.vertices[l, 0] - model.vertices[r, 0])
    assert np.allclose(now[:, 0], rest[:, 0] + (-0.05 + 0.1 * u))  # across: corners onto corners
    middle = np.abs(u - 0.5) < 0.02
    assert np.allclose(now[middle, 1], rest[middle, 1], atol=0.003)    # the middle stays
    right = u < 0.01
    assert np.allclose(now[right, 1] - rest[right, 1], 0.04)           # the right side rises with its corner
    assert np.allclose(rest[:, 2], model.parts["mouth_cavity"].vertices[:, 2] - BOWL_BACK)


@needs_data
def test_an_opening_mouth_on_the_astronaut_shows_her_teeth_under_her_lip_and_dark_below():
    # photo-teeth and teeth: a band of lower teeth rises above the dropped lower lip;
    # lit-upper-teeth: the lit inside reaches down to it
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target
    seen = {}
    for mode in ("photo-teeth", "teeth", "lit-upper-teeth"):       # her bands alone; with a lit inside behind
        astro = load_target(D.DATA / "photos" / "astronaut.png", mouth=mode)
        synth = TargetRenderer(None, astro, samples=0)
        rest = synth.render(P.zeros()).astype(int)
        pts = astro.to_image.to_image(astro.model.vertices[astro.model.feature_points, :2])
        x = int(round(pts[POINT_INDEX["lip_upper_inner"], 0]))
        y_up, y_lo = (int(round(pts[POINT_INDEX[n], 1])) for n in ("lip_upper_inner", "lip_lower_inner"))
        # at rest the opening is the photo's own
        window = (slice(y_up - 1, y_lo + 2), slice(x - 15, x + 16))
        assert np.abs(rest[window] - astro.image[window].astype(int)).mean() < 6
        opened = synth.render(P.from_dict({"orbicularis_oris_vertical": 1.0})).astype(int)
        gray = cv2.cvtColor(opened.astype(np.uint8), cv2.COLOR_RGB2GRAY)[:, x - 3:x + 4].mean(axis=1)
        deformed = synth.deformer.apply(P.from_dict({"orbicularis_oris_vertical": 1.0}))
        lo_now = astro.to_image.to_image(deformed[astro.model.feature_points[POINT_INDEX["lip_lower_inner"]], None, :2])[0, 1]
        assert lo_now > y_lo + 6                                    # the lower lip dropped
        teeth = gray[y_up + 1:y_up + 4].mean()                     # just under the upper lip: her teeth
        inside = gray[y_lo + 1:y_lo + 4].mean()                    # under where her teeth end
        lower_teeth = gray[int(lo_now) - 3:int(lo_now) - 1].mean()  # just above the dropped lower lip
        assert teeth > 180, (mode, teeth)
        assert lower_teeth > 180 if mode != "lit-upper-teeth" else lower_teeth < 160, (mode, lower_teeth)
        seen[mode] = inside
    assert seen["photo-teeth"] < 80                                 # the dark bowl
    assert seen["photo-teeth"] + 20 < seen["teeth"] < 160, seen     # a lit inside, darker than teeth
    assert abs(seen["lit-upper-teeth"] - seen["teeth"]) < 3, seen   # the same inside either way


def test_the_lower_teeth_rise_above_the_lower_lip_as_it_drops():
    from streamface.model.face import load_generic
    from streamface.model.fitting import fit_neutral
    from streamface.model.teeth import LOWER_TEETH_FOLLOW, teeth_bands
    model = fit_neutral(load_generic(), MEAN_SHAPE)
    up, lo = (np.asarray(model.rows[n]) for n in ("lip_upper_inner", "lip_lower_inner"))
    model.vertices[up[1:-1], 1] += 0.06                            # an opening to hold teeth
    bands = teeth_bands(model, np.ones(len(up)), taper=0.0)       # all the photo's teeth are upper ones; an even lag
    c = len(up)
    rest = bands.vertices(model.vertices)[6 * c:].reshape(c, 2, 3)
    assert np.allclose(rest[:, 0, :2], model.vertices[lo, :2])     # at rest behind the lower lip, top on its edge
    height = rest[:, 0, 1] - rest[:, 1, 1]
    opening = model.vertices[up, 1] - model.vertices[lo, 1]
    assert np.allclose(height, 0.5 * opening) and (height[1:-1] > 0.03).all()     # half the upper teeth's
    tex = bands.texture_xy[6 * c:].reshape(c, 2, 2)                # upside down: the top shows the teeth's edge
    assert np.allclose(tex[:, 0], model.vertices[lo, :2]) and (tex[1:-1, 1, 1] > tex[1:-1, 0, 1]).all()
    moved = model.vertices.copy()
    moved[lo[1:-1], 1] -= 0.1
    now = bands.vertices(moved)[6 * c:].reshape(c, 2, 3)
    assert np.allclose(now[1:-1, 0, 1] - rest[1:-1, 0, 1], -0.1 * LOWER_TEETH_FOLLOW) and LOWER_TEETH_FOLLOW < 1   # the top lags the lip
    assert np.allclose(now[1:-1, 1, 1] - rest[1:-1, 1, 1], -0.1)                        # the bottom goes with it
    assert len(teeth_bands(model, np.ones(c), lower_teeth=0.0).part.triangles) == 8 * (c - 1)


def test_a_part_moved_with_the_wrong_vertex_count_is_refused():
    from streamface.model.face import load_generic
    from streamface.render.renderer import Renderer
    model = load_generic()
    r = Renderer(model, 64, 64)
    n = len(model.parts["mouth_cavity"].vertices)
    r.move_part("mouth_cavity", model.parts["mouth_cavity"].vertices + [0.0, 0.0, -0.01])
    with pytest.raises(ValueError, match="vertices"):
        r.move_part("mouth_cavity", np.zeros((n - 1, 3)))


def test_the_inner_lip_rows_are_smoothed_from_corner_to_corner():
    from streamface.vision.photo_mouth import smooth_rows
    xs = np.linspace(-HALF, HALF, 15)
    rows = np.c_[upper_inner(xs), lower_inner(xs)]
    # a smile's opening (a quartic through the corners) comes back as it was
    assert np.allclose(smooth_rows(xs, rows, 7), rows, atol=1e-9)
    # columns where a finder saw the lips meet (the lower row on the upper) beside the
    # open ones: the opening no longer drops to nothing from one column to the next
    jagged = rows.copy()
    jagged[[1, 2, 12, 13], 1] = jagged[[1, 2, 12, 13], 0]
    out = smooth_rows(xs, jagged, 7)
    gap = out[:, 0] - out[:, 1]
    assert np.allclose(out[[0, -1]], rows[[0, -1]])                  # the corners stay
    true = rows[:, 0] - rows[:, 1]
    assert (gap >= 0).all() and gap[1] > 0.2 * true[1] and gap[13] > 0.2 * true[13]
    assert np.abs(np.diff(gap)).max() < 0.5 * np.abs(np.diff(jagged[:, 0] - jagged[:, 1])).max()


def test_the_lower_teeth_are_left_out_only_where_asked():
    from streamface import target as T
    assert T.lower_teeth_share("teeth") == T.lower_teeth_share("drawn-teeth") == T.lower_teeth_share("photo-teeth")
    assert T.lower_teeth_share("teeth") == T.LOWER_TEETH > 0
    assert T.lower_teeth_share("lit-upper-teeth") == T.lower_teeth_share("upper-teeth") == 0
    assert set(T.LIT_INSIDE) <= set(T.MOUTH_MODES) and "lit-upper-teeth" in T.LIT_INSIDE


def test_the_lower_teeth_lag_can_taper_to_nothing_at_the_corners(monkeypatch):
    from streamface.model import teeth as T
    from streamface.model.face import load_generic
    from streamface.model.fitting import fit_neutral
    model = fit_neutral(load_generic(), MEAN_SHAPE)
    up = np.asarray(model.rows["lip_upper_inner"])
    model.vertices[up[1:-1], 1] += 0.06
    c = len(up)
    tops = {}
    for taper in (0.0, 1.0):
        monkeypatch.setattr(T, "LOWER_TEETH_TAPER", taper)
        tops[taper] = T.teeth_bands(model, np.ones(c)).follow[6 * c::2]            # each column's top
    assert np.allclose(tops[0.0], T.LOWER_TEETH_FOLLOW)                            # the same lag across
    assert np.isclose(tops[1.0][0], 1.0) and np.isclose(tops[1.0][-1], 1.0)        # none at the corners
    middle = tops[1.0][c // 2 - 1:c // 2 + 1].min()
    assert middle < 1.0 - 0.8 * (1.0 - T.LOWER_TEETH_FOLLOW)                       # most of it in the middle
    assert np.all(tops[1.0] >= tops[0.0] - 1e-12)
    monkeypatch.undo()
    assert T.LOWER_TEETH_TAPER == 1.0
    np.testing.assert_array_equal(T.teeth_bands(model, np.ones(c), taper=0.0).follow[6 * c::2], tops[0.0])


def test_the_upper_teeths_biting_edge_stays_as_the_upper_lip_rises_a_little():
    from streamface.model.face import load_generic
    from streamface.model.fitting import fit_neutral
    from streamface.model.teeth import teeth_bands
    model = fit_neutral(load_generic(), MEAN_SHAPE)
    up = np.asarray(model.rows["lip_upper_inner"])
    model.vertices[up[1:-1], 1] += 0.06                            # an opening to hold teeth
    c, mid = len(up), len(up) // 2
    held, before = teeth_bands(model, np.full(c, 0.7), upper_hold=0.03), teeth_bands(model, np.full(c, 0.7), upper_hold=0.0)
    rest = held.vertices(model.vertices)[:6 * c].reshape(c, 6, 3)
    np.testing.assert_array_equal(rest, before.vertices(model.vertices)[:6 * c].reshape(c, 6, 3))   # at rest the same
    for rise, edge in ((0.02, 0.0), (0.05, 0.02), (-0.02, -0.02)):   # within the hold, beyond it, and down
        moved = model.vertices.copy()
        moved[up[1:-1], 1] += rise
        now = held.vertices(moved)[:6 * c].reshape(c, 6, 3)
        old = before.vertices(moved)[:6 * c].reshape(c, 6, 3)
        assert np.isclose(now[mid, 2, 1] - rest[mid, 2, 1], edge)      # the middle's biting edge
        assert np.isclose(now[mid, 1, 1] - rest[mid, 1, 1], rise)      # the band's lip edge goes with the lip
        assert np.allclose(now[:, 3:], old[:, 3:])                      # the lower band as before
        assert np.allclose(old[mid, 2, 1] - rest[mid, 2, 1], rise)     # (before: the edge went with the lip)
    moved = model.vertices.copy()
    moved[up[1:-1], 1] += 0.02
    now = held.vertices(moved)[:6 * c].reshape(c, 6, 3)
    assert np.isclose(now[1, 2, 1] - rest[1, 2, 1], 0.02, atol=0.02 * 0.25)  # next to a corner: nearly all followed
