"""argparse value types of the command line (sizes, positive numbers, HZ,BETA pairs) and
its parser class, whose errors are one line."""
from __future__ import annotations

import argparse


def parse_size(text: str) -> tuple[int, int]:
    """'512' or '640x360' -> (width, height), 16..8192 pixels per side."""
    try:
        parts = [int(p) for p in text.lower().split("x")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must be N or WxH, got {text!r}") from None
    if len(parts) == 1:
        parts = parts * 2
    if len(parts) != 2 or not all(16 <= p <= 8192 for p in parts):
        raise argparse.ArgumentTypeError(f"size must be N or WxH with 16..8192 pixels per side, got {text!r}")
    return parts[0], parts[1]


def _number(text: str) -> float:
    """`text` as a float, or argparse's error naming it."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None


def positive_float(text: str) -> float:
    """An argparse type: a number in (0, 1000]."""
    v = _number(text)
    if not (0 < v <= 1000):
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1000], got {text!r}")
    return v


def unit_fraction(text: str) -> float:
    """An argparse type: a number in [0, 1] (play's --blend weight)."""
    v = _number(text)
    if not (0 <= v <= 1):
        raise argparse.ArgumentTypeError(f"expected a number in [0, 1], got {text!r}")
    return v


def positive_int(text: str) -> int:
    """An argparse type: a whole number >= 1."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return v


def parse_pair(text: str) -> tuple[float, float]:
    """'1.0,0.5' -> (1.0, 0.5), both positive (min cutoff in Hz, beta)."""
    try:
        a, b = (float(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected two numbers as HZ,BETA, got {text!r}") from None
    if not (a > 0 and b >= 0):
        raise argparse.ArgumentTypeError(f"expected a positive cutoff and a beta >= 0, got {text!r}")
    return a, b


class OneLineErrors(argparse.ArgumentParser):
    """An argument parser whose errors are one line (the usage block is --help's)."""

    def error(self, message: str):
        """Print `prog: error: message (see prog --help)` and exit 2."""
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")

    def parse_args(self, args=None, namespace=None):
        """As argparse's, but an unrecognised option is reported by the sub-command's
        parser (`streamface retarget: error: ...`), whose --help lists the options."""
        ns, extra = self.parse_known_args(args, namespace)
        if extra:
            subs = [a.choices for a in self._actions if isinstance(a, argparse._SubParsersAction)]
            sub = subs[0].get(getattr(ns, "command", None)) if subs else None
            (sub or self).error(f"unrecognized arguments: {' '.join(extra)}")
        return ns
