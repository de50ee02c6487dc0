"""A small OSC 1.0 encoder: messages and bundles as bytes, for sending over UDP.

Only the types streamface sends: int32 (``i``), float32 (``f``) and strings (``s``).
Python ints become ``i`` and Python or NumPy floats ``f``: a value meant as a float
must be passed as a float (`vmc` does). All numbers are big-endian, strings are
NUL-terminated and padded to a multiple of 4 bytes, as OSC 1.0 specifies.

    packet = bundle([message("/VMC/Ext/OK", 1), message("/VMC/Ext/T", 1.5)])
"""
from __future__ import annotations

import struct

import numpy as np

IMMEDIATELY = 1          # the OSC time tag meaning "now"


def osc_string(text: str) -> bytes:
    """UTF-8 bytes, NUL-terminated, padded with NULs to a multiple of 4 bytes."""
    raw = text.encode("utf-8") + b"\0"
    return raw + b"\0" * (-len(raw) % 4)


def _argument(value) -> tuple[str, bytes]:
    if isinstance(value, str):
        return "s", osc_string(value)
    if isinstance(value, (bool, np.bool_)):
        raise TypeError("OSC booleans are not sent; pass an int or a float")
    if isinstance(value, (int, np.integer)):
        return "i", struct.pack(">i", int(value))
    if isinstance(value, (float, np.floating)):
        return "f", struct.pack(">f", float(value))
    raise TypeError(f"OSC argument of type {type(value).__name__} is not supported")


def message(address: str, *args) -> bytes:
    """One OSC message: address pattern, type tag string, arguments.

    Parameters
    ----------
    address : OSC address, starting with "/"
    args : str (s), int (i) or float (f) values, in order

    Returns
    -------
    bytes, a multiple of 4 long
    """
    if not address.startswith("/"):
        raise ValueError(f"an OSC address starts with '/', got {address!r}")
    tags, data = ",", b""
    for a in args:
        t, b = _argument(a)
        tags += t
        data += b
    return osc_string(address) + osc_string(tags) + data


def bundle(elements: list[bytes], timetag: int = IMMEDIATELY) -> bytes:
    """An OSC bundle of encoded messages (or bundles), each prefixed by its int32 size."""
    parts = [osc_string("#bundle"), struct.pack(">Q", timetag)]
    for e in elements:
        parts.append(struct.pack(">i", len(e)))
        parts.append(e)
    return b"".join(parts)
