import numpy as np
import pytest

from streamface import expressions as E
from streamface.render.renderer import Renderer, View

BG = np.array([0.12, 0.13, 0.15]) * 255


def face_mask(img):
    return np.abs(img.astype(float) - BG).sum(axis=2) > 12


def eye_box(renderer, model, side):
    """Pixel box (rows, cols) around one eye opening in the renderer's front view."""
    ids = np.r_[model.rows[f"lid_upper_{side}"], model.rows[f"lid_lower_{side}"]]
    v = renderer.view
    xs = v.ox + v.scale * model.vertices[ids, 0]
    ys = v.oy - v.scale * model.vertices[ids, 1]
    return slice(int(ys.min()) - 2, int(ys.max()) + 3), slice(int(xs.min()) - 2, int(xs.max()) + 3)


def test_output_is_deterministic_rgb(renderer, deformer):
    v = deformer.apply(E.preset("happiness"))
    a = renderer.render(v)
    b = renderer.render(v)
    assert a.shape == (256, 256, 3) and a.dtype == np.uint8
    assert np.array_equal(a, b)


def test_face_fills_the_expected_region(renderer, model):
    img = renderer.render(model.vertices)
    m = face_mask(img)
    rows, cols = np.nonzero(m)
    assert 0.3 < m.mean() < 0.8
    assert rows.min() < 40 and rows.max() > 215          # forehead to chin
    assert abs((cols.min() + cols.max()) / 2 - 128) < 6   # centred
    assert not m[:4].any() and not m[-4:].any()          # margins stay background


def test_eye_region_changes_between_open_and_closed(renderer, model, deformer):
    open_img = renderer.render(model.vertices).astype(int)
    closed = renderer.render(deformer.apply(E.preset("blink"))).astype(int)
    for side in "rl":
        r, c = eye_box(renderer, model, side)
        # open: the dark iris shows; closed: the lid covers it, leaving the lash line
        dark_open = (open_img[r, c].sum(axis=2) < 200).sum()
        dark_closed = (closed[r, c].sum(axis=2) < 200).sum()
        assert dark_open > 2 * dark_closed + 10, (dark_open, dark_closed)
        assert np.abs(open_img[r, c] - closed[r, c]).mean() > 20
    mouth_rows = slice(150, 256)
    assert np.array_equal(open_img[mouth_rows], closed[mouth_rows]), "a blink leaves the mouth alone"


def test_open_mouth_shows_a_dark_interior(renderer, model, deformer):
    closed = renderer.render(model.vertices).astype(int).sum(axis=2)
    opened = renderer.render(deformer.apply(E.preset("mouth_open"))).astype(int).sum(axis=2)
    lower = slice(150, 256)
    dark = lambda img: (img[lower] < 120).sum()   # noqa: E731
    assert dark(opened) > dark(closed) + 300


def test_side_view_and_wireframe(renderer, model):
    front = renderer.render(model.vertices)
    side = renderer.render(model.vertices, view="side")
    wire = renderer.render(model.vertices, wireframe=True)
    assert face_mask(side).mean() < 0.6 * face_mask(front).mean()     # a profile is narrower
    assert face_mask(side).any()
    diff = np.abs(wire.astype(int) - front.astype(int)).sum(axis=2) > 30
    assert diff.mean() > 0.05


def test_textured_mode_uses_the_texture(model):
    r = Renderer(model, 128, 128)
    tex = np.zeros((64, 64, 3), np.uint8)
    tex[:, :32] = (255, 0, 0)
    tex[:, 32:] = (0, 0, 255)
    v = model.vertices
    uv = np.c_[(v[:, 0] - v[:, 0].min()) / np.ptp(v[:, 0]), (v[1:2, 1] * 0 + 0.5).repeat(len(v))]
    r.set_texture(tex, uv)
    img = r.render(v, mode="textured").astype(int)
    m = face_mask(img)
    left, right = img[:, :64][m[:, :64]], img[:, 64:][m[:, 64:]]
    assert left[:, 0].mean() > 150 and right[:, 2].mean() > 150   # image-left red, image-right blue
    with pytest.raises(ValueError):
        r.set_texture(tex, uv[:10])
    r.close()


def test_render_into_preallocated_output_and_any_size(model):
    r = Renderer(model, 200, 120)
    out = np.zeros((120, 200, 3), np.uint8)
    res = r.render(model.vertices, out=out)
    assert res is out and face_mask(out).any()
    with pytest.raises(ValueError):
        r.render(model.vertices, out=np.zeros((120, 200, 4), np.uint8))     # not where RGB would go
    with pytest.raises(ValueError):
        r.render(model.vertices, mode="cartoon")
    with pytest.raises(ValueError):
        r.render(model.vertices, mode="textured")       # no texture yet
    r.close()
    with pytest.raises(ValueError):
        Renderer(model, 0, 10)


def test_view_fit_keeps_the_model_inside():
    v = np.array([[-1.0, -2.0, 0.0], [1.0, 1.0, 0.5]])
    view = View.fit(v, 300, 200)
    px = view.ox + view.scale * v[:, 0]
    py = view.oy - view.scale * v[:, 1]
    assert (px >= 0).all() and (px <= 300).all() and (py >= 0).all() and (py <= 200).all()
    assert py[0] > py[1]       # model up is image up
