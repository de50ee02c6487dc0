"""The head-pose options of the commands that drive a target (argparse option adders)."""
from __future__ import annotations


def add_pose(p) -> None:
    """--no-pose: the target's head stays still."""
    p.add_argument("--no-pose", action="store_true",
                   help="keep the target's head still (default: it turns, nods and tilts with the source's)")


def add_pose_normalise(p) -> None:
    """--pose-normalise 3d|2d: how expressions are measured free of the head's pose;
    --neutral-frame head|image: where the adaptive neutral is re-estimated;
    --rest-gate on|off: a face part held at rest within the rest's own scatter; and
    --pose-points unfiltered|filtered: the points the head's pose is solved from."""
    p.add_argument("--pose-normalise", choices=("3d", "2d"), default="3d",
                   help="expression measured in the head's own frame, its turn and nod undone (3d, "
                        "default), or by the thesis's 2-D normalisation of roll and scale only (2d)")
    p.add_argument("--neutral-frame", choices=("head", "image"), default="head",
                   help="where the neutral is re-estimated: head (default: the points with the head's pose taken "
                        "out, the ramp slowing as the clip goes on; with --pose-normalise 2d the 2-D points, the ramp "
                        "still slowing) or image (the 2-D points, a 3 s ramp: as before)")
    p.add_argument("--rest-gate", choices=("on", "off"), default="off",
                   help="hold the mouth's (the brows') channels at rest while its measures stay within the scatter "
                        "of the clip's own rest frames, once the neutral is re-estimated in the head's frame (on: fewer "
                        "rest faces read as expression, small motions drawn smaller; no effect with --neutral, "
                        "--fixed-neutral, --neutral-frame image or --pose-normalise 2d), or not (off, default)")
    p.add_argument("--pose-points", choices=("unfiltered", "filtered"), default="unfiltered",
                   help="the head pose solved from the points as measured, then filtered as angles "
                        "(unfiltered, default), or from the temporally filtered points (filtered: "
                        "the way before, 2-3 frames late)")


def add_pose_ahead(p) -> None:
    """--pose-ahead N: a file's frames drawn with the filtered pose N frames later."""
    p.add_argument("--pose-ahead", type=int, choices=range(0, 11), default=None, metavar="N",
                   help="draw each frame of a file with the filtered head pose of the frame N later, "
                        "so the turn is not late (default: 1; 0: as it arrives; a camera or --realtime never waits)")


def add_pose_options(p) -> None:
    """Both: --no-pose and --pose-normalise (with --pose-points)."""
    add_pose(p)
    add_pose_normalise(p)


def pose_kwargs(args) -> dict:
    """The parsed pose options as keyword arguments of run_retarget, run_live, run_bench."""
    return {"pose": not args.no_pose, "pose_normalise": args.pose_normalise, "pose_points": args.pose_points,
            "neutral_frame": args.neutral_frame, "rest_gate": args.rest_gate == "on"}
