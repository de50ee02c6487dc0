"""What the observer reads of a commanded head pose: the render's own pose gain and crosstalk.

    .venv/bin/python benchmarks/pose_sweep.py render --target PHOTO OUT.mp4 [--pitch-relief K] [--head-motion M]
                                                     [--head-depth real|real-mouth|real-generic|relief] [--no-lid-depth]
                                                     [--no-jaw-outline] [--head-tip DEG] [--skirt-bend]
    .venv/bin/python benchmarks/pose_sweep.py render --target CLIP.mp4:FRAME OUT.mp4 ...
                                                     [--expression CHANNEL=VALUE,...] [--expressions]
    $(../shared/tools/observer-venv.sh)/bin/python benchmarks/pose_sweep.py observe OUT.mp4 [--expressions]
    .venv/bin/python benchmarks/pose_sweep.py ours OUT.mp4 [--points]

`render` draws a photo target (no expression added) through `SCHEDULE`: a still
second (the observer's calibration), then pure turns, pure nods and pure tilts, each
a slow sine; `--pitch-relief` sets `render.posed.head_matrix`'s pitch_relief (default:
the renderer's own); a target `CLIP:FRAME` is that frame of a clip (0-based), so one
person under one camera can be swept as two targets, e.g. franck's neutral first frame
against a frame where he smiles (does the photo's own expression change what a turn
reads as?); `--expression` holds the target in an expression throughout
(channels of `streamface.params`, e.g. zygomatic_major_r=0.8,zygomatic_major_l=0.8:
does an expression change what a turn reads as?). `observe` (in the observer's
venv: MediaPipe) reads the video's head rotation as `../shared/tools/fidelity.py`
does (Umeyama on its rigid points, away from the first second) and regresses each
observed angle on the three commanded ones: per degree commanded, the degrees read
(the diagonal is the render's gain, the rest its crosstalk; a faithful render gives
the identity), and on the pure turn what is read per degree of |yaw| (a turn
either way round read as a nod: the even part).

Both print each angle's gain on its own sweep's two halves apart too (a turn one way
and the other). `ours` reads the same video with our own extractor and the drawn
pose's estimator (unfiltered), to compare with the observer's reading; `--points`
adds each extracted point's drift in the image per degree of |yaw| (`point_drift`).

`--expressions` (give it to both) measures the other way round: a still, frontal
photo target through each of `EXPRESSION_SWEEPS` (a half sine to full strength and
back), and per expression the degrees of yaw, pitch and roll the observer reads per
unit of it (0 would be no leak: the head never moved).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

FPS = 25
#: (angle index, amplitude degrees, frames) of each sweep after the still second.
SWEEPS = ((0, 20.0, 100), (1, 15.0, 100), (2, 20.0, 100))
#: (name, channels) of each expression sweep of `--expressions`, EXPRESSION_FRAMES long.
EXPRESSION_SWEEPS = (("smile", ("zygomatic_major_r", "zygomatic_major_l")),
                     ("eyes shut", ("orbicularis_oculi_r", "orbicularis_oculi_l")),
                     ("mouth open", ("orbicularis_oris_vertical",)),
                     ("brows raised", ("frontalis_inner_r", "frontalis_inner_l", "frontalis_major_r",
                                       "frontalis_major_l")),
                     ("frown", ("corrugator_r", "corrugator_l")))
EXPRESSION_FRAMES = 60


def expression_amplitude() -> np.ndarray:
    """(n_frames, len(EXPRESSION_SWEEPS)): each expression's strength per frame."""
    rows = [np.zeros((FPS, len(EXPRESSION_SWEEPS)))]
    for k in range(len(EXPRESSION_SWEEPS)):
        s = np.zeros((EXPRESSION_FRAMES, len(EXPRESSION_SWEEPS)))
        s[:, k] = np.sin(np.pi * np.arange(EXPRESSION_FRAMES) / EXPRESSION_FRAMES)
        rows.append(s)
    return np.vstack(rows)


def schedule() -> np.ndarray:
    """(n_frames, 3) commanded yaw, pitch, roll, degrees."""
    rows = [np.zeros((FPS, 3))]
    for j, amp, n in SWEEPS:
        s = np.zeros((n, 3))
        s[:, j] = amp * np.sin(2 * np.pi * np.arange(n) / n)
        rows.append(s)
    return np.vstack(rows)


def frames(args, P) -> list[tuple[np.ndarray, np.ndarray]] | None:
    """The (params (22,), pose (6,)) of each frame; None (and a message) on a bad --expression."""
    expression = P.zeros()
    for item in filter(None, (args.expression or "").split(",")):
        name, _, value = item.partition("=")
        try:
            expression[P.CHANNEL_INDEX[name.strip()]] = float(value)
        except (KeyError, ValueError):
            print(f"pose_sweep: --expression wants CHANNEL=NUMBER items, got {item!r}; channels: "
                  f"{', '.join(P.CHANNELS)}", file=sys.stderr)
            return None
    if not args.expressions:
        return [(expression, np.r_[ypr, 0.0, 0.0, 1.0]) for ypr in schedule()]
    out = []
    for amp in expression_amplitude():
        prm = expression.copy()
        for a, (_, channels) in zip(amp, EXPRESSION_SWEEPS):
            for c in channels:
                prm[P.CHANNEL_INDEX[c]] += a
        out.append((prm, np.array([0, 0, 0, 0.0, 0.0, 1.0])))
    return out


def load_sweep_target(spec: str):
    """The `streamface.target.Target` of a photo path or of `CLIP:FRAME` (a clip's frame,
    0-based, counted by reading as `../shared/data/reference` counts); None (and a message) when the frame cannot be read."""
    from streamface.target import load_target, target_from_image

    clip, _, frame = spec.rpartition(":")
    if not (clip and frame.isdigit()):
        return load_target(spec)
    import cv2

    cap = cv2.VideoCapture(clip)
    ok = all(cap.grab() for _ in range(int(frame)))      # frame i = the i-th read(), as the references count
    ok, bgr = cap.read() if ok else (False, None)
    cap.release()
    if not ok:
        print(f"pose_sweep: cannot read frame {frame} of {clip}", file=sys.stderr)
        return None
    return target_from_image(bgr, spec)


def render(args) -> int:
    """Write the sweep video of a photo target."""
    import cv2

    import streamface.render.posed as posed
    from streamface.render.target_renderer import TargetRenderer
    if args.pitch_relief is not None:
        plain = posed.head_matrix
        posed.head_matrix = lambda *a, **kw: plain(*a, **{**kw, "pitch_relief": args.pitch_relief})
    from streamface import params as P

    todo = frames(args, P)
    if todo is None:
        return 2
    target = load_sweep_target(args.target)
    if target is None:
        return 2
    synth = TargetRenderer(None, target, samples=4, head_motion=args.head_motion, head_depth=args.head_depth,
                           lid_depth=not args.no_lid_depth, jaw_outline=not args.no_jaw_outline,
                           head_tip=args.head_tip, skirt_bend=args.skirt_bend)
    w, h = synth.size
    out = cv2.VideoWriter(args.video, cv2.VideoWriter_fourcc(*"mp4v"), FPS, (w, h))
    for prm, pose in todo:
        out.write(cv2.cvtColor(synth.render(prm, pose)[..., :3], cv2.COLOR_RGB2BGR))
    out.release()
    print(f"wrote {args.video}")
    return 0


def observe(args) -> int:
    """Print the observer's angles regressed on the commanded ones."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1].parent / "shared" / "tools"))
    import fidelity as observer

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from observer_angles import observer_angles

    rows, _ = observer.track(args.video)
    seen = observer_angles(rows, FPS)
    cmd = (expression_amplitude() if args.expressions else schedule())[:len(seen)]
    seen = seen[:len(cmd)]
    ok = np.isfinite(seen).all(1)
    coef, *_ = np.linalg.lstsq(np.c_[cmd[ok], np.ones(ok.sum())], seen[ok], rcond=None)
    if args.expressions:
        print(f"{args.video}: {ok.sum()} of {len(seen)} frames seen; degrees read per unit of each expression")
        print(f"{'':14s} {'yaw':>7s} {'pitch':>7s} {'roll':>7s}")
        for i, (name, _) in enumerate(EXPRESSION_SWEEPS):
            print(f"{name:14s} " + " ".join(f"{coef[i, j]:7.3f}" for j in range(3)))
        return 0
    print_gains(args.video + " (observer)", cmd, seen)
    return print_leak(observer, rows, cmd, ok) if args.leak else 0


def print_leak(observer, rows: list, cmd: np.ndarray, ok: np.ndarray) -> int:
    """Print the observer's expression measures (frontalised as it does) regressed on the
    commanded yaw, pitch and roll: what a pure rotation of a still face reads as, per
    10 degrees (eye distances; 0 would be no leak)."""
    k = FPS
    frames, _ = observer.frontal_measures(rows, k)
    m = observer.table(frames, len(cmd))
    m = m - np.nanmedian(m[:k], 0)
    ok = ok & np.isfinite(m).all(1)
    coef, *_ = np.linalg.lstsq(np.c_[cmd[ok], np.ones(ok.sum())], m[ok], rcond=None)
    print(f"expression read per 10 degrees commanded ({ok.sum()} frames)")
    print(f"{'':12s} {'yaw':>7s} {'pitch':>7s} {'roll':>7s}")
    for j, name in enumerate(observer.MEASURES):
        print(f"{name:12s} " + " ".join(f"{10 * coef[i, j]:7.3f}" for i in range(3)))
    return 0


def side_gains(cmd: np.ndarray, seen: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """(3, 2): per angle, the degrees read per degree commanded on that angle's own
    sweep, the negative half and the positive half apart (slopes through the origin
    of the still second)."""
    out = np.full((3, 2), np.nan)
    for j in range(3):
        pure = ok & (np.abs(np.delete(cmd, j, axis=1)).sum(1) == 0) & (cmd[:, j] != 0)
        for k, side in enumerate((cmd[:, j] < 0, cmd[:, j] > 0)):
            m = pure & side
            if m.sum() > 3:
                out[j, k] = float(cmd[m, j] @ seen[m, j] / (cmd[m, j] @ cmd[m, j]))
    return out


def print_gains(name: str, cmd: np.ndarray, seen: np.ndarray) -> None:
    """Print the regression of the read angles on the commanded ones and each side's gain."""
    ok = np.isfinite(seen).all(1)
    coef, *_ = np.linalg.lstsq(np.c_[cmd[ok], np.ones(ok.sum())], seen[ok], rcond=None)
    print(f"{name}: {ok.sum()} of {len(seen)} frames seen; read (rows) per commanded degree (columns)")
    print(f"{'':8s} {'yaw':>7s} {'pitch':>7s} {'roll':>7s}   {'neg side':>8s} {'pos side':>8s}")
    sides = side_gains(cmd, seen, ok)
    for j, n in enumerate(("yaw", "pitch", "roll")):
        print(f"{n:8s} " + " ".join(f"{coef[i, j]:7.3f}" for i in range(3))
              + f"   {sides[j, 0]:8.3f} {sides[j, 1]:8.3f}")
    even = turn_even(cmd, seen, ok)
    print("on the pure turn, read per degree of |yaw| (either way round; 0 for a faithful render): "
          + ", ".join(f"{n} {even[j]:.3f}" for j, n in enumerate(("yaw", "pitch", "roll"))))


def turn_even(cmd: np.ndarray, seen: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """(3,): on the pure-turn frames (and the still second), each read angle's slope on
    |commanded yaw| fitted with yaw itself and a constant: what a turn reads as either way
    round (a turned smiling photo read nodded up, session 12)."""
    pure = ok & (np.abs(cmd[:, 1:]).sum(1) == 0)
    X = np.c_[cmd[pure, 0], np.abs(cmd[pure, 0]), np.ones(pure.sum())]
    coef, *_ = np.linalg.lstsq(X, seen[pure], rcond=None)
    return coef[1]


def ours(args) -> int:
    """Print our own pose estimator's reading of a sweep video (as `observe` prints the
    observer's): the extractor's unfiltered points, the drawn pose's estimate, unfiltered,
    relative to the still second's median points."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from pose_accuracy import measured_points
    from streamface.model.face import load_generic
    from streamface.solve.frame import FrameSolver

    pts, _, size = measured_points(args.video)
    solver = FrameSolver(np.nanmedian(pts[:FPS], axis=0), load_generic(), "lsq", "3d", size)
    neutral = solver.head.neutral
    seen = np.full((len(pts), 3), np.nan)
    for i, p in enumerate(pts):
        pose = solver.head.estimate_motion(p) if np.isfinite(p).all(axis=1).any() else None
        if pose is not None:
            seen[i] = pose.seen.relative_to(neutral.seen).euler_deg()
    cmd = schedule()[:len(seen)]
    print_gains(args.video + " (ours)", cmd, seen[:len(cmd)])
    if args.points:
        print_point_drift(cmd, pts[:len(cmd)])
    return 0


def point_drift(cmd: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """(n_points, 2) each point's image x, y drift (eye distances of the still second, y
    down) per degree of |commanded yaw| on the pure turn, fitted with yaw itself and a
    constant as `turn_even` does; NaN for a point found on fewer than 10 such frames.

    cmd (n, 3) commanded yaw, pitch, roll; pts (n, n_points, 2) pixels (NaN: not found).
    The renderer turns a photo orthographically about the image's vertical, so no drawn
    vertex moves up or down on a turn: a point's y drift here is its finder's reading
    of the turned texture (obama.jpg's outer eye corners, docs/pose.md)."""
    from streamface.points import POINT_INDEX

    still = pts[:FPS]
    eye = np.nanmedian(np.linalg.norm(still[:, POINT_INDEX["eye_r_outer"]] - still[:, POINT_INDEX["eye_l_outer"]],
                                      axis=1))
    rest = np.nanmedian(still, axis=0)
    pure = np.abs(cmd[:, 1:]).sum(1) == 0
    out = np.full(pts.shape[1:], np.nan)
    for j in range(pts.shape[1]):
        ok = pure & np.isfinite(pts[:, j]).all(1)
        if ok.sum() < 10:
            continue
        X = np.c_[cmd[ok, 0], np.abs(cmd[ok, 0]), np.ones(ok.sum())]
        coef, *_ = np.linalg.lstsq(X, (pts[ok, j] - rest[j]) / eye, rcond=None)
        out[j] = coef[1]
    return out


def print_point_drift(cmd: np.ndarray, pts: np.ndarray) -> None:
    """Print `point_drift` per 20 degrees of |yaw|, per point."""
    from streamface.points import POINT_NAMES

    drift = 20.0 * point_drift(cmd, pts)
    print("per 20 degrees of |yaw| (either way round), each point's drift, eye distances (x right, y down):")
    for name, (dx, dy) in zip(POINT_NAMES, drift):
        print(f"  {name:20s} x {dx:+.4f}  y {dy:+.4f}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="mode", required=True)
    r = sub.add_parser("render", help="write the sweep video of a neutral photo target")
    r.add_argument("video")
    r.add_argument("--target", required=True, help="a target photo, or CLIP:FRAME (a clip's frame, 0-based)")
    r.add_argument("--pitch-relief", type=float, default=None, help="head_matrix's pitch_relief")
    r.add_argument("--expression", default=None, help="CHANNEL=VALUE,... held throughout (default: neutral)")
    r.add_argument("--expressions", action="store_true", help="a still head through EXPRESSION_SWEEPS")
    r.add_argument("--head-motion", choices=("whole", "outline"), default="whole",
                   help="TargetRenderer's head_motion (render.posed.HEAD_MOTIONS)")
    r.add_argument("--head-depth", choices=("real", "real-mouth", "real-generic", "relief"), default="real",
                   help="TargetRenderer's head_depth (render.head_depth.ACROSS: real-generic is the way before)")
    r.add_argument("--no-lid-depth", action="store_true",
                   help="the upper lids drawn as deep as the lower ones (TargetRenderer's lid_depth=False)")
    r.add_argument("--no-jaw-outline", action="store_true",
                   help="the sides below the eyes fall from a fixed distance off the midline (TargetRenderer's "
                        "jaw_outline=False: the way before)")
    r.add_argument("--head-tip", type=float, default=None,
                   help="TargetRenderer's head_tip: degrees the photo's head is drawn tipped back (default: head_depth.TIP)")
    r.add_argument("--skirt-bend", action="store_true",
                   help="TargetRenderer's skirt_bend: the ears and hair follow a turn's and a nod's bending by BEND_FOLLOW")
    o = sub.add_parser("observe", help="the observer's reading of a sweep video (observer venv)")
    o.add_argument("video")
    o.add_argument("--expressions", action="store_true", help="the video is an --expressions sweep")
    o.add_argument("--leak", action="store_true", help="also the expression measures read per degree of rotation")
    u = sub.add_parser("ours", help="our own pose estimator's reading of a sweep video")
    u.add_argument("video")
    u.add_argument("--points", action="store_true", help="also each point's drift per degree of |yaw| (point_drift)")
    a = ap.parse_args(argv)
    return {"render": render, "observe": observe, "ours": ours}[a.mode](a)


if __name__ == "__main__":
    sys.exit(main())
