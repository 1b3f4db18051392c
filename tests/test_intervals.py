"""Every interval of a non-negative quantity (a final error, a lateral error, a count of pushes,
a time) stays within [0, inf): each function that makes one, on a skewed sample whose
Student-t interval goes below 0, and the report's tables on a record that stored such a
t-interval."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from scipy import stats

from experiments import arena_stats, compare, robustness
from experiments.report import robustness as robustness_report
from experiments.report.tables import compare_cells, final_error_cells
from experiments.reproduce.report import stat
from experiments.stats import CONFIDENCE, mean_ci

# Final errors [m] as a sensorless planner leaves them: most episodes end near the goal, two
# far off. Their Student-t interval reaches below 0 m (asserted below), a bootstrap cannot.
SKEWED = [0.01] * 18 + [0.9, 4.0]


def t_interval(values: list[float]) -> tuple[float, float]:
    """The Student-t interval of the mean, the one these functions must not use."""
    v = np.asarray(values, dtype=float)
    half = stats.t.ppf(0.5 + CONFIDENCE / 2, len(v) - 1) * stats.sem(v)
    return float(v.mean() - half), float(v.mean() + half)


def test_the_sample_is_one_a_t_interval_gets_wrong():
    lo, _ = t_interval(SKEWED)
    assert lo < -0.05


def _mean_ci(v: list[float]) -> tuple[float, float]:
    return mean_ci(v)[1:]


def _compare(v: list[float]) -> tuple[float, float]:
    cell = compare.interval(v)
    return cell["lo"], cell["hi"]


def _robustness(v: list[float]) -> tuple[float, float]:
    lo, hi = robustness.cell_summary(v)["final_error_ci95_m"]
    return lo, hi


def _reproduction(v: list[float]) -> tuple[float, float]:
    lo, hi = stat(v)["ci95"]
    return lo, hi


def _iqm(v: list[float]) -> tuple[float, float]:
    cell = arena_stats.iqm(v, reps=500)
    return cell["lo"], cell["hi"]


def _report_compare(v: list[float]) -> tuple[float, float]:
    per = {k: v for k in ("final_error_m", "mean_lateral_error_m", "max_lateral_error_m")}
    cell = compare_cells({"per_episode": {**per, "pushes": [10] * len(v)}})["final_error_m"]
    return cell["lo"], cell["hi"]


def _report_robustness(v: list[float]) -> tuple[float, float]:
    lo, hi = final_error_cells(v)["final_error_ci95_m"]
    return lo, hi


INTERVALS: dict[str, Callable[[list[float]], tuple[float, float]]] = {
    "stats.mean_ci": _mean_ci,
    "compare.interval": _compare,
    "robustness.cell_summary": _robustness,
    "reproduce.report.stat": _reproduction,
    "arena_stats.iqm": _iqm,
    "report.tables.compare_cells": _report_compare,
    "report.tables.final_error_cells": _report_robustness,
}


@pytest.mark.parametrize("name", INTERVALS)
def test_each_interval_of_a_distance_stays_non_negative(name):
    lo, hi = INTERVALS[name](SKEWED)
    assert 0.0 <= lo <= hi <= max(SKEWED), (name, lo, hi)


def test_the_robustness_table_recomputes_a_stored_t_interval():
    """A record made before the bootstrap stored a t-interval; the table prints a bootstrap."""
    lo, hi = t_interval(SKEWED)
    row = {
        "policy": "analytic",
        "preset": "nominal",
        "pushes_mean": 10.0,
        "episodes": [{"final_error_m": e} for e in SKEWED],
        "summary": {
            "final_error_median_m": float(np.median(SKEWED)),
            "final_error_p90_m": float(np.percentile(SKEWED, 90)),
            "final_error_mean_m": float(np.mean(SKEWED)),
            "final_error_ci95_m": [lo, hi],
            "success_rate": 0.9,
            "success_ci95": [0.7, 1.0],
        },
    }
    text = robustness_report.full_table({"rows": [row], "success_m": 0.05})
    _, blo, bhi = mean_ci(SKEWED)
    assert f"[{blo:.3f}, {bhi:.3f}]" in text
    assert f"{lo:.3f}" not in text and "[-" not in text
