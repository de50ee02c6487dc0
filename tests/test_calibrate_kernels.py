"""The adaptive neutral's kernels give their NumPy expressions' numbers to the bit
(`temporal._calibrate_kernels`; the oracles are the expressions `NeutralCalibration` ran)."""
import numpy as np

from streamface.temporal._calibrate_kernels import ramp_toward, shifted


def test_the_ramp_kernel_moves_the_neutral_as_the_numpy_expression_did():
    rng = np.random.default_rng(0)
    for _ in range(200):
        in_use, target = rng.normal(0, 0.5, (26, 2)), rng.normal(0, 0.5, (26, 2))
        target[rng.random((26, 2)) < 0.1] = np.nan                 # points the estimate lacks stay
        a = float(1.0 - np.exp(-rng.uniform(0, 0.2) / rng.uniform(0.5, 60)))
        out = np.empty((26, 2))
        ramp_toward(in_use, target, a, out)
        assert out.tobytes() == np.where(np.isfinite(target), in_use + a * (target - in_use), in_use).tobytes()


def test_the_shift_kernel_is_q_plus_the_nan_to_num_of_the_neutrals_difference():
    rng = np.random.default_rng(1)
    for _ in range(200):
        q, sn, iu = (rng.normal(0, 0.5, (26, 2)) for _ in range(3))
        sn[rng.random((26, 2)) < 0.1] = np.nan
        iu[rng.random((26, 2)) < 0.05] = np.inf
        sn[rng.random((26, 2)) < 0.05] = np.inf
        q[rng.random((26, 2)) < 0.05] = np.nan
        out = np.empty((26, 2))
        with np.errstate(invalid="ignore"):
            shifted(q, sn, iu, out)
            want = q + np.nan_to_num(sn - iu)
        assert out.tobytes() == want.tobytes()
