"""The intervals every experiment reports, from :mod:`scipy.stats` (one place, one method).

- the mean of per-episode values (a final error, a distance, a time, a count of pushes: all
  non-negative): the bias-corrected and accelerated bootstrap, ``scipy.stats.bootstrap``
  (``BCa``), seeded. Its bounds are quantiles of resampled means, so they never leave the range
  of the values, and an interval of a distance never goes below 0 (a Student-t interval of
  skewed errors does);
- a success rate: Wilson score interval, ``scipy.stats.binomtest(k, n).proportion_ci``.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
from scipy import stats as _st

CONFIDENCE = 0.95  # [-] level of every reported interval
RESAMPLES = 9999  # bootstrap resamples of a mean's interval (scipy's default)
SEED = 0  # seed of every mean's bootstrap: the same values give the same interval, bit for bit
MEAN_INTERVAL = "bootstrap BCa"  # how the interval of a mean is made, as the documents name it


def mean_ci(values: Sequence[float] | np.ndarray) -> tuple[float, float, float]:
    """(mean, lo, hi): the mean and its ``CONFIDENCE`` bootstrap interval (``BCa``; the
    percentile interval where BCa is undefined, e.g. two values), within [min, max] of values.

    With fewer than two values, or values that are all equal (a sensorless plan makes the same
    pushes for every seed), the interval is the mean itself: there is nothing to resample.
    """
    v = np.asarray(values, dtype=float)
    mean = float(v.mean())
    if len(v) < 2 or np.all(v == v[0]):
        return mean, mean, mean
    lo, hi = np.nan, np.nan
    for method in ("BCa", "percentile"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # BCa's degenerate-data warning: the fallback
            ci = _st.bootstrap(
                (v,),
                np.mean,
                confidence_level=CONFIDENCE,
                n_resamples=RESAMPLES,
                method=method,
                rng=np.random.default_rng(SEED),
            ).confidence_interval
        lo, hi = float(ci.low), float(ci.high)
        if np.isfinite(lo) and np.isfinite(hi):
            break
    return mean, lo, hi


def proportion_ci(successes: Sequence[bool | float] | np.ndarray) -> tuple[float, float, float]:
    """(rate, lo, hi): the success rate of 0/1 outcomes and its ``CONFIDENCE`` Wilson interval."""
    s = np.asarray(successes, dtype=float)
    k, n = int(s.sum()), len(s)
    if n == 0 or not np.all((s == 0) | (s == 1)):
        raise ValueError(f"successes must be a non-empty sequence of 0/1, got {s.tolist()}")
    ci = _st.binomtest(k, n).proportion_ci(CONFIDENCE, method="wilson")
    return k / n, float(ci.low), float(ci.high)
