"""Muscle parameters as avatar blendshapes: ARKit names and VRM 0.x presets, each in [0, 1].

The ARKit names (Apple's 52 face blendshapes; VRM avatars set up for "perfect sync"
carry them) that our 22 channels drive. Left and Right are the SUBJECT's sides, as
in ARKit and in our `_l`/`_r`; `pos(x)` is max(x, 0); a blinking eye is the blink
event of `temporal.blink` (its closure already drives `orbicularis_oculi_*`).

| blendshape | from |
|---|---|
| mouthSmileLeft / Right | zygomatic_major_l / _r |
| mouthFrownLeft / Right | angular_depressor_l / _r |
| mouthUpperUpLeft / Right | levator_labii_l / _r |
| noseSneerLeft / Right | levator_labii_inner_l / _r (levator labii alaeque nasi) |
| browInnerUp | max(mean frontalis_inner, mean frontalis_major) |
| browOuterUpLeft / Right | max(frontalis_outer, frontalis_major) of that side |
| browDownLeft / Right | corrugator_l / _r |
| eyeBlinkLeft / Right | 1 while that eye blinks, else pos(orbicularis_oculi) |
| eyeSquintLeft / Right | pos(orbicularis_oculi) while that eye does not blink, else 0 |
| eyeWideLeft / Right | pos(-orbicularis_oculi) |
| jawOpen | pos(orbicularis_oris_vertical) |
| mouthPucker | pos(orbicularis_oris_radial) |
| mouthStretchLeft / Right | pos(-orbicularis_oris_radial) |

`frontalis_secondary` drives no blendshape (ARKit has no match).

VRM presets, built from the ARKit values above; avatars add presets up, so the
ones that share a feature split it (smile = Joy + Fun, each eye's closure = Blink +
its own Blink_L or Blink_R) and the vowels share the open jaw:

| preset | from |
|---|---|
| Blink | min(eyeBlinkLeft, eyeBlinkRight) |
| Blink_L / Blink_R | eyeBlinkLeft / Right - Blink |
| A | jawOpen x (1 - max(pucker, stretch)) |
| E | min(jawOpen, stretch) |
| O | min(jawOpen, pucker) |
| I | stretch x (1 - jawOpen) |
| U | pucker x (1 - jawOpen) |
| Joy | smile - Fun |
| Fun | min(smile, jawOpen) |
| Angry | mean browDown |
| Sorrow | mean mouthFrown |

(smile = mean mouthSmile, pucker = mouthPucker, stretch = mean mouthStretch.)
"""
from __future__ import annotations

import numpy as np

from streamface import params as P

VRM_PRESETS = ("Blink", "Blink_L", "Blink_R", "A", "I", "U", "E", "O", "Joy", "Angry", "Sorrow", "Fun")
_SIDES = (("Left", "_l", 1), ("Right", "_r", 0))      # ARKit side, our suffix, index in (r, l) arrays


def _ch(p: np.ndarray, name: str) -> float:
    return float(p[P.CHANNEL_INDEX[name]])


def _pos(x: float) -> float:
    return min(max(x, 0.0), 1.0)


def arkit_blendshapes(params: np.ndarray, blinking=(False, False)) -> dict[str, float]:
    """ARKit blendshape values of one frame.

    Parameters
    ----------
    params : (22,) muscle parameters (clamped here to their ranges)
    blinking : (2,) bool, the subject's (right, left) eye blinking

    Returns
    -------
    dict name -> float in [0, 1], in a fixed order
    """
    p = P.clamp(params)
    out: dict[str, float] = {}
    for arkit, muscle in (("mouthSmile", "zygomatic_major"), ("mouthFrown", "angular_depressor"),
                          ("mouthUpperUp", "levator_labii"), ("noseSneer", "levator_labii_inner"),
                          ("browDown", "corrugator")):
        for side, suffix, _ in _SIDES:
            out[arkit + side] = _pos(_ch(p, muscle + suffix))
    major = [_ch(p, "frontalis_major_r"), _ch(p, "frontalis_major_l")]
    out["browInnerUp"] = _pos(max((_ch(p, "frontalis_inner_r") + _ch(p, "frontalis_inner_l")) / 2,
                                  sum(major) / 2))
    for side, suffix, k in _SIDES:
        out["browOuterUp" + side] = _pos(max(_ch(p, "frontalis_outer" + suffix), major[k]))
    for side, suffix, k in _SIDES:
        closure, blinks = _ch(p, "orbicularis_oculi" + suffix), bool(blinking[k])
        out["eyeBlink" + side] = 1.0 if blinks else _pos(closure)
        out["eyeSquint" + side] = 0.0 if blinks else _pos(closure)
        out["eyeWide" + side] = _pos(-closure)
    radial = _ch(p, "orbicularis_oris_radial")
    out["jawOpen"] = _pos(_ch(p, "orbicularis_oris_vertical"))
    out["mouthPucker"] = _pos(radial)
    out["mouthStretchLeft"] = out["mouthStretchRight"] = _pos(-radial)
    return out


def vrm_presets(arkit: dict[str, float]) -> dict[str, float]:
    """The 12 VRM 0.x expression presets from ARKit values (see the module table).

    Parameters
    ----------
    arkit : the dict of `arkit_blendshapes`

    Returns
    -------
    dict preset -> float in [0, 1], in `VRM_PRESETS` order
    """
    jaw, pucker = arkit["jawOpen"], arkit["mouthPucker"]
    stretch = (arkit["mouthStretchLeft"] + arkit["mouthStretchRight"]) / 2
    smile = (arkit["mouthSmileLeft"] + arkit["mouthSmileRight"]) / 2
    both = min(arkit["eyeBlinkLeft"], arkit["eyeBlinkRight"])
    fun = min(smile, jaw)
    v = {"Blink": both, "Blink_L": arkit["eyeBlinkLeft"] - both, "Blink_R": arkit["eyeBlinkRight"] - both,
         "A": jaw * (1.0 - max(pucker, stretch)), "I": stretch * (1.0 - jaw), "U": pucker * (1.0 - jaw),
         "E": min(jaw, stretch), "O": min(jaw, pucker), "Joy": smile - fun,
         "Angry": (arkit["browDownLeft"] + arkit["browDownRight"]) / 2,
         "Sorrow": (arkit["mouthFrownLeft"] + arkit["mouthFrownRight"]) / 2, "Fun": fun}
    return {k: _pos(v[k]) for k in VRM_PRESETS}


def blendshapes(params: np.ndarray, blinking=(False, False)) -> dict[str, float]:
    """ARKit values followed by the VRM presets (all floats in [0, 1]) of one frame."""
    arkit = arkit_blendshapes(params, blinking)
    return {**arkit, **vrm_presets(arkit)}
