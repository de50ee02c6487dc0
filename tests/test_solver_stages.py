"""benchmarks/solver_stages.py: the rest frames' table per block of frames."""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import solver_stages  # noqa: E402

from streamface import params as P  # noqa: E402


def test_each_block_names_the_channel_above_threshold_at_its_rest_frames():
    n = 30
    params = np.zeros((n, P.N_CHANNELS))
    corrugator, lid = P.CHANNELS.index("corrugator_l"), P.CHANNELS.index("orbicularis_oculi_l")
    params[10:20, corrugator] = 0.5          # the second block's brows lowered at rest
    params[:, lid] = 0.9                     # the eyes are not an expression of the face at rest
    params[12] = np.nan                      # a frame not solved
    rest = np.ones(n, bool)
    rest[25:] = False                        # the last block: 5 rest frames, enough
    rows = solver_stages.rest_block_rows("clip", rest, params, 10)
    assert len(rows) == 3
    assert "| 0-9 | 10 | 0% |" in rows[0] and "corrugator" not in rows[0]
    assert "| 10-19 | 9 | 100% | corrugator_l 100% (+0.50)" in rows[1]
    assert "| 20-29 | 5 | 0% |" in rows[2]
    rest[22:] = False                        # 2 rest frames left in the last block: left out
    assert len(solver_stages.rest_block_rows("clip", rest, params, 10)) == 2
