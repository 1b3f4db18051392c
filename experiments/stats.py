"""The intervals every experiment reports, from :mod:`scipy.stats` (one place, one method).

- the mean of per-episode values: Student-t interval, ``scipy.stats.t.interval`` with the
  standard error ``scipy.stats.sem`` (the normal approximation used before is too narrow for
  20-50 episodes: 1.96 against t = 2.09 at 20 and 2.01 at 50);
- a success rate: Wilson score interval, ``scipy.stats.binomtest(k, n).proportion_ci``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy import stats as _st

CONFIDENCE = 0.95  # [-] level of every reported interval
MEAN_INTERVAL = "Student t"  # how the interval of a mean is made, as the documents name it


def mean_ci(values: Sequence[float] | np.ndarray) -> tuple[float, float, float]:
    """(mean, lo, hi): the mean and its ``CONFIDENCE`` Student-t interval.

    With fewer than two values, or values that are all equal (a sensorless plan makes the same
    pushes for every seed), the interval is the mean itself: scipy returns nan for a zero
    standard error.
    """
    v = np.asarray(values, dtype=float)
    mean = float(v.mean())
    sem = float(_st.sem(v)) if len(v) > 1 else 0.0
    if sem == 0.0:
        return mean, mean, mean
    lo, hi = _st.t.interval(CONFIDENCE, len(v) - 1, loc=mean, scale=sem)
    return mean, float(lo), float(hi)


def proportion_ci(successes: Sequence[bool | float] | np.ndarray) -> tuple[float, float, float]:
    """(rate, lo, hi): the success rate of 0/1 outcomes and its ``CONFIDENCE`` Wilson interval."""
    s = np.asarray(successes, dtype=float)
    k, n = int(s.sum()), len(s)
    if n == 0 or not np.all((s == 0) | (s == 1)):
        raise ValueError(f"successes must be a non-empty sequence of 0/1, got {s.tolist()}")
    ci = _st.binomtest(k, n).proportion_ci(CONFIDENCE, method="wilson")
    return k / n, float(ci.low), float(ci.high)
