"""A file's frames drawn with the filtered pose of the frame after: the turn on time, the
still head as still, every frame out once; a camera's frames (live) not held."""
import numpy as np
import pytest

from streamface.pipeline.pose_ahead import PoseAhead
from streamface.pipeline.retargeter import Retargeter
from test_pose_points import FPS, H, W, Replayed, frames_of, half_way, yaw_track


def test_the_queue_hands_each_frame_the_pose_so_many_frames_later():
    q = PoseAhead(2)
    out = [pair for k in range(5) for pair in q.push(f"f{k}", np.full(6, float(k)))]
    assert [item for item, _ in out] == ["f0", "f1", "f2"] and len(q) == 2
    assert [p[0] for _, p in out] == [2.0, 3.0, 4.0]
    rest = q.drain()
    assert [item for item, _ in rest] == ["f3", "f4"] and [p[0] for _, p in rest] == [4.0, 4.0]
    assert len(q) == 0
    now = PoseAhead(0)
    assert [(i, p[0]) for i, p in now.push("a", np.zeros(6))] == [("a", 0.0)] and now.drain() == []
    with pytest.raises(ValueError, match="look-ahead"):
        PoseAhead(-1)


def drawn(frames, **kw):
    rt = Retargeter(None, calibration_frames=10, adaptive_neutral=False, **kw)
    rt.extractor = Replayed(frames)
    img = np.zeros((H, W, 3), np.uint8)
    res = [r for i in range(len(frames)) for r in rt.push(i, i / FPS, img)] + rt.flush()
    return [r.index for r in res], np.array([r.pose for r in res])


def test_a_file_draws_each_frame_with_the_next_frames_pose_and_a_camera_does_not_wait():
    truth = yaw_track()
    frames = frames_of(truth)
    idx0, before = drawn(frames, pose_ahead=0)
    idx1, ahead = drawn(frames)                               # the default: one frame ahead
    assert idx0 == idx1 == list(range(len(truth)))            # every frame out once, in order
    assert np.array_equal(ahead[:-1], before[1:]) and np.array_equal(ahead[-1], before[-1])
    assert half_way(before[:, 0]) - half_way(ahead[:, 0]) == pytest.approx(1.0, abs=0.05)
    still = slice(12, 39)
    assert np.abs(np.diff(ahead[still, 0])).mean() == pytest.approx(np.abs(np.diff(before[13:40, 0])).mean())
    _, live = drawn(frames, live=True)
    assert np.array_equal(live, before)
    _, unposed = drawn(frames, pose=False)          # nothing drawn with a pose: nothing held
    assert np.array_equal(unposed, before)


def test_a_frame_that_fails_to_solve_records_the_parameters_before_it_not_after():
    frames = frames_of(yaw_track())
    rt = Retargeter(None, calibration_frames=10, adaptive_neutral=False, smoothing=None)
    rt.extractor = Replayed(frames)
    img = np.zeros((H, W, 3), np.uint8)
    solve = rt._solve_frame
    bad = 20

    def flaky(index, *a):
        if index == bad:
            raise RuntimeError("solver hiccup")
        s = solve(index, *a)
        s.params[:] = index                  # each frame's parameters say which frame it is
        rt._last = s.params
        return s

    rt._solve_frame = flaky
    res = [r for i in range(len(frames)) for r in rt.push(i, i / FPS, img)] + rt.flush()
    assert [r.index for r in res] == list(range(len(frames))) and rt.errors == 1
    assert not res[bad].found and np.all(res[bad].params == bad - 1)   # not frame bad + 1's
    assert np.all(res[bad + 1].params == bad + 1)
