"""The subject's neutral face, robust to a start that is not neutral.

Taking the neutral as the median of the first second fails when the subject smiles
(or cries) in it: every rest face afterwards reads as the opposite expression. Here
the neutral is the median of the points of the LEAST EXPRESSIVE frames of a window:

* each frame is reduced to the observer's expression measures (mouth open, width,
  corner lift, both brows; `solve.measures`), in units of the eye distance;
* a frame's score is its squared distance, in typical expression steps
  (`REST_STEP`), from the window's current centre, plus its distance from the
  average face's measures (`vision.shape.MEAN_SHAPE`, lips closed) in steps of how
  much people differ (`PRIOR_STEP`): a prior for which way "neutral" lies in a smile;
* the `REST_SHARE` lowest-scoring frames give the new centre; a few rounds of this
  settle on the densest cluster of rest-like frames; the rest frames are then all
  those within `REST_RADIUS` steps of its centre (at least that share).

`NeutralCalibration` applies it to a stream: the first estimate from the first
`initial_frames` found frames (a file can look ahead: its window is longer), then,
if adaptive, a re-estimate over a trailing window every `update_frames` frames. A new
estimate does not replace the neutral at once (the target's expression would jump):
the neutral in use moves toward it with time constant `ramp_s`, and the solver keeps
the personal model of the first estimate; each frame's normalised points are shifted
by (first estimate - neutral in use), so a face equal to the neutral in use solves to
rest. An explicit neutral (`--neutral IMAGE`, or a recalibration the user asked for)
is trusted and not re-estimated.

Three refinements over that (all on by default, each selectable off):

* the re-estimates in the head's own frame (`start_head`, `correct_head`): once the
  solver knows the head's pose, the window holds each frame's points with the pose
  taken out (what the solver is given), and the shift is applied there. In the
  image's frame a nod or a turn held for a while moved the window's rest points (the
  brows and the mouth foreshortened) and the shift then read on every frame; franck's
  reference rest frames read as an expression 67.0% of the time that way, 49.4% now
  (with the growing ramp; docs/fidelity.md, session 10), at the cost of some of his
  brows' slow motion (re-projected brow r 0.70 -> 0.66);
* the ramp's time constant grows with the time since the first estimate
  (`ramp_growth` times it, from `ramp_s` up to `RAMP_MAX_S`): the first estimates
  rest on few frames and are followed quickly, later ones on a long history, and a
  neutral that followed every 30 s window took a held expression for the neutral
  (cap12 holds its corners lower for 40 s: the shift took 0.018 eye distances of
  corner lift out, the solver input's corner lift r / slope against the observer
  0.71 / 0.83 with the first estimate alone, 0.59 / 0.60 with the 3 s ramp, 0.63 /
  0.65 now). `Retargeter(neutral_frame="image")` keeps the earlier way (both off);
* the brows held at an estimate resting on `HOLD_FRAMES` frames (`HELD_PARTS`; `held=()`).
"""
from __future__ import annotations

import warnings

import numpy as np

from streamface.points import N_POINTS, PARTS
from streamface.solve.measures import expression_measures
from streamface.solve.normalize import DegenerateFrame, normalize_points
from streamface.temporal._calibrate_kernels import ramp_toward, shifted
from streamface.temporal.rest_gate import factors, rest_spread
from streamface.vision.shape import MEAN_SHAPE

#: A typical expression step of each measure (mouth open, width, corner lift, brow r, l).
REST_STEP = np.array([0.03, 0.04, 0.03, 0.015, 0.015])
#: How much people's rest faces differ from the average face, per measure.
PRIOR_STEP = np.array([0.03, 0.05, 0.04, 0.03, 0.03])
#: The average face's measures, lips closed.
PRIOR = np.r_[0.0, expression_measures(MEAN_SHAPE)[1:5]]
#: The share of a window's frames that picks the rest cluster, and the cluster's
#: radius (RMS over the measures, in REST_STEPs) within which every frame counts.
REST_SHARE = 0.2
REST_RADIUS = 1.0
ROUNDS = 4
#: A file looks ahead this far for its first neutral (seconds); a live stream takes
#: its first second and adapts.
FILE_CALIBRATION_S = 10.0
LIVE_CALIBRATION_S = 1.0
#: The ramp's time constant grows by RAMP_GROWTH seconds per second since the first
#: estimate (0: always `ramp_s`, as before), up to RAMP_MAX_S.
RAMP_GROWTH = 0.5
RAMP_MAX_S = 60.0
#: The parts whose neutral is held, not re-estimated, once an estimate rests on `HOLD_FRAMES`
#: frames: the brows. Tracked against a template of the face's own first frames
#: (`vision.brow_tracking`), their heights accumulate no drift for a re-estimate to take out;
#: it followed the subject's own slow brow motion (franck: the brows' shift grew to +0.012 eye
#: distances over the clip; the solver input's brows against the observer r 0.67 / 0.49
#: followed, 0.74 / 0.56 held; docs/fidelity.md, "The brows' neutral held, their lag").
HELD_PARTS = ("brows",)
#: Frames (not seconds) an estimate must rest on for the held parts to be held at it: 10 s at 25
#: fps (a 24 fps file's first estimate rests on 240: its brows follow one re-estimate, held from
#: about frame 265); live, followed until one rests on this many (4 s at 60 fps, 17 s at 15).
HOLD_FRAMES = 250


def first_window_s(calibration_s: float | None, camera: bool, fixed: bool = False) -> float:
    """The first estimate's window, seconds: `calibration_s` if given, else 10 s for a
    file (it can look ahead) and 1 s for a camera or a fixed neutral."""
    if calibration_s is not None:
        return calibration_s
    return LIVE_CALIBRATION_S if camera or fixed else FILE_CALIBRATION_S


def rest_frames(q: np.ndarray, share: float = REST_SHARE, rounds: int = ROUNDS,
                measures: np.ndarray | None = None) -> np.ndarray:
    """Indices of the least expressive frames of a window.

    Parameters
    ----------
    q : (K, 26, 2) float
        Normalised points (model units, y up) of K frames; frames with NaN measures
        are never chosen.
    measures : (K, 5) float, optional
        `rest_measures(q)`, if already known (a frame's measures do not depend on the
        others': `NeutralCalibration` keeps each frame's).

    Returns
    -------
    (M,) int
        Indices into q, sorted; at least max(1, share * the frames with finite
        measures); empty if none has them.
    """
    m = rest_measures(q) if measures is None else measures
    ok = np.flatnonzero(np.isfinite(m).all(axis=1))
    if ok.size == 0:
        return ok
    m = m[ok]
    prior = (((m - PRIOR) / PRIOR_STEP) ** 2).sum(axis=1)
    k = max(1, int(share * len(m)))
    centre = np.median(m, axis=0)
    chosen = ok
    for _ in range(rounds):
        score = (((m - centre) / REST_STEP) ** 2).sum(axis=1) + prior
        pick = np.argpartition(score, k - 1)[:k] if k < len(m) else np.arange(len(m))
        centre = np.median(m[pick], axis=0)
    # the prior picked the cluster; its members are every frame near its centre (the
    # prior would bias the choice within it, and more frames average more noise out)
    near = (((m - centre) / REST_STEP) ** 2).sum(axis=1)
    cut = max(REST_RADIUS ** 2 * m.shape[1], np.partition(near, k - 1)[k - 1])
    return ok[near <= cut]


def rest_measures(q: np.ndarray) -> np.ndarray:
    """The measures the rest frames are chosen by (mouth open, width, corner lift, brows):
    `expression_measures(q)[:, :5]` of normalised points q (K, 26, 2), (K, 5)."""
    return expression_measures(q)[:, :5]


def rest_neutral(q: np.ndarray, share: float = REST_SHARE, measures: np.ndarray | None = None,
                 whole: np.ndarray | None = None, idx: np.ndarray | None = None) -> np.ndarray:
    """The neutral of a window: the per-point median of its least expressive frames.

    Parameters
    ----------
    q : (K, 26, 2) float
        Normalised points of K frames (model units, y up).
    measures : (K, 5) float, optional
        `rest_measures(q)`, if already known.
    whole : (K,) bool, optional
        Each frame has all its points finite, if already known.
    idx : (M,) int, optional
        `rest_frames(q, share, measures=measures)`, if already known.

    Returns
    -------
    (26, 2) float
        Model units; NaN only where every chosen frame lacks that point. With no frame's
        measures finite (a point never found: one photo), the median of every frame.
    """
    idx = rest_frames(q, share, measures=measures) if idx is None else idx
    idx = idx if idx.size else np.arange(len(q))          # none measured: every frame
    picked = idx[np.isfinite(q[idx]).all(axis=(1, 2)) if whole is None else whole[idx]]
    if picked.size:                       # np.median is many times faster than nanmedian
        # the same medians as np.median(q[picked], axis=0), each point's values contiguous
        flat = q.reshape(len(q), -1)[picked]
        return np.median(np.ascontiguousarray(flat.T), axis=1).reshape(q.shape[1:])
    with warnings.catch_warnings(action="ignore", category=RuntimeWarning):   # all-NaN: NaN
        return np.nanmedian(q[idx], axis=0)


def as_pixels(q: np.ndarray) -> np.ndarray:
    """Normalised points (y up) as 'pixels' of a face with eye distance 1 (y down):
    `normalize_points` maps them back to q exactly."""
    return np.asarray(q, float) * [1.0, -1.0]


class NeutralCalibration:
    """The neutral of a stream of frames' points, first estimated, then kept up to date.

    Parameters
    ----------
    initial_frames : int
        Found frames the first estimate waits for.
    adaptive : bool
        Re-estimate over the trailing `window_frames` found frames (750: 30 s at 25 fps;
        an estimate costs about 1 ms) every `update_frames` frames.
    ramp_s : float
        Time constant (seconds) with which the neutral in use follows a new estimate.
    """

    def __init__(self, initial_frames: int, adaptive: bool = True, window_frames: int = 750,
                 update_frames: int = 25, ramp_s: float = 3.0, ramp_growth: float = RAMP_GROWTH,
                 held: tuple[str, ...] = HELD_PARTS, hold_frames: int = HOLD_FRAMES):
        """ramp_growth: the ramp's time constant is max(ramp_s, ramp_growth * the time since
        the first corrected frame), at most `RAMP_MAX_S` (0: ramp_s throughout). held: the
        parts (`points.PARTS` names) whose neutral is held at the first estimate that rests on
        at least `hold_frames` frames of the window (`HELD_PARTS`, `HOLD_FRAMES`; (): all
        re-estimated, the way before)."""
        self.initial_frames = max(1, int(initial_frames))
        self._held = np.array(sorted({i for part in held for i in PARTS[part]}), int)
        self.hold_frames = int(hold_frames)
        self.adaptive = adaptive
        self.update_frames = max(1, int(update_frames))
        self.ramp_s = float(ramp_s)
        self.ramp_growth = float(ramp_growth)
        self._window = np.empty((max(self.initial_frames, int(window_frames)), N_POINTS, 2))
        self._count = 0                  # frames in the window (a ring buffer)
        # each window frame's `rest_measures` and whether all its points are finite, kept
        # for the next estimates (filled in by `_rest_neutral`; `_measured` frames so far)
        self._measures = np.empty((len(self._window), 5))
        self._whole = np.empty(len(self._window), bool)
        self._measured = 0
        self._added: tuple[np.ndarray, np.ndarray] | None = None   # the last frame added, normalised
        self.reset(trusted=not adaptive)

    def reset(self, trusted: bool = False) -> None:
        """Start again from the next frames. trusted: the user says they are neutral
        now: those frames' plain median is the neutral, never re-estimated."""
        self._count = self._measured = 0
        self._trusted = trusted
        self.solver_neutral: np.ndarray | None = None   # (26, 2) model units, the solver's
        self._target: np.ndarray | None = None
        self._in_use: np.ndarray | None = None
        self._since_update = 0
        self._last_t: float | None = None
        self._first_t: float | None = None
        self._head = False                # re-estimated in the head's frame (`start_head`)
        self._held_at: np.ndarray | None = None    # the held parts' neutral, once held
        # the head-frame window's rest frames' measures: centre and sd (5,), or None
        self.rest_spread: tuple[np.ndarray, np.ndarray] | None = None

    def fixed(self, neutral_points: np.ndarray) -> None:
        """An explicit neutral (26, 2) image pixels, used as it is (raises DegenerateFrame)."""
        self.reset(trusted=True)
        self.solver_neutral = normalize_points(neutral_points)
        self._in_use = self._target = self.solver_neutral

    @property
    def trusted(self) -> bool:
        """The neutral is the user's (an image, or a recalibration they asked for)."""
        return self._trusted

    @property
    def ready(self) -> bool:
        """The first estimate is known."""
        return self.solver_neutral is not None

    def add(self, points: np.ndarray) -> None:
        """One found frame's (26, 2) pixels; frames that cannot be normalised are ignored."""
        self._added = None
        if self.ready and (self._trusted or not self.adaptive or self._head):
            return
        try:
            q = normalize_points(points)
        except DegenerateFrame:
            return
        self._added = (points, q)          # `correct` of the same frame reuses it
        self._keep(q)

    def _keep(self, q: np.ndarray) -> None:
        """A frame's normalised points (26, 2) into the window; the first estimate, or a
        re-estimate every `update_frames` frames."""
        self._window[self._count % len(self._window)] = q
        self._count += 1
        if not self.ready:
            if self._count >= self.initial_frames:
                self.estimate_now()
            return
        self._since_update += 1
        # (in the head's frame the window starts afresh: no re-estimate before it holds
        # as many frames as the first estimate did)
        if self._since_update >= self.update_frames and (not self._head or self._count >= self.initial_frames):
            self._target = self._rest_neutral()
            if self._held_at is None and self._count >= self.hold_frames:
                self._held_at = self._target[self._held].copy()
            if self._held_at is not None:
                self._target[self._held] = self._held_at          # those parts are not followed
            self._since_update = 0

    def _frames(self) -> np.ndarray:
        """The window's frames (in no particular order: the estimate does not need it)."""
        return self._window[: min(self._count, len(self._window))]

    def _rest_neutral(self) -> np.ndarray:
        """`rest_neutral` of the window's frames, the measures of only the frames added
        since the last estimate computed (the same numbers: a frame's measures do not
        depend on the others'). It measured the whole 750-frame window every
        `update_frames` frames (0.99 ms an estimate on franck at load 18; 0.55 now)."""
        n = len(self._window)
        new = np.arange(max(self._measured, self._count - n), self._count) % n
        if new.size:
            self._measures[new] = rest_measures(self._window[new])
            self._whole[new] = np.isfinite(self._window[new]).all(axis=(1, 2))
            self._measured = self._count
        q = self._frames()
        idx = rest_frames(q, measures=self._measures[:len(q)])
        if self._head and idx.size:       # the rest's scatter, for `gate` (temporal.rest_gate)
            self.rest_spread = rest_spread(self._measures[idx])
        return rest_neutral(q, measures=self._measures[:len(q)], whole=self._whole[:len(q)], idx=idx)

    def estimate_now(self) -> bool:
        """Make the first estimate from the frames so far (at the end of a short source);
        returns whether there is one."""
        if self.ready:
            return True
        if self._count == 0:
            return False
        if self._trusted:
            with warnings.catch_warnings(action="ignore", category=RuntimeWarning):
                neutral = np.nanmedian(self._frames(), axis=0)
        else:
            neutral = self._rest_neutral()
        self.solver_neutral = self._target = self._in_use = neutral
        self._hold_first()
        return True

    def _hold_first(self) -> None:
        """Hold the held parts at the first estimate if it rests on `hold_frames` frames."""
        self._held_at = self.solver_neutral[self._held].copy() if self.initial_frames >= self.hold_frames else None

    def neutral_pixels(self) -> np.ndarray:
        """The first estimate (26, 2) as pixels for `FrameSolver`."""
        return as_pixels(self.solver_neutral)

    def correct(self, points: np.ndarray, time_s: float) -> np.ndarray:
        """A frame's (26, 2) pixels as the solver should see them: shifted by how far the
        neutral in use has moved from the solver's. Unchanged if it cannot be normalised."""
        if not self.ready or self._trusted or not self.adaptive or self._head:
            return points
        self._ramp(time_s)
        if self._added is not None and self._added[0] is points:
            q = self._added[1]
        else:
            try:
                q = normalize_points(points)
            except DegenerateFrame:
                return points
        shift = np.nan_to_num(self.solver_neutral - self._in_use)
        return as_pixels(q + shift)

    def _ramp(self, time_s: float) -> None:
        """Move the neutral in use toward the latest estimate, for the time since the
        last frame, with the (growing) time constant."""
        dt = 0.0 if self._last_t is None else max(0.0, time_s - self._last_t)
        self._last_t = time_s
        self._first_t = time_s if self._first_t is None else self._first_t
        if self._target is not self._in_use:
            ramp = min(RAMP_MAX_S, max(self.ramp_s, self.ramp_growth * (time_s - self._first_t)))
            a = 1.0 - np.exp(-dt / ramp) if ramp > 0 else 1.0
            # np.where(np.isfinite(target), in_use + a * (target - in_use), in_use), a new array, in one kernel
            moved = np.empty(np.shape(self._in_use))
            ramp_toward(np.asarray(self._in_use, float), np.asarray(self._target, float), float(a), moved)
            self._in_use = moved

    def start_head(self, neutral: np.ndarray) -> None:
        """Re-estimate from now on in the head's own frame: `neutral` (26, 2) is the
        solver's neutral with the pose taken out (model units); the window starts
        afresh and is fed by `correct_head` (the image-frame `add` and `correct`
        then do nothing). Not for a trusted or fixed neutral."""
        if self._trusted or not self.adaptive:
            return
        self._head = True
        self.rest_spread = None
        self._count = self._measured = self._since_update = 0
        self.solver_neutral = self._target = self._in_use = np.asarray(neutral, float).copy()
        self._hold_first()

    def correct_head(self, q: np.ndarray, time_s: float) -> np.ndarray:
        """A frame's normalised points in the head's frame (26, 2, NaN where missing),
        kept in the window and returned shifted by how far the neutral in use has
        moved from the solver's (a new array); unchanged before `start_head`."""
        if not self._head:
            return q
        q = np.asarray(q, float)
        self._keep(q)
        self._ramp(time_s)
        out = np.empty(q.shape)          # q + np.nan_to_num(solver_neutral - in_use), in one kernel
        shifted(q, np.asarray(self.solver_neutral, float), np.asarray(self._in_use, float), out)
        return out

    def gate(self, params: np.ndarray) -> np.ndarray:
        """The last `correct_head` frame's parameters (22,) with each part's channels
        taken at its factor (`temporal.rest_gate.factors`: 0 while the part's measures
        stay within the rest's scatter); unchanged (a copy) before there is a rest
        scatter (the first re-estimate in the head's frame)."""
        if self.rest_spread is None:
            return params.copy()
        last = self._window[(self._count - 1) % len(self._window)]      # what correct_head kept
        return params * factors(rest_measures(last[None])[0], *self.rest_spread)

    @property
    def in_use(self) -> np.ndarray | None:
        """The neutral in use now (26, 2) model units, or None before the first estimate."""
        return self._in_use
