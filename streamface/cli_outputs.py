"""The output side of the command line: the --out, --framing and --vmc options, `plot`, the
closing lines of the commands (what was written, or that Ctrl-C interrupted it) and
the warnings of a run (no face at all, VMC datagrams that could not be sent).

One rule for Ctrl-C, every command alike: the current frame finishes, every output
is closed (playable), "interrupted after N frames" goes to stderr and the exit code
is 130.
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from streamface.errors import StreamfaceError

_INPUTS = ("source", "target", "target_video", "neutral", "params", "recording", "recordings")
_OUTPUTS = ("out", "params_out", "json")

OUT_HELP = ("where the frames go: a video (.mp4 H.264, .webm VP9, .avi MJPEG), a folder for PNG frames "
            "(ending in /), vcam (a virtual camera: pip install 'streamface[vcam]') or null")


def add_framing(p) -> None:
    """--framing face|photo (synth, play, retarget, live)."""
    p.add_argument("--framing", choices=("face", "photo"), default="face",
                   help="face (default): a steady crop to the target's head and shoulders, the outer eye "
                        "corners 30%% of the width apart (default size 512); photo: the whole photo "
                        "(default size: the photo's)")


def add_vmc(p) -> None:
    """--vmc HOST:PORT (retarget, live, play)."""
    p.add_argument("--vmc", metavar="HOST:PORT",
                   help="also send each frame to an avatar app (VSeeFace, Warudo, VNyan, VMagicMirror) over "
                        "the VMC protocol, OSC over UDP (port default 39539)")


def add_plot_parser(sub) -> argparse.ArgumentParser:
    """The `plot` sub-command's parser (its `run` is set by the caller)."""
    pt = sub.add_parser("plot", help="a recording's channels over time and its radar chart, as a PNG",
                        description="Plot a parameter recording: the 22 channels over time by region (brows, "
                                    "eyes, mouth) with the blinks shaded, and the radar chart of the parameter "
                                    "vector (thesis Fig. 5.10). Needs matplotlib: pip install 'streamface[plot]'.")
    pt.add_argument("recording", type=Path, metavar="REC.csv")
    pt.add_argument("--out", type=Path, required=True, help="the PNG to write")
    pt.add_argument("--at", metavar="FRAME|FIRST:LAST",
                    help="the radar's frame, or frames (mean and min-max band; default: all frames)")
    return pt


def finished(out, frames: int, interrupted: bool, detail: str, also=None) -> int:
    """The closing line of a command that writes frames, and its exit code: after Ctrl-C
    "interrupted" and 130 (every command alike), else "wrote ..." and 0. `also` is a second
    file written alongside (retarget's --params-out), named in both lines."""
    outs = f"{out} and {also}" if also else f"{out}"
    if interrupted:
        print(f"streamface: interrupted after {frames} frames; {outs} {'hold' if also else 'holds'} them",
              file=sys.stderr)
        return 130
    print(f"wrote {outs} ({frames} frames, {detail})")
    return 0


def exit_code(source: str, r: dict) -> int:
    """3 (with a one-line error) if the source failed mid-stream, 130 if interrupted, else 0."""
    if r.get("source_failure"):
        print(f"streamface: error: {source} stopped after {r['frames']} frames ({r['source_failure']}); "
              f"the outputs hold every frame before it", file=sys.stderr)
        return 3
    return 130 if r.get("interrupted") else 0


def live_summary(r: dict) -> None:
    """live's closing line: frames shown and dropped, the latency; on stderr and marked
    "interrupted" after Ctrl-C."""
    latency = (f"latency from arrival to display p50 {r['latency_p50_ms']:.1f} ms, p99 {r['latency_p99_ms']:.1f} ms"
               if r["measured"] else "no latency measured (the run ended within the warm-up)")
    print(f"{'streamface: interrupted: ' if r['interrupted'] else ''}showed {r['shown']} frames in "
          f"{r['seconds']:.1f} s, dropped {r['dropped']}; {latency}",
          file=sys.stderr if r["interrupted"] else sys.stdout)


def warn_if_no_face(source: str, r: dict) -> None:
    """A warning on stderr when a run (`r`: frames, found, source_failure) found no face
    in any of its frames; none when the source failed (its error says what happened)."""
    if r["frames"] and not r["found"] and not r.get("source_failure"):
        print(f"streamface: warning: no face found in any of the {r['frames']} frames of {source}",
              file=sys.stderr)


def warn_about_stream(source: str, r: dict) -> None:
    """retarget's warnings: no face at all, VMC sends that failed, frames whose stages raised."""
    warn_if_no_face(source, r)
    report_vmc(r["vmc"])
    if r["frame_errors"]:
        print(f"streamface: warning: {r['frame_errors']} frame(s) failed and show the previous output "
              f"(last: {r['last_error']})", file=sys.stderr)


def report_vmc(summary: dict | None) -> None:
    """One line on stderr if VMC datagrams could not be sent (the stream went on)."""
    if summary and summary["send_errors"]:
        print(f"streamface: warning: {summary['send_errors']} VMC datagram(s) to {summary['target']} could not "
              f"be sent (last: {summary['last_error']}); {summary['sent']} were", file=sys.stderr)


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve() or (a.exists() and b.exists() and os.path.samefile(a, b))
    except OSError:
        return False


def refuse_overwriting_inputs(args: argparse.Namespace) -> None:
    """Raise `StreamfaceError` before anything is written if an output path (--out,
    --params-out, --json) names one of the command's inputs or another output."""
    inputs = []
    for name in _INPUTS:
        v = getattr(args, name, None)
        inputs += [Path(x) for x in (v if isinstance(v, list) else [v]) if x is not None and not str(x).isdigit()]
    outputs = [(f"--{n.replace('_', '-')}", Path(v)) for n in _OUTPUTS
               if (v := getattr(args, n, None)) is not None and str(v) not in ("null", "vcam")]
    for k, (flag, out) in enumerate(outputs):
        if any(_same_file(out, x) for x in inputs):
            raise StreamfaceError(f"{flag} {out} is one of the inputs; it would be overwritten")
        if any(_same_file(out, other) for _, other in outputs[k + 1:]):
            raise StreamfaceError(f"{flag} {out} is also another output")
