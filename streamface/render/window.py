"""A glfw window that shows RGB images (the live view), with key presses collected."""
from __future__ import annotations

import glfw
import moderngl
import numpy as np

from streamface.errors import StreamfaceError

_VS = """
#version 330
in vec2 in_pos;
out vec2 v_uv;
void main() { v_uv = vec2(in_pos.x * 0.5 + 0.5, 0.5 - in_pos.y * 0.5); gl_Position = vec4(in_pos, 0.0, 1.0); }
"""
_FS = """
#version 330
uniform sampler2D tex;
in vec2 v_uv;
out vec4 f_color;
void main() { f_color = vec4(texture(tex, v_uv).rgb, 1.0); }
"""


class Window:
    """A glfw window that shows RGB frames and collects key presses.

    Its OpenGL context is `self.ctx`: give it to the renderer (one context per
    process; a standalone EGL context and a window's GLX one do not mix).

    Parameters
    ----------
    width, height : int
        The window's size in pixels.
    title : str
        Its title.

    Raises
    ------
    StreamfaceError
        No display, or no OpenGL 3.3 on it (a one-line message).
    """

    def __init__(self, width: int, height: int, title: str = "streamface"):
        glfw.ERROR_REPORTING = "ignore"          # failures are reported here, in one line
        if not glfw.init():
            raise StreamfaceError("cannot open a window: no display (set DISPLAY, or run under xvfb-run)")
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        self._win = glfw.create_window(width, height, title, None, None)
        if not self._win:
            glfw.terminate()
            raise StreamfaceError("cannot open a window (no OpenGL 3.3 on this display)")
        glfw.make_context_current(self._win)
        glfw.swap_interval(0)
        self.ctx = moderngl.create_context()
        self._prog = self.ctx.program(vertex_shader=_VS, fragment_shader=_FS)
        quad = np.array([-1, -1, 1, -1, -1, 1, 1, 1], np.float32)
        self._vao = self.ctx.vertex_array(self._prog, [(self.ctx.buffer(quad.tobytes()), "2f", "in_pos")],
                                          mode=moderngl.TRIANGLE_STRIP)
        self._tex = None
        self._keys: list[str] = []
        glfw.set_key_callback(self._win, self._on_key)

    def _on_key(self, win, key, scancode, action, mods) -> None:
        if action == glfw.PRESS:
            name = {glfw.KEY_ESCAPE: "escape", glfw.KEY_SPACE: "space"}.get(key) or glfw.get_key_name(key, scancode)
            if name:
                self._keys.append(name.lower())

    def show(self, rgb: np.ndarray) -> None:
        """Display one (H, W, 3) uint8 RGB image, scaled to the window."""
        img = np.ascontiguousarray(rgb, np.uint8)
        h, w = img.shape[:2]
        if self._tex is None or self._tex.size != (w, h):
            if self._tex is not None:
                self._tex.release()
            self._tex = self.ctx.texture((w, h), 3, alignment=1)
        self._tex.write(img.tobytes())
        self.ctx.screen.use()          # the renderer leaves its offscreen framebuffer bound
        fw, fh = glfw.get_framebuffer_size(self._win)
        self.ctx.viewport = (0, 0, fw, fh)
        self.ctx.clear(0, 0, 0)
        self._tex.use(0)
        self._vao.render()
        glfw.swap_buffers(self._win)
        glfw.poll_events()

    def take_keys(self) -> list[str]:
        """Poll events; the keys pressed since the last call, by glfw name ("q", "space", "escape")."""
        glfw.poll_events()
        keys, self._keys = self._keys, []
        return keys

    @property
    def should_close(self) -> bool:
        """Whether the user closed the window."""
        return bool(glfw.window_should_close(self._win))

    def close(self) -> None:
        """Destroy the window and end glfw."""
        if self._win:
            glfw.destroy_window(self._win)
            self._win = None
        glfw.terminate()
