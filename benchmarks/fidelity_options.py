"""`benchmarks/fidelity.py`'s method options: their flags, --published's values, and the
`TargetRenderer`, `Retargeter` and target keyword arguments they give.

--published sets every method option at once (`PUBLISHED`, applied as `retarget
--published` applies `streamface.published.OPTIONS`: a method option named otherwise on
the command line is refused), so a run is the published method end to end, as
`streamface retarget --published` draws it.
"""
from __future__ import annotations

import json

from streamface import published as PUB
from streamface.cli_types import parse_pair
from streamface.model.mouth_inside import TONGUE_PLACES
from streamface.pipeline.retargeter import Smoothing
from streamface.solve.head_size import SCALE, SCALES
from streamface.target import CLOSED_CORNERS, EYE_CORNER_WAYS, MOUTH_MODES, load_target
from streamface.temporal.calibrate import HELD_PARTS
from streamface.vision.extract import Extractor

#: --published's value of every method option (argparse destinations). From
#: `streamface.published` where it names the option; the way before where the option has
#: no effect on the published method (a fixed neutral: nothing re-estimated, so no brows
#: held nor a frame to re-estimate in; no head pose, so no pose ahead nor head motion; no
#: eyeball stretch to squeeze; the squeezed mouth has no teeth to taper nor lit inside; the band
#: brows no tracker window; no jaw skin; the 2-D normalisation no far brows' nod depth); and
#: `retarget --published`'s own (the renderer's defaults) for the drawn depth, which
#: changes the unposed drawing too and which `streamface.published` leaves at streamface's way.
_PUB_RT = PUB.retargeter_options(True)          # (builds the published Extractor: once)
PUBLISHED = {
    "fixed_neutral": PUB.OPTIONS["fixed_neutral"], "rest_gate": PUB.OPTIONS["rest_gate"],
    "mouth": PUB.OPTIONS["mouth"], "no_shut_eyes": PUB.OPTIONS["lids"] == "stretched",
    "no_pair_eyes": not _PUB_RT["pair_eyes"],
    "line_local_end": PUB.EXTRACTOR["line_local_end"], "brow_window": None,
    "no_lip_gap": False, "no_mouth_rows": False, "no_hair_strands": False, "lash_trace": False, "eye_below_brow": False,   # PUB.EXTRACTOR passed whole
    "closure_corners": False,
    "no_open_corners": False, "no_settle": False, "no_line_local_end": False,
    "no_closed_valley": False, "open_colour": False,
    "no_eye_stretch": not PUB.RENDERER["eye_stretch"], "no_lip_carry": not PUB.RENDERER["lip_carry"],
    "no_mouth_skin": not PUB.RENDERER["mouth_skin"], "no_lip_smooth": not PUB.RENDERER["lip_smooth"],
    "jaw": "on" if PUB.RENDERER["jaw"] else "off", "jaw_options": None,
    "brow_neutral": "followed", "neutral_frame": "image", "pose_ahead": 0, "head_motion": "outline",
    "no_eye_squeeze": True, "shut_fade_from": None, "shut_mask": "touching", "lower_teeth_taper": 0.0, "upper_teeth_hold": 0.0,
    "tongue_at": "bowl", "closed_corners": "colour", "eye_corners": "blob", "far_brow_nod": 0.0,
    "brow_pitch_s": 0.0, "no_corner_guard": True,
    "smooth_brows": None,                    # the channels' One Euro stay on (streamface.published)
    "head_depth": "real", "no_lid_depth": False, "no_jaw_outline": False, "jaw_smooth": False,
    "corner_fall": 0.0, "head_tip": 0.0, "lip_options": None, "skirt_bend": False, "scale": _PUB_RT["scale"],
}


def add_options(ap) -> None:
    """The method options (every one of `PUBLISHED`) and --published on argparse parser `ap`."""
    ap.add_argument("--fixed-neutral", action="store_true",
                    help="the earlier neutral: the median of the first --calibration (default 1) seconds, kept")
    ap.add_argument("--pose-ahead", type=int, default=None,
                    help="Retargeter's pose_ahead (pipeline.pose_ahead; default: its own, 1; 0: the way before)")
    add_extractor_options(ap)
    ap.add_argument("--no-pair-eyes", action="store_true",
                    help="the blink tracker reads each eye on its own (Retargeter(pair_eyes=False))")
    ap.add_argument("--rest-gate", choices=("on", "off"), default="off",
                    help="Retargeter's rest_gate (temporal.rest_gate; off, the default: none)")
    ap.add_argument("--brow-neutral", choices=("held", "followed"), default="held",
                    help="the brows' adaptive neutral held at the first estimate (default) or re-estimated "
                         "with the other parts' (followed: as before); Retargeter's neutral_held")
    ap.add_argument("--smooth-brows", type=parse_pair, default=None, metavar="HZ,BETA",
                    help="the brow channels' One Euro (default: Smoothing's, temporal.channel_smoothing.BROW_SMOOTHING; 1,1.5: as before)")
    ap.add_argument("--brow-window", type=parse_pair, default=None, metavar="ABOVE,BELOW",
                    help="the brow tracker's profile rows about the mean brow point, model units "
                         "(default: brow_tracking's ABOVE, BELOW; 0.16,0.08 narrow, 0.22,0.12 wide); Extractor's brow_window")
    ap.add_argument("--scale", choices=SCALES, default=SCALE,
                    help="the unit the solver measures the mouth in (Retargeter's scale, solve.head_size; "
                         "eyes: the outer eye corners', as before)")
    ap.add_argument("--far-brow-nod", type=float, default=None, metavar="DEPTH",
                    help="the far side's middle and outer brows un-nodded this much nearer per unit of the turn's "
                         "sine, chin up (Retargeter's far_brow_nod; default: solve.frame.FAR_BROW_NOD_DEPTH, 0.44; "
                         "0: none, the way before)")
    ap.add_argument("--brow-pitch-s", type=float, default=None, metavar="SECONDS",
                    help="the brows un-rotated with the nod low-passed at this time constant (Retargeter's "
                         "brow_pitch_s; default: solve.brow_pitch.BROW_PITCH_S; 0: the frame's own nod, the way before)")
    ap.add_argument("--no-corner-guard", action="store_true",
                    help="the pose solve's outer eye corners never counted less as their spread shrinks against the "
                         "nostrils' (Retargeter(corner_guard=False), solve.corner_guard; the way before)")
    ap.add_argument("--neutral-frame", choices=("head", "image"), default="head",
                    help="where the adaptive neutral is re-estimated (Retargeter's neutral_frame; image: as before)")
    ap.add_argument("--mouth", choices=MOUTH_MODES, default="teeth",
                    help="a photo target's open mouth (retarget's --mouth)")
    ap.add_argument("--lower-teeth-taper", type=float, default=None,
                    help="load_target's lower_teeth_taper (model.teeth.LOWER_TEETH_TAPER; 0: the way before)")
    ap.add_argument("--upper-teeth-hold", type=float, default=None,
                    help="load_target's upper_teeth_hold: how far the upper lip rises before the upper teeth's "
                         "biting edge follows it (model.teeth.UPPER_TEETH_HOLD; 0: all the way, the way before)")
    ap.add_argument("--tongue-at", choices=TONGUE_PLACES, default=None,
                    help="load_target's tongue_at: where the lit inside's tongue lies "
                         "(model.mouth_inside.TONGUE_AT, opening; bowl: the way before)")
    ap.add_argument("--closed-corners", choices=CLOSED_CORNERS, default=None,
                    help="load_target's closed_corners: a closed-lipped photo's mouth corners at the dark "
                         "line's ends (streamface.target.CLOSED_LIP_CORNERS, line) or the lips' colour's "
                         "(colour: the way before)")
    ap.add_argument("--eye-corners", choices=EYE_CORNER_WAYS, default=None,
                    help="load_target's eye_corners: a photo's eye corners as the extractor's blob ends "
                         "(blob, streamface.target.EYE_CORNERS) or, where one has slid down to its lower lid, "
                         "raised to where its lids meet just inward of it (valley; vision.photo_eyes)")
    ap.add_argument("--jaw", choices=("on", "off"), default=None,
                    help="carry the skin under the mouth down with the lower lip (render.jaw_skin); default its JAW")
    ap.add_argument("--jaw-options", default=None, help="JawSkin keywords as JSON, e.g. '{\"share\": 0.4}'")
    add_render_options(ap)
    ap.add_argument("--published", action="store_true",
                    help="the published method end to end (retarget's --published): sets every option "
                         "above (fidelity_options.PUBLISHED); one of them named otherwise is refused")


def add_extractor_options(ap) -> None:
    """The extractor's switches on `ap` (also accuracy_extract.py's); `extractor_keywords` reads them."""
    ap.add_argument("--line-local-end", action="store_true",
                    help="each end of the lips' line by its darkness near it (mouth_line.LINE_LOCAL_END, the default)")
    ap.add_argument("--no-line-local-end", action="store_true",
                    help="each end of the lips' line by the whole side's darkest (Extractor(line_local_end=False)), "
                         "as before")
    ap.add_argument("--no-lip-gap", action="store_true",
                    help="the inner lips' gap filtered with the points (Extractor(lip_gap_cutoff=None)), as before")
    ap.add_argument("--no-mouth-rows", action="store_true",
                    help="the mouth's rows filtered at the points' cutoff (Extractor(mouth_row_cutoff=None)), as before")
    ap.add_argument("--no-hair-strands", action="store_true",
                    help="an eye blob joined by hair ends at the strand (Extractor(hair_strands=False)), as before")
    ap.add_argument("--lash-trace", action="store_true",
                    help="an eye blob taken after one joined to the brow ends on along the lash line "
                         "(Extractor(lash_trace=True); off: at its own end, the default)")
    ap.add_argument("--eye-below-brow", nargs="?", const=True, default=False, type=float, metavar="RATIO",
                    help="each eye's window starts below its brow found first (Extractor(eye_below_brow=True); "
                         "with RATIO, only in frames whose brows are nearer the eyes than RATIO times their "
                         "first frames', `nod_gate`; off: 0.15 eye distances above the eye's line, the default)")
    ap.add_argument("--closure-corners", action="store_true",
                    help="the outer eye corners held in the face's frame while both eyes read closed "
                         "(Extractor(closure_corners=True); off: as found, the default)")
    ap.add_argument("--no-open-corners", action="store_true",
                    help="an open mouth's corners as found (Extractor(open_corner_gain=None)), as before")
    ap.add_argument("--no-closed-valley", action="store_true",
                    help="a closed mouth's corners at the lips' line's ends (Extractor(closed_valley=None)), as before")
    ap.add_argument("--open-colour", action="store_true",
                    help="an open mouth's corners out to the lips' redness's end before the gain "
                         "(Extractor(open_colour=True); off: the gain alone, the default)")
    ap.add_argument("--no-settle", action="store_true",
                    help="an acquired frame's points from the mean shape's windows only "
                         "(Extractor(settle_acquisition=False)), as before")


def extractor_keywords(args) -> dict:
    """`Extractor` keyword arguments of `add_extractor_options`' switches (empty: its defaults)."""
    kw = {key: value for dest, key, value in _EXTRACTOR_SWITCHES if getattr(args, dest)}
    if args.eye_below_brow is not False:
        kw["eye_below_brow"] = args.eye_below_brow
    return kw


#: `add_extractor_options`' store_true switches: (argparse dest, Extractor keyword, its value when set);
#: in order (--no-line-local-end after --line-local-end wins).
_EXTRACTOR_SWITCHES = (
    ("line_local_end", "line_local_end", True), ("no_line_local_end", "line_local_end", False),
    ("no_settle", "settle_acquisition", False), ("no_lip_gap", "lip_gap_cutoff", None),
    ("no_mouth_rows", "mouth_row_cutoff", None), ("no_open_corners", "open_corner_gain", None),
    ("no_closed_valley", "closed_valley", None), ("no_hair_strands", "hair_strands", False),
    ("closure_corners", "closure_corners", True), ("open_colour", "open_colour", True),
    ("lash_trace", "lash_trace", True))


def add_render_options(ap) -> None:
    """The photo targets' drawing options on `ap` (`TargetRenderer`'s switches)."""
    ap.add_argument("--no-shut-eyes", action="store_true",
                    help="photo targets' lids stretched shut, without the shut-eye image (render.closed_lids)")
    ap.add_argument("--no-eye-stretch", action="store_true",
                    help="photo targets' eyeballs as the photo shows them, however wide the lids open (render.eye_stretch)")
    ap.add_argument("--no-eye-squeeze", action="store_true",
                    help="photo targets' eyeballs stretched only, not squeezed as the lids close (render.eye_stretch)")
    ap.add_argument("--shut-fade-from", type=float, default=None, metavar="C",
                    help="the eyelid channel photo targets' shut-eye image fades in from (default "
                         "render.closed_lids.FADE_FROM, 0.5; 0.75: the lowered lids' own slit alone up to there)")
    ap.add_argument("--shut-mask", choices=("whole", "touching"), default="whole",
                    help="photo targets' shut-eye image fills the photo's eye found in a box reaching 0.08 eye "
                         "distances around the fitted one and 0.16 toward the nose, its holes filled (whole, "
                         "render.closed_lids.SHUT_MASK) or in the 0.08 box alone (touching: the way before)")
    ap.add_argument("--no-lip-carry", action="store_true",
                    help="photo targets' outer lip rows as the muscles move them (render.lip_carry)")
    ap.add_argument("--no-mouth-skin", action="store_true",
                    help="photo targets' skin around the mouth as the muscles move it (render.mouth_skin)")
    ap.add_argument("--no-lip-smooth", action="store_true",
                    help="photo targets' lip rows rising and falling as the muscles move them (render.lip_smooth)")
    ap.add_argument("--lip-options", default=None, metavar="JSON",
                    help="photo targets' lip layers (TargetRenderer's lip_options): {\"down\": 1} the outer lip rows "
                         "carried down with a falling corner whole, the way before (render.lip_carry.CARRY_DOWN, 0.5), "
                         "{\"vertical\": false} across only, {\"passes\": N} render.lip_smooth's passes")
    ap.add_argument("--head-depth", choices=("real", "real-mouth", "real-generic", "relief"), default="real",
                    help="photo targets drawn at a real head's depth (read across the photo's face, or the "
                         "generic's: the way before), or their model's tripled (render.head_depth)")
    ap.add_argument("--no-lid-depth", action="store_true",
                    help="photo targets' upper lids drawn as deep as the lower ones when posed (render.lid_depth)")
    ap.add_argument("--no-jaw-outline", action="store_true",
                    help="photo targets' sides below the eyes fall from a fixed distance off the midline, not from "
                         "their own outline (render.head_depth.side_from): the way before")
    ap.add_argument("--jaw-smooth", action="store_true",
                    help="photo targets' jaw fall smoothed over the mesh (render.head_depth.smooth_band): no crease "
                         "on a turned, nodded jaw, the turn read shorter (off by default)")
    ap.add_argument("--corner-fall", type=float, default=None,
                    help="photo targets' mouth corners drawn this much further behind the lips "
                         "(render.head_depth.CORNER_FALL, the default; 0: the way before)")
    ap.add_argument("--head-tip", type=float, default=None,
                    help="photo targets' heads drawn tipped back this many degrees, the chin nearer "
                         "(render.head_depth.TIP, the default; 0: the way before)")
    ap.add_argument("--skirt-bend", action="store_true",
                    help="photo targets' ears and hair follow a turn's and a nod's bending less than the face "
                         "(render.posed.BEND_FOLLOW; off: the way before)")
    ap.add_argument("--head-motion", choices=("whole", "outline"), default="whole",
                    help="a photo's hair and ears move with its head within soft limits, or the earlier "
                         "skirt and hard limits (render.posed.HEAD_MOTIONS)")


def apply_published(args, ap, argv: list[str]) -> None:
    """With args.published, set `PUBLISHED` on the parsed `args` (a `StreamfaceError` if
    `argv` names one of them with another value; `ap` gives the defaults)."""
    PUB.apply_to_args(args, ap, argv, PUBLISHED)


def render_options(args) -> dict:
    """The photo targets' TargetRenderer options the command line chose (--published:
    with `streamface.published`'s zones and drawing, which have no option here)."""
    chosen = {"shut_eyes": not args.no_shut_eyes, "lip_carry": not args.no_lip_carry,
              "mouth_skin": not args.no_mouth_skin, "lip_smooth": not args.no_lip_smooth,
              "head_depth": args.head_depth, "eye_stretch": not args.no_eye_stretch,
              "eye_squeeze": not args.no_eye_squeeze, "shut_fade_from": args.shut_fade_from,
              "shut_mask": args.shut_mask,
              "head_motion": args.head_motion, "lid_depth": not args.no_lid_depth,
              "jaw_outline": not args.no_jaw_outline, "jaw_smooth": args.jaw_smooth,
              "corner_fall": args.corner_fall, "head_tip": args.head_tip, "skirt_bend": args.skirt_bend,
              "jaw": args.jaw == "on" if args.jaw else None,
              "jaw_options": json.loads(args.jaw_options) if args.jaw_options else None,
              "lip_options": json.loads(args.lip_options) if args.lip_options else None}
    return {**chosen, **PUB.renderer_options()} if args.published else chosen


def photo_target(path, args):
    """The photo target at `path` as the command line asks for it (--mouth, --lower-teeth-taper,
    --tongue-at, --closed-corners, --upper-teeth-hold, --eye-corners; --published: on its zones, its
    muscles reaching as the thesis's)."""
    if args.published:
        return PUB.published_target(load_target(path, PUB.OPTIONS["zones"], args.mouth, args.lower_teeth_taper,
                                                args.tongue_at, closed_corners=args.closed_corners,
                                                upper_teeth_hold=args.upper_teeth_hold,
                                                eye_corners=args.eye_corners))
    return load_target(path, mouth=args.mouth, lower_teeth_taper=args.lower_teeth_taper, tongue_at=args.tongue_at,
                       closed_corners=args.closed_corners, upper_teeth_hold=args.upper_teeth_hold,
                       eye_corners=args.eye_corners)


def retargeter_options(args) -> dict:
    """Retargeter keyword arguments beyond the neutral's (--neutral-frame: where the adaptive
    neutral is re-estimated; --scale: the solver's unit; --line-local-end: the extractor's
    `mouth_line.LINE_LOCAL_END` on; --no-lip-gap, --no-mouth-rows, --no-open-corners, --no-settle: its
    `LIP_GAP_CUTOFF`, `MOUTH_ROW_CUTOFF`, `mouth.OPEN_CORNER_GAIN`, `extract.SETTLE_ACQUISITION` off;
    --brow-window: its brow tracker's rows; --far-brow-nod: the solve's far brows' nod depth,
    `solve.frame.FAR_BROW_NOD_DEPTH`; --brow-pitch-s: the brows' nod low-pass,
    `solve.brow_pitch.BROW_PITCH_S`; --published: with the published solver,
    normalisation, extractor, reach and lids, `streamface.published.retargeter_kwargs`)."""
    extractor = extractor_keywords(args)
    if args.brow_window:
        extractor["brow_window"] = args.brow_window
    extra = {"extractor": Extractor(**extractor)} if extractor else {}
    if args.no_corner_guard:
        extra["corner_guard"] = False
    if args.smooth_brows:
        extra["smoothing"] = Smoothing(brows=args.smooth_brows)
    for name in ("far_brow_nod", "brow_pitch_s"):
        if getattr(args, name) is not None:
            extra[name] = getattr(args, name)
    chosen = {"neutral_frame": args.neutral_frame,
              "neutral_held": () if args.brow_neutral == "followed" else HELD_PARTS,
              "rest_gate": args.rest_gate == "on", "pose_ahead": args.pose_ahead,
              "pair_eyes": not args.no_pair_eyes, "scale": args.scale, **extra}
    return {**chosen, **PUB.retargeter_kwargs()} if args.published else chosen
