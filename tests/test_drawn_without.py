"""benchmarks/drawn_without.py: a stored stream with channels or angles left out."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import drawn_without  # noqa: E402

from streamface import params as P  # noqa: E402


def _arrays(n=30, seed=1):
    rng = np.random.default_rng(seed)
    return {"params": rng.uniform(0.1, 1, (n, 22)), "poses": rng.normal(0, 5, (n, 6)), "fps": np.array(25.0)}


def test_only_the_named_channels_and_angles_are_left_out_and_the_input_is_untouched():
    z = _arrays()
    keep = {k: v.copy() for k, v in z.items()}
    out = drawn_without.without(z, ["orbicularis_oris_vertical"], ["yaw"])
    v = P.CHANNEL_INDEX["orbicularis_oris_vertical"]
    assert (out["params"][:, v] == 0).all() and (out["poses"][:, 0] == 0).all()
    others = np.arange(22) != v
    assert np.array_equal(out["params"][:, others], keep["params"][:, others])
    assert np.array_equal(out["poses"][:, 1:], keep["poses"][:, 1:])
    for k in z:
        assert np.array_equal(z[k], keep[k])


def test_the_command_writes_the_edited_stream_and_refuses_unknown_names(tmp_path):
    work, out = tmp_path / "w", tmp_path / "o"
    work.mkdir()
    np.savez(work / "clip.npz", **_arrays())
    assert drawn_without.main([str(work), str(out), "--clip", "clip", "--angles", "pitch"]) == 0
    z = np.load(out / "clip.npz")
    assert (z["poses"][:, 1] == 0).all() and (z["poses"][:, 0] != 0).all()
    assert drawn_without.main([str(work), str(out), "--clip", "clip", "--channels", "smile"]) == 2
    with pytest.raises(ValueError):
        drawn_without.without(_arrays(), angles=["tilt"])
