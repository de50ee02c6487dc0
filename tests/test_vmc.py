"""VMC over OSC/UDP: a real UDP receiver on 127.0.0.1 decodes the bundles (with
python-osc, an independent decoder) and checks their types, ranges and order."""
import socket

import numpy as np
import pytest

from streamface import expressions as E
from streamface import params as P
from streamface.errors import StreamfaceError
from streamface.io.blendshapes import VRM_PRESETS, blendshapes
from streamface.io.osc import bundle, message
from streamface.io.vmc import VmcSender, head_bone, parse_host_port, quaternion_xyzw

osc_bundle = pytest.importorskip("pythonosc.osc_bundle")
osc_message = pytest.importorskip("pythonosc.osc_message")

ARKIT_EXPECTED = {"eyeBlinkLeft", "eyeBlinkRight", "jawOpen", "mouthSmileLeft", "mouthSmileRight", "browInnerUp",
                  "browOuterUpLeft", "browDownLeft", "mouthFrownLeft", "mouthUpperUpLeft", "noseSneerLeft",
                  "mouthPucker", "mouthStretchLeft", "eyeSquintLeft", "eyeWideLeft"}


def type_tags(msg) -> str:
    """The OSC type tag string of a decoded message, read from its bytes."""
    raw = msg.dgram
    start = raw.index(b",")
    return raw[start:raw.index(b"\0", start)].decode()


class Receiver:
    """A UDP socket on 127.0.0.1 that collects datagrams and decodes them as OSC bundles."""

    def __init__(self):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(2.0)
        self.address = f"127.0.0.1:{self.sock.getsockname()[1]}"

    def bundles(self, n):
        out = []
        for _ in range(n):
            data, _ = self.sock.recvfrom(65536)
            assert osc_bundle.OscBundle.dgram_is_bundle(data)
            out.append([m for m in osc_bundle.OscBundle(data)])
        return out

    def close(self):
        self.sock.close()


def check_frame(msgs, t):
    """One frame's bundle as the VMC protocol wants it; returns its blend values."""
    addresses = [m.address for m in msgs]
    assert addresses[:4] == ["/VMC/Ext/OK", "/VMC/Ext/T", "/VMC/Ext/Root/Pos", "/VMC/Ext/Bone/Pos"]
    assert addresses[-1] == "/VMC/Ext/Blend/Apply" and addresses.count("/VMC/Ext/Blend/Apply") == 1
    assert set(addresses[4:-1]) == {"/VMC/Ext/Blend/Val"}
    ok, tm, root, head = msgs[:4]
    assert type_tags(ok) == ",i" and ok.params == [1]
    assert type_tags(tm) == ",f" and tm.params[0] == pytest.approx(t, abs=1e-6)
    assert type_tags(root) == ",s" + "f" * 7 and root.params[0] == "root"
    assert type_tags(head) == ",s" + "f" * 7 and head.params[0] == "Head"
    assert np.linalg.norm(head.params[4:]) == pytest.approx(1.0, abs=1e-6)       # a unit quaternion
    values = {}
    for m in msgs[4:-1]:
        assert type_tags(m) == ",sf", m.params
        name, v = m.params
        assert 0.0 <= v <= 1.0, (name, v)
        values[name] = v
    assert type_tags(msgs[-1]) == ","
    return values


def test_bundles_reach_a_udp_receiver():
    rx = Receiver()
    stream = [E.preset("happiness"), E.preset("surprise"), P.from_dict({"orbicularis_oculi_r": -1.0}),
              np.full(P.N_CHANNELS, 7.0), np.full(P.N_CHANNELS, np.nan)]      # out of range and NaN too
    try:
        with VmcSender(rx.address) as tx:
            for k, p in enumerate(stream):
                assert tx.send(0.04 * k, p, (k == 1, False))
            frames = rx.bundles(len(stream))
    finally:
        rx.close()
    values = [check_frame(msgs, 0.04 * k) for k, msgs in enumerate(frames)]
    names = set(values[0])
    assert ARKIT_EXPECTED <= names and set(VRM_PRESETS) <= names
    assert values[0]["mouthSmileLeft"] > 0.3 and values[0]["Joy"] > 0.3          # happiness smiles
    assert values[1]["eyeBlinkRight"] == 1.0 and values[1]["eyeBlinkLeft"] < 1.0  # the blink event drives it
    assert values[1]["browInnerUp"] > 0.3                                          # surprise raises the brows
    assert values[2]["eyeWideRight"] == 1.0 and values[2]["eyeWideLeft"] == 0.0


def test_vrm_presets_split_what_they_share():
    p = P.from_dict({"zygomatic_major_r": 0.8, "zygomatic_major_l": 0.8, "orbicularis_oris_vertical": 0.5,
                     "orbicularis_oculi_r": 0.9, "orbicularis_oculi_l": 0.4})
    b = blendshapes(p)
    assert b["Joy"] + b["Fun"] == pytest.approx(0.8)
    assert b["Blink"] + b["Blink_R"] == pytest.approx(b["eyeBlinkRight"]) == pytest.approx(0.9)
    assert b["Blink"] + b["Blink_L"] == pytest.approx(b["eyeBlinkLeft"]) == pytest.approx(0.4)
    assert all(isinstance(v, float) and 0.0 <= v <= 1.0 for v in b.values())


def test_a_failed_send_is_counted_not_raised():
    with VmcSender("255.255.255.255:39539") as tx:      # broadcast without SO_BROADCAST: the kernel refuses
        assert tx.send(0.0, P.zeros()) is False
        assert tx.send(0.04, P.zeros()) is False
    assert tx.send_errors == 2 and tx.last_error


@pytest.mark.parametrize("text,expected", [("127.0.0.1:9000", ("127.0.0.1", 9000)), ("localhost", ("localhost", 39539)),
                                           ("[::1]:39540", ("::1", 39540))])
def test_host_port(text, expected):
    assert parse_host_port(text) == expected


@pytest.mark.parametrize("text", ["host:port", "host:0", "host:70000", ":39539"])
def test_bad_host_port_is_one_line(text):
    with pytest.raises(StreamfaceError, match="--vmc"):
        VmcSender(text)


def test_head_bone_from_a_rotation():
    assert head_bone() == (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    a = 0.3                                      # a turn about y (the head turning) in streamface's frame
    r = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    q = quaternion_xyzw(r)
    assert q == pytest.approx([0, np.sin(a / 2), 0, np.cos(a / 2)])
    assert head_bone(r)[3:] == pytest.approx((0, -np.sin(a / 2), 0, np.cos(a / 2)))   # mirrored x: the turn reverses


def test_osc_encoding_matches_python_osc():
    from pythonosc.osc_message_builder import OscMessageBuilder

    b = OscMessageBuilder("/VMC/Ext/Blend/Val")
    b.add_arg("Joy", "s")
    b.add_arg(0.25, "f")
    assert message("/VMC/Ext/Blend/Val", "Joy", 0.25) == b.build().dgram
    decoded = osc_bundle.OscBundle(bundle([message("/a", 1), message("/b")]))
    assert [m.address for m in decoded] == ["/a", "/b"]
    with pytest.raises(TypeError):
        message("/a", True)


def test_a_turned_head_reaches_the_receiver_as_the_head_bone():
    from streamface.io.vmc import send_result
    from streamface.pipeline.retargeter import FrameResult
    from streamface.solve.pose import rotation_from_euler

    rx = Receiver()
    try:
        with VmcSender(rx.address) as tx:
            for yaw in (0.0, 20.0):
                pose = np.array([yaw, -5.0, 3.0, 0.0, 0.0, 1.0])
                result = FrameResult(0, 0.0, True, P.zeros(), np.full(2, np.nan), np.zeros(2, bool), None,
                                     None, pose=pose)
                assert send_result(tx, result)
        still, turned = rx.bundles(2)
    finally:
        rx.close()
    head = [m for m in turned if m.address == "/VMC/Ext/Bone/Pos"][0].params[1:]
    assert head[3:] == pytest.approx(head_bone(rotation_from_euler(20.0, -5.0, 3.0))[3:], abs=1e-6)
    assert abs(head[4]) == pytest.approx(np.sin(np.radians(10)), abs=0.01)   # about half the yaw's angle
    still_head = [m for m in still if m.address == "/VMC/Ext/Bone/Pos"][0].params[1:]
    assert abs(still_head[4]) < 0.01                                          # no yaw: hardly any y turn
