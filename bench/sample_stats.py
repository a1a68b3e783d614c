"""Sample statistics for the benchmark scripts, with the project's one percentile rule (the same as
common/include/wsr/core/statistics.hpp): sort the n values, take the fractional rank h = q * (n - 1)
and interpolate linearly between the order statistics at floor(h) and floor(h) + 1 (numpy's default).

>>> percentile([3, 1, 4, 1, 5], 0.9)   # sorted 1 1 3 4 5, h = 3.6: 4 + 0.6 * (5 - 4)
4.6
>>> percentile([40, 10, 30, 20], 0.1)  # sorted 10 20 30 40, h = 0.3: 10 + 0.3 * 10
13.0
>>> median([40, 10, 30, 20])           # h = 1.5: the mean of the two middle values
25.0
>>> median([3, 1, 4, 1, 5]), percentile([7], 0.37), percentile([2, 8], 1.5), median([])
(3, 7, 8, None)
"""
import math


def percentile(values, q):
    """Percentile q in [0, 1] (clamped) of 'values' by linear interpolation; None when empty."""
    v = sorted(values)
    if not v:
        return None
    h = min(max(q, 0.0), 1.0) * (len(v) - 1)
    lo = math.floor(h)
    hi = min(len(v) - 1, lo + 1)
    return v[lo] + (h - lo) * (v[hi] - v[lo]) if h > lo else v[lo]


def median(values):
    return percentile(values, 0.5)
