"""Per-frame feature-point extraction with tracking.

    ex = Extractor()
    fp = ex.process(frame)        # FacePoints: (26, 2) pixels, confidences, found, EAR

The Haar cascade runs on the first frame and after a loss only. Otherwise the
previous frame's face similarity (scale, roll, translation) warps the frame into
an upright canonical patch (`parts.S` pixels per eye distance), the parts are
found there in windows around their expected places, and the points are mapped
back. The similarity is then refitted to the rigid points (eye corners,
nostrils), so the tracker follows head roll, scale change and translation, and
stays on the face it acquired (the largest at acquisition; after a loss, the
one nearest to where it was).
"""
from __future__ import annotations

import math
import time

import cv2
import numpy as np

from streamface.points import EYES, N_POINTS, POINT_INDEX, FacePoints
from streamface.vision import brow_tracking, eyes, mouth, mouth_corners, parts
from streamface.vision._track_kernels import expected_uv, eye_aspect_ratios, named_points, steady_lids
from streamface.vision.brow_tracking import BrowTracker
from streamface.vision.corner_hold import CLOSURE_CORNERS, CornerHold
from streamface.vision.detect import EYE_DIST_PER_WIDTH, EYE_MID_IN_BOX, FaceDetector
from streamface.vision.median import median_of
from streamface.vision.nod_gate import NodGate
from streamface.vision.point_filter import (LID_COLUMNS, LID_L, LID_U, LIP_GAP_CUTOFF,  # noqa: F401
                                            MOUTH_ROW_CUTOFF, SMOOTH_BETA, SMOOTH_MIN_CUTOFF, PointFilter,
                                            unfiltered_lid_gaps)
from streamface.vision.prefilter import prefiltered
from streamface.vision.shape import MEAN_SHAPE, Similarity, fit_similarity

# (index arrays, not lists: NumPy indexes by an array at a quarter of a list's cost)
RIGID = np.array([POINT_INDEX[n] for n in ("eye_r_outer", "eye_r_inner", "eye_l_inner", "eye_l_outer",
                                           "nostril_r", "nostril_l")])
_EYE_R, _EYE_L = EYES
_BROW_R = np.array([POINT_INDEX[f"brow_r_{s}"] for s in ("inner", "mid", "outer")])
_BROW_L = np.array([POINT_INDEX[f"brow_l_{s}"] for s in ("inner", "mid", "outer")])
_BROWS = np.r_[_BROW_R, _BROW_L]
_BROW_SIDES, _EYE_SIDES = {"r": _BROW_R, "l": _BROW_L}, {"r": _EYE_R, "l": _EYE_L}
_BROWS_U = parts.MEAN_UV[_BROWS, 0]            # the brow columns in the patch (their u never moves)
_FROZEN = np.isin(np.arange(N_POINTS), _BROWS)   # the points whose windows stay on the mean shape
_NOSE = np.array([POINT_INDEX["nostril_r"], POINT_INDEX["nostril_l"]])
_MOUTH = np.array([POINT_INDEX[n] for n in ("mouth_r_corner", "mouth_l_corner", "lip_upper_outer",
                                            "lip_lower_outer", "lip_upper_inner", "lip_lower_inner")])
_LID_U, _LID_L = LID_U, LID_L
_LIDS = np.r_[_LID_U, _LID_L]
_NOSE_LIST, _LIDS_LIST = _NOSE.tolist(), _LIDS.tolist()
_NAN_POINTS = np.full((N_POINTS, 2), np.nan)     # copied each frame: a fraction of np.full's cost
MIN_SIDE, MAX_SIDE = 64, 4096 * 2
ROLL_CANDIDATES_DEG = (0.0, -12.0, 12.0, -24.0, 24.0)
ADAPT = 0.06          # how far (model units) a search window may follow its part
#: An acquired frame's mouth measured again in the windows its own points set, as the next
#: tracked frame's: the cue switch (`mouth.LINE_SPAN`) flipped between the two, so a `--neutral
#: IMAGE` (one acquisition) read the generic face's mouth 66.5 image px wide, tracked 92-98
#: (`mouth_line.LINE_LOCAL_END`). Only the mouth: the whole frame lost cap13's left brow.
SETTLE_ACQUISITION = True
#: canonical patch pixels -> model units (x, y up), (3, 3)
_PATCH_TO_MODEL = np.array([[1 / parts.S, 0, -parts.U0 / parts.S], [0, -1 / parts.S, parts.V0 / parts.S], [0, 0, 1]])


def as_bgr(frame: np.ndarray) -> np.ndarray | None:
    """Any image (gray, BGR, BGRA; uint8, uint16 or float in [0, 1]) as uint8 BGR, or None."""
    if not isinstance(frame, np.ndarray) or frame.ndim not in (2, 3) or frame.size == 0:
        return None
    if frame.dtype == np.uint16:
        frame = (frame >> 8).astype(np.uint8)
    elif frame.dtype.kind == "f":
        frame = np.clip(np.nan_to_num(frame) * 255.0, 0, 255).astype(np.uint8)
    elif frame.dtype != np.uint8:
        return None
    if frame.ndim == 2:
        return cv2.cvtColor(frame, cv2.COLOR_GRAY2BGR)
    if frame.shape[2] == 4:
        return cv2.cvtColor(frame, cv2.COLOR_BGRA2BGR)
    if frame.shape[2] == 1:
        return cv2.cvtColor(frame[:, :, 0], cv2.COLOR_GRAY2BGR)
    return frame if frame.shape[2] == 3 else None


#: `Extractor`'s keyword arguments of a few named values, and those values
_CHOICES = {"lids": ("window", "blob"), "brows": ("track", "band"), "mouth_corners": mouth.CORNER_CUES,
            "parted_corners": mouth.PARTED_CORNERS, "upper_lip": ("edge", "colour")}


def _check_choices(**given) -> None:
    """ValueError unless each keyword's value is one of its `_CHOICES`."""
    for name, value in given.items():
        if value not in _CHOICES[name]:
            raise ValueError(f"{name} must be one of {_CHOICES[name]}, not {value!r}")


def _ear(pts: np.ndarray) -> np.ndarray:
    """`points.eye_aspect_ratio` of (26, 2) points in one kernel (it is the oracle): (2,) [right, left]."""
    return eye_aspect_ratios(pts, EYES, np.empty(2))


class Extractor:
    """Tracks one face through a frame sequence and finds its 26 named points."""

    def __init__(self, detector: FaceDetector | None = None, lost_after: int = 3, smooth: bool = True,
                 min_cutoff: float = SMOOTH_MIN_CUTOFF, beta: float = SMOOTH_BETA,
                 offsets: np.ndarray | None = None, lid_gain: float | None = None, lids: str = "window",
                 brows: str = "track", mouth_corners: str = "line", fringe_brows: bool = True,
                 parted_corners: str = "valley", upper_lip: str = "edge", teeth_opening: bool = True,
                 subpixel_lips: bool = mouth.SUBPIXEL_LIPS, line_inside: bool = mouth.LINE_INSIDE,
                 colour_on_line: bool = mouth.COLOUR_ON_LINE, line_follow: bool = mouth.LINE_FOLLOW,
                 line_local_end: bool = mouth.LINE_LOCAL_END, lip_gap_cutoff: float | None = LIP_GAP_CUTOFF,
                 mouth_row_cutoff: float | None = MOUTH_ROW_CUTOFF, open_corner_gain: float | None = mouth.OPEN_CORNER_GAIN,
                 settle_acquisition: bool = SETTLE_ACQUISITION, open_colour: bool = mouth_corners.OPEN_COLOUR,
                 closed_valley: float | None = mouth_corners.CLOSED_VALLEY_DEPTH,
                 brow_window: tuple[float, float] = (brow_tracking.ABOVE, brow_tracking.BELOW),
                 register_lids: bool = eyes.REGISTER_LIDS, hair_strands: bool = eyes.HAIR_STRANDS, lash_trace=False,
                 eye_below_brow=False, closure_corners: bool = CLOSURE_CORNERS):
        """smooth: One Euro filter on the points (min_cutoff Hz; beta in Hz per eye distance per second), so a
        still face gives still points and fast motion passes; each lid pair keeps its unfiltered gap about its
        filtered middle (the filter's lag would blunt blinks), and the EAR is computed from them. offsets (26,
        2) model units and lid_gain: from the finders' points to the named points on output (defaults
        `parts.POINT_OFFSETS`, `parts.LOWER_LID_GAIN`; zeros give the finders' own points). lids: "window"
        places the lids from each eye's openness in its own window (`eyes.EyeOpenness`); "blob" keeps the patch
        finder's lids (the lash line and the dark run through the iris). brows: "track" measures each brow's
        height as its profile's shift against the face's own first frames (`brow_tracking.BrowTracker`); "band"
        keeps the patch finder's band centre of every frame. mouth_corners: which cue gives the mouth's corners
        first (`mouth.CORNER_CUES`: "line", the dark line between the lips; "colour", the lips' colour, the
        earlier way, with its own corner offsets). fringe_brows: a brow band found on the edge of hair above it
        is looked for again below (`parts.find_brow`'s fringe); False: the darkest band wherever it is (either
        way of two points found, one far off the mean brow's shape is dropped). parted_corners: how a parted
        mouth's corners go out from the lips' line (`mouth.PARTED_CORNERS`: "valley", where the lips meet;
        "wedge", to the dark corner wedge, the earlier way). upper_lip: the outer upper lip at its "edge" in the
        redness profile, or at the top of the lips' "colour" (the earlier way). teeth_opening: teeth open the
        mouth too, bright under a pale upper lip or between two dark lines (`mouth_opening`); False: the
        redness's and the darkness's openings only, the earlier way. subpixel_lips: the outer lips' edges
        between rows (`mouth.SUBPIXEL_LIPS`); False: on row boundaries, the earlier way. line_inside: the lips'
        line only through columns whose darkest row lies inside its window (`mouth.LINE_INSIDE`); False: every
        column's darkest row, the earlier way. colour_on_line: with the line first, the colour's corners (where
        they are taken) at the height of the line's ends (`mouth.COLOUR_ON_LINE`); False: the colour's rows.
        line_follow: a lips' line cut at the mouth's centre looked for again in a window about its own row
        (`mouth.LINE_FOLLOW`); False: the one window, the earlier way. line_local_end: each end of the lips'
        line at its share of the line's darkness near that end (`mouth_line.LINE_LOCAL_END`);
        False: of the whole side's darkest. lip_gap_cutoff, mouth_row_cutoff: the inner lips' own gap cutoff
        and the mouth's rows' cutoff (Hz, `point_filter.PointFilter`; None: the earlier way). brow_window: the
        brow tracker's profile rows (above, below) the mean brow point, model units (`brow_tracking`).
        open_corner_gain, settle_acquisition, closed_valley, open_colour: `mouth.OPEN_CORNER_GAIN`,
        `SETTLE_ACQUISITION`, `mouth_corners.CLOSED_VALLEY_DEPTH`, `.OPEN_COLOUR` (None, False, None, False: before).
        register_lids: an open eye's lid edges registered to its template (`lid_register`, off). hair_strands:
        an eye blob joined by hair ends at its lids' loop (`eye_hair`; False: at the hair). lash_trace, eye_below_brow:
        `eyes.find_eye`'s trace, its window below the brow found first (True; a ratio:
        only as the brows come nearer, `nod_gate`; off: before); closure_corners: `corner_hold` (off)."""
        _check_choices(lids=lids, brows=brows, mouth_corners=mouth_corners, parted_corners=parted_corners,
                       upper_lip=upper_lip)
        # find_mouth's options after its expected points
        self._mouth_options = (mouth_corners, parted_corners, upper_lip == "edge", bool(teeth_opening),
                               bool(subpixel_lips), bool(line_inside), bool(colour_on_line),
                               bool(line_follow), bool(line_local_end), float(open_corner_gain or 0.0),
                               float(closed_valley or 0.0), bool(open_colour))
        self._fringe_brows, self._eye_ways = bool(fringe_brows), (bool(hair_strands), bool(lash_trace))
        self._brows = BrowTracker(window=brow_window) if brows == "track" else None
        self._patch: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None   # the last measure's
        self._eyes = eyes.EyeOpenness(register=register_lids) if lids == "window" else None
        self._settle, self._corner_hold, self._nod = bool(settle_acquisition), CornerHold(closure_corners), NodGate(eye_below_brow)
        self.steady_width = True        # the EAR over each eye's steady width (`_steady_lids`)
        self.detector = detector or FaceDetector()
        self._offsets = parts.POINT_OFFSETS if offsets is None else np.asarray(offsets, float)
        if mouth_corners == "colour" and offsets is None:
            self._offsets = self._offsets.copy()
            self._offsets[_MOUTH[:2]] = np.multiply(mouth.COLOUR_CORNER_OFFSET, [[1, 1], [-1, 1]])
        self._lid_gain = parts.LOWER_LID_GAIN if lid_gain is None else float(lid_gain)
        self._filter = PointFilter(min_cutoff, beta, lip_gap_cutoff, mouth_row_cutoff) if smooth else None
        self._frame_count, self.lost_after = 0, lost_after
        self.similarity: Similarity | None = None
        self._misses = 0
        self._last_centre: tuple[float, float] | None = None
        self._prev_model: np.ndarray | None = None
        self._measured: Similarity | None = None      # this frame's and the previous frame's fits
        self._previous: Similarity | None = None
        self._last_good: Similarity | None = None
        self.acquisitions = 0
        self.errors = 0                 # frames whose processing raised (reported, not fatal)
        self.last_acquire_s = 0.0       # time of this frame's Haar acquisition, if it ran
        self.last_error = ""

    def reset(self) -> None:
        """Forget the tracked face; the next frame runs the detector."""
        self.similarity = self._prev_model = None
        self._measured = self._previous = self._last_good = None
        self._misses = 0
        self._corner_hold.reset(), self._nod.reset()
        if self._filter is not None:
            self._filter.reset()
        if self._brows is not None:
            self._brows.reset()
        if self._eyes is not None:
            self._eyes.hold.reset()
            if self._eyes.register is not None:
                self._eyes.register.reset()

    # ------------------------------------------------------------------ frame
    def process(self, frame: np.ndarray, t: float | None = None) -> FacePoints:
        """Points of the tracked face in one frame at time t (s; default: frame count / 25).

        Never raises for a bad frame."""
        self._frame_count += 1
        self.last_acquire_s = 0.0
        t = self._frame_count / 25.0 if t is None else float(t)
        try:
            fp = self._process(frame)
            if self._filter is not None:
                if not fp.found:
                    self._filter.reset()
                    return fp
                pts = self._steady_lids(self._filter(fp.points, t, self.similarity.scale))
                fp = FacePoints(pts, fp.confidence, True, _ear(pts), unfiltered=fp.points)
            return fp
        except Exception as e:  # a bad frame must not end the stream; counted for reports
            self.errors += 1
            self.last_error = f"{type(e).__name__}: {e}"
            self._miss()
            return FacePoints.missing()

    def _process(self, frame: np.ndarray) -> FacePoints:
        bgr = as_bgr(frame)
        if bgr is None or min(bgr.shape[:2]) < MIN_SIDE or max(bgr.shape[:2]) > MAX_SIDE:
            return FacePoints.missing()
        iterations = 1
        if self.similarity is not None and self._previous is not None:
            # constant-velocity prediction of the face's position from the last two frames
            last, prev = self.similarity, self._previous
            self.similarity = Similarity(last.scale, last.angle, 2 * last.tx - prev.tx, 2 * last.ty - prev.ty)
        if self.similarity is None:
            sim = self._acquire(bgr)
            if sim is None:
                return FacePoints.missing()
            self.similarity = sim
            iterations = 2
        for _ in range(iterations):
            pts, conf, ok = self._measure(bgr, self.similarity)
            if not ok:
                self._miss()
                return FacePoints.missing()
            new = self._refit(pts, conf)
            if new is None:
                self._miss()
                return FacePoints.missing()
            self.similarity = new
        if iterations == 2 and self._settle:
            self._settle_mouth(bgr, pts, conf)
        if self._brows is not None:
            self._track_brows(pts)
        self._misses = 0
        self._previous = self._measured
        self._measured = self._last_good = self.similarity
        self._last_centre = (self.similarity.tx, self.similarity.ty)
        self._prev_model = self.similarity.to_model(pts)
        named = self._named(self._prev_model)
        # a point found but of no confidence (a faint far nostril) does not move the next search
        for i in _NOSE_LIST:
            if not conf[i] > 0:
                self._prev_model[i] = np.nan
        if self._eyes is not None:
            named = self._eyes.place_lids(bgr, self.similarity, named)
            for i, (x, y) in zip(_LIDS_LIST, named[_LIDS].tolist()):     # (plain floats: NumPy's values)
                conf[i] = 0.8 if math.isfinite(x) and math.isfinite(y) else 0.0
        pts = self.similarity.to_image(self._corner_hold(named))     # (the corners held through a closure)
        # with the filter on, `process` computes the EAR from the filtered points
        if self._filter is not None:
            return FacePoints(pts, conf, True, np.full(2, np.nan))
        pts = self._steady_lids(pts)
        return FacePoints(pts, conf, True, _ear(pts))

    def _settle_mouth(self, bgr: np.ndarray, pts: np.ndarray, conf: np.ndarray) -> None:
        """The acquired frame's mouth points (in `pts` (26, 2) image px and `conf`, in place)
        measured once more in the windows its own points set, as the next tracked frame's
        (`SETTLE_ACQUISITION`); the other points, the fit and the patch stay the acquisition's."""
        kept = self._patch
        self._prev_model = self.similarity.to_model(pts)
        again, c, _ = self._measure(bgr, self.similarity)
        self._patch = kept
        pts[_MOUTH], conf[_MOUTH] = again[_MOUTH], c[_MOUTH]

    def _steady_lids(self, pts: np.ndarray) -> np.ndarray:
        """The output points (26, 2) image pixels with the lids' gaps over each eye's
        steady width (`eyes.lids_over_steady_width`; the window lids only)."""
        if self._eyes is None or not self.steady_width:
            return pts
        # `eyes.lids_over_steady_width` in one kernel (its oracle, tests/test_track_kernels.py)
        return steady_lids(pts, EYES, self._eyes.open_widths(), float(self.similarity.scale), np.empty_like(pts))

    def _track_brows(self, pts: np.ndarray) -> None:
        """The brow points of `pts` (26, 2) image pixels, in place, at the tracker's rows
        in the last measured patch."""
        gray, m, uv = self._patch
        rows, _ = self._brows.rows(gray, uv[_BROWS, 1])
        moved = np.stack([_BROWS_U, rows], axis=1)
        pts[_BROWS] = moved @ m[:, :2].T + m[:, 2]

    def _named(self, model: np.ndarray) -> np.ndarray:
        """The finders' points (26, 2) model units -> the named points: the constant
        offsets, and each lower-lid point moved down by `lid_gain` times the finders'
        opening of its column, so a closed eye stays closed. Output only: tracking
        keeps the finders' own points."""
        return named_points(model, self._offsets, _LID_U, _LID_L, self._lid_gain, np.empty_like(model))

    def _miss(self) -> None:
        self._misses += 1
        self._previous = self._measured = None
        if self.similarity is not None and self._last_good is not None:
            self.similarity = self._last_good
        if self._misses >= self.lost_after:
            self.similarity = None
            self._prev_model = None

    def _acquire(self, bgr: np.ndarray) -> Similarity | None:
        """Haar box -> the similarity, with the head roll (the box has none) chosen
        among candidate angles as the one whose rigid points fit the mean shape best."""
        t0 = time.perf_counter()
        gray = cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY)
        box = self.detector.detect(gray, near=self._last_centre)
        self.acquisitions += 1
        self.last_acquire_s = time.perf_counter() - t0
        if box is None:
            return None
        x, y, w, h = box
        best, best_resid = None, np.inf
        for angle in np.radians(ROLL_CANDIDATES_DEG):
            sim = Similarity(EYE_DIST_PER_WIDTH * w, float(angle), x + EYE_MID_IN_BOX[0] * w,
                             y + EYE_MID_IN_BOX[1] * h)
            pts, conf, ok = self._measure(bgr, sim, tracking=False)
            if not ok:
                continue
            new, resid = self._fit_rigid(pts, conf)
            if new is not None and resid < best_resid:
                best, best_resid = new, resid
        return best

    def patch_matrix(self, sim: Similarity) -> np.ndarray:
        """2x3 affine map from canonical patch pixels to image pixels."""
        return sim.matrix() @ _PATCH_TO_MODEL

    def _expected(self, sim: Similarity) -> np.ndarray:
        """Where to look in the patch: the previous frame's points (in model units) where
        they were found, kept within ADAPT of the mean shape so that no window drifts
        away from its part; the brows' windows stay on the mean shape."""
        prev = self._prev_model
        return expected_uv(MEAN_SHAPE, MEAN_SHAPE if prev is None else prev, prev is not None, _FROZEN, ADAPT,
                           parts.S, parts.U0, parts.V0, np.empty((N_POINTS, 2)))

    def _measure(self, bgr: np.ndarray, sim: Similarity, tracking: bool = True):
        m = self.patch_matrix(sim)
        expect = self._expected(sim) if tracking else parts.MEAN_UV
        src, m_src = prefiltered(bgr, m)
        patch = cv2.warpAffine(src, m_src, (parts.PATCH_W, parts.PATCH_H),
                               flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP, borderMode=cv2.BORDER_REPLICATE)
        gray = cv2.cvtColor(patch, cv2.COLOR_BGR2GRAY)
        r0, r1, c0, c1 = mouth.mouth_window(expect)
        redness = np.ascontiguousarray(cv2.cvtColor(patch[r0:r1, c0:c1], cv2.COLOR_BGR2LAB)[:, :, 1])
        uv = _NAN_POINTS.copy()
        conf = np.zeros(N_POINTS)
        eyes_found = 0
        for side, idx in (("r", _BROW_R), ("l", _BROW_L)):
            uv[idx], conf[idx] = parts.find_brow(gray, side, expect, self._fringe_brows)
        brow_v = self._nod.rows(uv, conf, expect, _BROW_SIDES, _EYE_SIDES)      # (eye_below_brow)
        for side, idx in (("r", _EYE_R), ("l", _EYE_L)):
            p, c = eyes.find_eye(gray, side, expect, *self._eye_ways, brow_v[side])
            uv[idx], conf[idx] = p, c
            (u0, v0), (u3, v3) = p[0].tolist(), p[3].tolist()
            eyes_found += math.isfinite(u0) and math.isfinite(v0) and math.isfinite(u3) and math.isfinite(v3)
        uv[_NOSE], conf[_NOSE] = parts.find_nostrils(gray, expect)
        uv[_MOUTH], conf[_MOUTH] = mouth.find_mouth(gray, redness, expect, *self._mouth_options)
        pts = uv @ m[:, :2].T + m[:, 2]
        self._patch = (gray, m, uv)
        return pts, conf, eyes_found == 2

    @staticmethod
    def _fit_rigid(pts: np.ndarray, conf: np.ndarray) -> tuple[Similarity | None, float]:
        """Similarity fitted to the rigid points, and their median residual (model units)."""
        w = np.zeros(N_POINTS)
        w[RIGID] = conf[RIGID]
        try:
            new = fit_similarity(MEAN_SHAPE, pts, w)
        except ValueError:
            return None, np.inf
        used = RIGID[w[RIGID] > 0]                        # a point of no confidence is not judged either
        d = new.to_model(pts[used]) - MEAN_SHAPE[used]
        resid = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1])   # np.linalg.norm(d, axis=1)'s sums
        resid = resid[np.isfinite(resid)]                 # np.nanmedian's value, at half its cost
        return new, median_of(resid) if resid.size else np.nan

    def _refit(self, pts: np.ndarray, conf: np.ndarray) -> Similarity | None:
        pts, conf = self._corner_hold.refit_points(pts, conf, self.similarity, self._offsets)
        new, resid = self._fit_rigid(pts, conf)
        old = self.similarity
        if new is None or resid > 0.15:
            return None
        if old is not None and not (0.75 < new.scale / old.scale < 1.33 and abs(new.angle - old.angle) < 0.4):
            return None
        return new
