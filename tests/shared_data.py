"""Locating ../shared/data (the real clips, reference landmarks and blink labels).

Tests and benchmarks read it when present and skip cleanly when it is absent.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("STREAMFACE_DATA", ROOT.parent / "shared" / "data"))


def available() -> bool:
    return (DATA / "reference").is_dir()


def clip_names() -> list[str]:
    return sorted(p.stem for p in (DATA / "reference").glob("*.npz"))


def reference(name: str) -> dict:
    z = np.load(DATA / "reference" / f"{name}.npz")
    return {k: z[k] for k in z.files}


def clip_path(name: str) -> Path:
    src = str(reference(name)["source"])
    for cand in (DATA / "clips" / src, DATA / "clips" / f"{src}.mpg", DATA / "clips" / f"{src}.mp4"):
        if cand.is_file():
            return cand
    raise FileNotFoundError(f"clip of {name} not found under {DATA / 'clips'}")


def reference_points(ref: dict, names) -> np.ndarray:
    """(n_frames, len(names), 2) reference pixels for the given point names."""
    col = {str(n): k for k, n in enumerate(ref["names"])}
    return ref["points"][:, [col[n] for n in names]]


def nme(pred: np.ndarray, ref26: np.ndarray, ref_names) -> np.ndarray:
    """Per-frame normalized mean error: mean point distance / reference outer-eye distance."""
    names = list(ref_names)
    d_eye = np.linalg.norm(ref26[:, names.index("eye_r_outer")] - ref26[:, names.index("eye_l_outer")], axis=1)
    err = np.linalg.norm(pred - ref26, axis=2)
    return np.nanmean(err, axis=1) / d_eye, err / d_eye[:, None]


def write_resized_clip(name: str, path: Path, size: tuple[int, int], n_frames: int) -> Path:
    """The first n_frames of a shared clip, resized, as an mp4v file at `path`."""
    import cv2

    ref = reference(name)
    cap = cv2.VideoCapture(str(clip_path(name)))
    out = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), float(ref["fps"]), size)
    for _ in range(n_frames):
        ok, f = cap.read()
        if not ok:
            break
        out.write(cv2.resize(f, size, interpolation=cv2.INTER_LINEAR))
    out.release()
    return path


def run_until_file_grows(args: list[str], watched: Path, min_bytes: int, sig: int, timeout_s: float = 120):
    """Start `python -m streamface ARGS`, wait until `watched` holds min_bytes, send it
    `sig`; returns (returncode, stdout, stderr)."""
    import subprocess
    import time

    from cli_runner import cli_argv

    proc = subprocess.Popen(cli_argv(*args), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and (not watched.exists() or watched.stat().st_size < min_bytes):
        time.sleep(0.1)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=60)
    return proc.returncode, stdout, stderr
