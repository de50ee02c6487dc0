"""The one place that creates OpenGL contexts (headless EGL first)."""
from __future__ import annotations

import moderngl

from streamface.errors import StreamfaceError


def create_headless_context() -> moderngl.Context:
    """A standalone OpenGL 3.3+ context, through EGL where available (no display needed)."""
    errors = []
    for kwargs in ({"backend": "egl"}, {}):
        try:
            return moderngl.create_context(standalone=True, require=330, **kwargs)
        except Exception as e:  # moderngl raises plain Exceptions for missing drivers
            errors.append(f"{kwargs.get('backend', 'default')}: {e}")
    raise StreamfaceError("no OpenGL context could be created (is Mesa's libEGL installed?): "
                          + "; ".join(errors))


def renderer_string(ctx: moderngl.Context) -> str:
    """e.g. 'llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6'."""
    info = ctx.info
    return f"{info.get('GL_RENDERER', '?')}, OpenGL {info.get('GL_VERSION', '?')}"
