"""The dead zone's relaxed solve against the unrelaxed one (`MuscleSolver(relax=False)`)."""
import numpy as np

from streamface import params as P
from streamface.solve.solvers import DEADZONE, MuscleSolver


def test_relaxing_reads_a_kept_channel_at_full_strength(model, deformer):
    # a smile of the right zygomatic at 0.4: the L1 term alone shrinks it by about the
    # dead zone's width; the relaxed solve (the default) solves the kept channels again
    # without it and reads it as the plain solve does; both keep the same channels at 0
    z = P.CHANNEL_INDEX["zygomatic_major_r"]
    c = np.zeros(P.N_CHANNELS)
    c[z] = 0.4
    v = deformer.apply(c)
    plain = MuscleSolver(model, deadzone=0.0).solve(v).params
    relaxed = MuscleSolver(model).solve(v).params
    shrunk = MuscleSolver(model, relax=False).solve(v).params
    assert abs(relaxed[z] - plain[z]) < 0.02
    assert shrunk[z] < relaxed[z] - 0.3 * DEADZONE
    assert np.array_equal(relaxed == 0.0, shrunk == 0.0)

