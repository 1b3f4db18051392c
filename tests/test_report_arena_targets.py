"""docs/learned.md's target table on synthetic arena records: the best pure learned agent per
world against robust, the hybrid never counted as pure, the closed loop against its bound."""

from __future__ import annotations

import json
from pathlib import Path

from experiments.report import manifest
from experiments.report.arena import ARENA
from experiments.report.arena_targets import HYBRID, targets_section
from experiments.report.tables import Results
from experiments.targets import BUDGET_TARGETS

SEEDS = [1000, 1019]


def _row(agent: str, observation: str, world: str, iqm: float, errors=None, seeds=0) -> dict:
    return {
        "agent": agent,
        "observation": observation,
        "randomize": world,
        "seeds": SEEDS,
        "training_runs": [{"training_seed": s} for s in range(seeds)],
        "iqm": {"final_error_m": {"point": iqm, "lo": iqm, "hi": iqm}},
        "per_episode": {"final_error_m": errors if errors is not None else [iqm] * 20},
    }


def _arena(root: Path, rows: list[dict]) -> Results:
    path = root / manifest.get(ARENA).path
    path.parent.mkdir(parents=True, exist_ok=True)
    record = {"command": manifest.get(ARENA).command, "version": "0", "commit": "0" * 40}
    path.write_text(json.dumps({**record, "date": "", "output": {"rows": rows}}))
    return Results(root)


def _cells(text: str, target: str) -> list[str]:
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if cells[0] == target:
            return cells
    raise AssertionError(f"no row {target!r} in\n{text}")


def test_each_target_is_judged_on_its_best_agent(tmp_path):
    ratio = BUDGET_TARGETS["sensorless_ratio"]
    bound = BUDGET_TARGETS["closed_loop_iqm_m"]
    rows = [
        _row("robust", "belief", "nominal", 0.010),
        _row("robust", "belief", "all", 0.020),
        _row("robust", "true", "nominal", 0.004),
        _row("a", "belief", "nominal", 0.010 * (ratio - 0.05), seeds=3),  # within the ratio
        _row("b", "belief", "nominal", 0.5, seeds=3),
        _row("a", "belief", "all", 0.020 * (ratio + 0.5), seeds=3),  # beyond it
        _row(HYBRID, "belief", "all", 0.001, seeds=3),  # the best, but not a pure agent
        _row("a", "true", "nominal", bound * 1.5, seeds=3),
        _row("c", "true", "nominal", bound * 0.9, seeds=3),
    ]
    text = targets_section(_arena(tmp_path, rows))
    assert "seeds 1000-1019 (the reporting seeds" in text
    nominal, world_all = _cells(text, "sensorless, nominal"), _cells(text, "sensorless, all")
    assert nominal[2] == "`a`" and nominal[-1] == "met"
    assert world_all[2] == "`a`" and world_all[-1] == "**missed**"
    closed = _cells(text, "true pose, nominal")
    assert closed[2] == "`c`" and closed[-1] == "met"


def test_the_hybrid_needs_its_iqm_and_its_tail(tmp_path):
    hyb = BUDGET_TARGETS["hybrid_ratio_all"]
    robust_errors = [0.02] * 18 + [0.05, 0.05]
    base = [
        _row("robust", "belief", "nominal", 0.010),
        _row("robust", "belief", "all", 0.020, robust_errors),
        _row("robust", "true", "nominal", 0.004),
    ]
    low = 0.020 * hyb * 0.9
    fat_tail = [low] * 16 + [0.3] * 4  # its IQM meets the ratio, its p90 does not
    text = targets_section(
        _arena(tmp_path, [*base, _row(HYBRID, "belief", "all", low, fat_tail, 3)])
    )
    assert _cells(text, "hybrid, all")[-1] == "**missed**"
    thin = [low] * 20
    text = targets_section(_arena(tmp_path, [*base, _row(HYBRID, "belief", "all", low, thin, 3)]))
    assert _cells(text, "hybrid, all")[-1] == "met"
    text = targets_section(_arena(tmp_path, base))
    assert _cells(text, "hybrid, all")[-1] == "not measured"
