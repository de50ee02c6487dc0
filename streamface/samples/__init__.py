"""Sample inputs shipped with streamface (credits and licences in README.md here).

CLIP: 3 s of a GRID corpus speaker (360x288, 25 fps, 75 frames; CC BY 4.0).
PHOTO: the NASA astronaut portrait, 512x512 (public domain).
"""
from pathlib import Path

FOLDER = Path(__file__).resolve().parent
CLIP = FOLDER / "grid_bbaf2n.mp4"
PHOTO = FOLDER / "astronaut.jpg"
