"""Exact (Clopper-Pearson) intervals for a measured rate, and the normal law's tail.

Stdlib only, like the rest of the grader (no SciPy on a bare Debian or Gradescope image):
the interval's ends are found by bisection on the exact binomial tail, which math.comb
gives for the few hundred to few thousand trials a study runs.
"""
from __future__ import annotations

import math


def _binomial_cdf(k: int, n: int, p: float) -> float:
    return sum(math.comb(n, i) * p ** i * (1 - p) ** (n - i) for i in range(k + 1))


def _bisect(f, low=0.0, high=1.0, steps=60) -> float:
    for _ in range(steps):
        middle = (low + high) / 2
        low, high = (middle, high) if f(middle) else (low, middle)
    return (low + high) / 2


def clopper_pearson(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """The exact two-sided interval for a binomial rate; (0, 1) when nothing was tried."""
    if trials == 0:
        return 0.0, 1.0
    alpha = 1 - confidence
    low = 0.0 if successes == 0 else _bisect(lambda p: 1 - _binomial_cdf(successes - 1, trials, p) < alpha / 2)
    high = 1.0 if successes == trials else _bisect(lambda p: _binomial_cdf(successes, trials, p) > alpha / 2)
    return low, high


def normal_two_sided_tail(z: float) -> float:
    """P(|Z| > z) for a standard normal Z."""
    return math.erfc(z / math.sqrt(2))
