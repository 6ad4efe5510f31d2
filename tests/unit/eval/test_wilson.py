"""The Wilson score interval: its closed form at k = 0, a textbook value, its symmetry, no data."""

import pytest

from grasp_gym.eval.wilson import Z_95, wilson_interval


def test_wilson_interval():
    n = 16
    assert wilson_interval(0, n) == pytest.approx((0.0, Z_95**2 / (n + Z_95**2)))  # closed form at k = 0
    assert wilson_interval(8, 10) == pytest.approx((0.4902, 0.9433), abs=1e-4)  # textbook value
    lo, hi = wilson_interval(3, 20)
    assert wilson_interval(17, 20) == pytest.approx((1 - hi, 1 - lo))  # symmetric in k <-> n - k
    assert wilson_interval(0, 0) == (0.0, 1.0)
