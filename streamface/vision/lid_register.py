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
from streamface.vision._lid_register_kernels import learn_template, normal_matrix, register_step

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
MAX_SHIFT = 1.0
MAX_TURN = 0.1
#: Nor is one whose last step still shifted the window or a lid by this much (window pixels;
#: the turn is bounded by MAX_TURN only): the registration has not settled.
CONVERGED = 0.1
#: The template's lid edges are read again (the window kernel) every this many open frames.
READ_EVERY = 5
#: The template learns the registered window with its lid bands read back by their shifts,
#: so it keeps its lids where they were (False: as they are).
UNSHIFT = True


def moved(m: np.ndarray, p: np.ndarray, h: int, w: int) -> np.ndarray:
    """The window -> image map (2, 3) `m` composed with the window's motion p[:3]: a shift
    (p[0], p[1]) window pixels and a turn p[2] (radians) about the centre of an (h, w) window."""
    (a, b, e), (c, d, f) = m.tolist()
    cy, cx = 0.5 * (h - 1), 0.5 * (w - 1)
    co, si = math.cos(p[2]), math.sin(p[2])
    tx, ty = cx - co * cx + si * cy + p[0], cy - si * cx - co * cy + p[1]
    return np.array([[a * co + b * si, -a * si + b * co, a * tx + b * ty + e],
                     [c * co + d * si, -c * si + d * co, c * tx + d * ty + f]])


def gray_window(bgr: np.ndarray, m: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """The window (H, W) float32 gray levels sampled from `bgr` by the window -> image map m
    (2, 3), as `eyes.eye_window` samples it; size (W, H)."""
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
        self._chol = np.zeros((5, 5))
        self._reads: dict = {}          # side -> template reads so far (`_read`)
        self._lift: dict = {}           # side -> the template window's lift (`edges`)

    def reset(self) -> None:
        """Forget the templates (a new face)."""
        self.template.clear()
        self.template_rows.clear()
        self._reads.clear()

    def edges(self, bgr: np.ndarray, m: np.ndarray, side: str, win: np.ndarray, is_open: bool,
              lift: float = 0.0) -> float:
        """The lid edges' distance (window pixels) of eye `side` this frame, NaN where
        the registration does not stand (no template yet, a shift past MAX_SHIFT or a
        turn past MAX_TURN, or not settled within the steps: CONVERGED).

        Parameters
        ----------
        bgr : the frame (h, w, 3) uint8; m : (2, 3) the eye window -> image map (`eyes.window_matrix`).
        win : (H, W) float32 the window sampled by m (`eyes.eye_window`; the first step's).
        is_open : whether the window kernel reads the eye open (only then the template learns).
        lift : how far the window sits above the eye line (window pixels; `EyeOpenness`'s
            windows follow their eyes): the registration starts from the template's height.
        """
        t = self.template.get(side)
        if t is None:
            if is_open:
                self.template[side] = np.array(win, np.float64)
                self._lift[side] = lift
                self._reads[side] = 0
                self._read(side)
            return float("nan")
        h, w = t.shape
        rows = self.template_rows[side]
        c0, c1 = int(w * (0.5 - BAND_COLS)), int(w * (0.5 + BAND_COLS)) + 1
        up, down = int(round(rows[2])), int(round(rows[3]))
        p = np.zeros(5)
        p[1] = lift - self._lift[side]            # the template's rows in this window
        normal_matrix(t, up, down, BAND_HALF, c0, c1, self._chol)
        cur = win
        for k in range(self.iterations):
            if k or p[1] != 0.0:
                cur = gray_window(bgr, moved(m, p, h, w), (w, h))
            last = p.tolist()
            register_step(cur, t, up, down, BAND_HALF, c0, c1, self._chol, p)
        step = max(abs(p[0] - last[0]), abs(p[1] - last[1]), abs(p[3] - last[3]), abs(p[4] - last[4]))
        if not (abs(p[3]) < MAX_SHIFT and abs(p[4]) < MAX_SHIFT and abs(p[2]) < MAX_TURN and step < CONVERGED):
            return float("nan")
        if is_open:
            d_up, d_low = (p[3], p[4]) if self.unshift else (0.0, 0.0)
            learn_template(t, gray_window(bgr, moved(m, p, h, w), (w, h)), up, down, BAND_HALF, c0, c1,
                           d_up, d_low, self.rate)
            self._read(side)
        return float(rows[3] - rows[2] + p[4] - p[3])

    def _read(self, side: str) -> None:
        """The window kernel's rows of eye `side`'s template, again every READ_EVERY calls."""
        n = self._reads.get(side, 0)
        self._reads[side] = n + 1
        if n % READ_EVERY == 0:
            eye_opening(self.clean(self.template[side].astype(np.float32)), self._rows)
            self.template_rows[side] = self._rows.copy()
