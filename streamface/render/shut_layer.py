"""The shut-eye layer of a photo target (see `render.closed_lids`): the skin around
the eyes drawn again over the textured skin, fading to the shut-eye image."""
from __future__ import annotations

import moderngl
import numpy as np

from streamface.render import shaders


class ShutLayer:
    """Draws the triangles around the eyes with the photo faded to a second image.

    Parameters
    ----------
    renderer : streamface.render.renderer.Renderer
        The renderer whose skin positions and photo texture coordinates it reuses
        (its photo texture bound to unit 0, as in textured mode).
    image : (H, W, 3) uint8 RGB
        The shut-eye image (the photo's size).
    triangles : (T, 3) int
        The skin triangles to draw again (vertex indices of the renderer's model).
    """

    def __init__(self, renderer, image: np.ndarray, triangles: np.ndarray) -> None:
        ctx = self.ctx = renderer.ctx
        n = renderer.model.n_vertices
        self._prog = ctx.program(vertex_shader=shaders.SHUT_VS, fragment_shader=shaders.SHUT_FS)
        self._prog["tex"].value, self._prog["shut"].value = 0, 1
        img = np.ascontiguousarray(image[..., :3], np.uint8)
        self._texture = ctx.texture((img.shape[1], img.shape[0]), 3, img.tobytes(), alignment=1)
        self._texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self._texture.repeat_x = self._texture.repeat_y = False
        self._uv = ctx.buffer(reserve=n * 8, dynamic=True)
        self._weight = ctx.buffer(np.zeros(n, np.float32).tobytes(), dynamic=True)
        self._vao = ctx.vertex_array(self._prog, [
            (renderer.skin_positions, "3f", "in_pos"), (renderer.skin_texcoords, "2f", "in_uv"),
            (self._uv, "2f", "in_uv_shut"), (self._weight, "1f", "in_weight")],
            ctx.buffer(np.ascontiguousarray(triangles, np.int32).tobytes()))
        self.active = False

    def write(self, weights: np.ndarray, uv: np.ndarray) -> None:
        """This frame's per-vertex weights (N,) in [0, 1] and shut-image coordinates (N, 2);
        the layer is drawn from now on."""
        self._weight.write(np.ascontiguousarray(weights, np.float32).tobytes())
        self._uv.write(np.ascontiguousarray(uv, np.float32).tobytes())
        self.active = True

    def draw(self, mvp: bytes) -> None:
        """Draw over the skin just drawn (same depths pass), if `active`."""
        if not self.active:
            return
        self._prog["mvp"].write(mvp)
        self._texture.use(1)
        self.ctx.depth_func = "<="
        self._vao.render()
        self.ctx.depth_func = "<"

    def release(self) -> None:
        """Release its GL objects."""
        for o in (self._vao, self._uv, self._weight, self._texture, self._prog):
            o.release()
