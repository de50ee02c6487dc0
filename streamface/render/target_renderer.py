"""The target renderer: a muscle-parameter vector (22,) -> an RGB image of the target face.

The target is a textured personal model (`streamface.target.Target`) drawn over its
photo, or, without one, the shaded generic model.
"""
from __future__ import annotations

import time

import numpy as np

from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.render.posed import PosedHead
from streamface.render.renderer import Renderer, View


class TargetRenderer:
    """Parameters -> image of a target: the shaded generic model, or a textured personal model."""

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
        """The target with expression `params` (22,) and head pose `pose` (6,): yaw,
        pitch, roll (degrees), x, y (eye distances) and scale (see `render.posed`);
        None: the head as in the photo. Returns (H, W, 3) uint8 RGB."""
        t0 = time.perf_counter()
        self.deformer.apply(params, out=self._verts)
        self.last_deform_s = time.perf_counter() - t0
        m, backdrop = self.head.frame(self._verts, pose)
        if self.target is None:
            return self.renderer.render(self._verts, model_matrix=m)
        return self.renderer.render(self._verts, mode="textured", background_image=True,
                                    model_matrix=m, backdrop=backdrop)
