"""The feature points of a face in one still image (a subject's neutral photo)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from streamface.errors import StreamfaceError
from streamface.io.sources import read_image
from streamface.vision.extract import Extractor


def points_of_image(path: Path, what: str = "neutral image") -> np.ndarray:
    """The 26 feature points of the face in one image file.

    Parameters
    ----------
    path : Path
        An image file.
    what : str
        What the image is, for the error message.

    Returns
    -------
    ndarray, shape (26, 2)
        The points in pixels, in `streamface.points` order.

    Raises
    ------
    StreamfaceError
        The file cannot be read or shows no face (a one-line message).
    """
    if not path.is_file():
        raise StreamfaceError(f"no such {what}: {path}")
    img = read_image(path)
    if img is None:
        raise StreamfaceError(f"cannot read the {what} {path}")
    fp = Extractor(smooth=False).process(img)
    if not fp.found:
        raise StreamfaceError(f"no face found in the {what} {path}")
    return fp.points
