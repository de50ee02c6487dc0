"""A photo target's shut eyes: the photo's own eyes filled in with skin and a lash line."""
import numpy as np
import pytest

import shared_data as D
from streamface import params as P
from streamface.render.closed_lids import FADE_FROM, eye_mask, fade_weight, lash_line, shut_eye_image

needs_data = pytest.mark.skipif(not D.available(), reason="../shared/data is absent")
SKIN = np.array([200, 160, 140], np.uint8)


def drawn_eye(fitted_short: float = 0.0):
    """A skin-coloured 200x120 image with one eye (white sclera, dark iris) 100 px wide,
    and its fitted contour, the inner corner found `fitted_short` px inside the eye."""
    import cv2
    img = np.tile(SKIN, (120, 200, 1))
    cv2.ellipse(img, (100, 60), (50, 14), 0, 0, 360, (245, 245, 240), -1)
    cv2.circle(img, (100, 60), 12, (60, 40, 30), -1)
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    contour = np.c_[100 + 50 * np.cos(t), 60 + 14 * np.sin(t)]
    contour[:, 0] = np.minimum(contour[:, 0], 150 - fitted_short)
    return img, contour


def test_fade_weight_rises_from_fade_from_to_full_at_one():
    assert fade_weight(0.0) == 0.0 and fade_weight(FADE_FROM) == 0.0 and fade_weight(-1.0) == 0.0
    assert fade_weight(1.0) == 1.0 and fade_weight(2.0) == 1.0
    assert fade_weight(float("nan")) == 0.0
    w = [fade_weight(c) for c in np.linspace(FADE_FROM, 1.0, 11)]
    assert (np.diff(w) > 0).all()


def test_a_shut_eye_shows_skin_and_a_lash_line_not_the_eye():
    """Where the fitted corner falls 20 px short of the photo's, the sclera beyond it is
    filled in too (the astronaut's left eye kept a white wedge there); the skin away from
    the eye is the photo's."""
    img, contour = drawn_eye(fitted_short=20.0)
    eye_px = 200.0
    upper = contour[contour[:, 1] <= 60]
    line = lash_line(np.c_[upper[:, 0], -upper[:, 1]])          # lash_line works y up
    line[:, 1] *= -1
    out = shut_eye_image(img, [contour], [line], eye_px)
    eye = (slice(48, 73), slice(52, 149))
    diff = np.abs(out[eye].astype(int) - SKIN.astype(int)).max(axis=2)
    white = (out[eye].min(axis=2) > 230).mean()
    assert white == 0.0
    # skin but for a thin dark line: in each column at most the lash line's 3 px (and
    # its antialiased edges) differ much from the skin
    assert (diff > 40).sum(axis=0).max() <= 6
    assert out[eye].min() < 120                                  # the lash line is there
    assert np.array_equal(out[:, :20], img[:, :20]) and np.array_equal(out[:30, :], img[:30, :])


def test_the_mask_covers_the_eye_beyond_a_short_fitted_corner():
    img, contour = drawn_eye(fitted_short=20.0)
    mask = eye_mask(img, contour, 200.0)
    assert mask[60, 145] > 0 and mask[60, 55] > 0
    assert mask[5, 100] == 0 and mask[60, 190] == 0


@needs_data
@pytest.mark.parametrize("photo", ["astronaut.png", "obama.jpg"])
def test_shut_lids_draw_the_shut_eye_image_and_open_lids_are_unchanged(photo):
    """At channel 0 the render is the same with or without the shut-eye layer; at 1 the
    eyes are drawn as the shut-eye image (the photo's eyes filled in), not the photo's
    lids stretched over them."""
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    t = load_target(D.DATA / "photos" / photo)
    shut_p = P.zeros()
    shut_p[P.CHANNEL_INDEX["orbicularis_oculi_r"]] = shut_p[P.CHANNEL_INDEX["orbicularis_oculi_l"]] = 1.0
    images = []
    for shut_eyes in (True, False):             # one headless context at a time
        r = TargetRenderer(None, t, samples=0, shut_eyes=shut_eyes)
        images.append((r.render(P.zeros()).copy(), r.render(shut_p).astype(int)))
        want = r.shut_lids.image.astype(int) if shut_eyes else want
        r.renderer.close()
    (rest_on, shut), (rest_off, stretched) = images
    assert np.array_equal(rest_on, rest_off)
    for side in "rl":
        rows = np.r_[t.model.rows[f"lid_upper_{side}"], t.model.rows[f"lid_lower_{side}"]]
        xy = t.to_image.to_image(t.model.vertices[rows, :2])
        x0, y0 = np.floor(xy.min(axis=0)).astype(int) - 2
        x1, y1 = np.ceil(xy.max(axis=0)).astype(int) + 3
        box = (slice(y0, y1), slice(x0, x1))
        assert np.abs(shut[box] - want[box]).mean() < 4, side
        assert np.abs(stretched[box] - want[box]).mean() > 8, side


def test_lids_option_chooses_the_shut_eye_image_or_the_stretched_lids(tmp_path):
    """synth --lids: a blink row differs between shut (default) and stretched; a rest row
    renders the same either way."""
    import cv2
    from streamface import expressions as E
    from streamface.commands.synth import run_synth
    from streamface.io.params_csv import ParamsCsvWriter
    from streamface.samples import PHOTO

    rec = tmp_path / "p.csv"
    with ParamsCsvWriter(rec) as w:
        w.write(0, 0.0, True, P.zeros())
        w.write(1, 0.04, True, E.preset("blink"))
    frames = {}
    for lids in ("shut", "stretched"):
        out = tmp_path / lids
        out.mkdir()
        run_synth(rec, f"{out}/", PHOTO, size=(256, 256), lids=lids, pose=False)
        frames[lids] = [cv2.imread(str(p)).astype(int) for p in sorted(out.glob("*.png"))]
    rest = np.abs(frames["shut"][0] - frames["stretched"][0])
    blink = np.abs(frames["shut"][1] - frames["stretched"][1])
    assert rest.max() == 0
    # the two ways differ where the eyes shut (46 pixels on the sample photo since its brows
    # are fitted below her fringe, which leaves her model's stretched lids more room; 65 before)
    assert (blink.max(axis=2) > 40).sum() > 35
    shut = np.abs(frames["shut"][1] - frames["shut"][0]).max(axis=2) > 40
    assert shut.sum() > 50                                            # and the shut image changes her eyes


def test_the_lash_line_covers_its_width_and_a_thin_one_comes_out_fainter():
    from streamface.render.closed_lids import lash_cover
    line = np.array([[10.0, 20.3], [90.0, 20.3]])
    for width in (3.0, 2.0, 0.5):
        cover = lash_cover((40, 100), line, width)
        col = cover[:, 50]
        assert abs(col.sum() - width) < 0.15 and col.max() <= min(width, 1.0) + 1e-6
        assert cover[:, :7].sum() == 0 and cover[:12].sum() == 0 and cover[29:].sum() == 0


def test_a_small_photos_lash_line_is_drawn_at_least_lash_min_px_wide():
    """At 66 px between the eyes LASH_WIDTH is under a pixel: the lit style draws the
    line LASH_MIN_PX wide (dark), the flat style as thin and faint as before."""
    from streamface.render.closed_lids import LASH_MIN_PX, LASH_WIDTH
    img, contour = drawn_eye()
    line = np.array([[55.0, 62.0], [145.0, 62.0]])
    eye_px = 66.0
    assert LASH_WIDTH * eye_px < 1.0 < LASH_MIN_PX
    darkness = []
    for style in ("lit", "flat"):
        out = shut_eye_image(img, [contour], [line], eye_px, style=style).astype(float)
        darkness.append((SKIN.mean() - out[52:72, 80:120].mean(axis=2)).clip(0).sum(axis=0).mean())
    assert darkness[0] > 2.0 * darkness[1]
    with pytest.raises(ValueError, match="style must be one of"):
        shut_eye_image(img, [contour], [line], eye_px, style="bold")


@needs_data
def test_a_raised_brow_does_not_show_twice_as_the_eyes_shut():
    """Brows raised, eyes shut: above the eyes the render is the brows-raised render with
    the eyes open (the shut-eye image moves with the brow); looked up where the skin is
    drawn (c919dfc) the photo's brow showed again where it was, under the raised one."""
    from streamface.render.closed_lids import ShutLids
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    t = load_target(D.DATA / "photos" / "obama.jpg")
    raised = P.zeros()
    for ch in ("frontalis_inner_r", "frontalis_inner_l", "frontalis_major_r", "frontalis_major_l"):
        raised[P.CHANNEL_INDEX[ch]] = 1.0
    shut = raised.copy()
    shut[P.CHANNEL_INDEX["orbicularis_oculi_r"]] = shut[P.CHANNEL_INDEX["orbicularis_oculi_l"]] = 1.0
    r = TargetRenderer(None, t, samples=0)
    brows = t.to_image.to_image(t.model.vertices[np.r_[t.model.rows["brow_r"], t.model.rows["brow_l"]], :2])
    lids = t.to_image.to_image(t.model.vertices[t.model.rows["lid_upper_r"], :2])
    x0, x1 = np.floor(brows[:, 0].min()).astype(int), np.ceil(brows[:, 0].max()).astype(int)
    y0 = int(brows[:, 1].min() - 0.15 * t.to_image.scale)
    y1 = int(lids[:, 1].min() - 0.04 * t.to_image.scale)              # above the upper lids
    box = (slice(y0, y1), slice(x0, x1))
    diff = {}
    for lookup in ("eyes", "drawn"):
        r.shut_lids = ShutLids(t, r.deformer, lookup=lookup)
        diff[lookup] = np.abs(r.render(shut)[box].astype(int) - r.render(raised)[box].astype(int)).mean()
    r.renderer.close()
    assert diff["eyes"] < 6.0 and diff["drawn"] > 2.5 * diff["eyes"], diff      # 4.2 and 12.5
    with pytest.raises(ValueError, match="lookup must be one of"):
        ShutLids(t, r.deformer, lookup="nowhere")


@needs_data
def test_no_crack_between_shut_lids_shows_the_photos_eye(monkeypatch):
    """obama.jpg with both eyes shut and the shut-eye image a flat green: no pixel
    inside the green shows anything else. Where the shut lids fold the skin mesh leaves
    pixel-wide cracks; the eyeballs behind them are drawn fading to the shut-eye image
    too, and drawn without that (the photo's eye in the cracks) some do show. Before the
    lids meet (channel 0.8) the eyeballs are drawn as before."""
    from streamface.render import closed_lids
    from streamface.render.shut_layer import ShutLayer
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    green = np.array([0, 255, 0], np.uint8)
    monkeypatch.setattr(closed_lids, "shut_eye_image", lambda image, *a, **k: np.zeros_like(image) + green)
    t = load_target(D.DATA / "photos" / "obama.jpg")
    shut_p = P.zeros()
    shut_p[P.CHANNEL_INDEX["orbicularis_oculi_r"]] = shut_p[P.CHANNEL_INDEX["orbicularis_oculi_l"]] = 1.0
    r = TargetRenderer(None, t, samples=0)
    try:
        cracks, closing = [], []
        for eyeballs in (("eyeball_r", "eyeball_l"), ()):
            r.renderer.layers.remove(r._shut_layer)
            r._shut_layer.release()
            r._shut_layer = ShutLayer(r.renderer, r.shut_lids.image, r.shut_lids.triangles, eyeballs)
            r.renderer.layers.append(r._shut_layer)
            img = r.render(shut_p).astype(int)
            n = 0
            for side in "rl":                  # the fitted opening's box, as drawn at rest
                rows = np.r_[t.model.rows[f"lid_upper_{side}"], t.model.rows[f"lid_lower_{side}"]]
                xy = t.to_image.to_image(t.model.vertices[rows, :2])
                (x0, y0), (x1, y1) = np.floor(xy.min(axis=0)).astype(int), np.ceil(xy.max(axis=0)).astype(int)
                n += int((np.abs(img[y0:y1 + 1, x0:x1 + 1] - green).max(axis=2) >= 8).sum())
            cracks.append(n)
            closing.append(r.render(0.8 * shut_p).copy())
        assert cracks[0] == 0 and cracks[1] > 0, cracks
        assert np.array_equal(*closing)
    finally:
        r.renderer.close()


@needs_data
def test_a_closing_eye_shows_one_lash_line_until_a_late_fade_from():
    """obama.jpg at the eyelid channel 0.65: with the shut image from LATE_FADE_FROM the
    drawn eye is its own lowered lids alone (the render equals the one without the
    shut-eye image), where from FADE_FROM (the default) the shut image's lash line, drawn
    where the shut lids rest 9 px below the lowered lids' slit, fades in under it; at 0.9
    it shows in both."""
    from streamface.render.closed_lids import LATE_FADE_FROM
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    t = load_target(D.DATA / "photos" / "obama.jpg")
    assert FADE_FROM < 0.65 < LATE_FADE_FROM
    eyes = t.to_image.to_image(t.model.vertices[np.r_[t.model.rows["lid_upper_r"], t.model.rows["lid_lower_r"]], :2])
    pad = 0.05 * t.to_image.scale
    box = (slice(int(eyes[:, 1].min() - pad), int(eyes[:, 1].max() + pad)),
           slice(int(eyes[:, 0].min() - pad), int(eyes[:, 0].max() + pad)))
    drawn = {}
    for name, kw in (("now", {"shut_fade_from": LATE_FADE_FROM}), ("before", {}), ("none", {"shut_eyes": False})):
        r = TargetRenderer(None, t, samples=0, **kw)
        drawn[name] = [r.render(P.from_dict({"orbicularis_oculi_r": c}))[box].astype(int) for c in (0.65, 0.9)]
        r.renderer.close()
    assert np.array_equal(drawn["now"][0], drawn["none"][0])
    assert np.abs(drawn["before"][0] - drawn["none"][0]).max() > 20          # a fifth of the way in: 39
    assert np.abs(drawn["now"][1] - drawn["none"][1]).max() > 40


def test_the_whole_mask_takes_the_photos_inner_corner_beyond_a_short_fitted_one():
    """The astronaut's left eye: fitted short of the photo's inner corner, the caruncle
    beyond the BOX_REACH box stayed a dark spot beside the shut lash line ("touching",
    the way before); "whole" reaches toward the nose (here +x) and fills it."""
    import cv2
    from streamface.render.closed_lids import BOX_REACH, WHOLE_REACH
    eye_px = 100.0
    img = np.tile(SKIN, (120, 260, 1))
    cv2.ellipse(img, (100, 60), (30, 9), 0, 0, 360, (245, 245, 240), -1)
    cv2.circle(img, (133, 60), 3, (120, 60, 60), -1)                   # the caruncle, past x 130
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    contour = np.c_[100 + 30 * np.cos(t), 60 + 9 * np.sin(t)]
    contour[:, 0] = np.minimum(contour[:, 0], 120.0)                   # fitted 10 px short
    assert 120 + BOX_REACH[0] * eye_px < 135 < 120 + WHOLE_REACH * eye_px
    before = eye_mask(img, contour, eye_px, "touching", nose_x=250.0)
    after = eye_mask(img, contour, eye_px, "whole", nose_x=250.0)
    assert before[60, 135] == 0 and after[60, 135] > 0
    assert after[60, 20] == 0 and after[5, 100] == 0
    line = np.c_[np.linspace(70, 120, 10), np.full(10, 62.0)]
    for way, dark in (("touching", True), ("whole", False)):
        out = shut_eye_image(img, [contour, contour + [140, 0]], [line, line + [140, 0]], eye_px, mask=way)
        assert (out[58:63, 131:136].astype(int).sum(axis=2).min() < 400) == dark


def test_fill_holes_fills_what_the_mask_encloses_only():
    from streamface.render.closed_lids import fill_holes
    m = np.zeros((20, 20), np.uint8)
    m[5:15, 5:15] = 255
    m[9, 9] = 0                       # enclosed
    m[5, 12] = 0                      # on the edge: open to the outside
    out = fill_holes(m)
    assert out[9, 9] == 255 and out[5, 12] == 0 and out[0, 0] == 0 and (out >= m).all()
