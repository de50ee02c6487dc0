"""`benchmarks/fidelity.py`'s stages scored without the observer: (a) extract, (b) solve,
(c') target model, and the neutral's figures; the measures are `solve.measures`'
(units of the eye distance), each stage as `agreement` (r and slope) of a follower's
series against a leader's."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface import params as P  # noqa: E402
from streamface.model.deform import Deformer  # noqa: E402
from streamface.points import POINT_NAMES  # noqa: E402
from streamface.solve.measures import agreement, expression_measures  # noqa: E402
from streamface.solve.normalize import DegenerateFrame, normalize_points  # noqa: E402

ANGULAR_DEPRESSOR_L = P.CHANNEL_INDEX["angular_depressor_l"]
NOT_EYES = [i for i, n in enumerate(P.CHANNELS) if not n.startswith("orbicularis_oculi")]


def normalised(points: np.ndarray) -> np.ndarray:
    """(K, 26, 2) pixels -> model units; frames that cannot be normalised are NaN."""
    out = np.full(points.shape, np.nan)
    for i, p in enumerate(points):
        try:
            out[i] = normalize_points(p)
        except DegenerateFrame:
            pass
    return out


def rest_frames(ref_m: np.ndarray) -> np.ndarray:
    """Frames at rest by the reference: lips together, and width, corners and brows
    within a small band around their clip medians (units of the eye distance)."""
    med = np.nanmedian(ref_m, axis=0)
    dev = np.abs(ref_m - med)
    return (ref_m[:, 0] < 0.02) & (dev[:, 1] < 0.02) & (dev[:, 2] < 0.01) & (dev[:, 3] < 0.01) & (dev[:, 4] < 0.01)


def reference_measures(clip: str, n: int) -> np.ndarray:
    """(n, 7) measures of the reference's 26 points over the clip's first n frames."""
    return expression_measures(normalised(D.reference_points(D.reference(clip), POINT_NAMES)[:n].astype(float)))


def target_model_measures(res: dict, target) -> np.ndarray:
    """(K, 7) measures of the target's own model points deformed by the delivered parameters."""
    deformer, model = Deformer(target.model), target.model
    return expression_measures(np.array([deformer.apply(p)[model.feature_points, :2] for p in res["params"]]))


def stage_scores(clip: str, res: dict) -> dict:
    """(a) extracted vs reference, (b) re-projected vs extracted, and the neutral's figures
    (`res`: `fidelity_pass.clip_pass`'s arrays)."""
    n = len(res["points"])
    ref_m = reference_measures(clip, n)
    ours_m = expression_measures(normalised(res["points"]))
    reproj_m = expression_measures(res["reprojected"])
    rest = rest_frames(ref_m)
    largest = np.abs(res["params"][:, NOT_EYES]).max(axis=1)      # the strongest non-eye channel
    return {
        "frames": n,
        "extract": agreement(ref_m, ours_m),
        "solve": agreement(ours_m, reproj_m),
        "neutral": {"angular_depressor_l_median": float(np.median(res["params"][:, ANGULAR_DEPRESSOR_L])),
                    "rest_frames": int(rest.sum()),
                    "rest_read_as_expression": float((largest[rest] > 0.3).mean()) if rest.any() else float("nan"),
                    "largest_at_rest_median": float(np.median(largest[rest])) if rest.any() else float("nan")},
    }
