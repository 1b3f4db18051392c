"""experiments.stats (the one place intervals are made) and the success threshold."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from experiments import compare, evaluation
from experiments.stats import mean_ci, proportion_ci


def test_mean_interval_is_scipys_seeded_bootstrap():
    values = [1.0, 2.0, 3.0, 6.0]
    ci = stats.bootstrap(
        (np.array(values),), np.mean, method="BCa", rng=np.random.default_rng(0)
    ).confidence_interval
    assert mean_ci(values) == (3.0, ci.low, ci.high)
    assert mean_ci(values) == mean_ci(values)  # seeded: the same interval every time


# Final errors [m] as a sensorless planner leaves them: most episodes end near the goal, one
# far off; a Student-t interval of their mean reaches below 0 m (lo = -0.21 m).
SKEWED = [0.01] * 19 + [4.0]


@pytest.mark.parametrize("values", [SKEWED, [0.0, 0.0, 0.0, 2.5], [0.02, 3.9]])
def test_the_interval_of_a_distance_never_goes_below_zero(values):
    mean, lo, hi = mean_ci(values)
    assert min(values) <= lo <= mean <= hi <= max(values)
    assert lo >= 0.0


def test_mean_interval_of_constant_or_single_values_is_the_mean():
    assert mean_ci([23.0] * 20) == (23.0, 23.0, 23.0)  # scipy alone would give nan
    assert mean_ci([0.5]) == (0.5, 0.5, 0.5)


@pytest.mark.parametrize(
    ("k", "n", "lo", "hi"),
    [(3, 20, 0.05236874589621662, 0.3604188647407569), (0, 20, 0.0, 0.16112515805281935)],
)
def test_success_rate_interval_is_wilson(k, n, lo, hi):
    z = 1.959963984540054
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    rate, a, b = proportion_ci([1.0] * k + [0.0] * (n - k))
    assert rate == p
    assert a == pytest.approx(max(centre - half, 0.0), abs=1e-12) == pytest.approx(lo, abs=1e-12)
    assert b == pytest.approx(centre + half, abs=1e-12) == pytest.approx(hi, abs=1e-12)


def test_success_rate_rejects_non_binary_outcomes():
    with pytest.raises(ValueError, match="0/1"):
        proportion_ci([0.5, 1.0])
    with pytest.raises(ValueError, match="0/1"):
        proportion_ci([])


def _result(final_error_m: float, seed: int = 0) -> evaluation.EpisodeResult:
    empty = np.zeros((0, 3))
    return evaluation.EpisodeResult(
        seed=seed,
        pushes=10,
        final_error_m=final_error_m,
        mean_lateral_error_m=0.0,
        max_lateral_error_m=0.0,
        terminated=True,
        wall_s=0.0,
        decision_s=0.0,
        overlaps=0,
        misses=0,
        unreachable=0,
        true_poses=empty,
        belief_poses=empty,
        contacts=empty[:, :2],
    )


def test_one_success_threshold_in_summaries_and_comparison_cells():
    at, above = evaluation.SUCCESS_M, math.nextafter(evaluation.SUCCESS_M, 1.0)
    summary = evaluation.summarize([_result(at, 0), _result(above, 1)])
    assert summary["success_rate"] == 0.5
    assert compare.SUCCESS_M is evaluation.SUCCESS_M
    lo, hi = summary["final_error_ci95_m"]
    assert (lo, hi) == mean_ci([at, above])[1:]
