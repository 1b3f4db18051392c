"""`sensorless-push reproduce`: plan, determinism, tables, figures and the quick run."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
import pytest

from experiments import reproduce as R
from experiments.reproduce import document, figures, plan, report, run
from push_env.mechanics.paths import make_path


@pytest.fixture(autouse=True)
def _agg_backend() -> None:
    matplotlib.use("Agg")


def _finite_numbers(obj: Any) -> list[float]:
    """Every number in a JSON document."""
    if isinstance(obj, dict):
        return [x for v in obj.values() for x in _finite_numbers(v)]
    if isinstance(obj, list):
        return [x for v in obj for x in _finite_numbers(v)]
    if isinstance(obj, bool) or not isinstance(obj, int | float):
        return []
    return [float(obj)]


def _fake_outcome(spec: plan.EpisodeSpec) -> run.Outcome:
    """A plausible episode without physics: a few poses along the S-curve."""
    rng = np.random.default_rng([spec.seed, len(spec.task_json)])
    path = make_path("s_curve")
    s = np.linspace(0, path.length, 5)
    xy = path.point_at(s) + rng.normal(scale=0.05, size=(5, 2))
    true = np.column_stack([xy, rng.normal(scale=0.1, size=5)])
    return run.Outcome(
        seed=spec.seed,
        pushes=4 + spec.seed,
        final_error_m=float(rng.uniform(0.1, 1.0)),
        terminated=True,
        progress_m=float(rng.uniform(3, 4)),
        belief_progress_m=4.0,
        mean_lateral_error_m=0.1,
        transit_contacts=int(rng.integers(0, 2)),
        misses=0,
        wall_s=0.01,
        true_poses=true,
        belief_poses=np.column_stack([path.point_at(s), np.zeros(5)]),
        contacts=xy[1:] - 0.35,
    )


def test_paper_counts_map_by_rank_to_a_constant_pushed_distance():
    pushed = [pushes * step for step, (_, pushes) in plan.PAPER_FIG7.items()]
    assert max(pushed) - min(pushed) < 0.2  # 16.3 to 16.4 m
    assert plan.PAPER_FIG7[0.18] == ("7c", 91)
    assert sorted(plan.PAPER_FIG7) == sorted(plan.STEP_SIZES)


def test_plan_shares_seeds_between_planners_and_runs_equal_tasks_once():
    groups = plan.Plan(episodes=3, seed=5, quick=True).groups()
    assert [s.seed for s in groups["step/0.18/paper"]] == [5, 6, 7]
    assert [s.seed for s in groups["step/0.18/limit_surface"]] == [5, 6, 7]
    assert groups["transit/teleport/paper"] == groups["step/0.18/paper"]
    assert groups["object/box/paper"] == groups["step/0.2/paper"]
    assert groups[f"margin/{plan.MARGINS[1]}/paper"] == groups["transit/unicycle/paper"]
    assert len(groups["literal/paper"]) == 1
    assert all(s.criterion == "path_distance" for s in groups["literal/limit_surface"])
    spec = groups["floor_patches/0.6/paper"][0]
    assert spec.env_kwargs["randomize"] == {"floor_patches": [plan.PATCH_SIDE, 0.6]}
    assert spec.env_kwargs["belief_model"] == "paper"


def test_a_reused_env_gives_the_same_episode_as_a_fresh_one():
    spec = plan.EpisodeSpec.make(
        "paper", 0, plan.task(step_size=0.4, randomize={"contact_noise": 0.02})
    )
    run._CACHE.clear()
    fresh = run.run_spec(spec)
    run.run_spec(plan.EpisodeSpec.make("paper", 1, json.loads(spec.task_json)))
    again = run.run_spec(spec)
    assert fresh.same_as(again)


def test_workers_do_not_change_the_results():
    specs = [
        plan.EpisodeSpec.make(m, s, plan.task(step_size=0.4, randomize=r))
        for m in plan.PLANNERS
        for r in ({}, {"push_angle_noise": math.radians(3)})
        for s in (0, 1)
    ]
    serial = run.run_specs(specs, workers=1, progress=False)
    parallel = run.run_specs(specs, workers=2, progress=False)
    assert list(serial) == list(parallel) == specs
    assert all(serial[s].same_as(parallel[s]) for s in specs)
    # another seed or planner is another episode
    assert not serial[specs[0]].same_as(serial[specs[1]])


@pytest.mark.parametrize("a", plan.ASSUMPTIONS, ids=lambda a: a.name)
def test_the_nominal_point_of_each_sweep_is_the_default_task(a):
    default = run.run_spec(plan.EpisodeSpec.make("paper", 0, plan.task(step_size=0.4)))
    nominal = run.run_spec(
        plan.EpisodeSpec.make(
            "paper", 0, plan.task(step_size=0.4, randomize=a.randomize(a.nominal))
        )
    )
    assert a.nominal in a.values and a.nominal in a.quick
    assert nominal.same_as(default)


def test_stat_and_cell_format():
    st = report.stat([1.0, 2.0, 3.0])
    assert st["mean"] == 2.0 and st["n"] == 3
    lo, hi = st["ci95"]
    assert 1.0 <= lo < 2.0 < hi <= 3.0  # a bootstrap of the mean: within the values
    assert report.fmt(st, 2) == f"2.00 [{lo:.2f}, {hi:.2f}]"
    assert report.stat([0.5])["ci95"] == [0.5, 0.5]
    table = report.markdown_table(["a", "b"], [[1, 2], [3, 4]])
    assert table.splitlines() == ["| a | b |", "|---|---|", "| 1 | 2 |", "| 3 | 4 |"]


def test_tables_figures_and_document_from_tiny_inputs(tmp_path):
    p = plan.Plan(episodes=2, seed=0, quick=True)
    groups = p.groups()
    results = {s: _fake_outcome(s) for specs in groups.values() for s in specs}
    rep = report.build_report(p, groups, results)
    tabs = report.tables(rep)
    names = {"step_sweep", "literal_criterion", "objects", "transit", "safety_margin"}
    assert names | {"assumptions"} | {a.name for a in plan.ASSUMPTIONS} == set(tabs)
    assert len(tabs["step_sweep"].splitlines()) == 2 + len(plan.STEP_SIZES) * len(plan.PLANNERS)
    assert "163 (7d)" in tabs["step_sweep"] and "97 (8b)" in tabs["objects"]
    assert len(tabs["floor_friction"].splitlines()) == 2 + 3
    assert "0.35 (nominal)" in tabs["floor_friction"]
    names = figures.write_figures(tmp_path, p, groups, results, rep)
    assert len(names) == 4 + len(plan.ASSUMPTIONS)
    for name in names:
        assert (tmp_path / name).stat().st_size > 1000
    meta = {
        "command": "sensorless-push reproduce --quick",
        "wall_s": 1.0,
        "workers": 1,
        "machine": "test",
        "python": "3",
        "numpy": "2",
        "pymunk": "7",
        "episodes": 2,
        "seeds": p.seeds,
    }
    md = document.render({"meta": meta, **json.loads(json.dumps(rep))})
    assert "`sensorless-push reproduce --quick`" in md
    for name in names:
        assert f"({name})" in md
    assert all(math.isfinite(x) for x in _finite_numbers(json.loads(json.dumps(rep))))


def test_committed_results_md_is_rendered_from_committed_results_json():
    folder = Path(__file__).resolve().parents[1] / "docs" / "reproduction"
    rendered = R.render_file(folder / "results.json")
    assert rendered == (folder / "results.md").read_text()


def test_the_document_states_the_numbers_of_its_json():
    """The prose follows the data: change a measured number and the sentence changes."""
    folder = Path(__file__).resolve().parents[1] / "docs" / "reproduction"
    doc = json.loads((folder / "results.json").read_text())
    lit = doc["literal_criterion"]["planners"]["paper"]
    before = document.render(doc)
    assert f"advances only {lit['progress_m']['mean']:.2f} m and" in before
    lit["progress_m"]["mean"] = 1.234
    after = document.render(doc)
    assert "advances only 1.23 m and" in after and after != before


def test_cli_registers_reproduce():
    from sensorless_push.cli import build_parser
    from sensorless_push.commands import reproduce as command

    args = build_parser().parse_args(["reproduce", "--quick", "--out", "x", "--episodes", "2"])
    assert args.func is command.run
    assert (args.quick, args.out, args.episodes, args.seed) == (True, "x", 2, 0)


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="episodes"):
        R.reproduce("unused", episodes=0, echo=None)
    with pytest.raises(ValueError, match="workers"):
        R.reproduce("unused", workers=0, echo=None)


@pytest.mark.slow
def test_quick_run_writes_results_and_figures(tmp_path, capsys):
    # about 25 s on the 2-core dev machine with 2 workers
    from sensorless_push.cli import main

    out = tmp_path / "repro"
    assert main(["reproduce", "--quick", "--out", str(out), "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "## step_sweep" in printed and "## contact_friction" in printed
    doc = json.loads((out / "results.json").read_text())
    keys = {"meta", "step_sweep", "literal_criterion", "objects", "transit", "safety_margin"}
    from experiments.provenance import KEYS

    # + its provenance: the diff's hash only when the tree is dirty
    provenance = set(KEYS) - ({"diff_sha256"} if doc["dirty"] is False else set())
    assert keys | {"assumptions", "path_length_m"} | provenance == set(doc)
    assert isinstance(doc["dirty"], bool) and doc["commit"]
    assert set(doc["assumptions"]) == {a.name for a in plan.ASSUMPTIONS}
    assert doc["meta"]["quick"] is True and doc["meta"]["episodes"] == plan.DEFAULT_EPISODES[1]
    numbers = _finite_numbers(doc)
    assert numbers and all(math.isfinite(x) for x in numbers)
    for name in doc["meta"]["figures"]:
        assert (out / name).stat().st_size > 1000
    md = (out / "results.md").read_text()
    assert doc["meta"]["command"] in md
    row = doc["step_sweep"][1]
    assert row["step_size"] == 0.18 and row["paper_pushes"] == 91
    for m in plan.PLANNERS:
        g = row["planners"][m]
        assert 15 <= g["pushes"]["mean"] <= 40  # about path length / step, never max_pushes
        assert g["final_error_m"]["mean"] < 1.5
    lit = doc["literal_criterion"]["planners"]["paper"]
    assert lit["progress_m"]["mean"] < 2.0  # the literal criterion does not move the box along
