"""benchmarks/fidelity_options.py: --published sets every method option of fidelity.py."""
import argparse
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import fidelity_options as FO  # noqa: E402

from streamface import published as PUB  # noqa: E402
from streamface.errors import StreamfaceError  # noqa: E402


def parser():
    ap = argparse.ArgumentParser()
    FO.add_options(ap)
    return ap


def parsed(*argv):
    """fidelity.py's method options parsed from `argv`, --published applied as its main applies it."""
    ap = parser()
    args = ap.parse_args(list(argv))
    FO.apply_published(args, ap, list(argv))
    return args


def test_every_method_option_has_a_published_value():
    """A new option without a value in PUBLISHED would be the newer way under --published unseen."""
    ap = parser()
    dests = {a.dest for a in ap._actions} - {"help", "published"}
    assert dests == set(FO.PUBLISHED)
    flags = {s for a in ap._actions for s in a.option_strings}
    assert all("--" + d.replace("_", "-") in flags for d in FO.PUBLISHED)    # what a refusal names


def test_published_sets_them_all_and_refuses_another_value():
    args = parsed("--published")
    assert {d: getattr(args, d) for d in FO.PUBLISHED} == FO.PUBLISHED
    assert parsed().mouth == "teeth" and not parsed().fixed_neutral
    assert parsed("--published", "--fixed-neutral").fixed_neutral          # the same value is fine
    with pytest.raises(StreamfaceError, match="--published sets --mouth squeezed"):
        parsed("--published", "--mouth", "teeth")                          # the default, named
    with pytest.raises(StreamfaceError, match="--no-lid-depth"):
        parsed("--published", "--no-lid-depth")


def test_published_switches_draw_and_solve_as_streamface_published():
    """The switches PUBLISHED sets give what `streamface.published` gives where both name
    one, so the merged options do not hide a disagreement."""
    args = parsed("--published")
    args.published = False                                  # the switches' own options only
    own_render, own_rt = FO.render_options(args), FO.retargeter_options(args)
    pub_render = PUB.renderer_options()
    assert {k: own_render[k] for k in pub_render if k in own_render} == \
        {k: v for k, v in pub_render.items() if k in own_render}
    pub_rt = PUB.retargeter_kwargs()
    shared = set(own_rt) & set(pub_rt)
    assert {"rest_gate", "pair_eyes", "scale"} <= shared and {k: own_rt[k] for k in shared} == {k: pub_rt[k] for k in shared}
    assert "extractor" not in own_rt           # the published extractor (PUB.EXTRACTOR) is not overridden
    args.published = True
    assert FO.render_options(args)["zones"] == "exclusive" and FO.retargeter_options(args)["method"] == "thesis"


def test_fidelity_main_refuses_a_conflict():
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    import fidelity
    assert fidelity.main(["--published", "--head-depth", "relief", "--no-observer"]) == 2
