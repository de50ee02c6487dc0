import numpy as np
import pytest

from streamface import params as P
from streamface import points


def test_channel_order_and_ranges():
    assert P.N_CHANNELS == 22
    assert P.CHANNELS[:4] == ("zygomatic_major_r", "zygomatic_major_l",
                              "angular_depressor_r", "angular_depressor_l")
    assert P.CHANNELS[-4:] == ("orbicularis_oculi_r", "orbicularis_oculi_l",
                               "orbicularis_oris_vertical", "orbicularis_oris_radial")
    assert (P.LOWER[:18] == 0).all() and (P.LOWER[18:] == -1).all() and (P.UPPER == 1).all()


def test_clamp_clips_and_neutralises_non_finite():
    p = np.full(22, 3.0)
    p[0], p[1], p[20] = np.nan, -np.inf, -7.0
    q = P.clamp(p)
    assert q[0] == 0 and q[1] == 0 and q[20] == -1 and q[2] == 1
    with pytest.raises(ValueError):
        P.clamp(np.zeros(21))


def test_from_dict_and_mirror():
    p = P.from_dict({"zygomatic_major_r": 0.7, "orbicularis_oculi_l": 0.4, "orbicularis_oris_radial": 0.2})
    m = P.mirror(p)
    assert m[P.CHANNEL_INDEX["zygomatic_major_l"]] == 0.7
    assert m[P.CHANNEL_INDEX["orbicularis_oculi_r"]] == 0.4
    assert m[P.CHANNEL_INDEX["orbicularis_oris_radial"]] == 0.2
    assert np.array_equal(P.mirror(m), p)
    with pytest.raises(ValueError, match="unknown muscle channel"):
        P.from_dict({"zygomatic": 1.0})


def test_point_set():
    assert points.N_POINTS == 26 and len(set(points.POINT_NAMES)) == 26
    assert points.POINT_NAMES[points.EYE_R[0]] == "eye_r_outer"
    assert points.POINT_NAMES[points.EYE_L[3]] == "eye_l_inner"
    assert points.mirror_name("brow_r_mid") == "brow_l_mid"
    assert points.mirror_name("nostril_l") == "nostril_r"
    assert points.mirror_name("lip_upper_inner") == "lip_upper_inner"
    cols = points.csv_columns()
    assert cols[:2] == ["brow_r_inner_x", "brow_r_inner_y"] and len(cols) == 52
