"""A head's teeth drawn behind a photo target's opening and its cavity lit as a mouth's
inside (`model.mouth_inside`, the "teeth" mouth mode of `target`)."""
import cv2
import numpy as np
import pytest

import shared_data as D
from streamface import params as P
from streamface.points import POINT_INDEX
from streamface.vision.shape import MEAN_SHAPE

needs_data = pytest.mark.skipif(not D.available(), reason="no ../shared/data")


def fitted():
    from streamface.model.face import load_generic
    from streamface.model.fitting import fit_neutral
    return fit_neutral(load_generic(), MEAN_SHAPE)


def test_the_drawn_teeth_hang_from_their_edge_behind_the_photos_bands_and_the_skin():
    from streamface.model.mouth_inside import ARCH_HALF_WIDTH, TEETH_HEIGHT, drawn_teeth
    from streamface.model.teeth import LOWER_TEETH_BACK, bands_depth
    model = fitted()
    up = np.asarray(model.rows["lip_upper_inner"])
    edge = model.vertices[up, 1] - 0.04 - 0.02 * np.linspace(-1, 1, len(up)) ** 2
    part = drawn_teeth(model, edge)
    v = part.vertices
    order = np.argsort(model.vertices[up, 0])
    at_edge = np.interp(v[:, 0], model.vertices[up, 0][order], edge[order])
    assert np.all(v[:, 1] >= at_edge - 1e-9) and np.isclose((v[:, 1] - at_edge).max(), TEETH_HEIGHT)
    width = np.ptp(model.vertices[up, 0])
    assert np.isclose(np.ptp(v[:, 0]), 2 * ARCH_HALF_WIDTH * width)
    assert (v[:, 2] < bands_depth(model) - LOWER_TEETH_BACK).all()  # behind the photo's bands
    near = np.linalg.norm(v[:, None, :2] - model.vertices[None, :, :2], axis=2) < 0.03
    skin_z = np.where(near, model.vertices[None, :, 2], np.inf).min(axis=1)
    assert (v[:, 2] < skin_z).all()                                 # and the skin in front
    middle = np.abs(v[:, 0] - v[:, 0].mean()) < 0.3 * width
    assert v[middle, 2].min() > v[~middle, 2].min()                 # the arch curves back at its ends
    lum = part.colors @ [0.299, 0.587, 0.114]
    assert lum[middle].max() > 0.8 and lum[~middle].min() < 0.5     # lit in front, shaded at the back


def test_the_inside_is_a_darkened_lip_colour_lightest_at_the_tongue():
    from streamface.model.face import load_generic
    from streamface.model.mouth_inside import BACK, TONGUE, inside_colours, lit_factor
    bowl = load_generic().parts["mouth_cavity"]
    lip = np.array([0.7, 0.4, 0.4])
    c = inside_colours(bowl, lip)
    v = bowl.vertices
    assert c.shape == v.shape and (c >= 0).all() and (c <= 1).all()
    shown = c * lit_factor(v, bowl.triangles)[:, None]              # as the lit program draws it
    share = shown / lip
    assert np.allclose(share, share[:, :1], atol=1e-3)              # the lip's colour, darkened
    assert share.min() >= BACK - 1e-3 and share.max() <= TONGUE + 1e-3
    lum = shown @ [0.299, 0.587, 0.114]
    low_middle = (v[:, 1] < np.quantile(v[:, 1], 0.3)) & (np.abs(v[:, 0]) < 0.1)
    top = v[:, 1] > np.quantile(v[:, 1], 0.8)
    assert lum[low_middle].mean() > 1.5 * lum[top].mean()


def opening_column(target, params):
    """A photo target drawn with params: the grey mean of 5 columns at the mouth's middle between
    its inner lips (top to bottom), and the inner lips' (x, y) image pixels."""
    from streamface.render.target_renderer import TargetRenderer
    synth = TargetRenderer(None, target, samples=0)
    img = cv2.cvtColor(synth.render(params), cv2.COLOR_RGB2GRAY).astype(float)
    deformed = synth.deformer.apply(params)
    fp = target.model.feature_points
    up, lo = (target.to_image.to_image(deformed[fp[POINT_INDEX[n]], None, :2])[0]
              for n in ("lip_upper_inner", "lip_lower_inner"))
    x = int(round(up[0]))
    return img[int(np.ceil(up[1])) + 1:int(lo[1]) - 1, x - 2:x + 3].mean(axis=1), up, lo


@needs_data
def test_a_closed_mouth_photo_opens_onto_teeth_and_a_lit_inside():
    from streamface.target import load_target
    photo = D.DATA / "photos" / "franck_neutral.png"              # lips closed: no teeth of its own
    params = P.from_dict({"orbicularis_oris_vertical": 1.0})
    shown = {}
    for mode in ("drawn-teeth", "photo-teeth"):
        target = load_target(photo, mouth=mode)
        assert target.teeth is None and ("drawn_teeth" in target.model.parts) == (mode == "drawn-teeth")
        shown[mode], up, lo = opening_column(target, params)
        assert lo[1] - up[1] > 6                                   # open, in pixels
    assert shown["drawn-teeth"][:2].mean() > 150                    # the upper teeth under the lip
    assert shown["photo-teeth"].max() < 60                          # before: a dark hole
    inside = shown["drawn-teeth"][-6:].mean()                       # then a lit inside down to the lip
    assert 1.8 * shown["photo-teeth"][-6:].mean() < inside < 150, shown


@needs_data
def test_a_photo_with_its_own_teeth_keeps_them_over_a_lit_inside():
    from streamface.model.face import load_generic
    from streamface.target import load_target
    astro = load_target(D.DATA / "photos" / "astronaut.png")
    assert astro.teeth is not None and "drawn_teeth" not in astro.model.parts
    drawn = load_target(D.DATA / "photos" / "astronaut.png", mouth="drawn-teeth")
    assert "drawn_teeth" not in drawn.model.parts                   # her own teeth: none drawn
    closed = load_target(D.DATA / "photos" / "franck_neutral.png")  # the default draws none either
    assert "drawn_teeth" not in closed.model.parts and closed.model.parts["mouth_cavity"].colors.mean() > 0.1
    before = load_target(D.DATA / "photos" / "astronaut.png", mouth="photo-teeth")
    assert np.array_equal(before.model.parts["mouth_cavity"].colors, load_generic().parts["mouth_cavity"].colors)
    assert astro.model.parts["mouth_cavity"].colors.mean() > 1.5 * before.model.parts["mouth_cavity"].colors.mean()


def test_the_tongue_lies_under_the_rest_lower_lip_where_an_opening_uncovers_it():
    from streamface.model.mouth_inside import BACK, TONGUE, TONGUE_RAMP, inside_colours, lit_factor
    model = fitted()
    bowl = model.parts["mouth_cavity"]
    lip = np.array([0.7, 0.4, 0.4])
    lower = model.vertices[model.rows["lip_lower_inner"], :2]
    v = bowl.vertices
    share = {at: (inside_colours(bowl, lip, lower, at=at) * lit_factor(v, bowl.triangles)[:, None])[:, 0] / lip[0]
             for at in ("opening", "bowl")}
    middle = np.abs(v[:, 0] - lower[:, 0].mean()) < 0.05
    rest_lip = lower[np.argmin(np.abs(lower[:, 0] - lower[:, 0].mean())), 1]
    uncovered = middle & (v[:, 1] < rest_lip - TONGUE_RAMP) & (v[:, 1] > rest_lip - 0.25)   # a wide opening's
    above = middle & (v[:, 1] > rest_lip + 0.01)
    assert uncovered.any() and above.any()
    assert share["opening"][uncovered].min() > 0.9 * TONGUE       # the tongue where the lower lip drops
    assert np.allclose(share["opening"][above], BACK, atol=1e-3)  # the back dark above the rest lip
    assert share["bowl"][uncovered].mean() < 0.7 * share["opening"][uncovered].mean()   # before: darker
    assert np.allclose(inside_colours(bowl, lip, lower, at="bowl"), inside_colours(bowl, lip))
    with pytest.raises(ValueError):
        inside_colours(bowl, lip, lower, at="palate")


@needs_data
def test_an_opening_photo_mouth_shows_its_tongue_above_the_lower_lip_the_back_as_before():
    from streamface.target import load_target
    params = P.from_dict({"orbicularis_oris_vertical": 1.0})
    cols = {}
    for at in ("opening", "bowl"):
        cols[at] = opening_column(load_target(D.DATA / "photos" / "franck_neutral.png", tongue_at=at), params)[0]
    n = len(cols["bowl"])
    assert n > 6
    low, high = slice(n - n // 3, n), slice(0, n // 4)
    assert cols["opening"][low].mean() > 1.3 * cols["bowl"][low].mean()        # the tongue shows
    assert abs(cols["opening"][high].mean() - cols["bowl"][high].mean()) < 5    # the back above it as before
