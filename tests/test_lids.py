"""The generic model's closing lids: one smooth sheet of skin, no spike above them."""
import numpy as np
import pytest

from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import load_generic


@pytest.mark.parametrize("side", ["r", "l"])
def test_a_closing_lid_pulls_the_skin_above_it_evenly(side):
    """Neighbours side by side above the lid move down alike: split between the eye
    sphincter and the brow muscles, one vertex above the middle of the lid fell with the
    lid (0.054) while the next stayed (0), a spike 0.75 of the lid's travel."""
    m = load_generic()
    p = P.zeros()
    p[P.CHANNEL_INDEX[f"orbicularis_oculi_{side}"]] = 1.0
    dv = Deformer(m).apply(p) - m.vertices
    v, up = m.vertices, m.rows[f"lid_upper_{side}"]
    lid = v[up][np.argsort(v[up, 0])]
    travel = np.abs(dv[up, 1]).max()
    assert travel > 0.03
    # the lids meet: every upper-lid vertex reaches its lower counterpart's height
    low = m.rows[f"lid_lower_{side}"]
    closed = Deformer(m).apply(p)
    assert np.abs(np.interp(closed[up, 0], *zip(*sorted(closed[low, :2].tolist()))) - closed[up, 1]).max() < 0.004
    e = np.r_[m.triangles[:, [0, 1]], m.triangles[:, [1, 2]], m.triangles[:, [2, 0]]]

    def above(i):
        return (v[i, 0] > lid[0, 0]) & (v[i, 0] < lid[-1, 0]) & (v[i, 1] > np.interp(v[i, 0], lid[:, 0], lid[:, 1]) + 0.01)

    e = e[above(e[:, 0]) & above(e[:, 1])]
    d = np.abs(v[e[:, 0], :2] - v[e[:, 1], :2])
    side_by_side = e[d[:, 1] < 0.5 * d[:, 0]]
    step = np.abs(dv[side_by_side[:, 0], 1] - dv[side_by_side[:, 1], 1]).max()
    assert step < 0.55 * travel


@pytest.mark.skipif(not __import__("shared_data").available(), reason="shared data absent")
@pytest.mark.parametrize("photo", ["astronaut.png", "obama.jpg"])
def test_a_photo_targets_lids_meet_when_shut(photo):
    """The astronaut's eyes are wider open than the generic model's: with the generic
    basis her closed lids stayed 0.011-0.017 apart (a slit of iris)."""
    import shared_data as D
    from streamface.target import load_target

    m = load_target(D.DATA / "photos" / photo).model
    p = P.zeros()
    p[P.CHANNEL_INDEX["orbicularis_oculi_r"]] = p[P.CHANNEL_INDEX["orbicularis_oculi_l"]] = 1.0
    shut = Deformer(m).apply(p)
    for side in "rl":
        up, low = m.rows[f"lid_upper_{side}"][2:-2], m.rows[f"lid_lower_{side}"][2:-2]
        gap = np.abs(shut[up, 1] - shut[low, 1])           # the five middle columns
        assert gap[1:-1].max() < 0.004 and gap.max() < 0.008, (side, gap)
