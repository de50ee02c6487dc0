"""The retargeter: a source's faces drive a target face, frame by frame.

    Frame ─► Extractor ─► FacePoints ─► FrameSolver ─► params ─► smoothing + blinks
          ─► target deformation ─► render ─► sink

The subject's neutral is the median of the least expressive of the first
`calibration_frames` found frames, then kept up to date over a trailing window
(`temporal.calibrate`), or an explicit neutral image; frames before it is known are
buffered, so a file gives exactly one output frame per input frame. Each stage is timed.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import cv2
import numpy as np

from streamface import params as P
from streamface.io.decode_gate import DECODING
from streamface.model.face import load_generic
from streamface.points import FacePoints
from streamface.solve.frame import FrameSolver
from streamface.solve.head_size import SCALE, SCALES
from streamface.solve.pose import HeadPose, rotation_from_euler
from streamface.solve.normalize import DegenerateFrame
from streamface.temporal.blink import PAIR_NOISE, BlinkTracker
from streamface.temporal.calibrate import HELD_PARTS, RAMP_GROWTH, NeutralCalibration
from streamface.temporal.channel_smoothing import BROW_SMOOTHING, MOUTH_SMOOTHING
from streamface.temporal.head_motion import FILTERED_ANGLE_FILTER, NEUTRAL6, HeadMotion
from streamface.temporal.one_euro import OneEuro
from streamface.pipeline.pose_ahead import POSE_AHEAD_FRAMES, PoseAhead
from streamface.pipeline.timing import Timings
from streamface.vision.extract import Extractor, as_bgr
from streamface.vision.overlay import draw_points

EYES = [P.CHANNEL_INDEX["orbicularis_oculi_r"], P.CHANNEL_INDEX["orbicularis_oculi_l"]]
BROWS = [i for i, n in enumerate(P.CHANNELS) if n.startswith(("frontalis", "corrugator"))]
MOUTH = [i for i in range(P.N_CHANNELS) if i not in BROWS and i not in EYES]
#: The points the drawn head pose is solved from (`Retargeter`'s pose_points).
POSE_POINT_SOURCES = ("unfiltered", "filtered")
#: Where the adaptive neutral is re-estimated once the pose is known (`Retargeter(neutral_frame=...)`).
NEUTRAL_FRAMES = ("head", "image")


@dataclass
class Smoothing:
    """One Euro settings (min_cutoff Hz, beta Hz per unit/s) per channel group; None = off."""
    brows: tuple[float, float] | None = BROW_SMOOTHING
    mouth: tuple[float, float] | None = MOUTH_SMOOTHING
    eyes: tuple[float, float] | None = None          # the EAR drives the lids: crisp blinks

    def filter(self) -> OneEuro | None:
        """The One Euro filter over the 22 channels these settings make, or None if all are off."""
        groups = [(self.brows, BROWS), (self.mouth, MOUTH), (self.eyes, EYES)]
        if all(g is None for g, _ in groups):
            return None
        mc, beta = np.full(P.N_CHANNELS, np.inf), np.zeros(P.N_CHANNELS)  # infinite cutoff: unfiltered
        for g, idx in groups:
            if g is not None:
                mc[idx], beta[idx] = g
        return OneEuro(mc, beta, d_cutoff=1.0)


@dataclass
class FrameResult:
    """One frame through the retargeter.

    Attributes
    ----------
    index : int
        The frame's index in its source.
    time_s : float
        Its time, seconds.
    found : bool
        A face was found (and, once calibrated, solved).
    params : ndarray, shape (22,)
        The parameters shown: solved, gained, smoothed, the lids from the EAR.
    ear : ndarray, shape (2,)
        Eye aspect ratios (right, left); NaN where not measured.
    blink : ndarray, shape (2,), bool
        A blink under way (right, left).
    image : ndarray, shape (H, W, 3), uint8, or None
        The rendered target (beside the source with `side_by_side`); None for a
        frame solved but not drawn (live catch-up).
    points : FacePoints
        The frame's feature points.
    """
    index: int
    time_s: float
    found: bool
    params: np.ndarray
    ear: np.ndarray
    blink: np.ndarray
    image: np.ndarray | None          # None for a frame solved but not drawn (live catch-up)
    points: FacePoints
    solved: np.ndarray | None = None  # the solver's own output (22,), before gain and smoothing
    pose: np.ndarray = field(default_factory=lambda: NEUTRAL6.copy())   # (6,), see temporal.head_motion

    @property
    def head_rotation(self) -> np.ndarray:
        """The head's rotation since calibration, (3, 3) in the model's axes, from the
        pose's yaw, pitch and roll (what a VMC Head bone sends)."""
        return rotation_from_euler(*self.pose[:3])


class Retargeter:
    """A source's frames in, the target's frames out: points -> parameters -> image.

    Push frames with `push`; while the subject's neutral is being calibrated (the
    median of the first `calibration_frames` found frames, unless `neutral_points` is
    given) frames are held back and released together, so a file gives one output
    per input. Every stage is timed into `timings`; a frame whose solving or
    rendering raises is counted (`errors`, `last_error`) and shows the last output.
    """

    def __init__(self, renderer, method: str = "lsq", smoothing: Smoothing | None = None,
                 neutral_points: np.ndarray | None = None, calibration_frames: int = 25,
                 gain: float = 1.0, side_by_side: bool = False, eyes_from_ear: bool = True,
                 live: bool = False, adaptive_neutral: bool = True, pose: bool = True,
                 pose_normalise: str = "3d", zones: str | None = None, pose_points: str = "unfiltered",
                 extractor: Extractor | None = None, reach: str | None = None, neutral_frame: str = "head",
                 rest_gate: bool = False, pose_ahead: int | None = None, pair_eyes: bool = True,
                 neutral_held: tuple[str, ...] = HELD_PARTS, scale: str = SCALE,
                 far_brow_nod: float | None = None, brow_pitch_s: float | None = None, corner_guard: bool = True):
        """renderer: a TargetRenderer (target or generic) with .render(params, pose) -> RGB,
        or None to solve without drawing (`streamface solve`); zones: the model variant
        solved for (default: the renderer's, else "shared"). live: of frames released together (at the
        end of calibration) only the newest is rendered; the others are solved, so the filters see them, but not drawn.
        adaptive_neutral: re-estimate the neutral as the stream goes on (see
        `NeutralCalibration`); never for an explicit `neutral_points`.
        pose: render the target with the source's head pose (False: the head stays
        still); pose_normalise: "3d" or "2d", see `FrameSolver`; pose_points: the points
        the drawn head pose is solved from, "unfiltered" (`FacePoints.unfiltered`, then
        filtered as angles only) or "filtered" (the extractor's smoothed points, the
        way before; they lag). extractor: the points' finder (default: `Extractor()`);
        reach: the subject's personal model's muscle reach (`model.fitting.REACHES`; None:
        the default). neutral_frame: where the adaptive neutral is re-estimated
        and applied once the solver knows the pose, "head" (the points with the pose
        taken out, what the solver reads; the ramp toward a new estimate slows as the
        stream goes on; with pose_normalise "2d" the 2-D points, the ramp still slowing)
        or "image" (the 2-D normalised points, a 3 s ramp: the way before); see
        `temporal.calibrate`. rest_gate: a part's channels are held at rest while its
        measures stay within the rest frames' own scatter, once the neutral has been
        re-estimated in the head's frame (`temporal.rest_gate`; off by default: it costs
        small motions' slopes, docs/fidelity.md). pose_ahead: frames each frame is
        drawn with the filtered pose of that many frames later (`pipeline.pose_ahead`;
        None: `POSE_AHEAD_FRAMES`, 0 when live or without a pose; 0: the way before).
        pair_eyes: the two EARs read as one openness and a difference
        (`temporal.blink.EyePair`; False: each eye on its own). neutral_held: the face
        parts whose adaptive neutral is held at the first estimate resting on `HOLD_FRAMES` frames
        (`temporal.calibrate.HELD_PARTS`, the brows; (): every part re-estimated, as before).
        scale: the solver's unit (`solve.head_size.SCALES`: the mouth's or every point's; "eyes": before).
        far_brow_nod, brow_pitch_s: `FrameSolver(far_brow_nod_depth=, brow_pitch_s=)` (None: its default; 0: none);
        corner_guard False: `FrameSolver(corner_guard=None)`, the way before."""
        for name, value, choices in (("neutral_frame", neutral_frame, NEUTRAL_FRAMES), ("scale", scale, SCALES),
                                     ("pose_points", pose_points, POSE_POINT_SOURCES)):
            if value not in choices:
                raise ValueError(f"{name} must be one of {choices}, not {value!r}")
        self.neutral_frame, self.rest_gate, self.scale = neutral_frame, rest_gate, scale
        self.live = live
        self.pose, self.pose_normalise, self.pose_points = pose, pose_normalise, pose_points
        self._frame_size: tuple[int, int] | None = None
        self._motion: HeadMotion | None = None
        self.renderer = renderer
        self.method = method
        self.extractor = extractor or Extractor()
        self.reach = reach
        self._solver_kw = {k: v for k, v in zip(("far_brow_nod_depth", "brow_pitch_s"), (far_brow_nod, brow_pitch_s))
                           if v is not None} | ({} if corner_guard else {"corner_guard": None})
        self.smoothing = smoothing or Smoothing()
        self._filter = self.smoothing.filter()
        self.blinks = BlinkTracker(pair_noise=PAIR_NOISE if pair_eyes else 0.0)
        self.gain = gain
        self.side_by_side = side_by_side
        self.eyes_from_ear = eyes_from_ear
        self.calibration_frames = max(1, calibration_frames)
        self.calibration = NeutralCalibration(self.calibration_frames, adaptive_neutral,
                                              ramp_growth=RAMP_GROWTH if neutral_frame == "head" else 0.0,
                                              held=neutral_held)
        self.solver: FrameSolver | None = None
        # the subject is solved with the target's model variant (exclusive or overlapping zones)
        self._generic = load_generic(zones or getattr(renderer, "zones", "shared"))
        self._neutral_given = neutral_points
        if neutral_points is not None:
            self.solver = self._solver_for(neutral_points)
            self.calibration.fixed(neutral_points)
        self._pending: list[tuple] = []
        self._raw_calib: list[np.ndarray] = []      # the calibration frames' own pixels (head pose)
        self._last = P.zeros()
        self._last_image: np.ndarray | None = None
        self.errors = 0
        ahead = POSE_AHEAD_FRAMES if pose_ahead is None else pose_ahead
        self._ahead = PoseAhead(0 if live or not pose else ahead)
        self.last_error = ""
        self.timings = Timings()

    def _solver_for(self, neutral_points: np.ndarray, pose_neutral: np.ndarray | None = None) -> FrameSolver:
        """pose_neutral: the neutral in this source's own pixels, for the head pose (the
        calibration's neutral is in normalised units)."""
        solver = FrameSolver(neutral_points, self._generic, self.method, self.pose_normalise, self._frame_size,
                             pose_neutral_points=pose_neutral, reach=self.reach, scale=self.scale,
                             **self._solver_kw)
        kw = {} if self.pose_points == "unfiltered" else {"angle_filter": FILTERED_ANGLE_FILTER, "noise_beta": None}
        self._motion = HeadMotion(solver.head.neutral, **kw) if solver.head is not None else None
        return solver

    def recalibrate(self) -> None:
        """Take the subject's neutral again from the next frames: the user is neutral
        now, so their median is the neutral, not re-estimated later."""
        self.solver = None
        self.calibration.reset(trusted=True)
        self._raw_calib = []

    def push(self, index: int, time_s: float, image: np.ndarray) -> list[FrameResult]:
        """Feed one frame; returns the frames that are ready (none while calibrating).

        Once calibrated, while it extracts and solves a frame it renders, a file's
        read-ahead thread waits (`io.decode_gate.DECODING`): it decodes during the
        render instead."""
        if self.renderer is not None and self.solver is not None:
            DECODING.hold()
        try:
            return self._push(index, time_s, image)
        finally:
            DECODING.release()

    def _push(self, index: int, time_s: float, image: np.ndarray) -> list[FrameResult]:
        if self._frame_size is None and getattr(image, "ndim", 0) >= 2:
            self._frame_size = (image.shape[1], image.shape[0])
            if self._neutral_given is not None and self.solver is not None:   # now with a pose
                self.solver = self._solver_for(self._neutral_given)
        t0 = time.perf_counter()
        fp = self.extractor.process(image, time_s)
        acquire = self.extractor.last_acquire_s
        self.timings.add("extract", time.perf_counter() - t0 - acquire)
        if acquire > 0:
            self.timings.add("acquire", acquire)
        # the image is kept only to be drawn beside the target (a file's look-ahead is long)
        self._pending.append((index, time_s, image if self.side_by_side else None, fp))
        if fp.found:
            self.calibration.add(fp.points)
            if self.solver is None:
                self._raw_calib.append(fp.points)
        if self.solver is None:
            if not self.calibration.ready or not self._start_solver():
                return []
        n = len(self._pending)
        draws = self.renderer is not None
        out = [r for k, item in enumerate(self._pending)
               for r in self._finish(*item, render=draws and (not self.live or k == n - 1))]
        self._pending = []
        return out

    def flush(self) -> list[FrameResult]:
        """At the end of a source: frames still waiting for calibration, as neutral."""
        if self.solver is None and self.calibration.estimate_now():
            self._start_solver()
        out = [r for item in self._pending for r in self._finish(*item, render=self.renderer is not None)]
        self._pending = []
        return out + [self._draw(s, pose) for s, pose in self._ahead.drain()]

    def _start_solver(self) -> bool:
        """The solver of the calibration's first estimate; False (and calibrating
        again) if that neutral cannot be normalised."""
        try:
            with warnings.catch_warnings():   # a point never found stays NaN, silently
                warnings.simplefilter("ignore", RuntimeWarning)
                raw = np.nanmedian(np.array(self._raw_calib), axis=0) if self._raw_calib else None
            self.solver = self._solver_for(self.calibration.neutral_pixels(), raw)
            self._raw_calib = []
            if self.neutral_frame == "head" and self.solver.normalise == "3d":
                self.calibration.start_head(self.solver.neutral_points)
        except DegenerateFrame:
            self.calibration.reset(self.calibration.trusted)
            return False
        return True

    def _finish(self, index, time_s, image, fp: FacePoints, render: bool = True) -> list[FrameResult]:
        """One frame through solving and smoothing, then the frames whose drawn pose is
        now known (`pose_ahead` frames back) through rendering. An exception in either
        is counted (`errors`, `last_error`) and the frame shows the last output."""
        try:
            state = self._solve_frame(index, time_s, image, fp, render)
        except Exception as e:  # one bad frame must not end the stream
            self._count_error(index, e)
            pose = self._motion.last.copy() if self._motion is not None else NEUTRAL6.copy()
            state = _Solved(index, time_s, image, fp, render, None, None, None, pose, self._last.copy())
        return [self._draw(s, pose) for s, pose in self._ahead.push(state, state.pose)]

    def _count_error(self, index: int, e: Exception) -> None:
        self.errors += 1
        self.last_error = f"frame {index}: {type(e).__name__}: {e}"

    def _draw(self, s: "_Solved", pose: np.ndarray) -> FrameResult:
        """A solved frame rendered with `pose` (6,); a frame that failed, or whose
        render fails, shows the last output (and records the parameters it had then)."""
        if s.params is not None:
            try:
                return self._draw_frame(s, pose)
            except Exception as e:  # one bad frame must not end the stream
                self._count_error(s.index, e)
        held = s.params if s.params is not None else s.held
        if self._last_image is None and s.render:
            self._last_image = self.renderer.render(held)
        return FrameResult(s.index, s.time_s, False, held.copy(), np.full(2, np.nan),
                           np.zeros(2, bool), self._last_image if s.render else None, s.fp)

    def _drawn_pose(self, fp: FacePoints) -> HeadPose | None:
        """The solved frame's absolute head pose to draw: of its points as measured
        (`pose_points` "unfiltered"), else the solve's own (of the filtered points)."""
        if self.pose_points == "unfiltered":
            return self.solver.head.estimate_motion(fp.measured)
        return self.solver.last_pose

    def _solve_frame(self, index, time_s, image, fp: FacePoints, render: bool) -> "_Solved":
        if render:
            DECODING.hold()                           # (again, for each frame of a batch)
        t0 = time.perf_counter()
        solved = self.solver is not None and fp.found
        raw = None
        if solved:
            cal = self.calibration
            r = self.solver.solve(cal.correct(fp.points, time_s), pose_points=fp.points,
                                  correct=lambda q: cal.correct_head(q, time_s), time_s=time_s)
            raw = cal.gate(r.params) if self.rest_gate else r.params
            params = np.where(r.confidence > 0, raw, self._last)
        else:
            params = self._last                       # no face: hold the last expression
        t1 = time.perf_counter()
        pose = self._motion.update(self._drawn_pose(fp) if solved else None, time_s) \
            if self._motion is not None else NEUTRAL6.copy()
        t1b = time.perf_counter()
        if solved:
            self.timings.add("fit", self.solver.last_fit_s)
            self.timings.add("pose", self.solver.last_pose_s + t1b - t1)
            self.timings.add("solve", t1 - t0 - self.solver.last_fit_s - self.solver.last_pose_s)
        t1 = t1b
        params = P.clamp(params * self.gain)
        if self._filter is not None:
            params = P.clamp(self._filter(params, time_s))
        closure, blinking = self.blinks.update(fp.ear, time_s)
        if self.eyes_from_ear and fp.found:
            params[EYES] = closure                    # closing, shut, or opened wider
        self._last = params
        self.timings.add("smooth", time.perf_counter() - t1)
        DECODING.release()                            # the render's wait: decoding's turn
        return _Solved(index, time_s, image, fp, render, params, raw, blinking, pose)

    def _draw_frame(self, s: "_Solved", pose: np.ndarray) -> FrameResult:
        render, params = s.render, s.params
        t2 = time.perf_counter()
        rendered = (self.renderer.render(params, pose) if self.pose else self.renderer.render(params)) \
            if render else None
        t3 = time.perf_counter()
        if self.side_by_side and rendered is not None:
            rendered = side_by_side(s.image, s.fp, rendered)
        if render:
            deform = self.renderer.last_deform_s
            readback = self.renderer.renderer.last_readback_s
            self.timings.add("deform", deform)
            self.timings.add("render", t3 - t2 - deform - readback)
            self.timings.add("readback", readback)
        if rendered is not None:
            self._last_image = rendered
        return FrameResult(s.index, s.time_s, s.fp.found, params.copy(), s.fp.ear, s.blinking, rendered, s.fp,
                           s.raw, np.array(pose, float))


@dataclass
class _Solved:
    """A frame solved and smoothed, not yet drawn (params None: it failed, and `held` is
    the last frame's parameters when it did, which a frame held for the pose ahead must not
    take from frames solved after it)."""
    index: int
    time_s: float
    image: np.ndarray | None
    fp: FacePoints
    render: bool
    params: np.ndarray | None
    raw: np.ndarray | None
    blinking: np.ndarray | None
    pose: np.ndarray
    held: np.ndarray | None = None


def side_by_side(source: np.ndarray, fp: FacePoints, target_rgb: np.ndarray) -> np.ndarray:
    """The source frame with its points (scaled to the target's height) | the target."""
    bgr = as_bgr(source)
    if bgr is None:
        bgr = np.zeros_like(target_rgb)
    left = draw_points(bgr, fp)[:, :, ::-1]
    h = target_rgb.shape[0]
    w = max(1, round(left.shape[1] * h / left.shape[0]))
    left = cv2.resize(left, (w, h), interpolation=cv2.INTER_AREA)
    return np.ascontiguousarray(np.hstack([left, target_rgb]))
