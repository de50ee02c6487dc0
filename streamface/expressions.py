"""Expression presets as parameter vectors, and interpolation between vectors (§6.3).

Presets are authored for the generic model, loosely after FACS: each names the
muscles of the expression at a typical intensity. All lie inside the channel
ranges of `streamface.params`.
"""
from __future__ import annotations

import numpy as np

from streamface import params as P


def _both(**kw: float) -> dict[str, float]:
    """{muscle: value} for both sides; keys ending in _r/_l or sphincters pass through."""
    out: dict[str, float] = {}
    for k, v in kw.items():
        if k in P.CHANNEL_INDEX:
            out[k] = v
        else:
            out[f"{k}_r"] = out[f"{k}_l"] = v
    return out


PRESETS: dict[str, np.ndarray] = {
    "neutral": P.zeros(),
    "happiness": P.from_dict(_both(zygomatic_major=0.95, levator_labii=0.15, orbicularis_oculi_r=0.25,
                                   orbicularis_oculi_l=0.25, orbicularis_oris_vertical=0.12,
                                   orbicularis_oris_radial=-0.25)),
    "sadness": P.from_dict(_both(frontalis_inner=0.9, corrugator=0.35, angular_depressor=0.85,
                                 orbicularis_oculi_r=0.15, orbicularis_oculi_l=0.15,
                                 orbicularis_oris_radial=0.1)),
    "surprise": P.from_dict(_both(frontalis_inner=0.9, frontalis_major=0.9, frontalis_outer=0.8,
                                  frontalis_secondary=0.8, orbicularis_oculi_r=-0.6,
                                  orbicularis_oculi_l=-0.6, orbicularis_oris_vertical=0.65)),
    "fear": P.from_dict(_both(frontalis_inner=0.85, frontalis_major=0.4, corrugator=0.45,
                              angular_depressor=0.35, orbicularis_oculi_r=-0.5,
                              orbicularis_oculi_l=-0.5, orbicularis_oris_vertical=0.25,
                              orbicularis_oris_radial=-0.5)),
    "anger": P.from_dict(_both(corrugator=1.0, levator_labii=0.25, orbicularis_oculi_r=0.3,
                               orbicularis_oculi_l=0.3, orbicularis_oris_vertical=-0.3,
                               orbicularis_oris_radial=0.3)),
    "disgust": P.from_dict(_both(levator_labii=0.9, levator_labii_inner=0.9, corrugator=0.4,
                                 angular_depressor=0.3, orbicularis_oculi_r=0.3,
                                 orbicularis_oculi_l=0.3)),
    "blink": P.from_dict({"orbicularis_oculi_r": 1.0, "orbicularis_oculi_l": 1.0}),
    "wink_r": P.from_dict({"orbicularis_oculi_r": 1.0, "zygomatic_major_r": 0.2}),
    "wink_l": P.from_dict({"orbicularis_oculi_l": 1.0, "zygomatic_major_l": 0.2}),
    "mouth_open": P.from_dict({"orbicularis_oris_vertical": 1.0}),
    "pucker": P.from_dict({"orbicularis_oris_radial": 1.0}),
}

BASIC_EXPRESSIONS = ("happiness", "sadness", "surprise", "fear", "anger", "disgust")


def preset(name: str) -> np.ndarray:
    """A copy of a named preset.

    Parameters
    ----------
    name : str
        A key of `PRESETS` ("happiness", "surprise", "wink_r", ...).

    Returns
    -------
    ndarray, shape (22,)

    Raises
    ------
    KeyError
        An unknown name (the message lists the known ones).
    """
    if name not in PRESETS:
        raise KeyError(f"unknown expression {name!r}; known: {', '.join(PRESETS)}")
    return PRESETS[name].copy()


def interpolate(a: np.ndarray, b: np.ndarray, t) -> np.ndarray:
    """In-between expressions, (1 - t) a + t b, clamped to the channel ranges.

    Parameters
    ----------
    a, b : ndarray, shape (22,)
        The two expressions.
    t : float or ndarray, shape (K,)
        The weight of `b`; outside [0, 1] it extrapolates (exaggeration).

    Returns
    -------
    ndarray, shape (22,) for a scalar t, (K, 22) otherwise
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    t = np.asarray(t, float)
    out = (1.0 - t)[..., None] * a + t[..., None] * b if t.ndim else (1.0 - t) * a + t * b
    return P.clamp(out)


def smoothstep(t):
    """Ease 0 -> 1 with zero slope at both ends, for transitions between presets."""
    if isinstance(t, float):            # one number: np.clip's value (NaN kept) without its cost
        t = min(max(t, 0.0), 1.0)
    else:
        t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


# The demo's tour: each preset held, then a smooth transition to the next, with periodic blinks
TOUR = ("neutral", "happiness", "surprise", "sadness", "wink_r", "anger", "mouth_open",
        "fear", "pucker", "disgust", "wink_l")
HOLD_S, MOVE_S = 0.8, 0.5          # time on a preset, time of a transition
BLINK_EVERY_S, BLINK_S = 2.9, 0.26


def blink_amount(t: float) -> float:
    """Eyelid closure 0..1 of the periodic blink at time t (s): a quick close and reopen."""
    phase = (t - 1.2) % BLINK_EVERY_S
    if t < 1.2 or phase > BLINK_S:
        return 0.0
    return float(np.sin(np.pi * phase / BLINK_S) ** 0.6)


def timeline(t: float) -> np.ndarray:
    """The demo's parameter vector (22,) at time t in seconds."""
    step = HOLD_S + MOVE_S
    k = int(t // step)
    a = preset(TOUR[k % len(TOUR)])
    b = preset(TOUR[(k + 1) % len(TOUR)])
    u = smoothstep((t - k * step - HOLD_S) / MOVE_S)
    p = interpolate(a, b, u)
    blink = blink_amount(t)
    for ch in ("orbicularis_oculi_r", "orbicularis_oculi_l"):
        i = P.CHANNEL_INDEX[ch]
        p[i] = max(p[i], blink)
    return p
