"""--published: the published method end to end (streamface/published.py)."""
import csv

import numpy as np
import pytest

from cli_runner import run_cli, synth_actor
from streamface import expressions as E
from streamface import params as P
from streamface.cli import build_parser
from streamface import published as PUB
from streamface.errors import StreamfaceError
from streamface.model.deform import Deformer
from streamface.samples import CLIP, PHOTO
from streamface.solve.frame import FrameSolver
from streamface.vision.image_points import points_of_image


def parsed(*argv):
    """retarget's parsed arguments with --published applied, as `cli.main` applies it."""
    argv = ["retarget", str(CLIP), "--out", "null", *argv]
    args = build_parser().parse_args(argv)
    PUB.apply_to_args(args, args.subparser, argv)
    return args


def test_published_sets_every_option_it_names():
    args = parsed("--published")
    assert {k: getattr(args, k) for k in PUB.OPTIONS} == PUB.OPTIONS
    plain = parsed()
    assert plain.solver == "lsq" and plain.zones == "shared" and not plain.no_pose and not plain.published


def test_published_refuses_an_option_it_sets_otherwise():
    with pytest.raises(StreamfaceError, match="--published sets --solver thesis; leave --solver out"):
        parsed("--published", "--solver", "lsq")          # lsq is the default: named, it still counts
    with pytest.raises(StreamfaceError, match="--zones exclusive"):
        parsed("--published", "--zones=overlap")
    assert parsed("--published", "--solver", "thesis").solver == "thesis"   # the same value is fine


def test_published_extractor_and_target():
    ex = PUB.retargeter_options(True)["extractor"]
    assert ex._brows is None and ex._eyes is None and not ex._fringe_brows     # the band brows, the blob lids
    # every way of extracting is decided for --published (a new Extractor switch must be), and
    # each one it sets otherwise than streamface reaches the extractor
    import inspect
    from streamface.vision.extract import Extractor
    keywords = inspect.signature(Extractor).parameters
    not_ways = {"detector", "lost_after", "smooth", "min_cutoff", "beta", "offsets", "lid_gain", "brow_window"}
    assert set(PUB.EXTRACTOR) == set(keywords) - not_ways       # (tracking, its filter, offsets, a window)

    def state(e):
        return (e._mouth_options, e._fringe_brows, e._eye_ways, e._brows is None, e._eyes is None,
                e._settle, e._corner_hold.enabled,
                e._filter.lip_gap is None, tuple(e._filter.points.min_cutoff))

    for key, value in PUB.EXTRACTOR.items():
        assert (state(Extractor(**{key: value})) != state(Extractor())) == (value != keywords[key].default), key
    assert PUB.retargeter_options(False) == {}
    from streamface.target import load_target
    target = load_target(PHOTO, "exclusive", "squeezed")
    pub = PUB.published_target(target)
    assert target.model.reach == "eye" and pub.model.reach == PUB.REACH
    assert pub.image is target.image and pub.model.vertices is target.model.vertices
    assert PUB.published_target(None) is None


def test_the_reach_reaches_the_subjects_model():
    """FrameSolver(reach=) fits the subject's model with it: the same channel moves its
    skin by other amounts than the default reach (the sample photo's pre-alignment is not 1)."""
    pts = points_of_image(PHOTO)
    a, b = FrameSolver(pts), FrameSolver(pts, reach="prealign")
    assert a.neutral.reach == "eye" and b.neutral.reach == "prealign"
    q = E.preset("mouth_open")
    da = Deformer(a.neutral).apply(q) - a.neutral.vertices
    db = Deformer(b.neutral).apply(q) - b.neutral.vertices
    assert np.abs(da).max() > 0.01 and np.abs(da - db).max() > 1e-3


@pytest.fixture(scope="module")
def mouth_clip(tmp_path_factory):
    """A synthetic actor (the shaded generic model): at rest, then its mouth open."""
    d = tmp_path_factory.mktemp("published")
    seq = [P.zeros()] * 30 + [E.preset("mouth_open")] * 10
    return synth_actor(d, seq), seq


def test_retarget_published_runs_the_thesis_solver_and_keeps_the_head_still(tmp_path, mouth_clip):
    video, seq = mouth_clip
    rec = tmp_path / "rec.csv"
    res = run_cli("retarget", video, "--published", "--out", tmp_path / "out.mp4", "--params-out", rec,
                  "--size", "128", "--msaa", "0")
    assert res.returncode == 0, res.stderr
    rows = list(csv.DictReader(rec.open()))
    assert len(rows) == len(seq)
    opening = np.array([float(r["orbicularis_oris_vertical"] or "nan") for r in rows])
    assert np.nanmedian(opening[30:]) > np.nanmedian(opening[:30]) + 0.2     # the mouth opens
    bad = run_cli("retarget", video, "--published", "--no-pose", "--pose-normalise", "3d", "--out", "null")
    assert bad.returncode == 2 and "leave --pose-normalise out" in bad.stderr and "Traceback" not in bad.stderr


def test_an_abbreviated_flag_counts_as_named():
    """argparse takes `--solv` for `--solver`: named at the default, --published still refuses it."""
    with pytest.raises(StreamfaceError, match="leave --solver out"):
        parsed("--published", "--solv", "lsq")
    with pytest.raises(StreamfaceError, match="leave --pose-normalise out"):
        parsed("--published", "--pose-n=3d")


def test_every_command_with_an_adaptive_neutral_takes_neutral_frame():
    parser = build_parser()
    for argv in (["retarget", "x", "--out", "null"], ["solve", "x", "--out", "p.csv"], ["live"], ["bench", "x"]):
        assert parser.parse_args(argv + ["--neutral-frame", "image"]).neutral_frame == "image"
        assert parser.parse_args(argv + ["--rest-gate", "off"]).rest_gate == "off"
