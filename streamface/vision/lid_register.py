"""Sub-pixel lid shifts of an open eye against the subject's own registered open eye.

On a small face the tracked similarity jitters (GRID's swiz3n: the eye window turns by
about 1-3 degrees and moves by 1-3 px from frame to frame while the head is still),
and the window kernel's lid edges (`_eye_kernels.eye_opening`, the strongest steps of
one smoothed column profile) carry it: their distance spreads by 1.1 px where the
source's lids move by 0.25 px. `LidRegister` keeps a template of each open eye's
window (an exponential mean of registered windows) and aligns each new window to it
by a rigid motion (shift and turn, Lucas-Kanade, `_lid_register_kernels`), solving at
once for the vertical shift of the upper and of the lower lid's edge band. The open
eye's edge distance is the kernel's distance measured on the template plus the lower
lid's shift less the upper's: the kernel reads the slow part on an average, the
registration the frame's part.
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from streamface.vision._eye_kernels import eye_opening
from streamface.vision._lid_register_kernels import register_step

#: Gauss-Newton steps per frame (each one warp of the window and one solve).
ITERATIONS = 4
#: Rows above and below each lid edge (window pixels) whose vertical shift is solved for.
BAND_HALF = 3
#: The lid bands' columns: this share of the window's width either side of its centre.
BAND_COLS = 0.24
#: Per open frame the template moves this share of the way to the registered window.
TEMPLATE_RATE = 0.02
#: A lid shift (window pixels) or turn (radians) past these is not an open eye's frame:
#: the window kernel's reading stands.
MAX_SHIFT = 2.0
MAX_TURN = 0.1
UNSHIFT = True


def unshifted(win: np.ndarray, up: int, down: int, half: int, c0: int, c1: int, d_up: float, d_low: float) -> np.ndarray:
    """The registered window (H, W) with its lid bands moved back by their shifts (rows
    up +- half by d_up, down +- half by d_low, columns c0..c1-1; linear along the rows),
    so the template keeps its lids where they were. A new array."""
    out = np.array(win, np.float64)
    h = out.shape[0]
    for mid, d in ((up, d_up), (down, d_low)):
        rows = np.arange(max(mid - half, 0), min(mid + half + 1, h))
        y = np.clip(rows + d, 0, h - 1.001)
        y0 = np.floor(y).astype(int)
        f = (y - y0)[:, None]
        out[rows, c0:c1] = win[y0, c0:c1] * (1 - f) + win[y0 + 1, c0:c1] * f
    return out


def _turned(m: np.ndarray, p: np.ndarray, h: int, w: int) -> np.ndarray:
    """The window -> image map (2, 3) `m` composed with a turn p[2] (radians) about the
    window's centre and a shift (p[0], p[1]) window pixels."""
    cy, cx = 0.5 * (h - 1), 0.5 * (w - 1)
    c, s = math.cos(p[2]), math.sin(p[2])
    r = np.array([[c, -s, cx - c * cx + s * cy + p[0]], [s, c, cy - s * cx - c * cy + p[1]], [0.0, 0.0, 1.0]])
    return (np.vstack([m, [0.0, 0.0, 1.0]]) @ r)[:2]


def gray_window(bgr: np.ndarray, m: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """The window (H, W) float32 gray levels sampled from `bgr` by the window -> image map m (2, 3)."""
    patch = cv2.warpAffine(bgr, m, size, flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP, borderMode=cv2.BORDER_REPLICATE)
    return cv2.cvtColor(patch, cv2.COLOR_BGR2GRAY).astype(np.float32)


class LidRegister:
    """Per eye, its open window's template and the registration's last reading."""

    def __init__(self, clean, rate: float | None = None, iterations: int = ITERATIONS) -> None:
        """clean: window (H, W) float32 -> the window the kernel reads (`eyes.without_specks`);
        rate: the template's share of each new open window (None: TEMPLATE_RATE); iterations: steps per frame."""
        self.clean = clean
        self.unshift = UNSHIFT
        self.rate = TEMPLATE_RATE if rate is None else rate
        self.iterations = iterations
        self.template: dict = {}        # side -> (H, W) float64 template
        self.template_rows: dict = {}   # side -> (5,) the window kernel's rows of the template
        self._rows = np.zeros(5)

    def reset(self) -> None:
        """Forget the templates (a new face)."""
        self.template.clear()
        self.template_rows.clear()

    def edges(self, bgr: np.ndarray, m: np.ndarray, side: str, win: np.ndarray, is_open: bool) -> float:
        """The lid edges' distance (window pixels) of eye `side` this frame, NaN where
        the registration does not stand (no template yet, or a shift past MAX_SHIFT).

        Parameters
        ----------
        bgr : the frame; m : (2, 3) the eye window -> image map (`eyes.window_matrix`).
        win : (H, W) float32 this frame's window as sampled by m (its first template).
        is_open : whether the window kernel reads the eye open (only then the template learns).
        """
        t = self.template.get(side)
        if t is None:
            if is_open:
                self._learn(side, np.asarray(win, np.float64))
            return float("nan")
        h, w = t.shape
        rows = self.template_rows[side]
        c0, c1 = int(w * (0.5 - BAND_COLS)), int(w * (0.5 + BAND_COLS)) + 1
        up, down = int(round(rows[2])), int(round(rows[3]))
        p = np.zeros(5)
        cur = win
        for k in range(self.iterations):
            if k:
                cur = gray_window(bgr, _turned(m, p, h, w), (w, h))
            register_step(cur, t, up, down, BAND_HALF, c0, c1, p)
        if not (abs(p[3]) < MAX_SHIFT and abs(p[4]) < MAX_SHIFT and abs(p[2]) < MAX_TURN):
            return float("nan")
        if is_open:
            reg = gray_window(bgr, _turned(m, p, h, w), (w, h))
            if self.unshift:
                reg = unshifted(reg, up, down, BAND_HALF, c0, c1, p[3], p[4])
            self._learn(side, reg)
        return float(rows[3] - rows[2] + p[4] - p[3])

    def _learn(self, side: str, win: np.ndarray) -> None:
        """Move eye `side`'s template toward the registered window `win` and read it again."""
        t = self.template.get(side)
        t = np.array(win, np.float64) if t is None else t + self.rate * (win - t)
        self.template[side] = t
        eye_opening(self.clean(t.astype(np.float32)), self._rows)
        self.template_rows[side] = self._rows.copy()
