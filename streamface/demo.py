"""`streamface demo`: the generic model through the presets, with blinks, to a video."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from streamface import expressions as E
from streamface import params as P

TOUR = ("neutral", "happiness", "surprise", "sadness", "wink_r", "anger", "mouth_open",
        "fear", "pucker", "disgust", "wink_l")
HOLD_S, MOVE_S = 0.8, 0.5          # time on a preset, time of a transition
BLINK_EVERY_S, BLINK_S = 2.9, 0.26


def blink_amount(t: float) -> float:
    """Eyelid closure 0..1 of the periodic blink at time t (s): a quick close and reopen."""
    phase = (t - 1.2) % BLINK_EVERY_S
    if t < 1.2 or phase > BLINK_S:
        return 0.0
    return float(np.sin(np.pi * phase / BLINK_S) ** 0.6)


def timeline(t: float) -> np.ndarray:
    """The demo's parameter vector (22,) at time t in seconds."""
    step = HOLD_S + MOVE_S
    k = int(t // step)
    a = E.preset(TOUR[k % len(TOUR)])
    b = E.preset(TOUR[(k + 1) % len(TOUR)])
    u = E.smoothstep((t - k * step - HOLD_S) / MOVE_S)
    p = E.interpolate(a, b, u)
    blink = blink_amount(t)
    for ch in ("orbicularis_oculi_r", "orbicularis_oculi_l"):
        i = P.CHANNEL_INDEX[ch]
        p[i] = max(p[i], blink)
    return p


def run_demo(out: Path, width: int, height: int, fps: float, frames: int, *,
             view: str = "front", wireframe: bool = False, samples: int = 4,
             progress: bool | None = None) -> int:
    """Render `frames` frames of the tour into `out`; returns the frames written.

    Ctrl-C stops early and still leaves a playable file with what was written.
    """
    from streamface.interrupt import StopOnSigint
    from streamface.io.video import VideoWriter
    from streamface.model.deform import Deformer
    from streamface.model.face import load_generic
    from streamface.progress import Progress
    from streamface.render.renderer import Renderer

    model = load_generic()
    deformer = Deformer(model)
    renderer = Renderer(model, width, height, samples=samples)
    verts = np.empty_like(model.vertices)
    img = np.empty((height, width, 3), np.uint8)
    with VideoWriter(out, width, height, fps) as sink, StopOnSigint() as stop, \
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
