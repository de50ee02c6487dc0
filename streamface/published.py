"""`--published`: the published method end to end, to compare with streamface's own.

At every step where streamface departs from the thesis, the thesis's way (or, where
the thesis gives none that runs on video, the project's first implementation of
it):

- extraction (§3.4): the patch finder's lids and brow bands, the mouth's corners and
  upper lip by the lips' colour, parted corners at the dark wedge, no teeth cue, the
  lower lip's edge on a row boundary, the lips' line through every column (`EXTRACTOR`);
- fitting (§3): the muscles' reach scaled by the pre-alignment (`REACH`), on the
  thesis's exclusive zones (one muscle per vertex);
- the neutral: the plain median of the first second, kept (no `temporal.rest_gate`);
- normalisation (§4.3): translation, roll and scale (the outer eye corners') only; no head pose drawn;
- parameters (eq. 4.1-4.4): the thesis solver, the lids from it (not from the EAR);
- synthesis (§4.5): the deformed personal model drawn with its photo, without the
  later layers (teeth bands, the photo's shut eyes, lips and the skin around the
  mouth carried with the corners, the lips' motion smoothed along them, folds
  smoothed out, eyeballs stretched) (`RENDERER`).

The video steps the thesis has no counterpart for stay on: the face tracked between
frames, the points' and the channels' One Euro filters (`--no-smooth` turns the
channels' off) and the blink flags in the recording.
"""
from __future__ import annotations

from dataclasses import replace

#: `Extractor` keyword arguments of the published extraction.
EXTRACTOR = {"lids": "blob", "brows": "band", "mouth_corners": "colour", "fringe_brows": False,
             "parted_corners": "wedge", "upper_lip": "colour", "teeth_opening": False, "subpixel_lips": False,
             "line_inside": False, "colour_on_line": False, "line_follow": False,
             "line_local_end": False, "lip_gap_cutoff": None, "mouth_row_cutoff": None,
             "open_corner_gain": None, "settle_acquisition": False,
             "closed_valley": None, "open_colour": False,
             "register_lids": False, "hair_strands": False, "lash_trace": False,
             "eye_below_brow": False, "closure_corners": False}
#: `fit_neutral`'s reach (see `model.fitting.REACHES`).
REACH = "prealign"
#: `TargetRenderer` keyword arguments beyond the command line's (--lids stretched sets shut_eyes).
RENDERER = {"lip_carry": False, "unfold": False, "eye_stretch": False, "mouth_skin": False, "lip_smooth": False,
            "jaw": False}
#: The command-line options --published sets, as argparse destinations and values.
OPTIONS = {"solver": "thesis", "zones": "exclusive", "pose_normalise": "2d", "no_pose": True,
           "fixed_neutral": True, "mouth": "squeezed", "lids": "stretched", "rest_gate": "off"}


def published_target(target):
    """`target` (a `Target`, or None for the generic model) with its personal model's
    muscles reaching as the thesis's (`REACH`); a new Target, the photo's fit unchanged."""
    if target is None:
        return None
    return replace(target, model=replace(target.model, reach=REACH))


def retargeter_options(published: bool) -> dict:
    """`Retargeter` keyword arguments that --published adds ({} without it): the
    published extractor, reach, the lids from the solver instead of the EAR, each eye's
    blinks on its own, and the whole face in units of the outer eye corners' distance."""
    if not published:
        return {}
    from streamface.vision.extract import Extractor
    return {"extractor": Extractor(**EXTRACTOR), "reach": REACH, "eyes_from_ear": False, "pair_eyes": False,
            "scale": "eyes"}


def load_published_target(photo):
    """The photo at `photo` as the published method's target (`OPTIONS`' zones and mouth,
    `REACH`; its closed lips' corners by their colour, as before `target.CLOSED_LIP_CORNERS`, its
    eye corners the extractor's, whatever `target.EYE_CORNERS` says);
    None without a photo (the generic model)."""
    if photo is None:
        return None
    from streamface.target import load_target
    return published_target(load_target(photo, OPTIONS["zones"], OPTIONS["mouth"], closed_corners="colour",
                                        eye_corners="blob"))


def renderer_options() -> dict:
    """`TargetRenderer` keyword arguments of the published drawing: zones, lids, `RENDERER`."""
    return {"zones": OPTIONS["zones"], "shut_eyes": OPTIONS["lids"] == "shut", **RENDERER}


def retargeter_kwargs() -> dict:
    """Every `Retargeter` keyword argument of the published method but the renderer,
    smoothing and calibration length: solver, pose, normalisation, fixed neutral,
    extractor, reach and lids."""
    return {"method": OPTIONS["solver"], "pose": not OPTIONS["no_pose"], "pose_normalise": OPTIONS["pose_normalise"],
            "adaptive_neutral": not OPTIONS["fixed_neutral"], "rest_gate": OPTIONS["rest_gate"] == "on",
            **retargeter_options(True)}


def add_option(p) -> None:
    """--published on an argparse parser."""
    p.add_argument("--published", action="store_true",
                   help="the published method end to end, to compare: the thesis's solver, zones, "
                        "normalisation, neutral, extraction, muscle reach and drawing, no head pose "
                        "(streamface/published.py lists them)")


def apply_to_args(args, parser, argv: list[str], options: dict | None = None) -> None:
    """Set `options` (default `OPTIONS`: argparse destination -> value) on parsed `args`
    when `args.published`; a `StreamfaceError` if the command line (`argv`) also chose one
    of them otherwise (`parser`, the sub-command's, gives each one's default; an option
    named in `argv` counts even at its default)."""
    if not getattr(args, "published", False):
        return
    from streamface.errors import StreamfaceError
    for dest, value in (OPTIONS if options is None else options).items():
        if not hasattr(args, dest):
            continue
        flag = "--" + dest.replace("_", "-")
        # (argparse takes an unambiguous prefix of a flag for the flag)
        named = any(a.startswith("--") and len(a.partition("=")[0]) > 2 and flag.startswith(a.partition("=")[0])
                    for a in argv)
        given = getattr(args, dest)
        if given != value and (named or given != parser.get_default(dest)):
            raise StreamfaceError(f"--published sets {flag} {value}; leave {flag} out")
        setattr(args, dest, value)
