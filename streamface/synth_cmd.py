"""`streamface synth`: render a parameter stream as an actor video (ground truth for the solvers)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from streamface.interrupt import StopOnSigint
from streamface.io.params_csv import read_params_csv
from streamface.io.video import VideoWriter
from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.progress import Progress
from streamface.render.renderer import Renderer, View


class SynthRenderer:
    """Renders parameter vectors on the shaded generic model or a textured target."""

    def __init__(self, size: tuple[int, int] | None = None, target=None, samples: int = 4, ctx=None):
        """samples: multisampling (0 = off: fastest; 4 = smooth edges); ctx: an OpenGL
        context to render in (a window's), else a headless one."""
        self.target = target
        w, h = self.output_size(size, target)
        if target is None:
            model = load_generic()
            self.renderer = Renderer(model, w, h, samples=samples, ctx=ctx)
        else:
            model = target.model
            ih, iw = target.image.shape[:2]
            self.renderer = Renderer(model, w, h, samples=samples, ctx=ctx)
            self.renderer.set_texture(target.image, target.texcoords, target.part_texcoords)
            m = target.to_image.matrix() * [[w / iw], [h / ih]]
            self.renderer.set_view(View.from_affine(m))
        self.size = (w, h)
        self.deformer = Deformer(model)
        self._verts = np.empty_like(model.vertices)

    @staticmethod
    def output_size(size, target) -> tuple[int, int]:
        """The frame size: `size`, else the target photo's, else 512x512."""
        if size:
            return tuple(size)
        if target is not None:
            return target.image.shape[1], target.image.shape[0]
        return 512, 512

    def render(self, params: np.ndarray) -> np.ndarray:
        self.deformer.apply(params, out=self._verts)
        if self.target is None:
            return self.renderer.render(self._verts)
        return self.renderer.render(self._verts, mode="textured", background_image=True)


def resample(time_s: np.ndarray, params: np.ndarray, fps: float) -> np.ndarray:
    """Parameters at the output frame times first..last time_s step 1/fps, by linear
    interpolation of each channel: (K, 22)."""
    t = np.arange(time_s[0], time_s[-1] + 0.5 / fps, 1.0 / fps)
    return np.stack([np.interp(t, time_s, params[:, c]) for c in range(params.shape[1])], axis=1)


def run_synth(params_csv: Path, out: Path, target_photo: Path | None = None,
              size: tuple[int, int] | None = None, fps: float | None = None,
              progress: bool | None = None, resample_to_fps: bool = False, label: str = "synth") -> dict:
    """One frame per row, or (resample_to_fps) frames at `fps` resampled by time_s."""
    from streamface.target import load_target

    track = read_params_csv(params_csv)
    target = load_target(target_photo) if target_photo else None
    synth = SynthRenderer(size, target)
    if fps is None:
        dt = np.diff(track.time_s)
        fps = float(1.0 / np.median(dt)) if dt.size and np.median(dt) > 0 else 25.0
        fps = 30.0 if resample_to_fps else fps
    rows = resample(track.time_s, track.params, fps) if resample_to_fps else track.params
    w, h = synth.size
    with VideoWriter(out, w, h, fps) as video, StopOnSigint() as stop, \
            Progress(len(rows), label, enabled=progress) as bar:
        for p in rows:
            if stop.requested:
                break
            video.write(synth.render(p))
            bar.update()
        return {"frames": video.frames, "problems": track.problems, "fps": fps, "size": (w, h)}
