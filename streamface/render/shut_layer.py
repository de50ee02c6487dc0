"""The shut-eye layer of a photo target (see `render.closed_lids`): the skin around
the eyes drawn again over the textured skin, fading to the shut-eye image; and each
eyeball drawn again fading to it with its eye: where the shut lids fold over each
other the skin mesh leaves pixel-wide cracks, and through them the eyeball showed the
photo's open eye (dark flecks above the shut lash line's inner end on obama.jpg and the
sample astronaut), where it now shows the shut-eye image too."""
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
    eyeballs : sequence of str
        The renderer's parts drawn again with the eyes, right then left (their photo
        texture coordinates look the shut-eye image up too); () for none.
    """

    def __init__(self, renderer, image: np.ndarray, triangles: np.ndarray, eyeballs=()) -> None:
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
        self._eyeballs = []             # (vao, weight buffer, vertex count, its last weight) per eyeball
        for name in eyeballs:
            pos, uv, ibo = renderer.part_buffers(name)          # (the renderer's buffers: not released here)
            weight = ctx.buffer(reserve=pos.size // 3, dynamic=True)
            vao = ctx.vertex_array(self._prog, [(pos, "3f", "in_pos"), (uv, "2f", "in_uv"), (uv, "2f", "in_uv_shut"),
                                                (weight, "1f", "in_weight")], ibo)
            self._eyeballs.append([vao, weight, pos.size // 12, None])
        self.active = False

    def write(self, weights: np.ndarray, uv: np.ndarray, eyes=None) -> None:
        """This frame's per-vertex weights (N,) in [0, 1] and shut-image coordinates (N, 2),
        and each eyeball's weight (`eyes`, one per eyeball, right then left; None: as
        before); the layer is drawn from now on."""
        self._weight.write(np.ascontiguousarray(weights, np.float32).tobytes())
        self._uv.write(np.ascontiguousarray(uv, np.float32).tobytes())
        for ball, w in zip(self._eyeballs, () if eyes is None else eyes):
            if ball[3] != float(w):
                ball[1].write(np.full(ball[2], w, np.float32).tobytes())
                ball[3] = float(w)
        self.active = True

    def draw(self, mvp: bytes) -> None:
        """Draw over the skin just drawn (same depths pass), if `active`."""
        if not self.active:
            return
        self._prog["mvp"].write(mvp)
        self._texture.use(1)
        self.ctx.depth_func = "<="
        self._vao.render()
        for vao, _, _, w in self._eyeballs:
            if w:                       # an eyeball of an eye not fading adds nothing
                vao.render()
        self.ctx.depth_func = "<"

    def release(self) -> None:
        """Release its GL objects."""
        for vao, weight, _, _ in self._eyeballs:
            vao.release()
            weight.release()
        for o in (self._vao, self._uv, self._weight, self._texture, self._prog):
            o.release()
