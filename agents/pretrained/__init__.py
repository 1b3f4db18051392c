"""Agents shipped with the package: ``<name>.zip`` (SB3 model) beside ``<name>.yml`` (how it
was made: algorithm, task, hyperparameters, command line, training time).

Importing this module registers each shipped agent (``learned``, ``learned-true``,
``learned-multi``, ``learned-multi-true``) and any ``model.zip`` path in
:mod:`baselines.registry` (``extra="rl"``). Nothing here imports torch until a policy is built.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

import yaml

from baselines import registry

PRETRAINED_DIR = Path(__file__).parent

#: CLI name -> (file stem, env keywords the agent needs).
AGENTS: dict[str, tuple[str, dict[str, Any]]] = {
    "learned": ("learned", {}),
    "learned-true": ("learned_true", {"observation": "true"}),
    "learned-multi": ("learned_multi", {}),
    "learned-multi-true": ("learned_multi_true", {"observation": "true"}),
}


def model_path(name: str) -> Path:
    """The zip of shipped agent ``name`` (FileNotFoundError if it is not shipped)."""
    if name not in AGENTS:
        raise KeyError(f"unknown shipped agent {name!r}; known: {sorted(AGENTS)}")
    path = PRETRAINED_DIR / f"{AGENTS[name][0]}.zip"
    if not path.exists():
        raise FileNotFoundError(f"shipped agent {name!r} is missing: {path}")
    return path


def available() -> list[str]:
    """Names of the shipped agents present in this install."""
    return [n for n, (stem, _) in AGENTS.items() if (PRETRAINED_DIR / f"{stem}.zip").exists()]


@cache
def config_of(name: str) -> dict[str, Any]:
    """The ``<name>.yml`` of a shipped agent (no torch)."""
    with open(model_path(name).with_suffix(".yml")) as f:
        return yaml.safe_load(f) or {}


def trained_for(name: str) -> tuple[tuple[str, ...], str]:
    """(shapes, observation) that shipped agent ``name`` was trained on."""
    cfg = config_of(name)
    return tuple(cfg["tasks"]["shapes"]), cfg["task"]["observation"]


def _loader(path: str | Path) -> Callable[[Any], Any]:
    """build(task) of a trained model at ``path`` (torch is imported when it is called)."""

    def build(task: Any) -> Any:
        from agents.policy import load_policy

        return load_policy(path, task)

    return build


def spec_of(name: str) -> registry.PolicySpec:
    """The registry entry of shipped agent ``name``."""
    stem, env = AGENTS[name]
    return registry.PolicySpec(
        name,
        f"shipped agent {stem}.zip (its training: {stem}.yml)",
        build=_loader(PRETRAINED_DIR / f"{stem}.zip"),
        env=env,
        extra="rl",
    )


def resolve_path(name: str) -> registry.PolicySpec | None:
    """A registry entry for a trained model's path (a run folder or a ``.zip``), or None."""
    if not (Path(name).exists() or name.endswith(".zip")):
        return None
    return registry.PolicySpec(name, f"trained model {name}", build=_loader(name), extra="rl")


for _name in available():
    registry.register(spec_of(_name), replace=True)
registry.register_resolver(resolve_path)
