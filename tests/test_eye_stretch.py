"""A photo target's widened eye: the eyeball stretched with the lids' gap (render.eye_stretch)."""
from pathlib import Path

import numpy as np
import pytest

from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.render.eye_stretch import LEAST, MOST, SINK, EyeStretch

SAMPLE = Path(__file__).resolve().parents[1] / "streamface" / "samples" / "astronaut.jpg"
EYE_R, EYE_L = P.CHANNEL_INDEX["orbicularis_oculi_r"], P.CHANNEL_INDEX["orbicularis_oculi_l"]


def deformed(**channels):
    model = load_generic()
    return model, Deformer(model).apply(P.from_dict(channels))


def test_an_eye_at_rest_or_half_closed_keeps_its_eyeball_unsqueezed_and_a_shut_one_sinks_it_back():
    for channels in ({}, {"orbicularis_oculi_r": 0.5, "orbicularis_oculi_l": 1.0}):
        model, verts = deformed(**channels)
        stretch = EyeStretch(model, squeeze=False)
        parts = dict(stretch.parts(verts))
        assert np.array_equal(stretch.scales, [1.0, 1.0])
        for k, side in enumerate("rl"):
            rest, now = model.parts[f"eyeball_{side}"].vertices, parts[f"eyeball_{side}"]
            assert np.allclose(now[:, :2], rest[:, :2])                    # x and y kept
            assert np.allclose(now[:, 2], rest[:, 2] - stretch.sinks[k])   # moved back whole
    assert np.array_equal(EyeStretch(model, squeeze=False).sinks, [0.0, 0.0])
    # half closed does not sink, shut sinks (nearly) all the way; off, nothing moves
    assert stretch.sinks[0] == 0.0 and 0.8 * SINK < stretch.sinks[1] <= SINK
    still = EyeStretch(model, sink=False, squeeze=False)
    for side, v in still.parts(verts):
        assert np.allclose(v, model.parts[side].vertices)
    assert np.array_equal(still.sinks, [0.0, 0.0])


@pytest.mark.skipif(not SAMPLE.is_file(), reason="the package's sample photo is absent")
def test_shut_eyeballs_lie_behind_the_shut_lids_at_the_drawn_depth():
    """The sample astronaut with both eyes shut: no eyeball vertex in front of the skin
    over it at the drawn depth (there the photo's eye corners showed through as dark
    hooks at the ends of the shut lash line), as some were without the sink."""
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    target = load_target(SAMPLE)
    renderer = TargetRenderer(None, target, samples=0)
    try:
        shut = P.from_dict({"orbicularis_oculi_r": 1.0, "orbicularis_oculi_l": 1.0})
        skin = renderer.deformer.apply(shut).copy()
        for on in (True, False):
            parts = dict(EyeStretch(target.model, sink=on).parts(skin))
            drawn = skin.copy()
            renderer.depth.skin(drawn, drawn)
            ahead = [_in_front(renderer.depth.part(n, v), drawn, target.model.triangles) for n, v in parts.items()]
            if on:
                assert max(ahead) <= 0.0, ahead
            else:
                assert max(ahead) > 0.0, ahead
    finally:
        renderer.renderer.close()


def _in_front(points: np.ndarray, skin: np.ndarray, triangles: np.ndarray) -> float:
    """The most any of `points` (K, 3) lies in front of (+z) the nearest skin triangle
    over its (x, y); -inf where none lies over any."""
    a, b, c = (skin[triangles[:, i]] for i in range(3))
    den = (b[:, 1] - c[:, 1]) * (a[:, 0] - c[:, 0]) + (c[:, 0] - b[:, 0]) * (a[:, 1] - c[:, 1])
    worst = -np.inf
    for x, y, z in points:
        with np.errstate(divide="ignore", invalid="ignore"):
            l1 = ((b[:, 1] - c[:, 1]) * (x - c[:, 0]) + (c[:, 0] - b[:, 0]) * (y - c[:, 1])) / den
            l2 = ((c[:, 1] - a[:, 1]) * (x - c[:, 0]) + (a[:, 0] - c[:, 0]) * (y - c[:, 1])) / den
        inside = (l1 >= 0) & (l2 >= 0) & (l1 + l2 <= 1)
        if inside.any():
            zs = (l1 * a[:, 2] + l2 * b[:, 2] + (1 - l1 - l2) * c[:, 2])[inside]
            worst = max(worst, float(z - zs.max()))
    return worst


def test_a_widened_eye_stretches_its_eyeball_about_the_opening_middle_alone():
    model, verts = deformed(orbicularis_oculi_r=-0.5)
    stretch = EyeStretch(model)
    parts = dict(stretch.parts(verts))
    # the model's lids stand 1.55 of their gap apart at -0.5 (the middle columns)
    assert 1.4 < stretch.scales[0] <= MOST and stretch.scales[1] == 1.0
    rest, now = model.parts["eyeball_r"].vertices, parts["eyeball_r"]
    assert np.array_equal(now[:, [0, 2]], rest[:, [0, 2]])              # x and depth kept
    dy_rest, dy_now = np.ptp(rest[:, 1]), np.ptp(now[:, 1])
    assert dy_now == pytest.approx(dy_rest * stretch.scales[0])
    assert np.allclose(parts["eyeball_l"], model.parts["eyeball_l"].vertices)


def test_a_closing_eye_squeezes_its_eyeball_with_its_lids_gap_and_a_shut_one_keeps_its_size():
    model, verts = deformed(orbicularis_oculi_r=0.5, orbicularis_oculi_l=1.0)
    stretch = EyeStretch(model)
    parts = dict(stretch.parts(verts))
    rows = {side: [np.asarray(model.rows[f"lid_{n}_{side}"])[2:-2] for n in ("upper", "lower")] for side in "rl"}
    gap = lambda v, side: float(np.mean(v[rows[side][0], 1] - v[rows[side][1], 1]))    # noqa: E731
    assert stretch.scales[0] == pytest.approx(gap(verts, "r") / gap(model.vertices, "r"))
    assert LEAST < stretch.scales[0] < 0.8
    assert stretch.scales[1] == pytest.approx(1.0, abs=0.05)             # shut: its own size again
    for k, side in enumerate("rl"):
        rest, now = model.parts[f"eyeball_{side}"].vertices, parts[f"eyeball_{side}"]
        assert np.array_equal(now[:, 0], rest[:, 0])                     # x kept
        assert np.ptp(now[:, 1]) == pytest.approx(np.ptp(rest[:, 1]) * stretch.scales[k])
    verts = verts.copy()
    up, lo = rows["l"]
    for share, want in ((LEAST, LEAST), (LEAST / 2, (1 + LEAST) / 2)):   # the least, then half way back
        verts[lo, 1] = verts[up, 1] - share * gap(model.vertices, "l")
        stretch.parts(verts)
        assert stretch.scales[1] == pytest.approx(want)


def test_the_stretch_is_capped():
    model, verts = deformed(orbicularis_oculi_l=-1.0)
    verts = verts.copy()
    up = np.asarray(model.rows["lid_upper_l"])
    verts[up, 1] += 1.0                                 # lids far apart: still at most MOST
    stretch = EyeStretch(model)
    stretch.parts(verts)
    assert stretch.scales[1] == MOST


@pytest.mark.skipif(not SAMPLE.is_file(), reason="the package's sample photo is absent")
def test_a_widened_photo_eye_shows_more_of_its_iris():
    """The sample astronaut's right eye at the channel's -0.5: the dark iris runs
    further up and down its middle column with the stretch than without (there the
    opening shows the photo's lid skin above the eye), and at rest the two renders agree."""
    import cv2
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    target = load_target(SAMPLE)
    x, y0, y1 = _middle_column(target)
    dark = {}
    for on in (True, False):
        renderer = TargetRenderer(None, target, samples=0, eye_stretch=on)
        rest = renderer.render(P.zeros()).copy()
        wide = renderer.render(P.from_dict({"orbicularis_oculi_r": -0.5})).copy()
        column = cv2.cvtColor(wide, cv2.COLOR_RGB2GRAY)[y0:y1, x - 1:x + 2].mean(axis=1)
        dark[on] = int((column < 0.5 * (column.min() + column.max())).sum())
        if on:
            rest_on = rest
        else:
            assert np.array_equal(rest, rest_on)
    assert dark[True] > dark[False], dark


def test_changed_only_leaves_out_an_eyeball_unstretched_now_and_before():
    model, wide = deformed(orbicularis_oculi_r=-0.5)
    _, rest = deformed()
    stretch = EyeStretch(model)
    assert [n for n, _ in stretch.parts(rest, changed_only=True)] == []
    assert [n for n, _ in stretch.parts(wide, changed_only=True)] == ["eyeball_r"]
    back = dict(stretch.parts(rest, changed_only=True))             # drawn back unstretched once
    assert list(back) == ["eyeball_r"] and np.allclose(back["eyeball_r"], model.parts["eyeball_r"].vertices)
    assert stretch.parts(rest, changed_only=True) == []


@pytest.mark.skipif(not SAMPLE.is_file(), reason="the package's sample photo is absent")
def test_a_half_closed_photo_eye_shows_less_of_its_eye_squeezed():
    """The sample astronaut's right eye at the channel's 0.6: the dark run down its
    middle column is shorter with the squeeze than without (the photo's lower lid margin
    lies inside the fitted lid row, and the rising lid slid skin over the eyeball's strip
    of skin first), and at rest the two renders agree."""
    import cv2
    from streamface.render.target_renderer import TargetRenderer
    from streamface.target import load_target

    target = load_target(SAMPLE)
    x, y0, y1 = _middle_column(target)
    dark, rests = {}, {}
    for on in (True, False):
        renderer = TargetRenderer(None, target, samples=0, eye_squeeze=on)
        rests[on] = renderer.render(P.zeros()).copy()
        column = cv2.cvtColor(rests[on], cv2.COLOR_RGB2GRAY)[y0:y1, x - 1:x + 2].mean(axis=1)
        level = 0.5 * (column.min() + column.max())                     # the open eye's half-way grey
        half = renderer.render(P.from_dict({"orbicularis_oculi_r": 0.6})).copy()
        column = cv2.cvtColor(half, cv2.COLOR_RGB2GRAY)[y0:y1, x - 1:x + 2].mean(axis=1)
        dark[on] = int((column < level).sum())
        renderer.renderer.close()
    assert np.array_equal(rests[True], rests[False])
    assert dark[True] < dark[False], dark


def _middle_column(target) -> tuple[int, int, int]:
    """The photo column x through the right eye's middle and the rows y0:y1 (pixels)
    from a gap above its fitted upper lid to a gap below its lower one."""
    model = target.model
    up, lo = (np.asarray(model.rows[n])[4] for n in ("lid_upper_r", "lid_lower_r"))
    top, bottom = target.to_image.to_image(model.vertices[[up, lo], :2])
    gap = abs(bottom[1] - top[1])
    return (int(round((top[0] + bottom[0]) / 2)), int(min(top[1], bottom[1]) - gap),
            int(max(top[1], bottom[1]) + gap) + 1)
