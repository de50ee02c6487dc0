"""The command line's shared options: each adds its arguments to a parser (`options`
makes a parent parser of several, for argparse's `parents=`); `streamface.cli` builds
the sub-commands from them."""
from __future__ import annotations

import argparse
from pathlib import Path

from streamface.cli_types import parse_size, positive_float


def options(*adders) -> argparse.ArgumentParser:
    """A parent parser (argparse `parents=`) holding options shared by several commands."""
    parent = argparse.ArgumentParser(add_help=False)
    for add in adders:
        add(parent)
    return parent


def target(p) -> None:
    """Add --target: the photo to drive."""
    p.add_argument("--target", type=Path, metavar="PHOTO",
                   help="frontal photo of the face to drive (default: the generic model)")


def target_video(p) -> None:
    """Add --target-video: the target from a clip."""
    p.add_argument("--target-video", type=Path, metavar="CLIP",
                   help="take the target from a clip: its neutral from the first second")


def target_size(p) -> None:
    """Add --size: the rendered frame's size."""
    p.add_argument("--size", type=parse_size, metavar="WxH",
                   help="frame size (default: 512, or with --framing photo the photo's)")


def zones(p) -> None:
    """Add --zones: the face model's muscle zones."""
    p.add_argument("--zones", choices=("shared", "exclusive", "overlap"), default="shared",
                   help="muscle zones of the face model: shared (default; the thesis's exclusive "
                        "zones, with the angular depressors, the corrugators and the radial mouth "
                        "also acting beyond them, so the corners can fall, the brows lower and the "
                        "mouth narrow or widen), exclusive (the thesis's, one muscle per vertex) or "
                        "overlap (Waters': muscles add up where their sectors meet)")


def mouth(p) -> None:
    """Add --mouth and --lids: how a photo target opens its mouth and closes its eyes."""
    p.add_argument("--mouth", choices=("teeth", "lit-upper-teeth", "drawn-teeth", "photo-teeth", "upper-teeth",
                                       "squeezed"), default="teeth",
                   help="a photo target's open mouth: its own opening, fitted along the lips, hanging "
                        "from them, lower teeth rising behind the lower lip, over a lit inside (teeth, "
                        "default); that without the lower teeth (lit-upper-teeth); teeth with a head's "
                        "upper teeth drawn where the photo's lips are closed (drawn-teeth); over a dark "
                        "inside (photo-teeth, before); that without the lower teeth (upper-teeth); or "
                        "squeezed onto the cavity behind the lips (squeezed, the earlier way)")
    p.add_argument("--lids", choices=("shut", "stretched"), default="shut",
                   help="a photo target's closing eyes: fading to the photo's own eyes shut (shut, "
                        "default) or its lids stretched over them (stretched, the earlier way)")


def folder_fps(p) -> None:
    """Add --fps: a folder of frames' frame rate."""
    p.add_argument("--fps", type=positive_float, help="frame rate of a folder of frames (default: 25)")


def source(p) -> None:
    """Add SOURCE: the video, image, folder or camera read."""
    p.add_argument("source", metavar="SOURCE",
                   help="a video file, an image, a folder of frames (sorted by name) or a camera index (0, 1, ...)")


def neutral(p) -> None:
    """Add --neutral, --calibration, --fixed-neutral: the subject's neutral face."""
    p.add_argument("--neutral", type=Path, help="an image of the subject's neutral face (default: the least "
                                                 "expressive frames of the first --calibration seconds, "
                                                 "re-estimated as the clip goes on)")
    p.add_argument("--calibration", type=positive_float, default=None, metavar="SECONDS",
                   help="window of the first neutral estimate (default: 10 for a file, 1 for a camera or "
                        "with --fixed-neutral)")
    p.add_argument("--fixed-neutral", action="store_true",
                   help="the neutral as the plain median of the first --calibration seconds (default 1 here), "
                        "never re-estimated (the earlier behaviour)")


def solver(p) -> None:
    """Add --solver: the muscle solver."""
    p.add_argument("--solver", choices=("lsq", "lsq-vshift", "lsq-anchored", "thesis"), default="lsq",
                   help="lsq (default: joint bounded least squares, the mouth's points in the mouth's own frame: "
                        "its shift up, down or sideways taken out), lsq-vshift (only its vertical shift taken "
                        "out), lsq-anchored (the earlier lsq: where the mouth sits under the eyes counts too) "
                        "or thesis (eq. 4.1-4.4 as published)")


def live_outputs(p) -> None:
    """Add --side-by-side and --params-out."""
    p.add_argument("--side-by-side", action="store_true", help="source with its points | target")
    p.add_argument("--params-out", type=Path, help="also record the parameter stream to this CSV")


def msaa(default: int) -> argparse.ArgumentParser:
    """A parent parser holding --msaa (the render's multisampling, `default` samples)."""
    return options(lambda p: p.add_argument(
        "--msaa", type=int, choices=(0, 2, 4, 8), default=default,
        help=f"multisampling of the render (0 fastest; default {default})"))
