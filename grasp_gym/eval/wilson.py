"""The Wilson score interval of a binomial rate: plain Python, so torch-free code (the seed sweep's statistics)
uses the same interval as the evaluation's success rates."""

from __future__ import annotations

import math

Z_95 = 1.959963984540054  # standard normal quantile of 0.975


def wilson_interval(successes: int, n: int, z: float = Z_95) -> tuple[float, float]:
    """Wilson score interval of a binomial rate k/n; z = 1.96 gives 95 %.

    With p = k/n: center = (p + z^2/(2n)) / (1 + z^2/n),
    half = z / (1 + z^2/n) * sqrt(p(1-p)/n + z^2/(4n^2)), interval = [center - half, center + half].
    Unlike the normal approximation it stays inside [0, 1] and is not empty at p = 0 or 1. n = 0 gives (0, 1).
    """
    if n <= 0:
        return 0.0, 1.0
    p = successes / n
    denom = 1.0 + z * z / n
    center = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, center - half), min(1.0, center + half)
