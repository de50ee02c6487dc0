"""Recovery of known muscle parameters by both solvers (issue 4, part a).

    python benchmarks/recovery_solve.py [--n 200] [--seed 0] [--face-px 70]

A fixed, seeded set of random expression vectors (blends of one or two of the six
basic presets at random intensities, plus random blinks or winks, mouth opening and
pucker or stretch) deforms the generic model; the feature points (F.P.) and muscle
points (M.P.) of the deformed model are the observations, without noise and with
1 px of Gaussian noise per coordinate for a face whose eye distance is --face-px
pixels. Prints the per-channel mean absolute error of `thesis` and `lsq`.

    python benchmarks/recovery_solve.py --rendered [--target PHOTO] [--photo-size]

Part (b): each vector rendered by synth on a textured target (default: the shared
astronaut photo), the points extracted from the frame, then both solvers; beside
them the same fitting and solving from the frames' true (projected) feature points,
which is what the 26 points can tell at best. --photo-size renders at the target
photo's own size (obama.jpg: 150 px between the eyes) instead of 512x512. --zones
picks the model (shared, exclusive, overlap) for the ground truth and the solvers alike.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from streamface import expressions as E
from streamface import params as P
from streamface.model.deform import Deformer
from streamface.model.face import ZONES, load_generic
from streamface.solve.normalize import mouth_model
from streamface.solve.solvers import MuscleSolver


def random_vectors(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    out = np.zeros((n, P.N_CHANNELS))
    for i in range(n):
        p = np.zeros(P.N_CHANNELS)
        for name in rng.choice(E.BASIC_EXPRESSIONS, size=rng.integers(1, 3), replace=False):
            p += rng.uniform(0.2, 1.0) * E.preset(name)
        if rng.random() < 0.35:                               # blink or wink
            which = rng.choice(["blink", "wink_r", "wink_l"])
            p = np.maximum(p, rng.uniform(0.3, 1.0) * E.preset(which))
        if rng.random() < 0.4:
            p[P.CHANNEL_INDEX["orbicularis_oris_vertical"]] += rng.uniform(0.1, 0.9)
        if rng.random() < 0.25:
            p[P.CHANNEL_INDEX["orbicularis_oris_radial"]] += rng.uniform(-0.6, 0.9)
        out[i] = P.clamp(p)
    return out


def run(n: int, seed: int, face_px: float, ridge: float = 1e-3, zones: str = "shared"):
    model = load_generic(zones)
    deformer = Deformer(model)
    solver = MuscleSolver(model, ridge=ridge)
    truth = random_vectors(n, seed)
    rng = np.random.default_rng(seed + 1)
    fp = model.feature_points
    results = {}
    for noise_px in (0.0, 1.0):
        for method in ("thesis", "lsq"):
            est = np.zeros_like(truth)
            times = []
            noise_rng = np.random.default_rng(seed + 2)
            for i, p in enumerate(truth):
                v = deformer.apply(p).copy()
                v[:, :2] += noise_rng.normal(0.0, noise_px / face_px, (len(v), 2))
                t0 = time.perf_counter()
                mouth = mouth_model(model.vertices[fp, :2], v[fp, :2])
                est[i] = solver.solve(v, method, mouth).params
                times.append(time.perf_counter() - t0)
            results[(method, noise_px)] = (np.abs(est - truth).mean(axis=0), np.median(times))
    del rng
    return results


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--face-px", type=float, default=209.0,
                    help="eye distance in pixels that 1 px of noise refers to (default: 209, the "
                         "generic face in a 512x512 synth render)")
    ap.add_argument("--ridge", type=float, default=1e-3, help="lsq regularisation weight")
    ap.add_argument("--rendered", action="store_true",
                    help="part (b): render each vector with synth on --target and extract the points")
    ap.add_argument("--zones", choices=ZONES, default="shared",
                    help="the model's zones, for the ground truth and the solvers alike")
    ap.add_argument("--photo-size", action="store_true",
                    help="--rendered: frames at the target photo's own size (default 512x512)")
    ap.add_argument("--target", default=None, help="target photo for --rendered (default: ../shared/data's astronaut)")
    args = ap.parse_args(argv)
    if args.rendered:
        from pathlib import Path
        photo = args.target or str(Path(__file__).resolve().parents[2] / "shared" / "data" / "photos" / "astronaut.png")
        res, found = run_rendered(args.n, args.seed, photo, args.zones, None if args.photo_size else (512, 512))
        print(f"per-channel MAE over {args.n} rendered frames (seed {args.seed}), target {photo}, "
              f"{args.zones} zones; face found in {100 * found:.1f}%; points extracted from the frames, "
              f"and the frames' true points projected")
        cols = list(res)
        print(f"{'channel':<28}" + "".join(f"{m + ' ' + kind:>18}" for kind, m in cols))
        for ch, name in enumerate(P.CHANNELS):
            print(f"{name:<28}" + "".join(f"{res[c][ch]:>18.4f}" for c in cols))
        print(f"{'mean':<28}" + "".join(f"{res[c].mean():>18.4f}" for c in cols))
        return 0
    res = run(args.n, args.seed, args.face_px, args.ridge, args.zones)
    cols = [("thesis", 0.0), ("lsq", 0.0), ("thesis", 1.0), ("lsq", 1.0)]
    print(f"per-channel MAE over {args.n} vectors (seed {args.seed}); noise in px at {args.face_px:g} px eye distance")
    print(f"{'channel':<28}" + "".join(f"{m + ' ' + format(nz, 'g') + 'px':>14}" for m, nz in cols))
    for ch, name in enumerate(P.CHANNELS):
        print(f"{name:<28}" + "".join(f"{res[c][0][ch]:>14.4f}" for c in cols))
    print(f"{'mean':<28}" + "".join(f"{res[c][0].mean():>14.4f}" for c in cols))
    print(f"{'max':<28}" + "".join(f"{res[c][0].max():>14.4f}" for c in cols))
    print(f"{'median solve ms':<28}" + "".join(f"{1000 * res[c][1]:>14.3f}" for c in cols))
    return 0



def run_rendered(n: int, seed: int, target_photo: str | None, zones: str = "shared",
                 size: tuple[int, int] | None = (512, 512)):
    """Part (b): frames rendered by synth (textured target), through the extractor; and,
    to separate the extractor's share of the error, the same fitting and solving from
    the frames' true feature points (the deformed model's, projected into the frame)."""
    from streamface.solve.dense import DenseFrameSolver
    from streamface.solve.frame import FrameSolver
    from streamface.render.target_renderer import TargetRenderer
    from streamface.vision.skin import SkinTracker
    from streamface.target import load_target
    from streamface.vision.extract import Extractor

    target = load_target(target_photo, zones) if target_photo else None
    synth = TargetRenderer(size, target, zones=zones)
    model = synth.deformer.model
    fp_idx = model.feature_points

    def projected(p):
        xy = synth.deformer.apply(p)[fp_idx, :2]
        return target.to_image.to_image(xy) if target is not None else None

    truth = random_vectors(n, seed)
    ex = Extractor(smooth=False)
    neutral = synth.render(P.zeros())[:, :, ::-1].copy()
    for _ in range(3):                                     # acquire on the neutral face
        fp0 = ex.process(neutral)
    kinds = {("extracted", m): FrameSolver(fp0.points, model, method=m) for m in ("thesis", "lsq")}
    dense = DenseFrameSolver(fp0.points, model)            # + skin points tracked from the neutral
    skin = SkinTracker()
    skin.start(neutral, ex.similarity, dense.skin_image_points, dense.rigid)
    sim = ex.similarity
    est_dense, dense_s = np.zeros_like(truth), []
    if target is not None:
        kinds.update({("projected", m): FrameSolver(projected(P.zeros()), model, method=m)
                      for m in ("thesis", "lsq")})
    est = {k: np.zeros_like(truth) for k in kinds}
    found = 0
    for i, p in enumerate(truth):
        frame = synth.render(p)[:, :, ::-1].copy()
        fp = ex.process(frame)
        found += fp.found
        t0 = time.perf_counter()
        sim = ex.similarity or sim                         # the face's, where the extractor lost it: the last
        est_dense[i] = dense.solve(fp.points if fp.found else None, skin.track(frame, sim)).params
        dense_s.append(time.perf_counter() - t0)
        true_pts = projected(p)
        for (kind, m), fs in kinds.items():
            pts = (fp.points if fp.found else None) if kind == "extracted" else true_pts
            est[(kind, m)][i] = fs.solve(pts).params
    est[("extracted", "dense")] = est_dense
    print(f"dense: {len(dense.vertices)} skin points ({dense.rigid.sum()} rigid); track + solve "
          f"{1000 * np.median(dense_s):.2f} ms per frame (median)")
    return {k: np.abs(e - truth).mean(axis=0) for k, e in est.items()}, found / n


if __name__ == "__main__":
    raise SystemExit(main())
