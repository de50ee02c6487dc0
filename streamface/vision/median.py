"""The median of a handful of finite numbers, as NumPy's `np.median` gives it, at a
tenth of its cost (np.median spends about 10 us on its bookkeeping; the tracker asks
for several small medians a frame)."""
from __future__ import annotations


def median_of(values) -> float:
    """The median of `values` (a non-empty sequence or 1-D array of finite numbers):
    the middle value, or the mean of the two middle values, exactly as `np.median`.

    Parameters
    ----------
    values : sequence of float, or ndarray of shape (n,)
        n >= 1, no NaN (`np.median` would return NaN; this does not check).

    Returns
    -------
    float
    """
    s = sorted(values)
    h = len(s) // 2
    return float(s[h]) if len(s) % 2 else float((s[h - 1] + s[h]) / 2)
