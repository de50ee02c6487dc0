"""The scene's light, shared by the renderer's shader and the colours computed to look
right under it (`model.mouth_inside`).

LIGHT_DIR (3,): unit vector toward the light, view space; AMBIENT: the ambient share of
the shading (the rest is diffuse, `render.shaders.SURFACE_FS`).
"""
import numpy as np

LIGHT_DIR = np.array([-0.35, 0.45, 0.82]) / np.linalg.norm([-0.35, 0.45, 0.82])
AMBIENT = 0.28
