"""The sim-to-sim transfer table (experiments.report.physics): from a small synthetic
``compare`` document, one row per policy x task, the medians, p90s and ratios of its episodes,
and the reading's verdicts."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from compare_rows import compare_row

from experiments.report import physics

NAMES = ["transfer/default", "transfer/triangle"]  # one result per task, as in the manifest


def _command(name: str) -> str:
    return f"sensorless-push compare --tasks {name.split('/')[1]} --physics pymunk,quasistatic"


def _row(task: str, agent: str, world: str, finals: list[float], seed: int = 1000) -> dict:
    return compare_row(task, agent, world, finals, seed)


#: (agent, task) -> (pymunk finals, quasistatic finals); `learned` only on the default task
CELLS = {
    ("robust", "default"): ([0.01, 0.02, 0.03, 0.04, 0.05], [0.01, 0.02, 0.03, 0.04, 0.06]),
    ("robust", "triangle"): ([0.02] * 5, [0.5] * 5),
    ("particles", "default"): ([0.01] * 5, [0.03] * 5),
    ("analytic", "default"): ([0.6] * 5, [0.9] * 5),
    ("analytic", "triangle"): ([0.7] * 5, [0.1] * 5),
    ("learned", "default"): ([0.04] * 5, [0.05] * 5),
}


class _Results:
    """The two methods of :class:`experiments.report.tables.Results` the renderer uses: each
    ``transfer/<task>`` result holds the rows of its task."""

    def __init__(self, rows: list[dict[str, Any]]) -> None:
        self.rows = rows

    def record(self, name: str) -> dict[str, Any]:
        assert name in NAMES
        task = name.split("/")[1]
        rows = [r for r in self.rows if r["task"] == task]
        return {"command": _command(name), "output": {"rows": rows}}

    def output(self, name: str) -> dict[str, Any]:
        return self.record(name)["output"]


def _rows(cells: dict = CELLS) -> list[dict[str, Any]]:
    return [
        _row(task, agent, world, finals)
        for (agent, task), pair in cells.items()
        for world, finals in zip(physics.PHYSICS, pair, strict=True)
    ]


def _table_rows(text: str) -> list[list[str]]:
    lines = [ln for ln in text.splitlines() if ln.startswith("| ")][1:]  # without the header
    return [[c.strip() for c in ln.strip("|").split("|")] for ln in lines]


def test_one_row_per_policy_and_task_with_its_numbers() -> None:
    text = physics.transfer_table(_Results(_rows()), NAMES)
    rows = _table_rows(text)
    assert [(r[0], r[1]) for r in rows] == [(f"`{a}`", t) for a, t in CELLS]
    by = {(r[0].strip("`"), r[1]): r for r in rows}
    for (agent, task), (a, b) in CELLS.items():
        row = by[(agent, task)]
        assert row[2] == f"{np.median(a):.3f} / {np.percentile(a, 90):.3f}"
        assert row[3] == f"{np.median(b):.3f} / {np.percentile(b, 90):.3f}"
        assert row[6] == f"{np.median(b) / np.median(a):.1f}x"
    assert all(f"- `{_command(n)}`" in text for n in NAMES)
    assert "seeds 1000-1004, the reporting seeds" in text


def test_a_dropped_cell_shows_as_a_dash_not_a_missing_row() -> None:
    rows = [r for r in _rows() if not (r["agent"] == "robust" and r["physics"] == "quasistatic")]
    table = _table_rows(physics.transfer_table(_Results(rows), NAMES))
    assert len(table) == len(CELLS)
    robust = [r for r in table if r[0] == "`robust`"]
    assert all(r[3] == "–" and r[6] == "–" for r in robust)


def test_tuning_seeds_are_called_so() -> None:
    rows = [_row("default", "robust", w, [0.01, 0.02], seed=0) for w in physics.PHYSICS]
    assert "the tuning seeds" in physics.transfer_table(_Results(rows), NAMES)


def test_verdicts_sort_bound_degraded_transferring_and_failing_policies() -> None:
    v = physics.transfer_verdicts(_rows())
    assert v["bound"] == [("robust", "triangle")]
    assert v["degrades"] == [("particles", "default")]
    assert v["transfers"] == [("robust", "default"), ("learned", "default")]
    assert v["fails"] == [("analytic", "default"), ("analytic", "triangle")]
    reading = physics.transfer_reading(_Results(_rows()), NAMES)
    assert "`robust` (triangle)" in reading and "`analytic` (default, triangle)" in reading


def test_no_rows_is_a_clear_error() -> None:
    with pytest.raises(ValueError, match="no rows"):
        physics.transfer_table(_Results([]), NAMES)
