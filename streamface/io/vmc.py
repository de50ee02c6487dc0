"""VMC protocol out: each frame's expression to avatar apps (VSeeFace, Warudo, VNyan,
VMagicMirror) as one OSC bundle over UDP (default port 39539).

Each bundle holds, in this order:

| address | arguments |
|---|---|
| /VMC/Ext/OK | int 1 (a model is loaded) |
| /VMC/Ext/T | float, seconds since the stream started |
| /VMC/Ext/Root/Pos | "root", 7 floats: position x y z, quaternion x y z w (the identity) |
| /VMC/Ext/Bone/Pos | "Head", 7 floats: position, quaternion x y z w |
| /VMC/Ext/Blend/Val | name, float in [0, 1]: one per ARKit blendshape and VRM preset (`blendshapes`) |
| /VMC/Ext/Blend/Apply | (none) |

The head bone is the identity rotation unless a head pose is given: a rotation
matrix in streamface's model frame (x toward the subject's left, y up, z toward the
viewer; right-handed), turned into Unity's left-handed frame (x to the avatar's
right) by mirroring x. Sending never stops the stream: a failed send (no route, the
receiver's port closed) is counted in `send_errors` and the next frame tries again.
"""
from __future__ import annotations

import socket

import numpy as np

from streamface.errors import StreamfaceError
from streamface.io.blendshapes import blendshapes
from streamface.io.osc import bundle, message

DEFAULT_PORT = 39539
IDENTITY = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)


def parse_host_port(text: str) -> tuple[str, int]:
    """'HOST:PORT', 'HOST' (port 39539) or '[IPv6]:PORT' -> (host, port)."""
    host, port = text, str(DEFAULT_PORT)
    if text.startswith("["):
        host, _, rest = text[1:].partition("]")
        port = rest[1:] if rest.startswith(":") else port
    elif text.count(":") == 1:
        host, port = text.split(":")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"expected HOST:PORT (port 1-65535), got {text!r}")
    return host, int(port)


def quaternion_xyzw(rotation: np.ndarray) -> np.ndarray:
    """A rotation matrix (3, 3) as a unit quaternion (4,) x y z w with w >= 0."""
    m = np.asarray(rotation, float)
    w = np.sqrt(max(0.0, 1.0 + m[0, 0] + m[1, 1] + m[2, 2])) / 2
    x = np.copysign(np.sqrt(max(0.0, 1.0 + m[0, 0] - m[1, 1] - m[2, 2])) / 2, m[2, 1] - m[1, 2])
    y = np.copysign(np.sqrt(max(0.0, 1.0 - m[0, 0] + m[1, 1] - m[2, 2])) / 2, m[0, 2] - m[2, 0])
    z = np.copysign(np.sqrt(max(0.0, 1.0 - m[0, 0] - m[1, 1] + m[2, 2])) / 2, m[1, 0] - m[0, 1])
    q = np.array([x, y, z, w])
    return q / np.linalg.norm(q)


def head_bone(rotation: np.ndarray | None = None) -> tuple[float, ...]:
    """The Head bone's 7 floats (position x y z, always 0: streamface sends no head
    offset; quaternion x y z w) in Unity's frame.

    Parameters
    ----------
    rotation : (3, 3) head rotation in streamface's model frame, or None (identity)
    """
    if rotation is None:
        return IDENTITY
    x, y, z, w = quaternion_xyzw(rotation)
    return tuple(float(v) for v in (0.0, 0.0, 0.0, x, -y, -z, w))       # mirrored x: (x, y, z) -> (x, -y, -z)


def frame_bundle(t: float, params: np.ndarray, blinking=(False, False), head_rotation=None) -> bytes:
    """One frame's VMC bundle (see the module table).

    Parameters
    ----------
    t : seconds since the stream started
    params : (22,) muscle parameters
    blinking : (2,) bool, the subject's (right, left) eye blinking
    head_rotation : the head's rotation, as in `head_bone` (None: identity)
    """
    msgs = [message("/VMC/Ext/OK", 1), message("/VMC/Ext/T", float(t)),
            message("/VMC/Ext/Root/Pos", "root", *IDENTITY),
            message("/VMC/Ext/Bone/Pos", "Head", *head_bone(head_rotation))]
    msgs += [message("/VMC/Ext/Blend/Val", name, float(v)) for name, v in blendshapes(params, blinking).items()]
    msgs.append(message("/VMC/Ext/Blend/Apply"))
    return bundle(msgs)


class VmcSender:
    """Sends one VMC bundle per frame to HOST:PORT over UDP, never blocking or raising
    once open (an unknown host name is a StreamfaceError when it opens)."""

    def __init__(self, target: str):
        self.target = target
        try:
            host, port = parse_host_port(target)
            family, _, _, _, self.address = socket.getaddrinfo(host, port, type=socket.SOCK_DGRAM)[0]
        except ValueError as e:
            raise StreamfaceError(f"--vmc: {e}") from None
        except OSError as e:
            raise StreamfaceError(f"--vmc: cannot resolve {target}: {e.strerror or e}") from None
        self._sock = socket.socket(family, socket.SOCK_DGRAM)
        self._sock.setblocking(False)
        self.sent = 0
        self.send_errors = 0
        self.last_error = ""

    def send(self, t: float, params: np.ndarray, blinking=(False, False), head_rotation=None) -> bool:
        """Send one frame; returns whether the datagram left (False: counted, not raised)."""
        packet = frame_bundle(t, params, blinking, head_rotation)
        try:
            self._sock.sendto(packet, self.address)
        except OSError as e:
            self.send_errors += 1
            self.last_error = e.strerror or str(e)
            return False
        self.sent += 1
        return True

    def close(self) -> None:
        """Close the socket (the counts stay readable)."""
        self._sock.close()

    def __enter__(self) -> "VmcSender":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def vmc_summary(sender: "VmcSender | None") -> dict | None:
    """{target, sent, send_errors, last_error} of a sender, or None without one."""
    if sender is None:
        return None
    return {"target": sender.target, "sent": sender.sent, "send_errors": sender.send_errors,
            "last_error": sender.last_error}


def send_result(sender: VmcSender, result) -> bool:
    """Send one retargeted frame (a `FrameResult`: time_s, params, blink, and a
    `head_rotation` (3, 3), the identity for results without one)."""
    return sender.send(result.time_s, result.params, result.blink, getattr(result, "head_rotation", None))
