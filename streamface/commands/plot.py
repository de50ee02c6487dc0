"""`streamface plot`: a recording's channels over time and its radar chart, as a PNG."""
from __future__ import annotations

from pathlib import Path

from streamface.plots import plot_recording


def run_plot(recording: Path, out: Path, at: str | None = None) -> dict:
    """Plot `recording` (a parameter CSV) into the PNG `out`; `at`: the radar's frame
    'F' or frames 'A:B' (default all). Returns what `plot_recording` returns."""
    return plot_recording(recording, out, at)
