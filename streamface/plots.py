"""Plots of a parameter recording (matplotlib, the optional `plot` extra).

The figure has the 22 channels over time in three panels by region (brows, eyes,
mouth), the frames where a blink was detected shaded, and the thesis's radar chart
(its Fig. 5.10) of the parameter vector: one spoke per channel, at one frame, or
over a stretch of frames as the mean with the band from the minimum to the maximum.
The stretch shown on the radar is marked on the time panels.
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from streamface import params as P
from streamface.errors import StreamfaceError
from streamface.io.params_csv import ParamsTrack, read_params_csv

REGIONS = {
    "brows": [i for i, n in enumerate(P.CHANNELS) if n.startswith(("frontalis", "corrugator"))],
    "eyes": [i for i, n in enumerate(P.CHANNELS) if n.startswith("orbicularis_oculi")],
}
REGIONS["mouth"] = [i for i in range(P.N_CHANNELS) if not any(i in v for v in REGIONS.values())]


def import_pyplot():
    """matplotlib.pyplot on the file-only Agg backend, or a one-line StreamfaceError."""
    try:
        import matplotlib
    except ImportError:
        raise StreamfaceError("streamface plot needs matplotlib: pip install 'streamface[plot]'") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def read_blinks(path: Path, frames: np.ndarray) -> np.ndarray:
    """The blink_r, blink_l flags of a recording, (T, 2) bool aligned with `frames`
    (all False where the columns are absent or a cell is not a number)."""
    out = np.zeros((len(frames), 2), bool)
    with open(path, newline="", errors="replace") as f:
        reader = csv.DictReader(f)
        if not {"blink_r", "blink_l", "frame"} <= set(reader.fieldnames or ()):
            return out
        flags = {}
        for row in reader:
            try:
                flags[int(float(row["frame"]))] = (float(row["blink_r"]) > 0, float(row["blink_l"]) > 0)
            except (TypeError, ValueError):
                continue
    for k, fr in enumerate(frames):
        out[k] = flags.get(int(fr), (False, False))
    return out


def parse_stretch(text: str | None, track: ParamsTrack) -> tuple[int, int]:
    """'F' (one frame), 'A:B' (frames A to B inclusive) or None (all) -> row indices (i0, i1)."""
    if text is None:
        return 0, len(track.frame) - 1
    try:
        a, _, b = text.partition(":")
        lo, hi = int(a), int(b) if b else int(a)
    except ValueError:
        raise StreamfaceError(f"--at takes FRAME or FIRST:LAST, got {text!r}") from None
    rows = np.flatnonzero((track.frame >= min(lo, hi)) & (track.frame <= max(lo, hi)))
    if rows.size == 0:
        raise StreamfaceError(f"--at {text}: the recording has frames {track.frame[0]}-{track.frame[-1]}")
    return int(rows[0]), int(rows[-1])


def _time_panels(axes, track: ParamsTrack, blinks: np.ndarray, stretch: tuple[int, int]) -> None:
    t = track.time_s
    for ax, (region, idx) in zip(axes, REGIONS.items()):
        muscles = list(dict.fromkeys(P.CHANNELS[i].removesuffix("_r").removesuffix("_l") for i in idx))
        for i in idx:                        # one colour per muscle; the left side dashed
            name = P.CHANNELS[i]
            muscle = name.removesuffix("_r").removesuffix("_l")
            ax.plot(t, track.params[:, i], lw=1.0, label=name, color=f"C{muscles.index(muscle)}",
                    ls="--" if name.endswith("_l") else "-")
        for k, side in ((0, "r"), (1, "l")):
            edges = np.flatnonzero(np.diff(np.r_[0, blinks[:, k].astype(int), 0]))
            for a, b in zip(edges[::2], edges[1::2]):
                ax.axvspan(t[a], t[b - 1] + 1e-3, color="tab:red" if side == "r" else "tab:blue", alpha=0.15, lw=0)
        if stretch != (0, len(t) - 1):
            ax.axvspan(t[stretch[0]], t[stretch[1]] + 1e-3, color="0.3", alpha=0.15, lw=0)
        ax.set_ylabel(region)
        ax.set_ylim(-1.05 if region != "brows" else -0.05, 1.05)
        ax.axhline(0, color="0.6", lw=0.5)
        ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False)
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title("channels over time (solid: right side, dashed: left; shaded: blinks, red right eye, "
                      "blue left; grey: the radar's frames)",
                      fontsize=8)


def _radar(ax, track: ParamsTrack, stretch: tuple[int, int]) -> None:
    rows = track.params[stretch[0]:stretch[1] + 1]
    ang = np.linspace(0, 2 * np.pi, P.N_CHANNELS, endpoint=False)
    close = lambda v: np.r_[v, v[:1]]       # noqa: E731
    a = close(ang)
    ax.plot(a, close(rows.mean(axis=0)), color="tab:green", lw=1.5)
    if len(rows) > 1:
        ax.fill_between(a, close(rows.min(axis=0)), close(rows.max(axis=0)), color="tab:green", alpha=0.2)
    ax.plot(a, np.zeros_like(a), color="0.5", lw=0.6)
    ax.set_ylim(-1, 1)
    ax.set_xticks(ang)
    ax.set_xticklabels([])
    for theta, name in zip(ang, P.CHANNELS):   # along the spokes: neighbours never overlap
        deg = np.degrees(theta)
        flip = 90 < deg < 270
        ax.text(theta, 1.06, name.replace("orbicularis_", "orb_").replace("_", " "), fontsize=6,
                rotation=deg - 180 if flip else deg, rotation_mode="anchor", ha="right" if flip else "left",
                va="center")
    ax.set_yticks([-0.5, 0, 0.5, 1])
    ax.tick_params(axis="y", labelsize=6)
    f0, f1 = track.frame[stretch[0]], track.frame[stretch[1]]
    what = f"frame {f0}" if f0 == f1 else f"frames {f0}-{f1}: mean, band min-max"
    ax.set_title(f"parameter vector, {what}", fontsize=8, pad=66)    # above the spokes' labels


def plot_recording(csv_path: str | Path, out: str | Path, at: str | None = None) -> dict:
    """Draw a recording's channels over time and its radar chart into one PNG.

    Parameters
    ----------
    csv_path : a parameter CSV (`retarget --params-out`, `solve`, ...)
    out : the PNG to write (its folder must exist)
    at : the radar's frame 'F' or frames 'A:B' (frame numbers; default: all frames)

    Returns
    -------
    dict with frames (rows plotted), blinks (frames with a blink on either eye), stretch (first, last frame)
    """
    out = Path(out)
    if out.suffix.lower() != ".png":
        raise StreamfaceError(f"cannot write {out}: plot writes a PNG, name it .png")
    if not out.parent.exists():
        raise StreamfaceError(f"cannot write {out}: folder {out.parent} does not exist")
    plt = import_pyplot()
    track = read_params_csv(csv_path)
    blinks = read_blinks(Path(csv_path), track.frame)
    stretch = parse_stretch(at, track)
    fig = plt.figure(figsize=(14, 7.5), dpi=100)
    grid = fig.add_gridspec(3, 2, width_ratios=(1.5, 1))
    axes = [fig.add_subplot(grid[k, 0]) for k in range(3)]
    for ax in axes[1:]:
        ax.sharex(axes[0])
    _time_panels(axes, track, blinks, stretch)
    _radar(fig.add_subplot(grid[:, 1], projection="polar"), track, stretch)
    fig.suptitle(Path(csv_path).name, fontsize=10)
    fig.tight_layout()
    try:
        fig.savefig(out)
    except OSError as e:
        raise StreamfaceError(f"cannot write {out}: {e.strerror or e}") from None
    finally:
        plt.close(fig)
    return {"frames": len(track.frame), "blinks": int(blinks.any(axis=1).sum()),
            "stretch": (int(track.frame[stretch[0]]), int(track.frame[stretch[1]])), "problems": track.problems}
