"""An acquired frame's mouth measured again in its own points' windows (`extract.SETTLE_ACQUISITION`)."""
import cv2
import numpy as np

from cli_runner import run_cli
from streamface import params as P
from streamface.io.params_csv import ParamsCsvWriter
from streamface.points import POINT_INDEX
from streamface.vision.extract import _MOUTH, Extractor

R, L = POINT_INDEX["mouth_r_corner"], POINT_INDEX["mouth_l_corner"]


def _frames(img, n, **kw):
    """The points (n, 26, 2) image px of n frames of the same image, one extractor."""
    ex = Extractor(smooth=False, **kw)
    return np.array([ex.process(img, i / 25).points for i in range(n)])


def test_the_acquired_frame_reads_the_mouth_as_the_tracked_frames_of_its_image(tmp_path):
    # the shaded generic face at rest: its faint lips' line (under LINE_SPAN of the
    # colour's width) ends by the darkness near each end 1 px longer in the mean shape's
    # windows than in the tracked ones; the cue switch flipped on it
    params = tmp_path / "p.csv"
    with ParamsCsvWriter(params) as w:
        w.write(0, 0.0, True, P.zeros())
    assert run_cli("synth", str(params), "--out", f"{tmp_path}/actor/", "--size", "384").returncode == 0
    img = cv2.imread(str(tmp_path / "actor" / "frame_000000.png"))
    settled = _frames(img, 4, line_local_end=True, settle_acquisition=True)
    unsettled = _frames(img, 4, line_local_end=True, settle_acquisition=False)
    width = lambda pts: pts[:, L, 0] - pts[:, R, 0]          # noqa: E731
    assert abs(width(settled)[0] - np.median(width(settled)[1:])) < 3.0
    assert abs(width(unsettled)[0] - np.median(width(unsettled)[1:])) > 10.0     # the flip it removes
    assert np.allclose(settled[1:], unsettled[1:], atol=3.0)        # the tracked frames alike
    others = np.setdiff1d(np.arange(settled.shape[1]), _MOUTH)
    assert np.array_equal(settled[0, others], unsettled[0, others])  # only the mouth measured again
