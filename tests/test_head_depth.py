"""A posed photo target drawn at a real head's depth (render.head_depth)."""
import numpy as np
import pytest

import shared_data as D
from streamface import params as P
from streamface.model.face import load_generic
from streamface.points import POINT_INDEX
from streamface.render.head_depth import HeadDepth, real_depth

needs_data = pytest.mark.skipif(not D.available(), reason="../shared/data is absent")


def test_the_profile_passes_its_knots_and_falls_away_to_the_sides():
    from streamface.render.head_depth import MIDLINE, NOSE, SIDE_FLOOR
    for y, z in MIDLINE:
        nose = dict(NOSE).get(y, 0.0) if y <= 0.15 else 0.0
        assert np.isclose(real_depth(np.array([[0.0, y]]))[0], z + nose) or not -0.58 <= y <= 0.15
    ys = np.linspace(-1.4, 0.7, 30)
    for x0, x1 in ((0.0, 0.3), (0.3, 0.6), (0.6, 0.9)):
        assert np.all(real_depth(np.c_[np.full(30, x1), ys]) < real_depth(np.c_[np.full(30, x0), ys]))
    assert real_depth(np.array([[3.0, 0.0]]))[0] == SIDE_FLOOR
    assert np.isclose(real_depth(np.array([[0.5, 0.0]]))[0], 0.0, atol=1e-6)     # the outer eye corners


def test_the_map_is_a_heads_shape_where_the_generic_model_is_flat():
    """The facts the drawn head is for: the lips well in front of the mouth's corners
    (the generic model's lips stood 0.05 in front of its corners), the
    nose tip about half an eye distance in front of the eyes, the brows and the chin
    in front of the outer eye corners."""
    at = lambda x, y: float(real_depth(np.array([[x, y]]))[0])            # noqa: E731
    lips, corner = at(0.0, -0.74), 0.5 * (at(-0.3, -0.78) + at(0.3, -0.78))
    assert lips - corner > 0.1 and lips > 0.25
    assert 0.4 < at(0.0, -0.42) < 0.7
    assert at(-0.45, 0.27) > 0.05 and at(0.45, 0.27) > 0.05
    assert at(0.0, -1.3) > 0.05
    g = load_generic()
    fp = lambda n: g.vertices[g.feature_points[POINT_INDEX[n]]]           # noqa: E731
    assert fp("lip_upper_outer")[2] - fp("mouth_r_corner")[2] < 0.1       # the model's own: flat


@needs_data
def test_the_drawn_skin_lies_on_the_real_head_and_the_parts_keep_their_place_behind_it():
    from streamface.target import load_target

    target = load_target(D.DATA / "photos" / "astronaut.png")
    model = target.model
    depth = HeadDepth(model)
    drawn = depth.skin(model.vertices, np.empty_like(model.vertices))
    assert np.allclose(drawn[:, :2], model.vertices[:, :2])
    eyes = [model.feature_points[POINT_INDEX[n]] for n in ("eye_r_outer", "eye_l_outer")]
    assert np.isclose(drawn[eyes, 2].mean(), model.vertices[eyes, 2].mean())   # the eyes' depth is the model's
    fp = lambda n: drawn[model.feature_points[POINT_INDEX[n]]]            # noqa: E731
    assert fp("lip_upper_outer")[2] - fp("mouth_r_corner")[2] > 0.1
    # an eyeball behind the lids stays behind them: its front against the skin at the eye's centre
    for side in ("r", "l"):
        ball = depth.part(f"eyeball_{side}", model.parts[f"eyeball_{side}"].vertices)
        rest = model.parts[f"eyeball_{side}"].vertices
        centre = rest[:, :2].mean(axis=0)
        skin = np.argsort(np.linalg.norm(model.vertices[:, :2] - centre, axis=1))[:3]
        gap_rest = model.vertices[skin, 2].mean() - rest[:, 2].max()
        gap_drawn = drawn[skin, 2].mean() - ball[:, 2].max()
        assert abs(gap_drawn - gap_rest) < 0.03


@needs_data
def test_a_still_target_is_drawn_as_before_and_a_nod_moves_its_lips_as_a_heads():
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    target = load_target(D.DATA / "photos" / "astronaut.png")
    real = TargetRenderer((256, 256), target, samples=0)
    plain = TargetRenderer((256, 256), target, samples=0, head_depth="relief")
    prm = P.zeros()
    prm[P.CHANNEL_INDEX["orbicularis_oris_vertical"]] = 0.6
    a, b = real.render(prm).copy(), plain.render(prm).copy()
    assert (np.abs(a.astype(int) - b).max(axis=2) > 8).mean() < 1e-3      # unposed: the same image
    # nodded, the lips move against the corners as a real head's, in front of them
    fp = lambda n: target.model.feature_points[POINT_INDEX[n]]             # noqa: E731
    lip, corner = fp("lip_upper_outer"), fp("mouth_r_corner")
    pose = np.r_[0, 10.0, 0, 0, 0, 1]

    def lift(r, verts):
        m, _ = r.head.frame(verts, pose)
        y = verts @ m[1, :3] + m[1, 3]
        return (y[lip] - y[corner]) - (verts[lip, 1] - verts[corner, 1])

    v = target.model.vertices
    assert abs(lift(real, real.depth.skin(v, np.empty_like(v)))) > 1.3 * abs(lift(plain, v))
    with pytest.raises(ValueError, match="head_depth"):
        TargetRenderer((64, 64), target, samples=0, head_depth="deep")


@needs_data
def test_a_bowl_that_does_not_follow_the_lips_is_drawn_at_depth_once():
    """The squeezed mouth's static bowl moves with the skin around it, as the eyeballs do
    (it stayed at the model's depth, 0.1-0.2 behind the drawn lips, and showed as a dark
    wedge beside the teeth of a turned head); a following bowl is moved each frame."""
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    def drawn(renderer, name):
        return np.frombuffer(renderer.renderer._parts[name][3].read(), np.float32).reshape(-1, 3)

    squeezed = TargetRenderer((64, 64), load_target(D.DATA / "photos" / "astronaut.png", mouth="squeezed"),
                              samples=0)
    rest = squeezed.target.model.parts["mouth_cavity"].vertices
    expect = squeezed.depth.part("mouth_cavity", rest)
    assert np.allclose(drawn(squeezed, "mouth_cavity"), expect, atol=1e-6)
    forward = expect[:, 2] - rest[:, 2]                                 # moved toward the drawn lips
    assert forward.min() > 0.01 and forward.mean() > 0.05
    plain = TargetRenderer((64, 64), squeezed.target, samples=0, head_depth="relief")
    assert np.allclose(drawn(plain, "mouth_cavity"), rest, atol=1e-6)
    following = TargetRenderer((64, 64), load_target(D.DATA / "photos" / "astronaut.png"), samples=0)
    following.render(P.zeros())
    bowl = following.cavity.vertices(following.deformer.apply(P.zeros()))
    assert np.allclose(drawn(following, "mouth_cavity"), following.depth.part("mouth_cavity", bowl), atol=1e-5)


def test_a_wide_face_falls_away_over_its_own_width():
    """Read across the photo's own face (`ACROSS` "photo"), a face fitted wider than the
    generic one is drawn deeper at its sides and as before on its midline and in the
    mouth's area ("photo-mouth": there too); read across the generic face ("generic",
    the way before) every face's sides get the generic's depth, however wide. Each way
    turns with its own relief. (The jaw outline off: "generic" never has it, and its
    smoothing reaches the corners of so wide a mouth, 0.01 eye distances.)"""
    from dataclasses import replace

    from streamface.render.head_depth import DRAWN_RELIEF, GENERIC_RELIEF, MIDLINE_RELIEF, mouth_share

    g = load_generic()
    wide = replace(g, vertices=g.vertices * [1.12, 1.0, 1.0], generic=g)
    own, mouth, before = (HeadDepth(wide, a, jaw_outline=False) for a in ("photo", "photo-mouth", "generic"))
    as_generic = HeadDepth(replace(g, generic=g), jaw_outline=False)
    assert np.array_equal(HeadDepth(wide, "generic").offset, before.offset)   # "generic": never the jaw outline
    outline = np.asarray(g.rows["outline"])
    side = outline[(np.abs(g.vertices[outline, 0]) > 0.6) & (g.vertices[outline, 1] > -0.4)]
    mid = np.flatnonzero((np.abs(g.vertices[:, 0]) < 0.02) & (np.abs(g.vertices[:, 1]) < 1.0))
    corners = [g.feature_points[POINT_INDEX[n]] for n in ("mouth_r_corner", "mouth_l_corner")]
    assert len(side) > 4 and len(mid) > 4
    assert np.allclose(before.offset, as_generic.offset)
    assert np.allclose(HeadDepth(replace(g, generic=g), jaw_outline=False).offset, as_generic.offset, atol=1e-9)
    for d in (own.offset - before.offset, mouth.offset - before.offset):   # both hold the eyes' depth
        assert np.ptp(d[mid]) < 0.02
        assert d[side].mean() - d[mid].mean() < -0.1
    assert np.all(mouth_share(g.vertices[corners, :2]) == 1.0)
    d, dm = own.offset - before.offset, mouth.offset - before.offset
    assert np.allclose(d[corners], d[mid].mean(), atol=1e-6)            # the mouth's corners as before
    assert np.all(dm[corners] - dm[mid].mean() < -0.01)                 # ... or further back, wide
    assert (own.relief, mouth.relief, before.relief) == (MIDLINE_RELIEF[0], MIDLINE_RELIEF[0], GENERIC_RELIEF)
    assert (HeadDepth(wide).relief, HeadDepth(wide, "generic").pitch_relief) == (DRAWN_RELIEF, MIDLINE_RELIEF[1])
    with pytest.raises(ValueError, match="across"):
        HeadDepth(g, "sideways")


def test_the_sides_fall_from_the_outline_below_the_eyes_and_from_a_fixed_width_above():
    from streamface.render.head_depth import SIDE_BAND, SIDE_FROM, side_from
    ys = np.linspace(0.7, -1.3, 41)
    half = np.where(ys < -0.6, 0.8 - 0.9 * (-0.6 - ys), 0.8)          # a jaw narrowing to the chin
    outline = np.r_[np.c_[-half, ys], np.c_[half, ys]]
    at = np.array([[0.3, 0.4], [-0.3, 0.2], [0.3, -0.9], [-0.3, -0.9], [0.1, -1.25]])
    start = side_from(at, outline)
    assert np.allclose(start[:2], SIDE_FROM)                             # above the eye line: as before
    jaw = 0.8 - 0.9 * 0.3
    assert np.allclose(start[2:4], jaw - SIDE_BAND)                      # both sides alike
    assert start[4] == 0.0                                               # never inside the midline
    assert np.all(real_depth(at, start) <= real_depth(at) + 1e-12)       # a narrow jaw only falls further


@needs_data
def test_a_turned_jaw_does_not_stand_out_of_its_outline():
    """Along the face's outline below the eyes the drawn depth changes smoothly (the jaw's
    outline below the mouth stood 0.4-0.5 eye distances ahead of the cheek's just above
    it, which a turn drew as a step in the far cheek's edge); jaw_outline=False keeps it."""
    from streamface.target import load_target

    for photo in ("astronaut.png", "obama.jpg"):
        model = load_target(D.DATA / "photos" / photo).model
        loop = np.asarray(model.rows["outline"])
        steps = {}
        for on in (True, False):
            z = model.vertices[loop, 2] + HeadDepth(model, jaw_outline=on).offset[loop]
            low = model.vertices[loop, 1] < -0.3
            dz = np.abs(np.diff(np.r_[z, z[:1]]))[low & np.roll(low, -1)]
            steps[on] = dz.max()
        assert steps[True] < 0.25 < steps[False], (photo, steps)


def test_smoothing_a_band_evens_a_step_and_leaves_the_rest():
    from streamface.render.head_depth import smooth_band
    # a strip of 2 x 6 vertices, a step in depth at its middle
    xs = np.arange(6.0)
    tris = np.array([(i, i + 1, i + 6) for i in range(5)] + [(i + 1, i + 7, i + 6) for i in range(5)])
    z = np.r_[np.where(xs < 3, 0.0, -1.0)] * np.ones((2, 1))
    z = z.ravel()
    w = np.ones(12)
    out = smooth_band(z, tris, w * 0.5, 10)
    jumps = np.abs(np.diff(out[:6]))
    assert jumps.max() < 0.5 < np.abs(np.diff(z[:6])).max()                # the step spread out
    assert np.allclose(smooth_band(z, tris, 0.0 * w, 10), z)              # weight 0: untouched
    assert np.allclose(smooth_band(np.full(12, 0.3), tris, w, 10), 0.3)   # a flat depth stays flat


@needs_data
def test_a_turned_nodded_jaw_does_not_fold_edge_on():
    """Turned 18 degrees and nodded 14 (cap12-astronaut frame 580) the near jaw's band
    next to the outline folded nearly edge-on (a crease against the photo around it):
    the skin triangles touching the outline on the near side keep a fair share of their
    width with jaw_smooth, and not without."""
    from streamface.render.posed import depth_slant, head_matrix, photo_roll
    from streamface.target import load_target

    target = load_target(D.DATA / "photos" / "astronaut.png")
    model = target.model
    loop = np.asarray(model.rows["outline"])
    tris = model.triangles[np.isin(model.triangles, loop).any(1)]
    rest = model.vertices[:, :2]
    e1, e2 = rest[tris[:, 1]] - rest[tris[:, 0]], rest[tris[:, 2]] - rest[tris[:, 0]]
    inv = np.linalg.inv(np.stack([e1, e2], -1))
    near = rest[tris].mean(1)[:, 0] < 0                                   # yaw > 0 brings x < 0 nearer
    least = {}
    for smooth in (True, False):
        depth = HeadDepth(model, jaw_smooth=smooth)
        v = depth.skin(model.vertices, np.empty_like(model.vertices))
        m = head_matrix(np.array([18.0, 14.0, 0.0, 0.0, 0.0, 1.0]), None, depth.relief,
                        photo_roll=photo_roll(target), slant=depth_slant(v), pitch_relief=depth.pitch_relief)
        p = (v @ m[:3, :3].T + m[:3, 3])[:, :2]
        g1, g2 = p[tris[:, 1]] - p[tris[:, 0]], p[tris[:, 2]] - p[tris[:, 0]]
        s = np.linalg.svd(np.stack([g1, g2], -1) @ inv, compute_uv=False)
        least[smooth] = np.sort(s[near, 1])[:3].mean()                    # the three most squeezed
    assert least[False] < 0.1 < least[True], least


def test_the_mouths_corners_fall_further_behind_the_lips_and_nothing_else_moves():
    """`corner_fall` deepens the mouth's corners against the lips (a nod of a still photo
    read as its corners dropping: MediaPipe takes a nod back out with the lips further in
    front of the corners than the profile drew them), and leaves the midline, the eyes,
    the brows and the chin where they were; 0 is the way before."""
    from streamface.render.head_depth import CORNER_BAND, CORNER_SIDE, corner_fall

    g = load_generic()
    fp = lambda n: g.feature_points[POINT_INDEX[n]]                       # noqa: E731
    before, after = HeadDepth(g, "generic", corners=0.0), HeadDepth(g, "generic", corners=0.6)
    ahead = lambda d: d.offset[fp("lip_upper_outer")] - d.offset[fp("mouth_r_corner")]   # noqa: E731
    corner_x = abs(g.vertices[fp("mouth_r_corner"), 0])
    assert np.isclose(ahead(after) - ahead(before), 0.6 * min(corner_x, CORNER_SIDE) ** 2, rtol=0.05)
    xy = g.vertices[:, :2]
    outside = (xy[:, 1] > CORNER_BAND[0]) | (xy[:, 1] < CORNER_BAND[3]) | (np.abs(xy[:, 0]) < 1e-9)
    assert np.allclose(after.offset[outside], before.offset[outside])
    assert np.array_equal(corner_fall(xy, 0.0), np.zeros(len(xy)))
    assert np.all(corner_fall(xy, 0.6) >= 0.0)
    # beyond the corners the cheek keeps the corners' extra: no step back toward the jaw
    row = np.c_[np.linspace(0.0, 0.8, 9), np.full(9, -0.84)]
    fall = corner_fall(row, 0.6)
    assert np.all(np.diff(fall) >= 0.0) and np.isclose(fall[-1], 0.6 * CORNER_SIDE ** 2)


def test_a_tipped_head_is_drawn_with_its_chin_nearer_and_turns_with_it():
    """`tip` (degrees the photo's head is tipped back) slants the drawn depth: each vertex
    comes -tan(tip) times its height nearer, the outer eye corners stay; turned, the chin
    then (its lower lip here) swings further sideways than the brows, as a head seen from below does (without
    it a turn moves every height alike). 0 is the way before."""
    from streamface.render.posed import depth_slant, head_matrix

    g = load_generic()
    before, tipped = HeadDepth(g, "generic", tip=0.0), HeadDepth(g, "generic", tip=10.0)
    assert np.array_equal(HeadDepth(g, "generic").offset, before.offset)
    eyes = [g.feature_points[POINT_INDEX[n]] for n in ("eye_r_outer", "eye_l_outer")]
    y = g.vertices[:, 1] - g.vertices[eyes, 1].mean()
    assert np.allclose(tipped.offset - before.offset, -np.tan(np.radians(10.0)) * y, atol=1e-9)
    chin, brow = g.feature_points[POINT_INDEX["lip_lower_outer"]], g.feature_points[POINT_INDEX["brow_r_mid"]]

    def swing(depth):
        v = depth.skin(g.vertices, np.empty_like(g.vertices))
        m = head_matrix(np.array([20.0, 0, 0, 0, 0, 1]), None, depth.relief, slant=depth_slant(v))
        moved = v @ m[:3, :3].T + m[:3, 3] - v
        return moved[chin, 0] - moved[brow, 0]          # the chin's sideways move beyond the brow's

    gain = np.sin(np.radians(20.0)) * np.tan(np.radians(10.0)) * (g.vertices[brow, 1] - g.vertices[chin, 1])
    assert np.isclose(swing(tipped) - swing(before), gain, rtol=0.05)


def test_a_tipped_head_turns_about_its_tilted_axis_without_a_roll_in_the_image():
    """Turned about the image's vertical, a tipped head's slanted depth shears the image
    (the chin swung further sideways than the brows: part of it a rotation about the line of
    sight, which the observer read as roll); `PosedHead` turns it about an axis tilted by
    `TIP_AXIS_SHARE` of the tip, and the turn's image motion rotates no more than an untipped
    head's does. The axis untilted (axis_tilt 0, the way before) keeps the shear's rotation."""
    from streamface.render.posed import TIP_AXIS_SHARE, PosedHead, depth_slant, head_matrix

    g = load_generic()
    pose = np.array([20.0, 0, 0, 0, 0, 1])

    def rotation_in_image(depth, tilt):
        v = depth.skin(g.vertices, np.empty_like(g.vertices))
        m = head_matrix(pose, None, depth.relief, slant=depth_slant(v), axis_tilt=tilt)
        d = (v @ m[:3, :3].T + m[:3, 3] - v)[:, :2]
        J, *_ = np.linalg.lstsq(np.c_[v[:, :2], np.ones(len(v))], d, rcond=None)    # d ~ [x y 1] J
        return 0.5 * (J[0, 1] - J[1, 0])               # the displacement's curl: radians per unit

    level, tipped = HeadDepth(g, "generic", tip=0.0), HeadDepth(g, "generic", tip=8.0)
    assert PosedHead(g, None, None, depth=tipped).axis_tilt == -TIP_AXIS_SHARE * 8.0
    assert PosedHead(g, None, None, depth=level).axis_tilt == 0.0
    base = rotation_in_image(level, 0.0)
    sheared = rotation_in_image(tipped, 0.0) - base
    half = 0.5 * np.sin(np.radians(20.0)) * np.tan(np.radians(8.0))
    assert np.isclose(abs(sheared), half, rtol=0.1)
    assert abs(rotation_in_image(tipped, -TIP_AXIS_SHARE * 8.0) - base) < 0.1 * half
