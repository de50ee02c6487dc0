"""Speed of feature-point extraction (target: <= 1.5 ms median per frame at 640x360 in
tracking mode, decoding excluded) and, reported apart, of a Haar acquisition.

    python -m pytest benchmarks/test_bench_extract.py --benchmark-columns=median,iqr,rounds
"""
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import shared_data as D  # noqa: E402

from streamface.vision import _kernels as K  # noqa: E402
from streamface.vision.extract import Extractor  # noqa: E402

pytestmark = pytest.mark.skipif(not D.available(), reason="../shared/data is absent")


@pytest.fixture(scope="module")
def frames_640():
    cap = cv2.VideoCapture(str(D.clip_path("franck")))
    frames = []
    for _ in range(200):
        ok, f = cap.read()
        frames.append(cv2.resize(f, (640, 360), interpolation=cv2.INTER_LINEAR))
    return frames


def test_extract_tracking_640x360(benchmark, frames_640):
    ex = Extractor()
    for f in frames_640[:10]:             # acquisition and numba warm-up outside the timing
        ex.process(f)
    state = {"i": 0}

    def one():
        fp = ex.process(frames_640[state["i"] % len(frames_640)])
        state["i"] += 1
        return fp

    fp = benchmark(one)
    assert fp.found and ex.acquisitions == 1


def test_haar_acquisition_640x360(benchmark, frames_640):
    ex = Extractor()
    ex.process(frames_640[0])

    def acquire():
        ex.reset()
        return ex.process(frames_640[0])

    assert benchmark(acquire).found


def test_kernels_on_an_eye_window(benchmark):
    rng = np.random.default_rng(0)
    win = rng.integers(0, 255, (24, 40), dtype=np.uint8)
    labels = np.empty(win.shape, np.int32)

    def kernels():
        t = K.ptile_threshold(win, 0.2)
        return K.label_components(((win <= t) * 255).astype(np.uint8), labels)

    benchmark(kernels)


@pytest.mark.parametrize("shape", [(24, 40), (48, 80)], ids=["eye_window", "mouth_window"])
@pytest.mark.parametrize("impl", ["numba", "opencv"])
def test_connected_components_numba_vs_opencv(benchmark, shape, impl):
    """label_components (numba) against cv2.connectedComponentsWithStats on the same
    dark-pixel mask of a window the size the part finders label."""
    rng = np.random.default_rng(0)
    win = rng.integers(0, 255, shape, dtype=np.uint8)
    mask = ((win <= K.ptile_threshold(win, 0.2)) * 255).astype(np.uint8)
    labels = np.empty(shape, np.int32)
    if impl == "numba":
        K.label_components(mask, labels)                     # compiled before timing
        n = benchmark(K.label_components, mask, labels)[0]
    else:
        n = benchmark(cv2.connectedComponentsWithStats, mask, connectivity=8)[0] - 1
    assert n == cv2.connectedComponentsWithStats(mask, connectivity=8)[0] - 1
