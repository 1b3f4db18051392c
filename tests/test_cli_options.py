"""The command line never surprises: every option says what it does and its default, the
top-level help imports nothing heavy, bad counts and missing model files are refused in one
line before any work, a policy's needs never silently override an option, ``evaluate`` records
or shows its episodes, and ``compare`` says "1 episode"."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import pytest

from sensorless_push import cli
from sensorless_push.commands._common import HelpFormatter

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("numpy", "scipy", "gymnasium", "pymunk", "torch", "stable_baselines3", "matplotlib")
COUNTED = ("evaluate", "compare", "reproduce", "robustness")  # the sub-commands with --episodes
EVALUATE = ("evaluate", "--episodes", "1", "--json", "--no-progress")


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def test_every_option_of_every_subcommand_has_help_and_shows_its_default():
    missing = []
    for name, sub in _subparsers(cli.build_parser()).items():
        assert sub.formatter_class is HelpFormatter, name
        formatter = sub.formatter_class(name)
        for action in sub._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            text = formatter._get_help_string(action) or ""
            if not action.help or "default" not in text.lower():
                missing.append(f"{name} {'/'.join(action.option_strings)}: {text!r}")
    assert not missing, "\n".join(missing)


def test_the_top_level_help_imports_nothing_heavy():
    code = (
        "import sys\nfrom sensorless_push import cli\n"
        "try:\n    cli.main(['--help'])\nexcept SystemExit:\n    pass\n"
        f"print(sorted(m for m in {HEAVY!r} if m in sys.modules))"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True
    )
    assert proc.stdout.splitlines()[-1] == "[]"


def test_the_top_level_help_shows_the_whole_description_without_markup(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["--help"])
    assert exc.value.code == 0
    shown = " ".join(capsys.readouterr().out.split())
    assert " ".join(cli.DESCRIPTION.split()) in shown
    assert "``" not in shown and all(c.NAME in shown for c in cli.COMMANDS)


@pytest.mark.parametrize("count", ["0", "-3"])
@pytest.mark.parametrize("command", COUNTED)
def test_episodes_below_one_are_refused_in_one_line(command, count, capsys):
    argv = [command, "--episodes", count]
    if command == "evaluate":
        argv += ["--policy", "analytic"]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"--episodes: must be at least 1, got {int(count)}" in err


@pytest.mark.parametrize("folder", [False, True])
def test_a_missing_model_file_is_refused_before_any_episode(tmp_path, capsys, folder):
    path = tmp_path if folder else tmp_path / "nope.zip"
    assert cli.main(["evaluate", "--policy", str(path), "--episodes", "3"]) == 2
    out = capsys.readouterr()
    assert out.out == "" and out.err.count("\n") == 1 and str(path) in out.err
    assert "unit/s" not in out.err  # no progress bar: nothing ran


@pytest.mark.parametrize("command", ["compare", "robustness"])
def test_compare_and_robustness_refuse_a_missing_model_file_too(tmp_path, capsys, command):
    path = tmp_path / "nope.zip"
    argv = [command, "--policies", f"analytic,{path}", "--episodes", "1", "--no-plot"]
    assert cli.main(argv) == 2
    out = capsys.readouterr()
    assert out.err == f"sensorless-push: error: no model file {str(path)!r}\n"


def test_a_policy_is_never_run_otherwise_than_asked(capsys):
    pytest.importorskip("stable_baselines3")
    argv = ["evaluate", "--policy", "learned-multi-true", "--observation", "belief"]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "observation 'true'" in err and "'belief'" in err
    assert cli.main(["evaluate", "--policy", "learned", "--shape", "z_shape"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "['box']" in err and "'z_shape'" in err


def test_an_option_the_policy_agrees_with_runs(capsys):
    pytest.importorskip("stable_baselines3")
    argv = [*EVALUATE, "--policy", "learned-multi-true", "--observation", "true"]
    assert cli.main([*argv, "--shape", "triangle"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["task"]["observation"] == "true" and doc["task"]["shape"] == "triangle"


def test_the_interval_of_the_final_error_never_goes_below_zero(capsys):
    """Seeds 0-7 of ``random`` on the default task: most end far off, some near the goal."""
    assert cli.main([*EVALUATE[:1], "--episodes", "8", "--json", "--policy", "random"]) == 0
    s = json.loads(capsys.readouterr().out)["summary"]
    lo, hi = s["final_error_ci95_m"]
    assert 0.0 <= lo <= s["final_error_m"] <= hi


def test_video_needs_moviepy_and_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "moviepy", None)  # as if it were not installed
    assert cli.main([*EVALUATE, "--policy", "analytic", "--video", str(tmp_path)]) == 2
    out = capsys.readouterr()
    assert out.err.count("\n") == 1 and "pip install moviepy" in out.err
    assert not list(tmp_path.iterdir())


def _untimed(doc: dict) -> list[dict]:
    return [{k: v for k, v in e.items() if k != "wall_s"} for e in doc["episodes"]]


def test_video_records_every_episode_with_the_same_numbers(tmp_path, capsys):
    pytest.importorskip("moviepy")
    argv = [*EVALUATE, "--policy", "analytic", "--episodes", "2"]
    assert cli.main([*argv, "--video", str(tmp_path / "videos")]) == 0
    recorded = json.loads(capsys.readouterr().out)
    assert len(list((tmp_path / "videos").glob("*.mp4"))) == 2
    assert cli.main(argv) == 0
    assert _untimed(recorded) == _untimed(json.loads(capsys.readouterr().out))


def test_render_shows_the_episodes_in_human_mode(capsys, monkeypatch):
    import gymnasium as gym

    from experiments import evaluation

    modes, real = [], gym.make

    def make(*args, **kwargs):
        modes.append(kwargs.get("render_mode"))
        return real(*args, **kwargs)

    monkeypatch.setenv("MPLBACKEND", "Agg")  # headless: the window keeps its last frame
    monkeypatch.setattr(evaluation.gym, "make", make)
    assert cli.main([*EVALUATE, "--policy", "analytic", "--render"]) == 0
    assert modes == ["human"]
    assert json.loads(capsys.readouterr().out)["episodes"][0]["pushes"] == 23


@pytest.mark.parametrize(
    ("episodes", "said"),
    [("1", "1 episode per row, seed 0;"), ("2", "2 episodes per row, seeds 0..1;")],
)
def test_compare_counts_its_episodes_in_words(capsys, episodes, said):
    argv = ["compare", "--episodes", episodes, "--policies", "analytic", "--tasks", "default",
            "--observations", "true", "--no-plot", "--no-progress", "--reps", "20"]  # fmt: skip
    assert cli.main(argv) == 0
    assert said in capsys.readouterr().out


def test_model_file_options_warn_that_loading_runs_code(capsys):
    from agents.training import build_parser

    parsers = _subparsers(cli.build_parser())
    helps = [
        next(a.help for a in parsers["evaluate"]._actions if a.dest == "policy"),
        next(a.help for a in build_parser()._actions if a.dest == "resume"),
    ]
    assert all("runs code (pickle)" in h and "only files you trust" in h for h in helps)
