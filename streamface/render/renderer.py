"""Offscreen moderngl renderer of a face model: shaded, wireframe overlay, textured.

Images come back as numpy arrays (H, W, 3) uint8 RGB, row 0 at the top. The
projection is orthographic and maps NDC y = -1 to image row 0, so the
framebuffer reads back top row first without a flip.

    r = Renderer(model, 512, 512)
    img = r.render(deformer.apply(params))                 # shaded, frontal
    img = r.render(verts, wireframe=True, view="side")
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import cv2
import moderngl
import numpy as np

from streamface.model import _kernels as K
from streamface.model.face import FaceModel
from streamface.model.light import AMBIENT, LIGHT_DIR
from streamface.render import shaders
from streamface.render.context import create_headless_context

VIEWS = ("front", "side")


@dataclass(frozen=True)
class View:
    """Orthographic framing: model (x, y) -> output pixel (ox + s*x, oy - s*y) for
    "front"; for "side" (seen from the subject's left) the horizontal axis is -z.
    `affine` (2, 3), if given, is a general model -> pixel map for "front" (a face
    rolled in a photo)."""
    kind: str
    scale: float
    ox: float
    oy: float
    affine: tuple | None = None

    @staticmethod
    def from_affine(m: np.ndarray) -> "View":
        """A front view through the 2x3 model (x, y up) -> pixel affine m."""
        m = np.asarray(m, float)
        return View("front", float(np.sqrt(abs(np.linalg.det(m[:, :2])))), float(m[0, 2]), float(m[1, 2]),
                    tuple(map(tuple, m)))

    @staticmethod
    def fit(vertices: np.ndarray, width: int, height: int, kind: str = "front",
            margin: float = 0.06) -> "View":
        """The view that fits the vertices' extent into width x height."""
        if kind not in VIEWS:
            raise ValueError(f"view must be one of {VIEWS}, got {kind!r}")
        h_axis = vertices[:, 0] if kind == "front" else -vertices[:, 2]
        lo = np.array([h_axis.min(), vertices[:, 1].min()])
        hi = np.array([h_axis.max(), vertices[:, 1].max()])
        if kind == "side":   # keep the frontal scale so both views show the same size
            lo[0], hi[0] = min(lo[0], -0.9), max(hi[0], 0.9)
        ext = np.maximum(hi - lo, 1e-6)
        s = min(width * (1 - 2 * margin) / ext[0], height * (1 - 2 * margin) / ext[1])
        cx, cy = (lo + hi) / 2
        return View(kind, float(s), width / 2 - s * cx, height / 2 + s * cy)

    def mvp(self, width: int, height: int) -> np.ndarray:
        """Column-major 4x4 matrix for GLSL (model -> clip space)."""
        sx, sy = 2 * self.scale / width, -2 * self.scale / height
        tx, ty = 2 * self.ox / width - 1, 2 * self.oy / height - 1
        kz = 0.25
        m = np.zeros((4, 4))
        if self.affine is not None:
            a = np.asarray(self.affine)
            m[0, :2] = 2 * a[0, :2] / width
            m[1, :2] = 2 * a[1, :2] / height
            m[2, 2], m[3, 3] = -kz, 1.0
            m[0, 3], m[1, 3] = 2 * a[0, 2] / width - 1, 2 * a[1, 2] / height - 1
            return m
        if self.kind == "front":
            m[0, 0], m[1, 1], m[2, 2] = sx, sy, -kz
        else:
            m[0, 2], m[1, 1], m[2, 0] = -sx, sy, -kz
        m[0, 3], m[1, 3], m[3, 3] = tx, ty, 1.0
        return m

    def normal_rotation(self) -> np.ndarray:
        """The (3, 3) matrix taking model normals into view space: the identity for the
        front view (unless its affine mirrors), a quarter turn about y for the side view."""
        if self.kind == "front":
            if self.affine is not None:
                a = np.asarray(self.affine)[:, :2] / self.scale
                return np.array([[a[0, 0], -a[0, 1], 0.0], [-a[1, 0], a[1, 1], 0.0], [0.0, 0.0, 1.0]]) \
                    if np.linalg.det(a) < 0 else np.eye(3)
            return np.eye(3)
        return np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])


class Renderer:
    """Draws one face model into an offscreen framebuffer of a fixed size.

    The skin is redrawn from new vertex positions each frame; the eyeballs and the
    mouth cavity are static parts behind the openings. Not thread-safe: one per thread.
    """

    def __init__(self, model: FaceModel, width: int = 512, height: int = 512, *,
                 ctx: moderngl.Context | None = None, samples: int = 0,
                 background=(0.12, 0.13, 0.15)):
        if width < 8 or height < 8 or width > 8192 or height > 8192:
            raise ValueError(f"render size must be 8..8192 pixels per side, got {width}x{height}")
        self.model = model
        self.width, self.height = int(width), int(height)
        self._own_ctx = ctx is None
        self.ctx = ctx or create_headless_context()
        self.background = tuple(float(c) for c in background)
        self.view = View.fit(model.vertices, self.width, self.height)
        self._fitted = {"front": self.view}
        ctx = self.ctx
        self._prog = ctx.program(vertex_shader=shaders.SURFACE_VS, fragment_shader=shaders.SURFACE_FS)
        self._tex_prog = ctx.program(vertex_shader=shaders.TEXTURED_VS, fragment_shader=shaders.TEXTURED_FS)
        self._line_prog = ctx.program(vertex_shader=shaders.LINE_VS, fragment_shader=shaders.LINE_FS)
        self._bg_prog = ctx.program(vertex_shader=shaders.BACKGROUND_VS, fragment_shader=shaders.BACKGROUND_FS)

        n = model.n_vertices
        self._normals = np.zeros((n, 3), np.float32)
        self._pos32 = np.zeros((n, 3), np.float32)
        self._tris = np.ascontiguousarray(model.triangles, np.int32)
        self._pos_buf = ctx.buffer(reserve=n * 12, dynamic=True)
        self._nrm_buf = ctx.buffer(reserve=n * 12, dynamic=True)
        self._col_buf = ctx.buffer(np.ascontiguousarray(model.colors, np.float32).tobytes())
        self._uv_buf = ctx.buffer(reserve=n * 8, dynamic=True)
        self._uv_buf.write(np.zeros((n, 2), np.float32).tobytes())
        self.skin_positions, self.skin_texcoords = self._pos_buf, self._uv_buf   # for layers
        self.layers: list = []            # drawn over the textured skin: .draw(mvp), .release()
        ibo = ctx.buffer(self._tris.tobytes())
        self._skin = ctx.vertex_array(self._prog, [
            (self._pos_buf, "3f", "in_pos"), (self._nrm_buf, "3f", "in_normal"),
            (self._col_buf, "3f", "in_color")], ibo)
        self._skin_textured = ctx.vertex_array(self._tex_prog, [
            (self._pos_buf, "3f", "in_pos"), (self._uv_buf, "2f", "in_uv")], ibo)
        edges = np.unique(np.sort(np.r_[self._tris[:, [0, 1]], self._tris[:, [1, 2]],
                                        self._tris[:, [2, 0]]], axis=1), axis=0).astype(np.int32)
        self._edges = ctx.vertex_array(self._line_prog, [(self._pos_buf, "3f", "in_pos")],
                                       ctx.buffer(edges.tobytes()), mode=moderngl.LINES)
        self._parts = {}
        for name, part in model.parts.items():
            pv = part.vertices.astype(np.float32)
            pn = np.zeros_like(pv)
            K.vertex_normals(pv, part.triangles.astype(np.int32), pn)
            if name == "mouth_cavity":
                pn = -pn                                  # seen from inside
            uv = ctx.buffer(reserve=len(pv) * 8, dynamic=True)
            uv.write(np.zeros((len(pv), 2), np.float32).tobytes())
            pos, part_ibo = ctx.buffer(pv.tobytes(), dynamic=True), ctx.buffer(part.triangles.astype(np.int32).tobytes())
            vao = ctx.vertex_array(self._prog, [
                (pos, "3f", "in_pos"), (ctx.buffer(pn.tobytes()), "3f", "in_normal"),
                (ctx.buffer(part.colors.astype(np.float32).tobytes()), "3f", "in_color")], part_ibo)
            self._parts[name] = (vao, uv, ctx.vertex_array(self._tex_prog, [(pos, "3f", "in_pos"), (uv, "2f", "in_uv")],
                                                            part_ibo), pos, part_ibo)
        quad = np.array([-1, -1, 1, -1, -1, 1, 1, 1], np.float32)
        self._bg = ctx.vertex_array(self._bg_prog, [(ctx.buffer(quad.tobytes()), "2f", "in_pos")],
                                    mode=moderngl.TRIANGLE_STRIP)
        self._texture = None
        self._bg_fbo = None               # the background image drawn once, copied each frame
        self.cache_background = True      # False: draw the background quad every frame
        self._backdrop = None
        self._textured_parts: set[str] = set()
        self.last_readback_s = 0.0
        self._uniforms: dict[View, tuple[bytes, bytes]] = {}

        self._samples = int(samples)
        self._rgba = np.empty((self.height, self.width, 4), np.uint8)
        color = ctx.renderbuffer((self.width, self.height), 4, samples=self._samples)
        depth = ctx.depth_renderbuffer((self.width, self.height), samples=self._samples)
        self._fbo = ctx.framebuffer(color, depth)
        if self._samples:
            self._resolve = ctx.framebuffer(ctx.renderbuffer((self.width, self.height), 4))
        else:
            self._resolve = self._fbo
        self._prog["light_dir"].value = tuple(LIGHT_DIR)
        self._prog["ambient"].value = AMBIENT
        self._tex_prog["tex"].value = 0
        self._bg_prog["tex"].value = 0
        self.set_background_rect((0.0, 0.0, 1.0, 1.0))

    # ------------------------------------------------------------------ setup
    def set_view(self, view: View) -> None:
        """Use this framing from now on (e.g. the model-to-photo mapping of a target)."""
        self.view = view

    def set_background_rect(self, rect: tuple[float, float, float, float]) -> None:
        """The part of the texture image drawn behind the face (`background_image`):
        (u0, v0, u1, v1) in texture coordinates, (0, 0, 1, 1) the whole image."""
        self._bg_prog["uv_rect"].value = tuple(float(c) for c in rect)
        self._drop_background()

    def set_texture(self, image: np.ndarray, texcoords: np.ndarray,
                    part_texcoords: dict[str, np.ndarray] | None = None) -> None:
        """Texture for the textured mode: image (H, W, 3) uint8 RGB and per-vertex
        texture coordinates (N, 2) in [0, 1] (u = column / W, v = row / H).
        Parts named in `part_texcoords` are textured too; the others keep their colours."""
        img = np.ascontiguousarray(image[..., :3], np.uint8)
        if img.ndim != 3:
            raise ValueError("texture image must be (H, W, 3)")
        tc = np.asarray(texcoords, np.float32)
        if tc.shape != (self.model.n_vertices, 2):
            raise ValueError(f"texcoords must be ({self.model.n_vertices}, 2), got {tc.shape}")
        if self._texture is not None:
            self._texture.release()
        self._drop_background()
        self._texture = self.ctx.texture((img.shape[1], img.shape[0]), 3, img.tobytes(), alignment=1)
        self._texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self._texture.repeat_x = self._texture.repeat_y = False
        self._uv_buf.write(np.ascontiguousarray(tc).tobytes())
        self._textured_parts = set()
        for name, uv in (part_texcoords or {}).items():
            self._parts[name][1].write(np.asarray(uv, np.float32).tobytes())
            self._textured_parts.add(name)

    def part_buffers(self, name: str):
        """Part `name`'s GL position, texture-coordinate and index buffers (its triangles,
        int32), for a layer that draws it again (`render.shut_layer`; the renderer's own)."""
        _, uv, _, pos, ibo = self._parts[name]
        return pos, uv, ibo

    def move_part(self, name: str, vertices: np.ndarray) -> None:
        """Draw part `name` at new positions (K, 3), model units, from the next frame on
        (its normals stay those of its rest shape)."""
        buf = self._parts[name][3]              # its position buffer
        v = np.ascontiguousarray(vertices, np.float32)
        if v.nbytes != buf.size:
            raise ValueError(f"part {name} has {buf.size // 12} vertices, got shape {v.shape}")
        buf.write(v)

    # ------------------------------------------------------------------ frame
    def render(self, vertices: np.ndarray, *, mode: str = "shaded", wireframe: bool = False,
               view: str | View | None = None, background_image: bool = False,
               out: np.ndarray | None = None, model_matrix: np.ndarray | None = None,
               backdrop: np.ndarray | None = None) -> np.ndarray:
        """Draw the skin at `vertices` (N, 3) with the parts; return (H, W, 3) uint8 RGB.

        mode "shaded" (lit vertex colours) or "textured" (needs `set_texture`);
        view "front", "side" or a View (default: the renderer's view);
        background_image draws the texture image behind the face (textured mode).
        `out`, if given, is a C-contiguous (H, W, 3) uint8 array to read into.
        model_matrix (4, 4): moves the face and its parts (a head pose) before the view;
        backdrop (K, 3): the positions of the textured backdrop mesh (`set_backdrop`),
        drawn over the background image and under the face, not moved by model_matrix.
        """
        if mode not in ("shaded", "textured"):
            raise ValueError(f"mode must be 'shaded' or 'textured', got {mode!r}")
        textured = mode == "textured"
        if textured and self._texture is None:
            raise ValueError("textured mode needs set_texture() first")
        v = self._view_for(view)
        np.copyto(self._pos32, vertices, casting="same_kind")
        self._pos_buf.write(self._pos32)
        if not textured:                     # the textured skin is unlit
            K.vertex_normals(self._pos32, self._tris, self._normals)
            self._nrm_buf.write(self._normals)

        ctx = self.ctx
        ctx.disable(moderngl.CULL_FACE)
        if textured and background_image:
            self._clear_to_background()
        else:
            self._fbo.use()
            ctx.viewport = (0, 0, self.width, self.height)
            ctx.clear(*self.background, 1.0, depth=1.0)
        if textured:
            self._texture.use(0)
            if backdrop is not None and self._backdrop is not None:
                self._draw_backdrop(backdrop, v)
        ctx.enable(moderngl.DEPTH_TEST)
        mvp, normal_rot = self._matrices(v)
        if model_matrix is not None:
            mvp, normal_rot = self._posed_matrices(v, model_matrix)
        self._prog["mvp"].write(mvp)
        self._prog["normal_rot"].write(normal_rot)
        self._tex_prog["mvp"].write(mvp)
        for name, (lit, _, tex, _, _) in self._parts.items():
            (tex if textured and name in self._textured_parts else lit).render()
        (self._skin_textured if textured else self._skin).render()
        for layer in self.layers if textured else ():
            layer.draw(mvp)
        if wireframe:
            self._line_prog["mvp"].write(mvp)
            self._line_prog["color"].value = (0.1, 0.1, 0.1) if not textured else (0.2, 0.9, 0.3)
            self._edges.render()
        if self._samples:
            ctx.copy_framebuffer(self._resolve, self._fbo)
        if out is None:
            out = np.empty((self.height, self.width, 3), np.uint8)
        elif out.shape != (self.height, self.width, 3) or out.dtype != np.uint8 or not out.flags.c_contiguous:
            raise ValueError(f"out must be a C-contiguous ({self.height}, {self.width}, 3) uint8 array")
        t0 = time.perf_counter()
        # RGBA is Mesa's memcpy (0.07 ms at 512x512), RGB its converting path (0.5 ms);
        # OpenCV drops the alpha in 0.12 ms
        self._resolve.read_into(self._rgba, components=4, alignment=1)     # waits for the GPU to finish
        cv2.cvtColor(self._rgba, cv2.COLOR_RGBA2RGB, dst=out)
        self.last_readback_s = time.perf_counter() - t0
        return out

    def _clear_to_background(self) -> None:
        """The framebuffer cleared (depth 1) to the background colour with the texture
        image over it (`set_background_rect`). The image is drawn once into a framebuffer
        of its own and copied from there each frame: in llvmpipe the copy is a memcpy
        (0.2 ms of CPU at 512x512), texturing the quad again 2.3 ms. The same pixels
        either way; `cache_background = False` draws the quad every frame."""
        ctx = self.ctx
        key = (self.background, self._samples)
        if self._bg_fbo is None or self._bg_fbo[0] != key or not self.cache_background:
            self._drop_background()
            fbo = self._fbo
            if self.cache_background:
                size = (self.width, self.height)
                fbo = ctx.framebuffer(ctx.renderbuffer(size, 4, samples=self._samples),
                                      ctx.depth_renderbuffer(size, samples=self._samples))
            fbo.use()
            ctx.viewport = (0, 0, self.width, self.height)
            ctx.clear(*self.background, 1.0, depth=1.0)
            self._texture.use(0)
            ctx.disable(moderngl.DEPTH_TEST)
            self._bg.render()
            if not self.cache_background:
                return
            self._bg_fbo = (key, fbo)
        ctx.copy_framebuffer(self._fbo, self._bg_fbo[1])     # colour and depth
        self._fbo.use()
        ctx.viewport = (0, 0, self.width, self.height)
        ctx.disable(moderngl.DEPTH_TEST)

    def _drop_background(self) -> None:
        """Forget the cached background (the texture or its rectangle changed)."""
        bg = getattr(self, "_bg_fbo", None)
        if bg is not None:
            for att in bg[1].color_attachments + (bg[1].depth_attachment,):
                att.release()
            bg[1].release()
        self._bg_fbo = None

    def _matrices(self, v: View) -> tuple[bytes, bytes]:
        """The view's projection and normal rotation as shader uniforms, built once per view."""
        m = self._uniforms.get(v)
        if m is None:
            m = self._uniforms[v] = (v.mvp(self.width, self.height).T.astype(np.float32).tobytes(),
                                     v.normal_rotation().T.astype(np.float32).tobytes())
        return m

    def _posed_matrices(self, v: View, model_matrix: np.ndarray) -> tuple[bytes, bytes]:
        """The view's uniforms after `model_matrix` (4, 4) (not cached: one per frame)."""
        m = np.asarray(model_matrix, float)
        lin = m[:3, :3]
        nrm = np.linalg.inv(lin).T
        nrm /= np.cbrt(abs(np.linalg.det(nrm))) or 1.0
        return ((v.mvp(self.width, self.height) @ m).T.astype(np.float32).tobytes(),
                (v.normal_rotation() @ nrm).T.astype(np.float32).tobytes())

    def set_backdrop(self, triangles: np.ndarray, texcoords: np.ndarray) -> None:
        """A textured mesh drawn between the background image and the face (textured
        mode): triangles (T, 3) int, texcoords (K, 2); positions come with each frame."""
        tc = np.ascontiguousarray(texcoords, np.float32)
        self._backdrop_pos = self.ctx.buffer(reserve=len(tc) * 12, dynamic=True)
        vbo = [(self._backdrop_pos, "3f", "in_pos"), (self.ctx.buffer(tc.tobytes()), "2f", "in_uv")]
        self._backdrop = self.ctx.vertex_array(self._tex_prog, vbo, self.ctx.buffer(
            np.ascontiguousarray(triangles, np.int32).tobytes()))

    def _draw_backdrop(self, positions: np.ndarray, v: View) -> None:
        self._backdrop_pos.write(np.ascontiguousarray(positions, np.float32).tobytes())
        self._tex_prog["mvp"].write(self._matrices(v)[0])
        self._backdrop.render()

    def _view_for(self, view) -> View:
        if view is None:
            return self.view
        if isinstance(view, View):
            return view
        if view == self.view.kind:
            return self.view
        if view not in self._fitted:
            self._fitted[view] = View.fit(self.model.vertices, self.width, self.height, kind=view)
        return self._fitted[view]

    def close(self) -> None:
        """Release the GL objects (the context too, if this renderer created it)."""
        self._drop_background()
        self._fbo.release()
        for layer in self.layers:
            layer.release()
        if self._texture is not None:
            self._texture.release()
        if self._own_ctx:
            self.ctx.release()

    def __enter__(self) -> "Renderer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
