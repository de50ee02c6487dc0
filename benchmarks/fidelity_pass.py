"""`benchmarks/fidelity.py`'s pipeline pass over one clip: the project's own `Retargeter`
rendering the clip's first target, with every frame's points, parameters, pose and the
solve's re-projection kept."""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface import params as P  # noqa: E402
from streamface.io.sources import open_source  # noqa: E402
from streamface.io.video import VideoWriter  # noqa: E402
from streamface.model.deform import Deformer  # noqa: E402
from streamface.pipeline.loop import Lane, file_arrivals, run_loop  # noqa: E402
from streamface.pipeline.retargeter import Retargeter  # noqa: E402
from streamface.points import POINT_NAMES  # noqa: E402
from streamface.render.target_renderer import TargetRenderer  # noqa: E402


def clip_pass(clip: str, target, out_video: Path, frames: int | None, calibration_s: float,
              adaptive: bool = True, retargeter: dict | None = None, **options):
    """One pipeline pass over a clip, rendering its first target (a `Target`) into
    `out_video` (`options`: TargetRenderer's, as `fidelity_options.render_options` gives
    them; `retargeter`: Retargeter's beyond the neutral's, as
    `fidelity_options.retargeter_options` gives them).

    Returns a dict of (K, ...) arrays: points (pixels), params (delivered), poses (K, 6)
    (the head pose the target was drawn with; absent when drawn without one), solved (the
    solver's own output, NaN where none), reprojected (26 feature points of the
    personal model deformed by `solved`, model units), and the wall time."""
    renderer = TargetRenderer(None, target, samples=4, **options)
    pts, delivered, solved, reproj, poses = [], [], [], [], []
    t0 = time.perf_counter()
    with open_source(str(D.clip_path(clip))) as src:
        rt = Retargeter(renderer, calibration_frames=max(1, round(calibration_s * src.fps)),
                        **{"adaptive_neutral": adaptive, **(retargeter or {})})
        deformers: dict[int, Deformer] = {}
        with VideoWriter(out_video, *renderer.size, src.fps) as video:
            def emit(results, arrival):
                for r in results:
                    video.write(r.image)
                    pts.append(r.points.points)
                    delivered.append(r.params)
                    poses.append(r.pose)
                    raw = np.full(P.N_CHANNELS, np.nan) if r.solved is None else r.solved
                    solved.append(raw)
                    reproj.append(reprojection(rt, deformers, raw))

            run_loop(file_arrivals(src), [Lane(rt, emit)], max_frames=frames, flush=True)
    return {"points": np.array(pts), "params": np.array(delivered), "solved": np.array(solved),
            **({"poses": np.array(poses)} if rt.pose else {}),
            "reprojected": np.array(reproj), "fps": src.fps, "wall_s": time.perf_counter() - t0,
            "errors": rt.errors}


def reprojection(rt: Retargeter, deformers: dict, raw: np.ndarray) -> np.ndarray:
    """The personal model's 26 feature points (model units) deformed by `raw`."""
    if rt.solver is None or not np.isfinite(raw).all():
        return np.full((len(POINT_NAMES), 2), np.nan)
    model = rt.solver.neutral
    deformer = deformers.get(id(model))
    if deformer is None:
        deformer = deformers[id(model)] = Deformer(model)
    return deformer.apply(raw)[model.feature_points, :2]
