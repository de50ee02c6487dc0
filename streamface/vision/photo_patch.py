"""A still photo warped into the extractor's canonical patch (`streamface.vision.parts`).

The photo fits of a target (`photo_mouth`, `photo_brows`) measure the photo where the
extractor's finders look, in the patch, at its scale (`parts.S` pixels per eye
distance), the photo area-averaged down first where it is larger (`prefiltered`).
"""
from __future__ import annotations

import cv2
import numpy as np

from streamface.vision import parts
from streamface.vision.prefilter import prefiltered
from streamface.vision.shape import Similarity


def patch_to_image(sim: Similarity) -> np.ndarray:
    """2x3 affine map from canonical patch pixels to image pixels, for `sim` (model -> image)."""
    to_model = np.array([[1 / parts.S, 0, -parts.U0 / parts.S], [0, -1 / parts.S, parts.V0 / parts.S], [0, 0, 1]])
    return sim.matrix() @ to_model


def canonical_patch(bgr: np.ndarray, sim: Similarity) -> np.ndarray:
    """The photo (H, W, 3) BGR uint8 in the canonical patch: (PATCH_H, PATCH_W, 3) BGR
    uint8; `sim` maps model units (eye distance 1, y up) to photo pixels."""
    src, m_src = prefiltered(bgr, patch_to_image(sim))
    return cv2.warpAffine(src, m_src, (parts.PATCH_W, parts.PATCH_H),
                          flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP, borderMode=cv2.BORDER_REPLICATE)
