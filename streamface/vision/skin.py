"""Skin points tracked against a reference frame: dense motion inside the face.

    t = SkinTracker()
    t.start(neutral_frame, neutral_sim, points, rigid)   # (K, 2) pixels in the neutral frame
    obs = t.track(frame, sim)                            # SkinObservation: where they are now

The 26 named points come from finders that see blobs, edges and colour; between them
the skin's own texture moves with the muscles. Each skin point is followed by
pyramidal Lucas-Kanade optical flow (OpenCV's) from the REFERENCE frame (the
neutral) straight to the current one, so nothing drifts over a clip; the previous
frame's result is only the starting guess. A point is kept where the flow back from
the current frame lands within `fb_px` of where it started (forward-backward check:
a lid closing over it, a lip parting, a shadow fails it). The rigid points (skin no
muscle moves: nose, forehead top, sides of the face) give the similarity that takes
the current frame back onto the reference, fitted robustly (least median of squares),
with which every point, the 26 as well, is compared with the neutral.

The flow runs in a face patch: each frame warped upright at `SCALE` pixels per eye
distance, placed by the last frame's alignment onto the reference (`follow`; the
extractor's similarity before there is one), area-averaged first where the face is
larger (`prefilter.prefiltered`), so its cost and its window do not grow with
the face, and the flow sees only what the similarity leaves: the expression and
the similarity's own error, which the rigid points then take out. The window is
`WINDOW` patch pixels (0.0625 eye distances): motion is local (a levator moves a few
vertices beside the nose), and a wider window averages it with the still skin
around it (on obama.jpg in the frame itself, 150 px between the eyes: mean parameter
error 0.056 with 11 px windows, 0.104 with 21 px, 0.139 with 31 px).
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from streamface.vision.prefilter import prefiltered
from streamface.vision.shape import Similarity

SCALE = 80.0            # the skin patch's pixels per eye distance
WINDOW = 5              # the flow window, patch pixels
MARGIN = 0.12           # the patch reaches this far (eye distances) past the points
FB_PX = 0.3             # forward-backward tolerance, patch pixels
LEVELS = 2
MIN_RIGID = 6           # fewer rigid points kept than this: the frame is not aligned


@dataclass(frozen=True)
class SkinObservation:
    """One frame's tracked skin points.

    points : (K, 2) pixels in the current frame; ok : (K,) bool, kept by the
    forward-backward check; to_reference : (2, 3) affine (a similarity) from the
    current frame's pixels onto the reference frame's, or None where too few rigid
    points were kept."""
    points: np.ndarray
    ok: np.ndarray
    to_reference: np.ndarray | None


def to_gray(frame: np.ndarray) -> np.ndarray:
    """A BGR (or gray) uint8 frame as a gray image."""
    return frame if frame.ndim == 2 else cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)


def apply_affine(m: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """A 2x3 affine applied to points (K, 2)."""
    return np.asarray(xy, float) @ m[:, :2].T + m[:, 2]


def compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The 2x3 affine a after b."""
    return np.hstack([a[:, :2] @ b[:, :2], (a[:, :2] @ b[:, 2] + a[:, 2])[:, None]])


class SkinTracker:
    """Skin points of one face followed from a reference frame (see the module's notes)."""

    def __init__(self, scale: float = SCALE, window: int = WINDOW, fb_px: float | None = FB_PX,
                 levels: int = LEVELS):
        """scale: the patch's pixels per eye distance; window: the flow's, patch pixels;
        fb_px: the forward-backward tolerance, patch pixels (None: no check, half the
        cost); levels: pyramid levels above the patch. `follow` (True): place each
        frame's patch by the last frame's alignment rather than by the similarity
        given to `track` (on the rendered astronaut, 200 frames of seed 1: mean
        parameter error 0.068 against 0.135 by the extractor's similarity)."""
        self.scale, self.fb_px = scale, fb_px
        self.follow = True
        self._lk = dict(winSize=(window, window), maxLevel=levels, flags=cv2.OPTFLOW_USE_INITIAL_FLOW,
                        criteria=(cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 20, 0.01))
        self._ref: np.ndarray | None = None
        self._p0 = self._guess = None
        self._rigid = np.zeros(0, bool)

    @property
    def started(self) -> bool:
        """Whether a reference frame is set."""
        return self._ref is not None

    def _map(self, sim: Similarity) -> np.ndarray:
        """The patch-to-image 2x3 map of a face with similarity `sim` (model -> pixels)."""
        s = self.scale
        to_model = np.array([[1 / s, 0, self._corner[0]], [0, -1 / s, self._corner[1]], [0, 0, 1]])
        return sim.matrix() @ to_model

    def _patch(self, frame: np.ndarray, m: np.ndarray) -> np.ndarray:
        """The frame's skin patch (gray) through the patch-to-image 2x3 map m."""
        src, m_src = prefiltered(frame, m, self._size)
        patch = cv2.warpAffine(src, m_src, self._size, flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                               borderMode=cv2.BORDER_REPLICATE)
        return to_gray(patch)

    def start(self, reference: np.ndarray, sim: Similarity, points: np.ndarray, rigid: np.ndarray) -> None:
        """Set the reference frame (BGR or gray, uint8) and the face's similarity in it
        (model units -> pixels), its skin points (K, 2) pixels and which are rigid (K,) bool."""
        xy = sim.to_model(np.asarray(points, float).reshape(-1, 2))
        lo, hi = xy.min(axis=0) - MARGIN, xy.max(axis=0) + MARGIN
        self._corner = (lo[0], hi[1])                  # the patch's top-left, model units
        self._size = (int(np.ceil((hi[0] - lo[0]) * self.scale)), int(np.ceil((hi[1] - lo[1]) * self.scale)))
        m = self._map(sim)
        self._ref = self._patch(reference, m)
        self._last_to_ref: np.ndarray | None = None
        self._p0 = np.ascontiguousarray(apply_affine(cv2.invertAffineTransform(m), points), np.float32)
        self._guess = self._p0.copy()
        self._ref_map = m
        self._rigid = np.asarray(rigid, bool)

    def track(self, frame: np.ndarray, sim: Similarity | None = None) -> SkinObservation:
        """The skin points in `frame`. The patch follows the face by the last frame's
        alignment onto the reference; before one (or after a frame without one) by
        `sim`, the face's similarity (model -> pixels) if given, else the reference's."""
        if self._ref is None:
            raise RuntimeError("SkinTracker.track before start")
        if self.follow and self._last_to_ref is not None:
            m = compose(cv2.invertAffineTransform(self._last_to_ref), self._ref_map)
        else:
            m = self._map(sim) if sim is not None else self._ref_map
        cur = self._patch(frame, m)
        p1, st, _ = cv2.calcOpticalFlowPyrLK(self._ref, cur, self._p0, self._guess.copy(), **self._lk)
        ok = st[:, 0] == 1
        if self.fb_px is not None:
            back, st2, _ = cv2.calcOpticalFlowPyrLK(cur, self._ref, p1, self._p0.copy(), **self._lk)
            ok &= (st2[:, 0] == 1) & (np.hypot(*(back - self._p0).T) < self.fb_px)
        ok &= np.isfinite(p1).all(axis=1)
        rig = ok & self._rigid
        t = None
        if rig.sum() >= MIN_RIGID:
            t, _ = cv2.estimateAffinePartial2D(p1[rig], self._p0[rig], method=cv2.LMEDS)
        if t is None:
            self._last_to_ref = None
            self._guess = self._p0.copy()
            return SkinObservation(apply_affine(m, p1), ok, None)
        if self.follow:      # the next patch is this one aligned onto the reference
            self._guess = np.where(ok[:, None], apply_affine(t, p1), self._p0).astype(np.float32)
        else:
            self._guess = np.where(ok[:, None], p1, apply_affine(cv2.invertAffineTransform(t), self._p0)
                                   ).astype(np.float32)
        # current pixels -> current patch -> reference patch -> reference pixels
        to_ref = compose(self._ref_map, compose(t, cv2.invertAffineTransform(m)))
        self._last_to_ref = to_ref
        return SkinObservation(apply_affine(m, p1), ok, to_ref)
