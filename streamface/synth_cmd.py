"""`streamface synth`: render a parameter stream as an actor video (ground truth for the solvers)."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from streamface.errors import StreamfaceError
from streamface.interrupt import StopOnSigint
from streamface.io.params_csv import read_params_csv
from streamface.io.video import VideoWriter
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.progress import Progress
from streamface.render.posed import PosedHead
from streamface.render.renderer import Renderer, View


class SynthRenderer:
    """Renders parameter vectors on the shaded generic model or a textured target."""

    def __init__(self, size: tuple[int, int] | None = None, target=None, samples: int = 4, ctx=None,
                 zones: str = "exclusive"):
        """samples: multisampling (0 = off: fastest; 4 = smooth edges); ctx: an OpenGL
        context to render in (a window's), else a headless one; zones: of the generic
        model when there is no target (a target's model has its own)."""
        self.target = target
        w, h = self.output_size(size, target)
        if target is None:
            model = load_generic(zones)
            self.renderer = Renderer(model, w, h, samples=samples, ctx=ctx)
        else:
            model = target.model
            ih, iw = target.image.shape[:2]
            self.renderer = Renderer(model, w, h, samples=samples, ctx=ctx)
            self.renderer.set_texture(target.image, target.texcoords, target.part_texcoords)
            m = target.to_image.matrix() * [[w / iw], [h / ih]]
            self.renderer.set_view(View.from_affine(m))
        self.head = PosedHead(model, self.renderer, target)
        self.size = (w, h)
        self.deformer = Deformer(model)
        self._verts = np.empty_like(model.vertices)

    @property
    def zones(self) -> str:
        """The model's zones ("exclusive" or "overlap")."""
        return self.deformer.model.zones

    @staticmethod
    def output_size(size, target) -> tuple[int, int]:
        """The frame size: `size`, else the target photo's, else 512x512."""
        if size:
            return tuple(size)
        if target is not None:
            return target.image.shape[1], target.image.shape[0]
        return 512, 512

    def render(self, params: np.ndarray, pose: np.ndarray | None = None) -> np.ndarray:
        """params (22,); pose (6,) the head's yaw, pitch, roll (degrees), x, y (eye
        distances) and scale (see `render.posed`), None: the head as in the photo."""
        t0 = time.perf_counter()
        self.deformer.apply(params, out=self._verts)
        self.last_deform_s = time.perf_counter() - t0
        m, backdrop = self.head.frame(self._verts, pose)
        if self.target is None:
            return self.renderer.render(self._verts, model_matrix=m)
        return self.renderer.render(self._verts, mode="textured", background_image=True,
                                    model_matrix=m, backdrop=backdrop)


def resample(time_s: np.ndarray, params: np.ndarray, fps: float) -> np.ndarray:
    """Parameters at the output frame times first..last time_s step 1/fps, by linear
    interpolation of each channel: (K, 22)."""
    t = np.arange(time_s[0], time_s[-1] + 0.5 / fps, 1.0 / fps)
    return np.stack([np.interp(t, time_s, params[:, c]) for c in range(params.shape[1])], axis=1)


def combine(tracks, fps: float, mode: str = "first", blend: float = 0.5, attr: str = "params") -> np.ndarray:
    """The applications of thesis ch. 6 on recordings resampled to `fps` over their common
    time span: "average" (the mean expression of several people), "blend" ((1 - b) A + b B,
    in-between expressions of two), or "first" (one recording as it is). attr: the
    tracks' rows to combine ("params", or "pose" where every track has one)."""
    if mode == "first":
        return resample(tracks[0].time_s, getattr(tracks[0], attr), fps)
    start = max(tr.time_s[0] for tr in tracks)
    end = min(tr.time_s[-1] for tr in tracks)
    if end < start:
        raise StreamfaceError("the recordings share no time span to combine")
    t = np.arange(start, end + 0.5 / fps, 1.0 / fps)
    rows = [np.stack([np.interp(t, tr.time_s, getattr(tr, attr)[:, c]) for c in range(getattr(tr, attr).shape[1])],
                     axis=1) for tr in tracks]
    if mode == "average":
        return np.mean(rows, axis=0)
    if mode == "blend":
        if len(rows) != 2:
            raise StreamfaceError("--blend takes exactly two recordings")
        return (1.0 - blend) * rows[0] + blend * rows[1]
    return rows[0]


def write_video(rows: np.ndarray, out: Path, synth: SynthRenderer, fps: float, label: str,
                progress: bool | None = None, poses: np.ndarray | None = None) -> int:
    """Render each parameter row (K, 22), with its head pose (K, 6) if given, into a
    video at `out`; returns the frames written. Ctrl-C stops after the current frame;
    the file stays playable."""
    w, h = synth.size
    with VideoWriter(out, w, h, fps) as video, StopOnSigint() as stop, \
            Progress(len(rows), label, enabled=progress) as bar:
        for k, p in enumerate(rows):
            if stop.requested:
                break
            video.write(synth.render(p, poses[k] if poses is not None else None))
            bar.update()
        return video.frames


def run_play(recordings: list[Path], out: Path, target_photo: Path | None = None, size=None,
             fps: float = 30.0, mode: str = "first", blend: float = 0.5, gain: float = 1.0,
             progress: bool | None = None, zones: str = "exclusive", pose: bool = True) -> dict:
    """Render one recording, the average of several, or a blend of two, resampled to fps;
    with the recorded head pose unless `pose` is False or a recording has none."""
    from streamface import params as P
    from streamface.target import load_target

    tracks = [read_params_csv(p) for p in recordings]
    rows = P.clamp(combine(tracks, fps, mode, blend) * gain)
    target = load_target(target_photo, zones) if target_photo else None
    synth = SynthRenderer(size, target, zones=zones)
    poses = combine(tracks, fps, mode, blend, "pose") if pose and all(tr.pose is not None for tr in tracks) \
        else None
    frames = write_video(rows, out, synth, fps, "play", progress, poses)
    problems = [f"{r}: {line}" for r, tr in zip(recordings, tracks) for line in tr.problems]
    return {"frames": frames, "problems": problems, "fps": fps, "size": synth.size}


def run_synth(params_csv: Path, out: Path, target_photo: Path | None = None,
              size: tuple[int, int] | None = None, fps: float | None = None,
              progress: bool | None = None, zones: str = "exclusive") -> dict:
    """One frame per row of a parameter CSV (with its head pose, if recorded); fps from
    its time_s unless given."""
    from streamface.target import load_target

    track = read_params_csv(params_csv)
    target = load_target(target_photo, zones) if target_photo else None
    synth = SynthRenderer(size, target, zones=zones)
    if fps is None:
        dt = np.diff(track.time_s)
        fps = float(1.0 / np.median(dt)) if dt.size and np.median(dt) > 0 else 25.0
    frames = write_video(track.params, out, synth, fps, "synth", progress, track.pose)
    return {"frames": frames, "problems": track.problems, "fps": fps, "size": synth.size}
