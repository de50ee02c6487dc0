"""A photo target's feature points against MediaPipe's on each shared photo.

    $(../shared/tools/observer-venv.sh)/bin/python benchmarks/photo_points.py observe OUT.npz [--photos a.png,b.jpg]
    .venv/bin/python benchmarks/photo_points.py compare OUT.npz [--ways run,blob] [--points eyes|corners|all]

`observe` runs in the observer's venv: MediaPipe's face mesh (static mode, refined
landmarks, as `benchmarks/width_warp.py`) on each photo of ``../shared/data/photos``,
its 26 named points (the reference's mapping, ``../shared/data/README.md``) stored per
photo, pixels (MediaPipe's convention: x * width). `compare` runs in ours: the points
each photo target is fitted to (`streamface.target.photo_points`), for each way of
its eye corners (`target.EYE_CORNER_WAYS`), and prints per photo and point the error
(dx, dy px; |d| in MediaPipe's outer-eye-corner distances), and per way the mean |dy|
and |d| over the chosen points and photos.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

PHOTOS = D.DATA / "photos"
#: Our names -> MediaPipe landmark indices (their mean: the brows' centre line).
MEDIAPIPE = {
    "brow_r_inner": (107, 55), "brow_r_mid": (105, 52), "brow_r_outer": (70, 46),
    "brow_l_inner": (336, 285), "brow_l_mid": (334, 282), "brow_l_outer": (300, 276),
    "eye_r_outer": (33,), "eye_r_upper_outer": (160,), "eye_r_upper_inner": (158,), "eye_r_inner": (133,),
    "eye_r_lower_inner": (153,), "eye_r_lower_outer": (144,),
    "eye_l_outer": (263,), "eye_l_upper_outer": (387,), "eye_l_upper_inner": (385,), "eye_l_inner": (362,),
    "eye_l_lower_inner": (380,), "eye_l_lower_outer": (373,),
    "nostril_r": (98,), "nostril_l": (327,), "mouth_r_corner": (61,), "mouth_l_corner": (291,),
    "lip_upper_outer": (0,), "lip_lower_outer": (17,), "lip_upper_inner": (13,), "lip_lower_inner": (14,),
}
CORNERS = ("eye_r_outer", "eye_r_inner", "eye_l_inner", "eye_l_outer")


def observe(out: Path, photos: list[Path]) -> None:
    """MediaPipe's named points (26, 2) of each photo, to `out` (npz keyed by file name)."""
    import mediapipe as mp  # the observer's venv only

    from streamface.points import POINT_NAMES

    mesh = mp.solutions.face_mesh.FaceMesh(static_image_mode=True, max_num_faces=1, refine_landmarks=True)
    found = {}
    for path in photos:
        img = cv2.imread(str(path))
        h, w = img.shape[:2]
        res = mesh.process(cv2.cvtColor(img, cv2.COLOR_BGR2RGB))
        if not res.multi_face_landmarks:
            print(f"{path.name}: no face")
            continue
        lm = np.array([[p.x * w, p.y * h] for p in res.multi_face_landmarks[0].landmark])
        found[path.name] = np.array([lm[list(MEDIAPIPE[n])].mean(axis=0) for n in POINT_NAMES])
    np.savez(out, **found)
    print(f"{len(found)} photos -> {out}")


def compare(stored: Path, ways: list[str], which: str) -> None:
    """Print our points' errors against the stored MediaPipe points, per way of the eye corners."""
    from streamface.points import EYE_L, EYE_R, POINT_INDEX, POINT_NAMES
    from streamface.target import photo_points

    ref = np.load(stored)
    names = {"corners": list(CORNERS), "eyes": [POINT_NAMES[i] for i in EYE_R + EYE_L],
             "all": list(POINT_NAMES)}[which]
    idx = [POINT_INDEX[n] for n in names]
    totals = {w: ([], []) for w in ways}
    for photo in sorted(ref.files):
        theirs = ref[photo]
        eye = float(np.linalg.norm(theirs[POINT_INDEX["eye_l_outer"]] - theirs[POINT_INDEX["eye_r_outer"]]))
        img = cv2.imread(str(PHOTOS / photo))
        print(f"{photo}: {eye:.0f} px between MediaPipe's outer eye corners")
        for way in ways:
            d = photo_points(img, photo, eye_corners=way)[idx] - theirs[idx]
            nan = [n for n, e in zip(names, d) if not np.isfinite(e).all()]
            totals[way][0].extend(np.abs(d[:, 1]) / eye)
            totals[way][1].extend(np.hypot(d[:, 0], d[:, 1]) / eye)
            cells = " ".join(f"{n.replace('eye_', '')} {e[0]:+.1f},{e[1]:+.1f}" for n, e in zip(names, d)) \
                if which == "corners" else \
                f"mean |d| {np.nanmean(np.hypot(d[:, 0], d[:, 1])) / eye:.4f} ed, mean dy {np.nanmean(d[:, 1]):+.2f} px"
            print(f"  {way:5s} {cells}" + (f"  (NaN: {', '.join(nan)})" if nan else ""))
    for way, (dy, dd) in totals.items():
        print(f"{way}: {which} over {len(ref.files)} photos: mean |dy| {np.nanmean(dy):.4f}, "
              f"mean |d| {np.nanmean(dd):.4f}, max |d| {np.nanmax(dd):.4f} eye distances")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    o = sub.add_parser("observe")
    o.add_argument("out", type=Path)
    o.add_argument("--photos", default=None, help="comma-separated file names in ../shared/data/photos (default all)")
    c = sub.add_parser("compare")
    c.add_argument("stored", type=Path)
    c.add_argument("--ways", default="blob,valley")
    c.add_argument("--points", choices=("corners", "eyes", "all"), default="corners")
    args = ap.parse_args()
    if args.cmd == "observe":
        photos = [PHOTOS / n for n in args.photos.split(",")] if args.photos else sorted(PHOTOS.iterdir())
        observe(args.out, photos)
    else:
        compare(args.stored, args.ways.split(","), args.points)


if __name__ == "__main__":
    main()
