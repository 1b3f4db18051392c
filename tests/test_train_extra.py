"""``python train.py`` without the rl extra: one line naming it, exit 2, no traceback."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# As if the rl extra were not installed: the path finder does not find torch or
# stable_baselines3, so importing them raises ModuleNotFoundError and find_spec is None (a
# None in sys.modules instead breaks scipy.stats, which looks torch up there).
HIDE_RL = """
import importlib.machinery, runpy, sys
_find = importlib.machinery.PathFinder.find_spec
def _hidden(cls, name, path=None, target=None):
    if name.split(".")[0] in ("torch", "stable_baselines3"):
        return None
    return _find(name, path, target)
importlib.machinery.PathFinder.find_spec = classmethod(_hidden)
sys.argv = ["train.py", *sys.argv[1:]]
runpy.run_path("train.py", run_name="__main__")
"""


def _train(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", HIDE_RL, *args], cwd=ROOT, capture_output=True, text=True
    )


def test_train_without_rl_extra_names_it_and_exits_2(tmp_path: Path) -> None:
    proc = _train("--algo", "ppo", "--timesteps", "8", "--out", str(tmp_path / "run"))
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().splitlines() == [
        'train.py needs the rl extra: pip install -e ".[rl]"'
    ]
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "run").exists()


def test_train_help_works_without_rl_extra() -> None:
    proc = _train("--help")
    assert proc.returncode == 0, proc.stderr
    assert "--algo" in proc.stdout


def test_planner_information_options_are_checked_in_one_line_without_torch(tmp_path: Path) -> None:
    cases = {
        ("--algo", "dqn", "--residual", "robust"): "needs a continuous action",
        ("--observation", "belief+spread", "--shape", "box", "triangle"): "one shape",
        ("--residual", "robust", "--observation", "true"): "--residual is sensorless",
        ("--residual", "robust", "--residual-contact", "2"): "contact must be in [0, 1], got 2.0",
        ("--resume", "--timesteps", "8"): "give --out",
    }
    for args, message in cases.items():
        proc = (
            _train(*args, "--out", str(tmp_path / "run"))
            if "--resume" not in args
            else (_train(*args))
        )
        assert proc.returncode == 2, (args, proc.stderr)
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("train.py: error: "), (args, lines)
        assert message in lines[0], (args, lines)
    assert not (tmp_path / "run").exists()
