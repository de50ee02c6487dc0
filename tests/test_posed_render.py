"""The target rendered with a head pose: the model matrix, its limits, the skirt of photo."""
import cv2
import numpy as np
import pytest

import shared_data as D
from streamface import params as P
from streamface.render.posed import (EDGE_RAMP, HEAD_EXTENT, HEAD_FOLLOW, PIVOT, RING_FOLLOW, RING_SCALES, PoseLimits,
                                     Skirt, depth_slant, head_matrix, photo_roll, similarity_2d)
from streamface.solve.pose import POSE_RELIEF, euler_deg, rotation_from_euler

needs_data = pytest.mark.skipif(not D.available(), reason="../shared/data is absent")


def test_the_neutral_pose_leaves_the_model_where_it_is_and_a_turn_pivots_behind_the_eyes():
    m = head_matrix(np.array([0, 0, 0, 0, 0, 1.0]))
    assert np.allclose(m[:2], np.eye(4)[:2]) and np.isclose(m[2, 2], POSE_RELIEF)   # x, y as drawn before
    m = head_matrix(np.array([20, 0, 0, 0, 0, 1.0]), relief=1.0)
    assert np.allclose(euler_deg(m[:3, :3]), [20, 0, 0])
    assert np.allclose(m[:3, :3] @ PIVOT + m[:3, 3], PIVOT)                  # the pivot stays
    nose = np.array([0.0, -0.45, 0.3])
    assert (m[:3, :3] @ nose + m[:3, 3])[0] > 0.3       # positive yaw: the face turns to the image's right


def test_a_model_tilted_in_its_photo_turns_about_the_images_axes():
    tilt = 8.7                                            # franck_neutral.png's eye line
    to_image = rotation_from_euler(0, 0, tilt)            # the model as drawn, camera axes
    for ypr in ([15, 0, 0], [0, 10, 0], [0, 0, 12], [10, -6, 5]):
        m = head_matrix(np.r_[ypr, 0.3, -0.2, 1.0], None, relief=1.0, photo_roll=tilt)
        assert np.allclose(euler_deg(to_image @ m[:3, :3] @ to_image.T), ypr)
        assert np.allclose((to_image @ m[:3, 3])[:2] - (to_image @ (PIVOT - m[:3, :3] @ PIVOT))[:2], [0.3, -0.2])
    plain = head_matrix(np.r_[0, 10, 0, 0, 0, 1.0], relief=1.0)      # untilted: a nod shows as yaw too
    assert abs(euler_deg(to_image @ plain[:3, :3] @ to_image.T)[0]) > 1.0


def test_the_relief_deepens_the_face_about_its_slant_and_keeps_the_slant():
    rng = np.random.default_rng(1)
    xy = rng.uniform(-1, 1, (200, 2))
    flat = np.c_[xy, 0.1 * xy[:, 0] - 0.05 * xy[:, 1] - 0.2]            # a slanted plane
    slant = depth_slant(flat)
    assert np.allclose(slant, [0.1, -0.05])
    still = head_matrix(np.r_[0, 0, 0, 0, 0, 1.0], relief=3.0, slant=slant)
    z = flat @ still[:3, :3].T + still[:3, 3]
    # on the plane the depth keeps its slant: only the offset is deepened
    assert np.allclose(z[:, 2] - z[0, 2], flat[:, 2] - flat[0, 2])
    bump = flat + [0, 0, 0.1]                                             # 0.1 in front of it
    zb = bump @ still[:3, :3].T + still[:3, 3]
    assert np.allclose(zb[:, 2] - z[:, 2], 0.3)                           # deepened 3 times
    # turned, a point's place across depends on its height by the slant's own amount,
    # not three times it (which draws the midline tilted)
    def across_per_height(m):
        x = (flat @ m[:3, :3].T + m[:3, 3])[:, 0]
        return np.linalg.lstsq(np.c_[np.ones(len(flat)), flat[:, :2]], x, rcond=None)[0][2]
    s20 = np.sin(np.radians(20))
    assert np.isclose(across_per_height(head_matrix(np.r_[20, 0, 0, 0, 0, 1.0], relief=3.0, slant=slant)), s20 * -0.05)
    assert np.isclose(across_per_height(head_matrix(np.r_[20, 0, 0, 0, 0, 1.0], relief=3.0)), 3 * s20 * -0.05)


def test_the_photo_roll_is_read_from_the_models_placement_in_its_photo():
    class _Placement:
        def __init__(self, deg):
            c, s = 60 * np.cos(np.radians(deg)), 60 * np.sin(np.radians(deg))
            self._m = np.array([[c, s, 100.0], [s, -c, 80.0]])    # model y up -> image y down, tilted

        def matrix(self):
            return self._m

    class _Target:
        def __init__(self, deg):
            self.to_image = _Placement(deg)

    # the eye line rising to the image's right (counter-clockwise on screen) is a positive roll
    assert np.isclose(photo_roll(_Target(-5.0)), 5.0) and np.isclose(photo_roll(_Target(3.0)), -3.0)


def test_the_limits_clip_what_a_photo_cannot_show():
    lim = PoseLimits(shift=0.5, scale=(0.85, 1.15), soft=False)             # the way before: hard
    p = lim.clip(np.array([50, -40, 10, 2.0, -0.1, 1.5]))
    assert np.allclose(p, [lim.yaw, -lim.pitch, 10, lim.shift, -0.1, lim.scale[1]])
    assert np.allclose(lim.clip(np.full(6, np.nan)), [0, 0, 0, 0, 0, 1])
    soft = PoseLimits()
    assert np.allclose(soft.clip(np.full(6, np.nan)), [0, 0, 0, 0, 0, 1])
    p = soft.clip(np.array([50, -40, 10, 2.0, -0.1, 1.5]))
    assert np.allclose(p[:3], [soft.yaw, -soft.pitch, 10])                   # the angles: clipped as before


def test_soft_limits_pass_small_moves_and_approach_the_limits_without_a_plateau():
    lim = PoseLimits()
    shifts = np.linspace(-3, 3, 301)
    out = np.array([lim.clip(np.array([0, 0, 0, s, -s, 1.0]))[3:5] for s in shifts])
    assert np.all(np.diff(out[:, 0]) > 0) and np.all(np.diff(out[:, 1]) < 0)     # still moving
    assert np.abs(out).max() < lim.shift and np.abs(out).max() > 0.99 * lim.shift
    assert np.isclose(lim.clip(np.array([0, 0, 0, 0.02, 0, 1.0]))[3], 0.02, rtol=0.01)
    scales = np.exp(np.linspace(-1, 1, 201))
    got = np.array([lim.clip(np.array([0, 0, 0, 0, 0, s]))[5] for s in scales])
    assert np.all(np.diff(got) > 0) and lim.scale[0] < got.min() < 1.01 * lim.scale[0]
    assert 0.99 * lim.scale[1] < got.max() < lim.scale[1]
    assert np.isclose(lim.clip(np.array([0, 0, 0, 0, 0, 1.02]))[5], 1.02, atol=0.002)


class _Model:
    def __init__(self):
        a = np.linspace(0, 2 * np.pi, 24, endpoint=False)
        self.vertices = np.c_[0.8 * np.cos(a), np.sin(a) - 0.3, np.zeros(24)]
        self.rows = {"outline": np.arange(24)}


@pytest.mark.parametrize("head_follow", [HEAD_FOLLOW, None])
def test_the_skirt_is_tied_to_the_posed_outline_inside_and_to_the_photo_outside(head_follow):
    model = _Model()
    skirt = Skirt(model, lambda xy: xy * 0.1 + 0.5, head_follow=head_follow)
    moved = model.vertices[:, :2] + [0.2, -0.1]
    v = skirt.vertices(moved)
    n = len(model.vertices)
    assert np.allclose(v[:n, :2], moved)                                      # inner ring: on the face
    assert np.allclose(v[-n:, :2], skirt.rest[-1])                           # outer ring: where it was
    assert skirt.triangles.max() == skirt.n_vertices - 1 and len(skirt.texcoords) == skirt.n_vertices


def test_the_hair_moves_and_scales_with_a_head_that_leans_back():
    model = _Model()
    n = len(model.vertices)
    rest0 = model.vertices[:, :2]
    c, a = rest0.mean(axis=0), 0.8 * np.array([[np.cos(0.1), -np.sin(0.1)], [np.sin(0.1), np.cos(0.1)]])
    whole = Skirt(model, lambda xy: xy * 0.1 + 0.5, head_follow=HEAD_FOLLOW)     # all well inside the photo
    smaller = (rest0 - c) @ a.T + c                                             # smaller and tilted
    A, t = similarity_2d(rest0, smaller)
    assert np.allclose(A, a) and np.allclose(smaller, rest0 @ A.T + t)
    v = whole.vertices(smaller)[:, :2].reshape(len(RING_SCALES), n, 2).copy()
    for k, s in enumerate(RING_SCALES):                                         # the head's rings: its move
        if s <= HEAD_EXTENT:
            assert np.allclose(v[k], (whole.rest[k] - c) @ a.T + c)
    assert np.allclose(whole.vertices(smaller, a)[:, :2].reshape(v.shape), v)   # the head's own: the same
    # a shift is followed as the outline's motion is (RING_FOLLOW), on top of the size
    lower = whole.vertices(smaller + [0.1, -0.3])[:, :2].reshape(v.shape)
    assert np.allclose(lower - v, np.asarray(RING_FOLLOW)[:, None, None] * [0.1, -0.3], atol=1e-6)
    # the old skirt kept the hair's size: the ring just outside the face as far from it as at rest
    old = Skirt(model, lambda xy: xy * 0.1 + 0.5, head_follow=None).vertices(smaller)[:, :2].reshape(v.shape)
    gap = lambda r: np.linalg.norm(r[1] - r[0], axis=1).mean()                  # noqa: E731
    assert np.isclose(gap(v), 0.8 * gap(whole.rest)) and np.isclose(gap(old), gap(whole.rest))


def test_a_nods_foreshortening_does_not_narrow_the_hair():
    model = _Model()
    skirt = Skirt(model, lambda xy: xy * 0.1 + 0.5)
    c = model.vertices[:, :2].mean(axis=0)
    nod = (model.vertices[:, :2] - c) * [1.0, 0.8] + c                          # foreshortened
    v = skirt.vertices(nod, np.eye(2))[:, :2].reshape(len(RING_SCALES), -1, 2)
    k = HEAD_FOLLOW.index(0.0) - 1
    assert np.allclose(np.ptp(v[k][:, 0]), np.ptp(skirt.rest[k][:, 0]))       # the hair keeps its width
    fitted = skirt.vertices(nod)[:, :2].reshape(v.shape)                       # a fitted similarity: narrower
    assert np.ptp(fitted[k][:, 0]) < np.ptp(skirt.rest[k][:, 0]) - 0.05


def test_the_skirt_brings_nothing_from_beyond_the_photos_border_into_it():
    model = _Model()
    n = len(model.vertices)
    to_uv = lambda xy: (xy - [-4.0, -1.7]) / [8.0, 6.0]                  # noqa: E731 (the bottom border at y -1.7)
    skirt = Skirt(model, to_uv, head_follow=HEAD_FOLLOW)
    rest = skirt.rest.reshape(-1, 2)
    margin = rest[:, 1] + 1.7                                                   # above the bottom border
    up = skirt.vertices(model.vertices[:, :2] + [0.0, 0.3]).copy()[:, :2]      # the head rises
    rise = up[:, 1] - rest[:, 1]
    assert np.all(rise[margin <= 0][n:] <= 1e-5) and rise[:n].min() > 0.29     # beyond it: stays; the outline rises
    ramp = np.clip(margin / EDGE_RAMP, 0.0, 1.0)                                # near it: held back
    assert np.all(rise[n:] <= 0.3 * ramp[n:] + 1e-5) and (rise[n:][ramp[n:] < 1] > 0.01).any()
    down = skirt.vertices(model.vertices[:, :2] - [0.0, 0.3])[:, :2]           # the head drops: out of the photo
    low = (margin < 0.2) & (np.arange(len(rest)) >= n) & (skirt.head_follow.repeat(n) * 0.3 > 0.05)
    assert low.any() and np.all(rest[low, 1] - down[low, 1] > 0.05)            # what moves out is not held


@needs_data
def test_a_turned_photo_target_stays_whole_and_unchanged_far_from_the_face():
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    target = load_target(D.DATA / "photos" / "astronaut.png")
    r = TargetRenderer((256, 256), target, samples=0)
    still = r.render(P.zeros()).astype(int)
    turned = r.render(P.zeros(), np.array([25, 10, 5, 0, 0, 1.0])).astype(int)
    bg = np.array(r.renderer.background) * 255
    assert not (np.abs(turned - bg).max(axis=2) < 3).any()                  # no hole shows the clear colour
    # the skirt's outer ring, in pixels: beyond it the photo is untouched
    m = target.to_image.matrix() * [[256 / target.image.shape[1]], [256 / target.image.shape[0]]]
    ring = r.head.skirt.rest[-1] @ m[:, :2].T + m[:, 2]
    yy, xx = np.mgrid[:256, :256]
    c = ring.mean(axis=0)
    far = np.hypot(xx - c[0], yy - c[1]) > np.hypot(*(ring - c).T).max() + 2
    assert np.abs(turned - still)[far].max() <= 2
    near = np.hypot(xx - c[0], yy - c[1]) < 0.3 * np.hypot(*(ring - c).T).max()
    assert np.abs(turned - still)[near].mean() > 5                             # and the face did turn


def test_recordings_carry_the_pose_and_old_ones_play_with_a_still_head(tmp_path):
    from streamface.io.params_csv import POSE_COLUMNS, ParamsCsvWriter, read_params_csv
    from streamface.commands.play import run_play

    new, old = tmp_path / "new.csv", tmp_path / "old.csv"
    with ParamsCsvWriter(new, POSE_COLUMNS) as w:
        for i in range(6):
            w.write(i, i / 25, True, P.zeros(), (4.0 * i, 0.0, 0.0, 0.0, 0.0, 1.0))
    with ParamsCsvWriter(old) as w:
        for i in range(6):
            w.write(i, i / 25, True, P.zeros())
    assert np.allclose(read_params_csv(new).pose[:, 0], 4.0 * np.arange(6))
    assert read_params_csv(old).pose is None
    for name, path, pose in (("new", new, True), ("old", old, True), ("still", new, False)):
        out = tmp_path / f"{name}.mp4"
        assert run_play([path], out, size=(96, 96), fps=25, pose=pose, progress=False)["frames"] == 6

    def last(p):
        cap = cv2.VideoCapture(str(p))
        frames = []
        while True:
            ok, f = cap.read()
            if not ok:
                return frames[-1].astype(int)
            frames.append(f)
    assert np.abs(last(tmp_path / "new.mp4") - last(tmp_path / "old.mp4")).mean() > 2       # turned 20 degrees
    assert np.abs(last(tmp_path / "still.mp4") - last(tmp_path / "old.mp4")).mean() < 1     # --no-pose


@needs_data
@pytest.mark.parametrize("samples", [0, 4])
def test_the_cached_background_gives_the_pixels_of_the_quad_drawn_each_frame(samples):
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    target = load_target(D.DATA / "photos" / "astronaut.png")
    cached, drawn = (TargetRenderer((200, 160), target, samples=samples) for _ in range(2))
    drawn.renderer.cache_background = False
    rng = np.random.default_rng(1)
    for k in range(4):
        params, pose = rng.uniform(0, 0.6, P.N_CHANNELS), np.r_[rng.uniform(-20, 20, 3), 0.05, -0.05, 1.0]
        a, b = cached.render(params, pose), drawn.render(params, pose)
        assert np.array_equal(a, b)
        assert np.abs(a.astype(int) - cached.render(P.zeros()).astype(int)).max() > 50   # the face moved
        if k == 1:                                    # a new texture replaces the cached background
            for r in (cached, drawn):
                r.renderer.set_texture(target.image[::-1].copy(), target.texcoords, target.part_texcoords)
    assert cached.renderer._bg_fbo is not None and drawn.renderer._bg_fbo is None


def test_a_nod_is_drawn_on_the_pitch_relief_and_a_turn_on_the_full_relief():
    from streamface.render.posed import relief_matrix
    slant = (0.1, -0.05)
    # deepened by k and then by relief / k: deepened by relief, about the same plane
    assert np.allclose(relief_matrix(1.5, slant) @ relief_matrix(2.0, slant), relief_matrix(3.0, slant))
    point = np.array([0.0, -0.5, 0.4])                    # a nose, in front of the eyes
    def drawn(pose, **kw):
        m = head_matrix(np.r_[pose, 0, 0, 1.0], None, relief=3.0, slant=slant, **kw)
        return m[:3, :3] @ point + m[:3, 3]
    nod = np.r_[0.0, -12.0, 0.0]
    flat = point - [0, 0, point[2] - slant[0] * point[0] - slant[1] * point[1]]   # its twin on the slant plane
    def lift(k, p):     # how far the nod moves p up the image
        m = head_matrix(np.r_[nod, 0, 0, 1.0], None, relief=3.0, slant=slant, pitch_relief=k)
        m0 = head_matrix(np.r_[0, 0, 0, 0, 0, 1.0], None, relief=3.0, slant=slant, pitch_relief=k)
        return (m[:3, :3] @ p + m[:3, 3])[1] - (m0[:3, :3] @ p + m0[:3, 3])[1]
    # the nose's lift beyond its flat twin's: its height above the plane deepened k times
    bump = [lift(k, point) - lift(k, flat) for k in (1.0, 2.0, 3.0)]
    assert bump[0] > 0.02 and np.allclose(bump, np.array([1.0, 2.0, 3.0]) * bump[0])
    # a turn, a tilt and the shift are drawn as without it; None or the relief itself: as before
    for pose in (np.r_[20.0, 0, 0], np.r_[0, 0, 15.0], np.r_[-10.0, 0, 8.0]):
        assert np.allclose(drawn(pose, pitch_relief=2.0), drawn(pose, pitch_relief=3.0))
    mixed = np.r_[15.0, -10.0, 5.0]
    assert np.allclose(drawn(mixed, pitch_relief=3.0), drawn(mixed))
    # a nod drawn deeper than the turn: the nose lifts more, a turn is drawn as before
    assert lift(4.0, point) - lift(4.0, flat) > bump[2] and np.allclose(
        drawn(np.r_[20.0, 0, 0], pitch_relief=4.0), drawn(np.r_[20.0, 0, 0]))
    assert not np.allclose(drawn(mixed, pitch_relief=2.0), drawn(mixed))


def test_the_eyes_swing_on_the_pivots_own_arm_whatever_the_relief():
    eyes = np.zeros(3)                                   # the outer eye corners' midpoint
    for relief in (1.0, 2.0, 3.0):
        for pose in ([20.0, 0, 0], [0, -14.0, 0], [15.0, -14.0, -19.0]):
            m = head_matrix(np.r_[pose, 0, 0, 1.0], None, relief=relief, slant=(0.1, -0.05))
            moved = (m[:3, :3] @ eyes + m[:3, 3])[:2]
            plain = rotation_from_euler(*pose)           # the eyes turned about the pivot, depth as is
            assert np.allclose(moved, (plain @ (eyes - PIVOT) + PIVOT)[:2], atol=0.02 * relief), (relief, pose)
    m = head_matrix(np.r_[20.0, 0, 0, 0, 0, 1.0], None, relief=3.0)
    assert np.isclose((m[:3, :3] @ eyes + m[:3, 3])[0], -PIVOT[2] * np.sin(np.radians(20)))


def test_the_ears_and_hair_follow_a_turns_bending_less_than_a_shift():
    """With `BEND_FOLLOW`, the part of the outline's motion a turn or a nod makes (`bend`)
    moves each ring by its BEND_FOLLOW share, the rest (a shift) by RING_FOLLOW's as before;
    without it (None, the way before) the bend is followed as a shift. In a real render the
    turned photo target's rings beside the face move less than with the skirt unbent."""
    from streamface.render.posed import BEND_FOLLOW

    model = _Model()
    n = len(model.vertices)
    bent = Skirt(model, lambda xy: xy * 0.1 + 0.5, bend_follow=BEND_FOLLOW)
    plain = Skirt(model, lambda xy: xy * 0.1 + 0.5)
    rest = model.vertices[:, :2]
    turn = np.c_[0.3 * np.cos(np.linspace(0, 2 * np.pi, n)), np.zeros(n)]      # a turn's bending (L, 2)
    moved = rest + turn + [0.1, -0.05]
    shape = (len(RING_SCALES), n, 2)
    v0 = plain.vertices(moved, np.eye(2), turn)[:, :2].reshape(shape).copy()
    v1 = bent.vertices(moved, np.eye(2), turn)[:, :2].reshape(shape)
    assert np.allclose(v0, plain.vertices(moved, np.eye(2))[:, :2].reshape(shape))   # unbent: bend as a shift
    follow = np.asarray(RING_FOLLOW)[:, None, None]
    expect = bent.rest + follow * [0.1, -0.05] + np.asarray(BEND_FOLLOW)[:, None, None] * turn[None]
    assert np.allclose(v1, expect, atol=1e-6)
    assert np.allclose(v1[0], moved)                                          # the inner ring stays on the face

    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    target = load_target(D.DATA / "photos" / "astronaut.png")
    pose = np.array([20.0, 0, 0, 0, 0, 1.0])
    rings = {}
    for on in (False, True):
        r = TargetRenderer((128, 128), target, samples=0, skirt_bend=on)
        m, skirt = r.head.frame(target.model.vertices, pose)
        rings[on] = (skirt[:, :2].reshape(shape[0], -1, 2) - r.head.skirt.rest)[1]   # ring 1's move
    assert np.allclose(np.abs(rings[True]).mean(), BEND_FOLLOW[1] * np.abs(rings[False]).mean(), rtol=0.15)
