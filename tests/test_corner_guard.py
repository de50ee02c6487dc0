"""The pose solve's outer eye corners counted less as their spread shrinks against the
nostrils' (`solve.corner_guard`): a nod down with the corners found inward (cap12_edit's
frames 565-590) is not read as a turn, and a real turn is solved as before."""
import math

import numpy as np
import pytest

from streamface.model.face import load_generic
from streamface.points import POINT_INDEX
from streamface.solve.corner_guard import CORNER_GUARD, CornerGuard, guard_for, span_ratio
from streamface.solve.pose import NOSTRIL_NOD_DEPTH, POSE_DEPTH, POSE_RELIEF, Camera, HeadPose, head_tracker, \
    rotation_from_euler

CAM = Camera.for_frame(360, 288)
GENERIC = load_generic()
FACE = GENERIC.vertices[GENERIC.feature_points] * [1, 1, POSE_RELIEF]
for _name, _depth in POSE_DEPTH.items():
    FACE[POINT_INDEX[_name], 2] = _depth
NOS = [POINT_INDEX["nostril_r"], POINT_INDEX["nostril_l"]]
R_OUT, L_OUT = POINT_INDEX["eye_r_outer"], POINT_INDEX["eye_l_outer"]


def seen(yaw, pitch, roll=0.0, t=(0.1, -0.2, -6.0)):
    """The face's points (26, 2) pixels, the nostrils' height at their nod depth (as found)."""
    pose = HeadPose(rotation_from_euler(yaw, pitch, roll), np.array(t, float))
    uv = CAM.project(pose.apply(FACE))
    nodded = FACE.copy()
    nodded[NOS, 2] += NOSTRIL_NOD_DEPTH
    uv[NOS, 1] = CAM.project(pose.apply(nodded))[NOS, 1]
    return uv


def eye_px(uv):
    return float(np.hypot(*(uv[L_OUT] - uv[R_OUT])))


def relative(ht, uv):
    return ht.estimate(uv).relative_to(ht.neutral).euler_deg()


def test_the_share_falls_linearly_from_hi_to_lo_and_is_whole_where_not_measurable():
    lo, hi = CORNER_GUARD
    uv = seen(0, 0)
    model_ratio = span_ratio(uv)
    use = np.array([R_OUT, L_OUT, *NOS])
    guard = CornerGuard(np.c_[uv, np.zeros(26)], use, np.ones((4, 2)))
    assert guard.model_ratio == pytest.approx(model_ratio)
    mid = 0.5 * (uv[R_OUT] + uv[L_OUT])
    for ratio, share in ((1.0, 1.0), (hi, 1.0), (0.5 * (lo + hi), 0.5), (lo, 0.0), (0.6, 0.0)):
        p = uv.copy()
        p[[R_OUT, L_OUT]] = mid + ratio * (uv[[R_OUT, L_OUT]] - mid)
        assert guard.share(p) == pytest.approx(share, abs=1e-9)
        w = guard.weights(p)
        assert np.allclose(w[:2, 0], share) and np.allclose(w[:2, 1], 1.0) and np.allclose(w[2:], 1.0)
    p = uv.copy()
    p[NOS[0]] = np.nan
    assert guard.share(p) == 1.0 and math.isnan(span_ratio(p))
    assert guard_for(FACE, use, np.ones((4, 2)), None) is None
    assert guard_for(FACE, use[:3], np.ones((3, 2)), CORNER_GUARD) is None
    with pytest.raises(ValueError):
        CornerGuard(FACE, use, np.ones((4, 2)), (0.9, 0.8))


def test_a_nod_down_with_the_outer_corners_found_inward_is_not_read_as_a_turn():
    """Nodded down 14 degrees facing the camera, the right outer corner found 0.12 eye
    distances inward and the left 0.05 (as on cap12_edit; the span ratio 0.85 of the
    neutral's): without the guard the solve reads a turn of 1.9 degrees, with it 0.5;
    the nod within a degree of 14 (13.6: the corners' x held the head's scale too)."""
    uv = seen(0, 14)
    e = eye_px(uv)
    centre = 0.5 * (uv[R_OUT, 0] + uv[L_OUT, 0])
    uv[R_OUT, 0] += 0.12 * e * np.sign(centre - uv[R_OUT, 0])
    uv[L_OUT, 0] += 0.05 * e * np.sign(centre - uv[L_OUT, 0])
    rel = {}
    for guard in (None, CORNER_GUARD):
        ht = head_tracker(seen(0, 0), GENERIC, (360, 288), corner_guard=guard)
        rel[guard] = relative(ht, uv)
    old, new = rel[None], rel[CORNER_GUARD]
    assert abs(old[0]) > 1.5, old
    assert abs(new[0]) < 0.35 * abs(old[0]), (old, new)
    assert abs(new[1] - 14) < 1.0, new


@pytest.mark.parametrize("ypr", [(20, 0, 0), (-25, 5, 0), (0, 12, 0), (10, -8, 6)])
def test_a_real_turn_or_nod_with_the_corners_where_they_are_is_solved_as_before(ypr):
    a = head_tracker(seen(0, 0), GENERIC, (360, 288))
    b = head_tracker(seen(0, 0), GENERIC, (360, 288), corner_guard=None)
    assert np.allclose(relative(a, seen(*ypr)), relative(b, seen(*ypr)), atol=1e-9)


def test_the_tracker_measures_the_span_against_its_neutrals_own_image():
    """The nostrils, nearer the camera, are seen larger than the model's frontal points
    say: the guard's reference is the neutral frame's image ratio, so the neutral and a
    turn of it keep their whole weight, and the off switch has no guard at all."""
    neutral = seen(0, 0)
    ht = head_tracker(neutral, GENERIC, (360, 288))
    for est in (ht.estimator, ht.motion_estimator):
        assert est.guard.model_ratio == pytest.approx(span_ratio(neutral))
        assert est.guard.share(neutral) == 1.0 and est.guard.share(seen(25, 0)) == 1.0
    off = head_tracker(neutral, GENERIC, (360, 288), corner_guard=None)
    assert off.estimator.guard is None and off.motion_estimator.guard is None


def test_the_solve_guards_the_drawn_pose_alone_unless_asked():
    from streamface.solve.frame import FrameSolver

    neutral = seen(0, 0)
    drawn = FrameSolver(neutral, frame_size=(360, 288))
    assert drawn.head.estimator.guard is None and drawn.head.motion_estimator.guard is not None
    both = FrameSolver(neutral, frame_size=(360, 288), guard_solve=True)
    assert both.head.estimator.guard is not None and both.head.motion_estimator.guard is not None
    off = FrameSolver(neutral, frame_size=(360, 288), corner_guard=None, guard_solve=True)
    assert off.head.estimator.guard is None and off.head.motion_estimator.guard is None
