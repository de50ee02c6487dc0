import numpy as np
import pytest

from streamface import params as P
from streamface.solve.normalize import normalize_points
from streamface.temporal import rest_gate as G
from streamface.temporal.calibrate import NeutralCalibration, rest_measures

from test_calibrate import FPS, face_points, retarget, smiling_clip  # noqa: F401  (a fixture)

BROWS = [i for i, n in enumerate(P.CHANNELS) if n.startswith(("frontalis", "corrugator"))]
EYES = [i for i, n in enumerate(P.CHANNELS) if n.startswith("orbicularis_oculi")]
MOUTH = [i for i in range(P.N_CHANNELS) if i not in BROWS and i not in EYES]
CENTRE = np.array([0.0, 1.2, -0.05, 0.9, 0.9])
SD = np.array([0.002, 0.02, 0.01, 0.005, 0.005])


def test_a_frame_within_the_rest_scatter_holds_the_mouth_and_brows_but_not_the_eyes():
    f = G.factors(CENTRE + 0.3 * SD, CENTRE, SD)
    assert (f[MOUTH] == 0).all() and (f[BROWS] == 0).all() and (f[EYES] == 1).all()


def test_each_part_is_gated_by_its_own_farthest_measure():
    m = CENTRE.copy()
    m[1] += 3 * SD[1]                                 # the mouth widened, three sds
    f = G.factors(m, CENTRE, SD)
    assert (f[MOUTH] == 1).all() and (f[BROWS] == 0).all()
    m = CENTRE.copy()
    m[4] -= 1.25 * SD[4]                              # the left brow lowered, between the ramp's ends
    f = G.factors(m, CENTRE, SD)
    expected = (1.25 - G.GATE_FROM) / (G.GATE_FULL - G.GATE_FROM)
    assert f[BROWS] == pytest.approx(np.full(len(BROWS), expected)) and (f[MOUTH] == 0).all()


def test_a_part_without_measures_is_not_gated():
    m = CENTRE.copy()
    m[:3] = np.nan                                    # the mouth not found
    f = G.factors(m, CENTRE, SD)
    assert (f[MOUTH] == 1).all() and (f[BROWS] == 0).all()


def test_the_rest_spread_is_robust_and_never_below_its_floor():
    rng = np.random.default_rng(3)
    m = CENTRE + rng.normal(0, 1, (400, 5)) * SD
    m[:, 0] = 0.0                                      # lips closed in every frame
    m[:20, 1] = 5.0                                    # a few wild frames
    centre, sd = G.rest_spread(m)
    assert sd[0] == G.MIN_SD
    np.testing.assert_allclose(sd[1:], SD[1:], rtol=0.2)
    np.testing.assert_allclose(centre[1:], CENTRE[1:], atol=0.2 * SD[1:].max())


def head_stream(cal, frames, t0=0):
    """Feed normalised frames through `correct_head` (as the solver does)."""
    for i, p in enumerate(frames, start=t0):
        cal.correct_head(normalize_points(p), i / FPS)


def test_the_calibration_gates_only_after_a_head_frame_re_estimate():
    """Before the first head-frame re-estimate nothing is gated; after it, a rest frame's
    mouth and brow channels are held at 0 and a smiling frame's pass whole."""
    rng = np.random.default_rng(11)
    rest = [face_points(P.zeros(), rng) for _ in range(3 * FPS)]
    cal = NeutralCalibration(FPS, ramp_s=1.0, ramp_growth=0.0)
    for p in rest[:FPS]:
        cal.add(p)
    cal.start_head(cal.solver_neutral)
    params = np.full(P.N_CHANNELS, 0.4)
    head_stream(cal, rest[FPS:FPS + 5])
    assert cal.rest_spread is None
    np.testing.assert_array_equal(cal.gate(params), params)
    head_stream(cal, rest[FPS + 5:], FPS + 5)
    assert cal.rest_spread is not None
    centre, sd = cal.rest_spread
    quiet = face_points(P.zeros(), rng, noise=0.0)     # the rest face itself, without the noise
    assert (np.abs(rest_measures(normalize_points(quiet)[None])[0] - centre) < G.GATE_FROM * sd).all()
    head_stream(cal, [quiet], 3 * FPS)
    g = cal.gate(params)
    assert (g[MOUTH] == 0).all() and (g[BROWS] == 0).all() and (g[EYES] == 0.4).all()
    smile = np.zeros(P.N_CHANNELS)
    smile[P.CHANNEL_INDEX["zygomatic_major_r"]] = smile[P.CHANNEL_INDEX["zygomatic_major_l"]] = 0.8
    head_stream(cal, [face_points(smile, rng)], 3 * FPS + 1)
    np.testing.assert_array_equal(cal.gate(params)[MOUTH], params[MOUTH])


def test_a_trusted_neutral_is_never_gated():
    rng = np.random.default_rng(5)
    cal = NeutralCalibration(FPS)
    cal.fixed(face_points(P.zeros(), rng))
    cal.start_head(np.zeros((26, 2)))
    head_stream(cal, [face_points(P.zeros(), rng) for _ in range(3 * FPS)])
    params = np.full(P.N_CHANNELS, 0.4)
    assert cal.rest_spread is None
    np.testing.assert_array_equal(cal.gate(params), params)


def test_the_retargeter_takes_a_parts_channels_at_the_gates_factor_only_when_asked(smiling_clip):
    """A rendered clip (a smile for a second, then at rest) with a 1 s first estimate,
    without the channels' filter: the solve does not depend on the gate, so the gated
    run's mouth and brow channels are the plain run's times a factor in [0, 1] (and
    the eyes the same), below 1 somewhere once the head-frame neutral is re-estimated;
    off is the default."""
    plain = retarget(smiling_clip, calibration_frames=FPS)
    assert not retarget.last.rest_gate
    gated = retarget(smiling_clip, calibration_frames=FPS, rest_gate=True)
    assert retarget.last.calibration.rest_spread is not None
    parts = MOUTH + BROWS
    assert (np.abs(gated[:, parts]) <= np.abs(plain[:, parts]) + 1e-12).all()
    assert (np.sign(gated[:, parts]) * np.sign(plain[:, parts]) >= 0).all()
    np.testing.assert_array_equal(gated[:, EYES], plain[:, EYES])
    np.testing.assert_array_equal(gated[:FPS // 2], plain[:FPS // 2])    # no rest scatter yet
    assert (np.abs(gated[:, parts]) < np.abs(plain[:, parts]) - 0.05).any()
