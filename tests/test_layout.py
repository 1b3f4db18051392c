"""The floors of the house (docs/environment.md, layout): each package imports only floors below it.

Read statically from the source (every ``import`` statement, also those inside functions, and
every ``importlib.import_module("...")`` with a literal name), so a lazy import that runs back up
a floor is caught as surely as a top-level one.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PROJECT = ("push_env", "calibrate", "baselines", "agents", "experiments", "sensorless_push")

# package (or sub-package) -> top-level names it must never import
FORBIDDEN: dict[str, tuple[str, ...]] = {
    "push_env": ("calibrate", "baselines", "agents", "experiments", "sensorless_push"),
    "push_env/mechanics": (
        "pymunk",
        "gymnasium",
        "push_env.env",
        "push_env.world",
        "push_env.render",
        "push_env.tasks",
        "calibrate",
        "baselines",
        "agents",
        "experiments",
        "sensorless_push",
    ),
    "calibrate": ("baselines", "agents", "experiments", "sensorless_push"),
    "baselines": ("agents", "experiments", "sensorless_push"),
    "agents": ("experiments", "sensorless_push"),
    "experiments": ("sensorless_push",),
}


def imported_names(path: Path, root: Path = ROOT) -> set[str]:
    """Every module name ``path`` imports (absolute; relative imports resolved)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = ".".join(path.relative_to(root).with_suffix("").parts[:-1])
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join([*base, node.module] if node.module else base)
            else:
                module = node.module or ""
            names.add(module)
            names.update(f"{module}.{alias.name}" for alias in node.names)
        elif (
            isinstance(node, ast.Call)
            and getattr(node.func, "attr", getattr(node.func, "id", None)) == "import_module"
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
        ):
            names.add(node.args[0].value)
    return names


def _violations(folder: str, forbidden: tuple[str, ...], root: Path = ROOT) -> list[str]:
    bad = []
    for path in sorted((root / folder).rglob("*.py")):
        for name in imported_names(path, root):
            for f in forbidden:
                if name == f or name.startswith(f + "."):
                    bad.append(f"{path.relative_to(root)} imports {name}")
    return bad


@pytest.mark.parametrize("folder", sorted(FORBIDDEN))
def test_no_import_runs_up_a_floor(folder: str) -> None:
    assert (ROOT / folder).is_dir(), f"{folder} is missing"
    assert _violations(folder, FORBIDDEN[folder]) == []


def test_the_checker_sees_lazy_and_string_imports(tmp_path: Path) -> None:
    """The check itself can fail: a function-local import and an import_module string count."""
    (tmp_path / "push_env").mkdir()
    (tmp_path / "push_env" / "probe.py").write_text(
        "def f():\n    from baselines import SamplingPlanner\n"
        "def g():\n    import importlib\n    importlib.import_module('agents.policy')\n"
        "from . import world\n"
    )
    found = _violations("push_env", FORBIDDEN["push_env"], tmp_path)
    assert _violations("push_env", ("push_env.world",), tmp_path) == [
        "push_env/probe.py imports push_env.world"
    ]
    assert any("imports baselines" in v for v in found)
    assert any("imports agents.policy" in v for v in found)


def test_train_py_is_a_shim() -> None:
    """train.py only hands over: to the training module, or with ``--seeds`` to the trials
    runner (it stands on the top floor, beside the CLI)."""
    names = imported_names(ROOT / "train.py")
    doors = ("agents.training", "experiments.trials")
    project = {n for n in names if n.split(".")[0] in PROJECT}
    assert project and all(n in ("agents", "experiments") or n.startswith(doors) for n in project)
