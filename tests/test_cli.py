"""The ``sensorless-push`` command line: sub-commands, the evaluate JSON, missing extras,
custom shapes and paths as JSON."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import pytest

import push_env
from experiments.evaluation import METRICS
from sensorless_push import cli

ROOT = Path(__file__).resolve().parents[1]
SUBCOMMANDS = ("demo", "evaluate", "reproduce", "calibrate", "compare", "report", "robustness")
SUMMARY_KEYS = {
    *METRICS,
    "final_error_median_m",
    "final_error_p90_m",
    "final_error_ci95_m",
    "success_rate",
    "decision_ms",
}
RL_LINE = 'needs the rl extra: pip install -e ".[rl]"'


def test_the_parser_lists_every_subcommand():
    actions = [a for a in cli.build_parser()._actions if a.dest == "command"]
    assert tuple(actions[0].choices) == SUBCOMMANDS


@pytest.mark.parametrize("command", SUBCOMMANDS)
def test_every_subcommand_has_help(command, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main([command, "--help"])
    assert exc.value.code == 0
    assert f"usage: sensorless-push {command}" in capsys.readouterr().out


def test_python_dash_m_runs_the_cli():
    out = subprocess.run(
        [sys.executable, "-m", "sensorless_push", "--help"],
        check=True, capture_output=True, text=True, cwd=ROOT,
    )  # fmt: skip
    assert all(c in out.stdout for c in SUBCOMMANDS)


def _evaluate_json(capsys, *argv: str) -> dict:
    assert cli.main(["evaluate", "--episodes", "1", "--json", *argv]) == 0
    return json.loads(capsys.readouterr().out)


def test_evaluate_json_schema(capsys):
    doc = _evaluate_json(capsys, "--policy", "analytic")
    assert list(doc) == ["policy", "task", "episodes", "summary"]
    assert doc["policy"] == "analytic" and doc["task"] == {"belief_model": "paper"}
    assert [list(e) for e in doc["episodes"]] == [["seed", *METRICS]]
    assert set(doc["summary"]) == SUMMARY_KEYS
    assert doc["episodes"][0]["pushes"] == 23  # the paper planner's default task, seed 0


def test_evaluate_custom_shape_and_path_as_json(capsys):
    shape, path = [[0, 0], [0.8, 0], [0.8, 0.3]], [[0, 0], [2, 1]]
    doc = _evaluate_json(
        capsys, "--policy", "analytic", "--shape", json.dumps(shape), "--path", json.dumps(path)
    )
    assert doc["task"] == {"shape": shape, "path": path, "belief_model": "paper"}
    assert doc["episodes"][0]["pushes"] > 0


def test_evaluate_on_the_quasistatic_world(capsys):
    """``--physics quasistatic`` runs the same task on the exact quasi-static reference."""
    doc = _evaluate_json(capsys, "--policy", "analytic", "--physics", "quasistatic")
    assert doc["task"] == {"physics": "quasistatic", "belief_model": "paper"}
    plain = _evaluate_json(capsys, "--policy", "analytic")
    assert doc["episodes"][0]["final_error_m"] != plain["episodes"][0]["final_error_m"]


def test_evaluate_takes_randomize_as_a_preset_or_json(capsys):
    from push_env.randomize import PRESETS

    doc = _evaluate_json(capsys, "--policy", "analytic", "--randomize", "com")
    assert doc["task"]["randomize"] == {"com_offset": 0.03} == PRESETS["com"]
    doc = _evaluate_json(capsys, "--policy", "analytic", "--randomize", '{"floor_friction": 0.3}')
    assert doc["task"]["randomize"] == {"floor_friction": 0.3}
    code = cli.main(["evaluate", "--policy", "analytic", "--episodes", "1",
                     "--randomize", '{"com_ofset": 0.03}'])  # fmt: skip
    assert code == 2 and "unknown randomize key 'com_ofset'" in capsys.readouterr().err
    code = cli.main(["evaluate", "--policy", "analytic", "--randomize", "bogus"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "not a preset" in err and "usage" not in err


def test_a_bad_custom_shape_gets_gym_makes_error(capsys):
    bad = [[0, 0], [0.8, 0]]
    with pytest.raises(ValueError) as direct:
        gym.make(push_env.ENV_ID, shape=bad)
    code = cli.main(["evaluate", "--policy", "analytic", "--episodes", "1", "--shape", str(bad)])
    assert code == 2
    assert capsys.readouterr().err.strip() == f"sensorless-push: error: {direct.value}"


def test_compare_custom_shape_and_path_as_json(capsys, tmp_path):
    shape, path = [[0, 0], [0.8, 0], [0.8, 0.3]], [[0, 0], [2, 1]]
    argv = ["compare", "--episodes", "1", "--observations", "true", "--policies", "analytic",
            "--shape", json.dumps(shape), "--path", json.dumps(path), "--json",
            "--out", str(tmp_path / "c.png")]  # fmt: skip
    assert cli.main(argv) == 0
    (row,) = json.loads(capsys.readouterr().out)["rows"]
    assert (row["task"], row["shape"], row["policy"]) == ("custom", shape, "analytic")
    assert (tmp_path / "c.png").stat().st_size > 10_000
    bad = [[0, 0], [0.8, 0]]
    with pytest.raises(ValueError) as direct:
        gym.make(push_env.ENV_ID, shape=bad)
    assert cli.main(["compare", "--episodes", "1", "--shape", str(bad), "--no-plot", "--json"]) == 2
    assert capsys.readouterr().err.strip() == f"sensorless-push: error: {direct.value}"


def test_malformed_json_is_an_argument_error(capsys):
    assert cli.main(["evaluate", "--policy", "analytic", "--path", "[[0, 0], [2"]) == 2
    err = capsys.readouterr().err
    assert "argument --path: not a JSON list of points" in err and err.count("\n") == 1


def _without_rl(monkeypatch: pytest.MonkeyPatch) -> None:
    """As on a core install: the rl extra's modules cannot be imported or found."""
    for name in ("torch", "stable_baselines3"):
        monkeypatch.setitem(sys.modules, name, None)


@pytest.mark.parametrize(
    ("argv", "what"),
    [
        (["evaluate", "--policy", "learned", "--episodes", "1"], "sensorless-push evaluate "
         "--policy learned"),
        (["compare", "--episodes", "1", "--no-plot"], "sensorless-push compare"),
    ],
)  # fmt: skip
def test_a_missing_extra_is_one_line_and_exit_2(monkeypatch, capsys, argv, what):
    _without_rl(monkeypatch)
    assert cli.main(argv) == 2
    out = capsys.readouterr()
    assert out.err == f"{what} {RL_LINE}\n" and out.out == ""


def test_subcommands_are_listed_without_the_extra(monkeypatch, capsys):
    _without_rl(monkeypatch)
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    printed = capsys.readouterr().out
    assert all(c in printed for c in SUBCOMMANDS)


def test_compare_without_learned_needs_no_extra(monkeypatch, capsys):
    _without_rl(monkeypatch)
    argv = ["compare", "--episodes", "1", "--tasks", "default", "--observations", "true",
            "--policies", "analytic", "--no-plot", "--json"]  # fmt: skip
    assert cli.main(argv) == 0
    assert [r["policy"] for r in json.loads(capsys.readouterr().out)["rows"]] == ["analytic"]


def test_an_extra_module_missing_deeper_down_is_reported_too(monkeypatch, capsys):
    from experiments import evaluation

    def needs_torch(*args, **kwargs):
        raise ModuleNotFoundError("No module named 'torch'", name="torch")

    monkeypatch.setattr(evaluation, "evaluate_request", needs_torch)
    assert cli.main(["evaluate", "--policy", "analytic", "--episodes", "1"]) == 2
    assert capsys.readouterr().err == f"sensorless-push evaluate {RL_LINE}\n"


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
    return out


def test_no_lower_floor_imports_the_cli():
    folders = ("push_env", "baselines", "calibrate", "agents", "experiments", "benchmarks")
    for folder in folders:
        for path in (ROOT / folder).rglob("*.py"):
            bad = {m for m in _imports(path) if m.split(".")[0] == "sensorless_push"}
            assert not bad, f"{path.relative_to(ROOT)} imports {bad}"


def test_the_cli_imports_its_subcommands_by_name():
    for path in (ROOT / "sensorless_push").rglob("*.py"):
        assert "importlib" not in _imports(path), path


HIDE_RL = """
import importlib.abc, runpy, sys
class Hide(importlib.abc.MetaPathFinder):  # as on a core install: no torch, no SB3
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in ("torch", "stable_baselines3"):
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
sys.meta_path.insert(0, Hide())
sys.argv = sys.argv[1:]
runpy.run_path(sys.argv[0], run_name="__main__")
"""


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        ([str(ROOT / "sensorless_push" / "__main__.py"), "compare", "--episodes", "1"],
         f"sensorless-push compare {RL_LINE}"),
    ],
)  # fmt: skip
def test_without_torch_and_sb3_a_process_says_so_in_one_line(argv, line):
    proc = subprocess.run(
        [sys.executable, "-c", HIDE_RL, *argv], capture_output=True, text=True, cwd=ROOT
    )
    assert (proc.returncode, proc.stderr, proc.stdout) == (2, line + "\n", "")


@pytest.mark.parametrize(
    "argv",
    [
        ["evaluate", "--policy", "analytic", "--episodes", "2"],
        [
            "compare",
            "--policies",
            "analytic",
            "--tasks",
            "default",
            "--observations",
            "true",
            "--episodes",
            "2",
            "--no-plot",
        ],
    ],  # fmt: skip
)
def test_text_output_has_a_progress_bar_that_no_progress_turns_off(capsys, argv):
    assert cli.main(argv) == 0
    shown = capsys.readouterr()
    assert "unit/s]" in shown.err  # the bar, on stderr
    assert cli.main([*argv, "--no-progress"]) == 0
    quiet = capsys.readouterr()
    assert "unit/s]" not in quiet.err and "|" not in quiet.err
    timeless = [
        [x for x in o.splitlines() if " ms" not in x and " s " not in x]
        for o in (shown.out, quiet.out)
    ]
    assert timeless[0] == timeless[1]  # the same table, timings aside
