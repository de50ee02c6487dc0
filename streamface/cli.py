"""The `streamface` command line: parses arguments, runs a command, prints errors as one line."""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

# OpenCV and FFmpeg would print their own warnings for unreadable inputs; streamface
# reports those itself, in one line
os.environ.setdefault("OPENCV_LOG_LEVEL", "ERROR")
os.environ.setdefault("OPENCV_FFMPEG_LOGLEVEL", "-8")

from streamface import __version__, cli_pose
from streamface import cli_options as O
from streamface import published
from streamface.cli_types import (OneLineErrors, parse_pair, parse_size, positive_float, positive_int,
                                  unit_fraction)
from streamface.cli_outputs import (OUT_HELP, add_framing, add_plot_parser, add_vmc, finished, live_summary,
                                   exit_code, refuse_overwriting_inputs, report_vmc, warn_about_stream,
                                   warn_if_no_face)
from streamface.errors import StreamfaceError
from streamface.temporal.channel_smoothing import BROW_SMOOTHING, MOUTH_SMOOTHING, as_flag


def build_parser() -> argparse.ArgumentParser:
    """The `streamface` argument parser: one sub-command per job, shared options from parents."""
    ap = OneLineErrors(
        prog="streamface",
        description="Retarget facial expressions through a Waters-style muscle face model.")
    ap.add_argument("--version", action="version", version=f"streamface {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    # render a target: synth, play, ...; read a SOURCE: extract, solve, retarget
    drive = O.options(O.target, O.target_size, O.zones, O.mouth, add_framing, cli_pose.add_pose)
    tracked = O.options(O.source, O.folder_fps)
    _add_file_commands(sub, drive, tracked)
    _add_stream_commands(sub, drive, tracked)
    return ap


def _add_file_commands(sub, drive, tracked) -> None:
    """demo, extract, solve, synth and play: files in, files out."""
    demo = sub.add_parser("demo", help="render the generic face through the expression presets to a video",
                          description="Render the generic muscle face model through the six basic "
                                      "expressions, winks, mouth opening and pucker, with smooth "
                                      "transitions and blinks, into a video file.")
    demo.add_argument("--out", default="streamface_demo.mp4", help=OUT_HELP + " (default: %(default)s)")
    demo.add_argument("--size", type=parse_size, default=(512, 512), metavar="WxH",
                      help="frame size, N or WxH (default: 512)")
    demo.add_argument("--fps", type=positive_float, default=30.0, help="frame rate (default: 30)")
    demo.add_argument("--frames", type=positive_int, default=480, help="number of frames (default: 480)")
    demo.add_argument("--view", choices=("front", "side"), default="front", help="camera (default: front)")
    demo.add_argument("--wireframe", action="store_true", help="draw the mesh edges over the surface")
    demo.set_defaults(run=_run_demo)

    ex = sub.add_parser("extract", parents=[tracked], help="find the 26 feature points in every frame of a source",
                        description="Track a face through SOURCE (a video file, an image, a folder of "
                                    "frames sorted by name, or a camera index) and write the 26 named "
                                    "feature points and both eye aspect ratios of every frame to a CSV.")
    ex.add_argument("--out", type=Path, required=True, help="points CSV to write")
    ex.add_argument("--overlay", type=Path, help="also write the frames with the points drawn (a video file: .mp4, .webm, ...)")
    ex.add_argument("--max-frames", type=positive_int, help="stop after this many frames")
    ex.set_defaults(run=_run_extract)

    so = sub.add_parser("solve", parents=[tracked, O.options(O.solver, O.zones, O.neutral, cli_pose.add_pose_normalise,
                                                              published.add_option)],
                        help="muscle parameters of every frame of a source",
                        description="Track a face through SOURCE (video, image, folder of frames or "
                                    "camera index) and write one row of raw (unsmoothed) muscle "
                                    "parameters per frame, with the eye aspect ratios, blink flags and "
                                    "head pose. The subject's neutral is found as retarget finds it.")
    so.add_argument("--out", type=Path, required=True, help="parameter CSV to write")
    so.set_defaults(run=_run_solve, subparser=so)

    sy = sub.add_parser("synth", parents=[drive], help="render a parameter stream as an actor video",
                        description="Render PARAMS.csv (frame,time_s, the 22 channels; other columns "
                                    "ignored) on the shaded generic model, or on a textured personal "
                                    "model of --target PHOTO, into a video.")
    sy.add_argument("params", type=Path, metavar="PARAMS.csv")
    sy.add_argument("--out", required=True, help=OUT_HELP)
    sy.add_argument("--fps", type=positive_float, help="frame rate (default: from time_s)")
    sy.set_defaults(run=_run_synth)

    pl = sub.add_parser("play", parents=[drive, O.options(add_vmc)], help="render a parameter recording onto any face",
                        description="Render a recording (a parameter CSV from retarget --params-out, solve "
                                    "or elsewhere) on --target PHOTO or the generic model, resampled by "
                                    "time_s to --fps.")
    pl.add_argument("recordings", type=Path, nargs="+", metavar="FILE.csv")
    how = pl.add_mutually_exclusive_group()
    how.add_argument("--average", action="store_true", help="the average expression of several recordings")
    how.add_argument("--blend", type=unit_fraction, metavar="T",
                     help="in-between expressions of two recordings: (1 - T) first + T second")
    pl.add_argument("--gain", type=positive_float, default=1.0, help="exaggerate (>1) or tone down (<1)")
    pl.add_argument("--out", required=True, help=OUT_HELP)
    pl.add_argument("--fps", type=positive_float, default=30.0, help="output frame rate (default: 30)")
    pl.set_defaults(run=_run_play)
    add_plot_parser(sub).set_defaults(run=_run_plot)



def _add_stream_commands(sub, drive, tracked) -> None:
    """retarget, live and bench: a source through the frame loop."""
    rt = sub.add_parser("retarget", parents=[tracked, drive,
                                             O.options(O.target_video, O.live_outputs, O.solver, add_vmc, O.neutral,
                                                       cli_pose.add_pose_normalise, cli_pose.add_pose_ahead,
                                                       published.add_option),
                                             O.msaa(4)],
                        help="drive a target face with the expressions of a source",
                        description="Track the face in SOURCE (video, image, folder of frames or camera "
                                    "index), compute its muscle parameters and render them on the target: "
                                    "a textured personal model of --target PHOTO, or the shaded generic "
                                    "model. One output frame per input frame.")
    rt.add_argument("--out", required=True, help=OUT_HELP)
    rt.add_argument("--gain", type=positive_float, default=1.0, help="exaggerate (>1) or tone down (<1) expressions")
    rt.add_argument("--smooth-brows", type=parse_pair, default=None, metavar="HZ,BETA",
                    help=f"One Euro min cutoff and beta of the brow channels (default: {as_flag(BROW_SMOOTHING)}; "
                         "1,1.5: the earlier way)")
    rt.add_argument("--smooth-mouth", type=parse_pair, default=MOUTH_SMOOTHING, metavar="HZ,BETA",
                    help=f"One Euro min cutoff and beta of the mouth channels (default: {as_flag(MOUTH_SMOOTHING)})")
    rt.add_argument("--smooth-eyes", type=parse_pair, default=None, metavar="HZ,BETA",
                    help="One Euro on the eyelid channels too (default: off; the EAR drives them)")
    rt.add_argument("--no-smooth", action="store_true", help="no temporal smoothing")
    rt.add_argument("--realtime", action="store_true", help="pace a file source at its own frame rate")
    rt.set_defaults(run=_run_retarget, subparser=rt)

    lv = sub.add_parser("live", parents=[drive, O.options(O.target_video, O.live_outputs, add_vmc,
                                                          cli_pose.add_pose_normalise), O.msaa(0)],
                        help="a camera drives a target face in a window",
                        description="Show the target face driven live by a camera (or by a video file "
                                    "played at its own frame rate, standing in for one) in a window, with "
                                    "an fps and latency readout. Space or c recalibrates the neutral; q or "
                                    "Esc quits.")
    lv.add_argument("--camera", default="0", help="camera index (default: 0)")
    lv.add_argument("--source", help="a video file standing in for the camera")
    lv.add_argument("--max-seconds", type=positive_float, help="stop after this long")
    lv.set_defaults(run=_run_live)

    be = sub.add_parser("bench", parents=[O.options(O.source, O.target, cli_pose.add_pose_options), O.msaa(0)],
                        help="where every millisecond of a frame goes",
                        description="Run the retargeting pipeline on SOURCE into a null sink and print "
                                    "p50/p95/p99/max per stage, the throughput, the machine and versions, "
                                    "and the start-up costs apart.")
    be.add_argument("--frames", type=positive_int, default=300, help="frames measured (default: 300)")
    be.add_argument("--warmup", type=positive_int, default=30, help="frames run first and not measured (default: 30)")
    be.add_argument("--json", type=Path, help="also write the figures as JSON")
    be.add_argument("--realtime", action="store_true",
                    help="pace the file at its frame rate through the live path: latency and dropped frames")
    be.add_argument("--compare", metavar="KEY=VALUE",
                    help="a second configuration, alternating: solver=thesis, smooth=off, msaa=4, zones=overlap, ...")
    be.add_argument("--read-ahead", type=int, metavar="N",
                    help="decode a file up to N frames ahead in a thread (default: as retarget does, 2; 0: in the loop)")
    be.add_argument("--decode-anytime", action="store_true",
                    help="that thread decodes whenever it has room, also while a frame is extracted and solved "
                         "(the earlier way; default: while the frame renders)")
    be.add_argument("--sink-delay-ms", type=float, default=0.0, help=argparse.SUPPRESS)
    be.set_defaults(run=_run_bench)


def _run_demo(args) -> int:
    from streamface.commands.demo import run_demo

    w, h = args.size
    n = run_demo(args.out, w, h, args.fps, args.frames, view=args.view, wireframe=args.wireframe)
    return finished(args.out, n, n < args.frames, f"{w}x{h}, {args.fps:g} fps")


def _run_extract(args) -> int:
    from streamface.commands.extract import run_extract

    r = run_extract(args.source, args.out, args.overlay, args.fps, args.max_frames)
    if r["skipped"]:
        print(f"streamface: skipped {len(r['skipped'])} unreadable file(s): {', '.join(r['skipped'][:5])}",
              file=sys.stderr)
    warn_if_no_face(args.source, r)
    finished(args.out, r["frames"], r["interrupted"], f"face found in {r['found']}"
             + (f"; overlay {args.overlay}" if args.overlay else ""))
    return exit_code(args.source, r)


def _run_solve(args) -> int:
    from streamface.commands.solve import run_solve

    r = run_solve(args.source, args.out, args.neutral, args.solver, args.fps, zones=args.zones,
                  calibration_s=args.calibration, fixed_neutral=args.fixed_neutral,
                  pose_normalise=args.pose_normalise, pose_points=args.pose_points, published=args.published,
                  neutral_frame=args.neutral_frame, rest_gate=args.rest_gate == "on")
    warn_if_no_face(args.source, r)
    finished(args.out, r["frames"], r["interrupted"], f"parameters in {r['found']}")
    return exit_code(args.source, r)


def _run_synth(args) -> int:
    from streamface.commands.synth import run_synth
    r = run_synth(args.params, args.out, args.target, args.size, args.fps, zones=args.zones, framing=args.framing,
                  mouth=args.mouth, lids=args.lids, pose=not args.no_pose)
    for line in r["problems"][:10]:
        print(f"streamface: {args.params}: {line}", file=sys.stderr)
    w, h = r["size"]
    return finished(args.out, r["frames"], r["interrupted"], f"{w}x{h}, {r['fps']:g} fps")


def _run_retarget(args) -> int:
    from streamface.commands.retarget import run_retarget
    from streamface.pipeline.retargeter import Smoothing

    smoothing = Smoothing(None, None, None) if args.no_smooth else \
        Smoothing(args.smooth_brows or BROW_SMOOTHING, args.smooth_mouth, args.smooth_eyes)
    r = run_retarget(args.source, args.out, args.target, target_video=args.target_video,
                     neutral=args.neutral, params_out=args.params_out,
                     side_by_side=args.side_by_side, size=args.size, method=args.solver, gain=args.gain,
                     calibration_s=args.calibration, fps=args.fps, smoothing=smoothing, msaa=args.msaa,
                     realtime=args.realtime, zones=args.zones, framing=args.framing, mouth=args.mouth,
                     lids=args.lids, vmc=args.vmc, fixed_neutral=args.fixed_neutral, published=args.published,
                     pose_ahead=args.pose_ahead, **cli_pose.pose_kwargs(args))
    t = ", ".join(f"{k} {v:.2f} ms" for k, v in r["timings_ms"].items())
    rate = r["frames"] / max(r["wall_s"], 1e-9)
    warn_about_stream(args.source, r)
    finished(args.out, r["frames"], r["interrupted"], f"face found in {r['found']}, {rate:.0f} fps overall; "
                                                     f"median {t}", also=args.params_out)
    return exit_code(args.source, r)


def _run_play(args) -> int:
    from streamface.commands.play import run_play
    mode = "average" if args.average else "blend" if args.blend is not None else "first"
    if mode == "first" and len(args.recordings) > 1:
        raise StreamfaceError("several recordings need --average or --blend")
    r = run_play(args.recordings, args.out, args.target, args.size, args.fps, mode,
                 args.blend if args.blend is not None else 0.5, args.gain, zones=args.zones,
                 framing=args.framing, mouth=args.mouth, lids=args.lids, vmc=args.vmc, pose=not args.no_pose)
    for line in r["problems"][:10]:
        print(f"streamface: {line}", file=sys.stderr)
    report_vmc(r["vmc"])
    w, h = r["size"]
    return finished(args.out, r["frames"], r["interrupted"], f"{w}x{h}, {r['fps']:g} fps")


def _run_plot(args) -> int:
    from streamface.commands.plot import run_plot

    r = run_plot(args.recording, args.out, args.at)
    print("".join(f"streamface: {args.recording}: {line}\n" for line in r["problems"][:10]), end="", file=sys.stderr)
    print(f"wrote {args.out} ({r['frames']} frames, {r['blinks']} with a blink; radar at frames "
          f"{r['stretch'][0]}-{r['stretch'][1]})")
    return 0


def _run_live(args) -> int:
    from streamface.commands.live import run_live
    r = run_live(args.source or args.camera, args.target, target_video=args.target_video,
                 size=args.size, side_by_side=args.side_by_side,
                 max_seconds=args.max_seconds, params_out=args.params_out, msaa=args.msaa,
                 zones=args.zones, framing=args.framing, mouth=args.mouth, lids=args.lids, vmc=args.vmc,
                 **cli_pose.pose_kwargs(args))
    report_vmc(r["vmc"])
    live_summary(r)
    return exit_code(args.source or args.camera, {**r, "frames": r["shown"] + r["dropped"]})


def _run_bench(args) -> int:
    from streamface.commands.bench import format_report, parse_compare, run_bench
    from streamface.io.decode_gate import DECODING

    if args.compare:
        parse_compare(args.compare)
    enabled, DECODING.enabled = DECODING.enabled, not args.decode_anytime
    try:
        r = run_bench(args.source, args.target, args.frames, args.warmup, args.json, args.realtime, args.compare,
                      args.sink_delay_ms, msaa=args.msaa, read_ahead=args.read_ahead, **cli_pose.pose_kwargs(args))
    finally:
        DECODING.enabled = enabled                    # (the gate is the process's: as it was for what follows)
    print(format_report(r))
    if args.json:
        print(f"wrote {args.json}")
    if r["interrupted"]:
        print(f"streamface: interrupted after {r['frames']} measured frames (after {args.warmup} warm-up); "
              f"the figures are over those", file=sys.stderr)
        return 130
    if r["frames"] < args.frames and not args.realtime:        # (paced, frames are dropped, not run out)
        print(f"streamface: warning: {args.source} ran out after {r['frames']} measured frames of the "
              f"{args.frames} asked for (after {args.warmup} warm-up); the figures are over those", file=sys.stderr)
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run the `streamface` command line.

    Parameters
    ----------
    argv : list of str or None
        The arguments (default: `sys.argv[1:]`).

    Returns
    -------
    int
        The exit code: 0 done, 2 a user error (printed as one line), 3 the source
        failed mid-stream, 130 interrupted.
    """
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser().parse_args(argv)
    from streamface import compile_notice

    compile_notice.install()
    try:
        refuse_overwriting_inputs(args)
        if hasattr(args, "subparser"):
            published.apply_to_args(args, args.subparser, argv)
        return args.run(args)
    except StreamfaceError as e:
        print(f"streamface: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("streamface: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
