import numpy as np

from streamface.temporal.blink import BlinkTracker


def test_blinks_and_winks_with_hysteresis():
    bt = BlinkTracker()
    t = np.arange(200) / 25
    ear = np.full((200, 2), 0.28) + np.random.default_rng(0).normal(0, 0.005, (200, 2))
    ear[80:86, :] = 0.06            # a blink of both eyes
    ear[140:146, 0] = 0.07          # a wink of the right eye
    out = [bt.update(e, ti) for e, ti in zip(ear, t)]
    closure = np.array([o[0] for o in out])
    blinking = np.array([o[1] for o in out])
    assert blinking[81:86].all() and not blinking[60:79].any() and not blinking[90:139].any()
    assert (closure[81:86] > 0.9).all() and (closure[60:79] < 0.2).all()
    assert blinking[141:146, 0].all() and not blinking[141:146, 1].any()
    assert abs(bt.eyes[0].baseline - 0.28) < 0.02                # the baseline did not follow the blinks


def test_baseline_adapts_to_the_person_and_nan_keeps_state():
    bt = BlinkTracker()
    for k in range(300):
        bt.update(np.array([0.2, 0.2]), k / 25)
    assert abs(bt.eyes[0].baseline - 0.2) < 1e-6
    c, b = bt.update(np.array([np.nan, 0.2]), 12.1)
    assert c[0] == 0.0 and not b[0]
