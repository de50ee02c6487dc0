"""The eye window's brow gate (`nod_gate.NodGate`, `Extractor(eye_below_brow=RATIO)`): the window moves below
the brow only as the brow comes nearer the eye than in the face's own first frames."""
import numpy as np

from streamface.vision import eyes
from streamface.vision.extract import _BROW_SIDES, _EYE_SIDES
from streamface.vision.nod_gate import NodGate
from streamface.vision.parts import MEAN_UV, S
from test_nod_corners import BROW_DY, nodded_patch


def frame_at(height: float):
    """Patch points (N, 2) with each brow's points `height` eye distances above its eye's mean line, and conf (N,)."""
    uv = MEAN_UV.copy()
    for s in "rl":
        uv[_BROW_SIDES[s], 1] = uv[_EYE_SIDES[s], 1].mean() - height * S
    return uv, np.ones(len(uv))


def gate_after(way, calibration: float, frames: int = 5) -> NodGate:
    g = NodGate(way, frames=frames)
    for _ in range(frames):            # none while it calibrates
        assert g.rows(*frame_at(calibration), MEAN_UV, _BROW_SIDES, _EYE_SIDES) == {"r": None, "l": None}
    return g


def corner_error(gate: NodGate, side: str) -> float:
    """The outer corner's distance (eye distances) from the drawn opening's end, on the drawn nodded patch."""
    g = nodded_patch()
    rows = gate.rows(*frame_at(BROW_DY - 3 / S), MEAN_UV, _BROW_SIDES, _EYE_SIDES)
    p, _ = eyes.find_eye(g, side, MEAN_UV, brow_v=rows[side])
    o, n = MEAN_UV[_EYE_SIDES[side][0]], MEAN_UV[_EYE_SIDES[side][3]]
    c = 0.5 * (o + n)
    drawn = c[0] - (1 if side == "r" else -1) * int(abs(c[0] - o[0]))
    return abs(p[0, 0] - drawn) / S


def test_a_brow_that_always_sits_that_near_keeps_the_earlier_window():
    # franck's brows sit about 0.10 above his eyes face on: the ungated way moves his windows every frame
    for side in "rl":
        old = corner_error(NodGate(False), side)
        assert corner_error(NodGate(True), side) < 0.03 < old            # the ungated way moves the window
        assert abs(corner_error(gate_after(0.8, BROW_DY - 3 / S), side) - old) < 1e-9


def test_a_brow_come_down_from_its_first_frames_moves_the_window():
    for side in "rl":
        assert corner_error(NodGate(False), side) > 0.1
        assert corner_error(gate_after(0.8, 0.16), side) < 0.03         # calibrated at cap12's face-on 0.15


def test_the_window_top_moves_continuously_with_the_brow():
    g = gate_after(0.8, 0.15)
    tops = []
    for h in np.linspace(0.15, 0.06, 40):
        uv, conf = frame_at(h)
        row = g.rows(uv, conf, MEAN_UV, _BROW_SIDES, _EYE_SIDES)["r"]
        mv = MEAN_UV[_EYE_SIDES["r"], 1].mean()
        tops.append(min(max(mv - eyes.EYE_ABOVE * S, row + eyes.BROW_GAP * S), mv - eyes.EYE_MIN_ABOVE * S))
    steps = np.diff(tops)
    assert (steps >= -1e-9).all() and steps.max() < 0.01 * S                  # no jump as the gate opens
    assert tops[0] == MEAN_UV[_EYE_SIDES["r"], 1].mean() - eyes.EYE_ABOVE * S    # face on: the earlier top
    assert tops[-1] > tops[0] + 0.05 * S
