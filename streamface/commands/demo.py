"""`streamface demo`: the generic model through the presets, with blinks, to a video (or any --out)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from streamface.expressions import timeline


def run_demo(out: str | Path, width: int, height: int, fps: float, frames: int, *,
             view: str = "front", wireframe: bool = False, samples: int = 4,
             progress: bool | None = None) -> int:
    """Render the generic model through the expression tour into a video.

    Ctrl-C stops early and still leaves a playable file with what was written.

    Parameters
    ----------
    out : str or Path
        Where the frames go, as retarget's --out (`io.sinks.open_sink`): a video, a
        folder for PNG frames (ending in /), "vcam" or "null".
    width, height : int
        Frame size, pixels.
    fps : float
        Frame rate; frame i shows `expressions.timeline(i / fps)`.
    frames : int
        How many frames.
    view : str
        "front" or "side".
    wireframe : bool
        Draw the mesh edges over the surface.
    samples : int
        Multisampling.
    progress : bool or None
        Show a progress bar.

    Returns
    -------
    int
        The frames written.
    """
    from streamface.interrupt import StopOnSigint
    from streamface.io.sinks import open_sink
    from streamface.model.deform import Deformer
    from streamface.model.face import load_generic
    from streamface.progress import Progress
    from streamface.render.renderer import Renderer

    model = load_generic()
    deformer = Deformer(model)
    renderer = Renderer(model, width, height, samples=samples)
    verts = np.empty_like(model.vertices)
    img = np.empty((height, width, 3), np.uint8)
    with open_sink(out, fps) as sink, StopOnSigint() as stop, \
            Progress(frames, "demo", enabled=progress) as bar:
        for i in range(frames):
            if stop.requested:
                break
            deformer.apply(timeline(i / fps), out=verts)
            renderer.render(verts, view=view, wireframe=wireframe, out=img)
            sink.write(img)
            bar.update()
    renderer.close()
    return sink.frames
