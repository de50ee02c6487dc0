"""The upper lids drawn ahead of the lower ones on a posed photo target (render.lid_depth)."""
import numpy as np
import pytest

import shared_data as D
from streamface.model.face import load_generic
from streamface.points import POINT_INDEX
from streamface.render.head_depth import HeadDepth
from streamface.render.lid_depth import UPPER_LID_AHEAD, upper_lid_ahead

needs_data = pytest.mark.skipif(not D.available(), reason="../shared/data is absent")


def test_only_the_skin_above_each_eye_comes_forward():
    g = load_generic()
    for side in ("r", "l"):
        upper = g.vertices[g.rows[f"lid_upper_{side}"], :2]
        lower = g.vertices[g.rows[f"lid_lower_{side}"], :2]
        middle = upper[np.abs(upper[:, 0] - upper[:, 0].mean()) < 0.05]
        assert len(middle) and upper_lid_ahead(middle).min() > 0.8 * UPPER_LID_AHEAD
        assert np.all(upper_lid_ahead(lower) == 0.0)                 # at or below the eye line
    corners = g.feature_points[[POINT_INDEX[n] for n in ("eye_r_outer", "eye_r_inner", "eye_l_outer", "eye_l_inner")]]
    assert np.all(upper_lid_ahead(g.vertices[corners, :2]) < 0.05 * UPPER_LID_AHEAD)
    brows = g.feature_points[[i for n, i in POINT_INDEX.items() if n.startswith("brow")]]
    assert np.all(upper_lid_ahead(g.vertices[brows, :2]) == 0.0)    # the brows keep their depth
    far = np.array([[0.0, 0.1], [0.0, -0.5], [0.9, 0.05], [-0.9, 0.05], [0.35, 0.3]])
    assert np.all(upper_lid_ahead(far) == 0.0)                      # the bridge, the nose, the temples
    ys = np.linspace(-0.1, 0.08, 19)                               # up the right eye's middle
    rising = upper_lid_ahead(np.c_[np.full(19, -0.346), ys])
    assert np.all(np.diff(rising) >= 0) and rising[0] == 0.0 and np.isclose(rising[-1], UPPER_LID_AHEAD)


@needs_data
def test_the_drawn_head_moves_the_upper_lids_alone_and_the_switch_keeps_the_earlier_depth():
    from streamface.target import load_target

    model = load_target(D.DATA / "photos" / "astronaut.png").model
    on, off = HeadDepth(model), HeadDepth(model, lid_ahead=False)
    ahead = on.offset - off.offset
    generic = model.generic if model.generic is not None else model
    assert np.allclose(ahead, upper_lid_ahead(generic.vertices[:, :2]))
    upper = np.r_[model.rows["lid_upper_r"], model.rows["lid_upper_l"]]
    lower = np.r_[model.rows["lid_lower_r"], model.rows["lid_lower_l"]]
    assert ahead[upper].max() > 0.8 * UPPER_LID_AHEAD and np.all(ahead[lower] == 0.0)
    assert np.count_nonzero(ahead) < 0.2 * model.n_vertices
