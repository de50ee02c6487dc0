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
