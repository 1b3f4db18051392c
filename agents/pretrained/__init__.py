"""Agents shipped with the package: ``<name>.zip`` (SB3 model) beside ``<name>.yml`` (how it
was made: algorithm, task, hyperparameters, command line, training time).

``CLI_POLICIES`` gives ``sensorless-push evaluate --policy NAME`` each shipped agent. Nothing
here imports torch until a policy is built.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

import yaml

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


def factory(name: str) -> Callable[[], tuple[Callable[[Any], Any], dict[str, Any]]]:
    """Zero-argument callable: (make_policy(env), env keywords) for shipped agent ``name``."""

    def build() -> tuple[Callable[[Any], Any], dict[str, Any]]:
        path = model_path(name)

        def make_policy(env: Any) -> Any:
            from agents.policy import load_policy

            return load_policy(path, env)

        return make_policy, dict(AGENTS[name][1])

    return build


CLI_POLICIES: dict[str, Callable[[], tuple[Callable[[Any], Any], dict[str, Any]]]] = {
    name: factory(name) for name in available()
}
