"""Skin points tracked against a reference frame: dense motion inside the face.

    t = SkinTracker()
    t.start(neutral_gray, points, rigid, eye_px)    # (K, 2) pixels in the neutral frame
    obs = t.track(gray)                              # SkinObservation: where they are now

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

The flow window is `window_ed` eye distances wide: motion is local (a levator moves a
few vertices beside the nose), and a window much wider than that averages it with
the still skin around it (on obama.jpg, 150 px between the eyes: mean parameter error
0.056 with 11 px windows, 0.104 with 21 px, 0.139 with 31 px).
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

WINDOW_ED = 0.07        # the flow window's width, eye distances
MIN_WINDOW = 5          # pixels
FB_PX = 0.5             # forward-backward tolerance, pixels
LEVELS = 3
MIN_RIGID = 6           # fewer rigid points kept than this: the frame is not aligned
MARGIN_ED = 0.25        # the region flowed: the points' bounding box and this margin, eye distances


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


def window_px(eye_px: float, window_ed: float = WINDOW_ED) -> int:
    """The flow window's side in pixels for a face `eye_px` pixels between the eyes (odd)."""
    w = max(MIN_WINDOW, int(round(window_ed * eye_px)))
    return w + 1 - w % 2


def to_gray(frame: np.ndarray) -> np.ndarray:
    """A BGR (or gray) uint8 frame as a contiguous gray image."""
    return frame if frame.ndim == 2 else cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)


def region(points: np.ndarray, margin: float, shape: tuple[int, ...]) -> tuple[int, int, int, int]:
    """(x0, y0, x1, y1) pixels: the bounding box of points (K, 2) with `margin` pixels
    around it, clipped to an image of `shape`."""
    ok = np.isfinite(points).all(axis=1)
    lo = np.floor(points[ok].min(axis=0) - margin).astype(int)
    hi = np.ceil(points[ok].max(axis=0) + margin).astype(int)
    x0, y0 = np.maximum(lo, 0)
    x1, y1 = np.minimum(hi, (shape[1], shape[0]))
    return int(x0), int(y0), max(int(x1), int(x0) + 1), max(int(y1), int(y0) + 1)


def apply_affine(m: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """A 2x3 affine applied to points (K, 2)."""
    return np.asarray(xy, float) @ m[:, :2].T + m[:, 2]


class SkinTracker:
    """Skin points of one face followed from a reference frame (see the module's notes)."""

    def __init__(self, window_ed: float = WINDOW_ED, fb_px: float = FB_PX, levels: int = LEVELS):
        self.window_ed, self.fb_px, self.levels = window_ed, fb_px, levels
        self._ref: np.ndarray | None = None
        self._p0 = self._guess = None
        self._rigid = np.zeros(0, bool)
        self._lk: dict = {}

    @property
    def started(self) -> bool:
        """Whether a reference frame is set."""
        return self._ref is not None

    def start(self, reference: np.ndarray, points: np.ndarray, rigid: np.ndarray, eye_px: float) -> None:
        """Set the reference frame (BGR or gray, uint8), its skin points (K, 2) pixels,
        which of them are rigid (K,) bool, and the face's eye distance in pixels."""
        gray = to_gray(reference)
        pts = np.asarray(points, np.float32).reshape(-1, 2)
        self._margin = MARGIN_ED * eye_px
        x0, y0, x1, y1 = region(pts, self._margin, gray.shape)
        self._origin = np.array([x0, y0], np.float32)    # the reference region's corner
        w = window_px(eye_px, self.window_ed)
        self._win = (w, w)
        self._ref = np.ascontiguousarray(gray[y0:y1, x0:x1])

        self._p0 = np.ascontiguousarray(pts - self._origin)   # in the reference region
        self._guess = pts.copy()                              # in the frame
        self._rigid = np.asarray(rigid, bool)
        self._lk = dict(winSize=self._win, maxLevel=self.levels, flags=cv2.OPTFLOW_USE_INITIAL_FLOW,
                        criteria=(cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 30, 0.01))

    def track(self, frame: np.ndarray) -> SkinObservation:
        """The skin points in `frame` (same size as the reference)."""
        if self._ref is None:
            raise RuntimeError("SkinTracker.track before start")
        gray = to_gray(frame)
        h, w = self._ref.shape
        # the reference region's size, moved with the points (replicated past the frame's edge)
        ok0 = np.isfinite(self._guess).all(axis=1)
        shift = np.round((self._guess[ok0] - self._p0[ok0] - self._origin).mean(axis=0))
        origin = (self._origin + shift).astype(np.float32)
        cur = cv2.getRectSubPix(gray, (w, h), (float(origin[0] + (w - 1) / 2), float(origin[1] + (h - 1) / 2)))

        p1, st, _ = cv2.calcOpticalFlowPyrLK(self._ref, cur, self._p0, self._guess - origin, **self._lk)
        back, st2, _ = cv2.calcOpticalFlowPyrLK(cur, self._ref, p1, self._p0.copy(), **self._lk)
        ok = (st[:, 0] == 1) & (st2[:, 0] == 1) & (np.hypot(*(back - self._p0).T) < self.fb_px)
        p1 = p1.astype(float) + origin
        ok &= np.isfinite(p1).all(axis=1)
        p0 = self._p0 + self._origin
        rig = ok & self._rigid
        m = None
        if rig.sum() >= MIN_RIGID:
            m, _ = cv2.estimateAffinePartial2D(p1[rig], p0[rig], method=cv2.LMEDS)
        if m is not None:
            self._guess = np.where(ok[:, None], p1, apply_affine(cv2.invertAffineTransform(m), p0)
                                   ).astype(np.float32)
        return SkinObservation(p1, ok, m)
