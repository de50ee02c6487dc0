"""The eyes' open levels (`vision/eye_levels.py`)."""
import math
import warnings

from streamface.vision.eye_levels import LEVEL_FRAMES, OpenLevel


def test_a_level_before_any_value_is_nan_without_a_warning():
    # the lids of a first frame (a photo target's only one) ask for the open gap before
    # the levels have learned: NaN, and no "Mean of empty slice" printed to the user
    level = OpenLevel()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert math.isnan(level.value())
    level.update(4.0, True)
    assert level.value() == 4.0
    for _ in range(LEVEL_FRAMES - 1):          # the first LEVEL_FRAMES values: their median
        level.update(10.0, True)
    assert level.level == 10.0
