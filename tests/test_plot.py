"""streamface plot: the channels over time and the radar chart, into a PNG."""
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from streamface.errors import StreamfaceError
from streamface.plots import plot_recording

pytest.importorskip("matplotlib")
RECORDING = Path(__file__).resolve().parents[1] / "recordings" / "grid_bbaf2n.csv"


@pytest.mark.parametrize("at", [None, "40", "30:50"])
def test_plot_writes_a_png(tmp_path, at):
    out = tmp_path / "rec.png"
    r = plot_recording(RECORDING, out, at)
    img = cv2.imread(str(out))
    assert img.shape == (750, 1400, 3)
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50          # lines, text, shading: not blank
    assert r["frames"] == 75 and r["blinks"] > 0
    assert r["stretch"] == {None: (0, 74), "40": (40, 40), "30:50": (30, 50)}[at]


def test_plot_errors_are_one_line(tmp_path, monkeypatch):
    with pytest.raises(StreamfaceError, match="--at takes"):
        plot_recording(RECORDING, tmp_path / "a.png", "x:y")
    with pytest.raises(StreamfaceError, match="has frames 0-74"):
        plot_recording(RECORDING, tmp_path / "a.png", "500")
    with pytest.raises(StreamfaceError, match="does not exist"):
        plot_recording(RECORDING, tmp_path / "missing" / "a.png")
    with pytest.raises(StreamfaceError, match="plot writes a PNG"):
        plot_recording(RECORDING, tmp_path / "a.mp4")
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(StreamfaceError, match=r"pip install 'streamface\[plot\]'"):
        plot_recording(RECORDING, tmp_path / "a.png")
