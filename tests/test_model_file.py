import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from streamface import params as P
from streamface.errors import ModelFileError
from streamface.model import face as F
from streamface.points import POINT_NAMES

ROOT = Path(__file__).resolve().parents[1]


def test_generic_model_shape(model):
    assert model.n_vertices >= 400
    v = model.vertices
    assert v[:, 1].max() > 0.7 and v[:, 1].min() < -1.25        # forehead to chin
    assert v[:, 0].min() < -0.75 and v[:, 0].max() > 0.75       # ear to ear
    assert np.ptp(v[:, 2]) > 0.25                               # a surface with depth
    a, b, c = (v[model.triangles[:, k], :2] for k in range(3))
    signed = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    assert (signed > 0).all(), "every triangle is counter-clockwise seen from the front"
    assert {"eyeball_r", "eyeball_l", "mouth_cavity"} <= set(model.parts)


def test_openings_have_distinct_rows(model):
    for up, lo in (("lid_upper_r", "lid_lower_r"), ("lid_upper_l", "lid_lower_l"),
                   ("lip_upper_inner", "lip_lower_inner")):
        u, low = model.rows[up], model.rows[lo]
        assert u[0] == low[0] and u[-1] == low[-1], "rows share their corners"
        assert not set(u[1:-1]) & set(low[1:-1]), "inner vertices of the rows are distinct"
        assert len(u) >= 5


def test_feature_and_muscle_points(model):
    assert len(model.feature_points) == len(POINT_NAMES)
    fp = dict(zip(POINT_NAMES, model.feature_points))
    v = model.vertices
    assert v[fp["eye_r_outer"], 0] < 0 < v[fp["eye_l_outer"], 0]      # subject's right = -x
    assert np.allclose(v[fp["eye_r_outer"], :2], [-0.5, 0.0]) and np.allclose(v[fp["eye_l_outer"], :2], [0.5, 0])
    assert v[fp["brow_r_mid"], 1] > v[fp["eye_r_upper_outer"], 1] > v[fp["eye_r_lower_outer"], 1]
    assert v[fp["lip_upper_outer"], 1] > v[fp["lip_upper_inner"], 1] > v[fp["lip_lower_inner"], 1] \
        > v[fp["lip_lower_outer"], 1]
    for ch, vid in zip(P.CHANNELS, model.muscle_points):
        m = ch if ch in F.MUSCLES else "orbicularis_oris"
        assert model.owner[vid] == F.MUSCLES.index(m), f"M.P. of {ch} lies in its own zone"


def test_every_muscle_has_a_zone_and_zones_are_exclusive(model):
    counts = np.bincount(model.owner[model.owner >= 0], minlength=F.N_MUSCLES)
    assert (counts > 0).all()
    assert model.owner.shape == (model.n_vertices,)      # one owner per vertex, by construction


def test_builder_reproduces_the_shipped_model(tmp_path):
    out = tmp_path / "face.json"
    subprocess.run([sys.executable, str(ROOT / "tools" / "build_face_model.py"), "--out", str(out)],
                   check=True, capture_output=True)
    assert json.loads(out.read_text()) == json.loads(F.default_model_path().read_text())


def _damaged(tmp_path, mutate):
    data = json.loads(F.default_model_path().read_text())
    mutate(data)
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(data))
    return p


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d["triangles"].__setitem__(0, [0, 1, 10 ** 6]), "out of range"),
    (lambda d: d["triangles"].__setitem__(0, [5, 5, 6]), "degenerate"),
    (lambda d: d["zones"]["corrugator_r"].append(d["zones"]["orbicularis_oris"][0]), "not exclusive"),
    (lambda d: d["feature_points"].pop("nostril_l"), "nostril_l"),
    (lambda d: d.__setitem__("version", 99), "version"),
    (lambda d: d["linear_muscles"][0].__setitem__("r2", 0.0), "invalid geometry"),
    (lambda d: d["vertices"].__setitem__(3, [0.0, "x", 0.0]), "numeric"),
])
def test_damaged_file_gives_clear_error(tmp_path, mutate, message):
    with pytest.raises(ModelFileError, match=message) as e:
        F.load(_damaged(tmp_path, mutate))
    assert "damaged face model file" in str(e.value) and "\n" not in str(e.value)


def test_truncated_and_missing_files(tmp_path):
    p = tmp_path / "cut.json"
    p.write_text(F.default_model_path().read_text()[:5000])
    with pytest.raises(ModelFileError, match="not readable JSON"):
        F.load(p)
    with pytest.raises(ModelFileError, match="not found"):
        F.load(tmp_path / "nope.json")
