"""studies/world_ensemble/study.py: the summary and page of the solver study, and its errors (the
study itself identifies a calibration per world: ~1 minute a world, not a default test)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from studies.world_ensemble import study as we

ROOT = Path(__file__).resolve().parents[1]


def _doc(medians: dict[int, float]) -> dict:
    rows = [
        {
            "iterations": n,
            "calibration_seed": 0,
            "shipped": n == 5,
            "calibration_s": 1.0,
            "policies": {"robust": {"0": [m - 0.001, m, m + 0.001]}},
        }
        for n, m in medians.items()
    ]
    return {
        "command": we.COMMAND,
        "policies": ["robust"],
        "iterations": list(medians),
        "calibration_seeds": [],
        "seed_starts": [0],
        "episodes": 3,
        "shipped_iterations": 5,
        "worlds": rows,
        "summary": we.summarize(rows, ["robust"], [0]),
    }


def test_summary_spans_the_worlds_medians():
    doc = _doc({4: 0.03, 5: 0.02, 6: 0.05})
    q = doc["summary"]["robust"]["0"]
    assert q["world_medians_m"] == pytest.approx([0.03, 0.02, 0.05])
    assert (q["min_m"], q["median_m"], q["max_m"]) == pytest.approx((0.02, 0.03, 0.05))
    # one world's three episodes are 2 mm apart: its median's interval is no wider
    assert 0 < q["seed_interval_width_max_m"] <= 0.002 + 1e-12


def test_page_marks_the_shipped_world_and_lists_every_world():
    page = we.markdown(_doc({4: 0.03, 5: 0.02, 6: 0.05}))
    assert "| **5** | **0.020 / 0.021** |" in page
    assert "| 4 | 0.030 / 0.031 |" in page
    assert "| robust | 0-2 | 0.020 | 0.030 | 0.050 |" in page


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"iterations": [0]}, "iterations"),
        ({"iterations": [2.5]}, "iterations"),
        ({"calibration_seeds": [-1]}, "calibration seeds"),
        ({"policies": ["nope"]}, "nope"),
    ],
)
def test_bad_input_is_a_value_error(kwargs, match, tmp_path):
    with pytest.raises(ValueError, match=match):
        we.ensemble(**kwargs, cache=tmp_path, progress=False)


@pytest.mark.parametrize(
    "stem", ["world_ensemble", "world_ensemble_median", "world_ensemble_tuned"]
)
def test_committed_page_renders_from_its_json(stem):
    doc = json.loads((ROOT / f"studies/world_ensemble/{stem}.json").read_text())
    assert (ROOT / f"studies/world_ensemble/{stem}.md").read_text() == we.markdown(doc)
    assert doc["shipped_iterations"] == we.C.SOLVER_ITERATIONS
    assert len([r for r in doc["worlds"] if r["shipped"]]) == 1


def _shipped_row(stem: str) -> tuple[list[float], dict]:
    """robust's tuning-seed final errors in the shipped world of
    studies/world_ensemble/STEM.json, and studies/tune_robust/tuning.json."""
    doc = json.loads((ROOT / f"studies/world_ensemble/{stem}.json").read_text())
    (shipped,) = [r for r in doc["worlds"] if r["shipped"]]
    tuning = json.loads((ROOT / "studies/tune_robust/tuning.json").read_text())
    return shipped["policies"]["robust"]["0"], tuning


def _nominal(tuning: dict, name: str, n: int) -> list[float]:
    """The first ``n`` nominal-world final errors of tuning candidate ``name``."""
    cand = next(r for r in tuning["candidates"] if r["name"] == name)
    return cand["cells"]["nominal"]["final_errors_m"][:n]


def test_the_median_end_ensemble_is_of_robust_before_its_tuning():
    """world_ensemble_median.json is of robust with its last push on the median and the
    settings before studies.tune_robust (world_ensemble.json is of the planner before that,
    with the mean): its shipped world's tuning-seed row is the tuning's "shipped" candidate on
    the same seeds, in the same world (its calibration identified again by the study: equal to
    4.4e-13 m, measured, not bit for bit; another calibration seed moves episodes by
    millimetres)."""
    row, tuning = _shipped_row("world_ensemble_median")
    assert tuning["seeds"][0] == 0  # the tuning's episodes start at seed 0, as the row's
    assert np.allclose(row, _nominal(tuning, "shipped", len(row)), rtol=0, atol=1e-9)


def test_the_tuned_ensemble_is_of_robust_as_shipped():
    """world_ensemble_tuned.json is of robust with the settings studies.tune_robust picked
    (the registry's): its shipped world's tuning-seed row is the picked candidate's nominal
    cell on the same seeds, in the same world."""
    row, tuning = _shipped_row("world_ensemble_tuned")
    assert np.allclose(row, _nominal(tuning, tuning["picked"], len(row)), rtol=0, atol=1e-9)
    assert not np.allclose(row, _nominal(tuning, "shipped", len(row)))


def test_each_world_is_evaluated_with_its_own_calibration(monkeypatch, tmp_path):
    """The shipped world's other calibration seeds share its key: the models this process
    holds of the first must be forgotten before the workers fork (they once were not, and the
    three seeds' rows came out bit-identical to the shipped one's)."""
    from calibrate import task_models
    from experiments import evaluation

    events = []
    sentinel = object()

    class Env:
        def close(self):
            pass

    def fake_report(shape, *, seed, world):
        task_models._TASKS["held"] = sentinel  # what an evaluation of the last world left
        # and the planner an in-process (one worker) evaluation keeps (it once was kept, and
        # with --workers 1 the other seeds' rows came out bit-identical to the first's)
        evaluation._CACHE[("robust", "held")] = (Env(), sentinel)
        return (seed, world.iterations)

    def fake_evaluate(name, spec, overrides, **kw):
        held = "held" in task_models._TASKS or ("robust", "held") in evaluation._CACHE
        events.append((held, overrides["solver_iterations"]))
        return {"episodes": [{"final_error_m": 0.01}] * kw["episodes"]}

    monkeypatch.setattr(we, "calibration_report", fake_report)
    monkeypatch.setattr(we, "save_report", lambda report, folder: [])
    monkeypatch.setattr(we, "evaluate_spec", fake_evaluate)
    doc = we.ensemble(
        ["robust"], [5], [0, 1], episodes=2, seed_starts=[0], cache=tmp_path, progress=False
    )
    assert [(r["iterations"], r["calibration_seed"]) for r in doc["worlds"]] == [(5, 0), (5, 1)]
    assert events == [(False, 5), (False, 5)]
