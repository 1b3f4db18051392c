"""Agents shipped with the package: ``<name>.zip`` (SB3 model) beside ``<name>.yml`` (how it
was made: algorithm, task, hyperparameters, command line, training time).

Importing this module registers each shipped agent (``learned``, ``learned-true``,
``learned-multi``, ``learned-multi-true``, ``learned-calibrated``, ``learned-model-true``,
``learned-model``, ``learned-spread``; the hybrid ``robust+residual`` once its zip ships)
and any ``model.zip`` path in :mod:`baselines.registry` (``extra="rl"``); a name whose zip is
absent is not registered, so it is not :func:`baselines.registry.installed`. Nothing here
imports torch until a policy is built.

An agent trained on the robust planner's information (:mod:`agents.wrappers`) runs on
``robust``'s env (its calibrated belief and push-length action). An agent shipped from several
training seeds (``python -m agents.ship RUN_DIR --seeds``) is the median seed's zip, and
``<stem>_seed<S>.zip`` beside it for every seed: :func:`training_runs` names them all
(``<name>@seed<S>``, resolved here), so the arena can pool every seed.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

import yaml

from baselines import registry

PRETRAINED_DIR = Path(__file__).parent
#: SHA-256 of every shipped model file (``sha256sum *.zip``), checked before one is loaded.
MANIFEST = PRETRAINED_DIR / "SHA256SUMS"

#: CLI name -> (file stem, env keywords the agent needs).
AGENTS: dict[str, tuple[str, dict[str, Any]]] = {
    "learned": ("learned", {}),
    "learned-true": ("learned_true", {"observation": "true"}),
    "learned-multi": ("learned_multi", {}),
    "learned-multi-true": ("learned_multi_true", {"observation": "true"}),
    "learned-calibrated": ("learned_calibrated", {}),  # robust's calibrated belief, DQN's contact
    # PPO on the true pose, trained in the batched model world (studies/ppo_model_true)
    "learned-model-true": ("learned_model_true", {"observation": "true"}),
    # robust's calibrated belief and actions, trained in the batched model world (studies/
    # model_world_agents): the algorithm whose seeds did best on the validation seeds
    "learned-model": ("learned_model", {}),
    "learned-spread": ("learned_spread", {}),  # observation belief+spread, robust's actions
    "robust+residual": ("robust_residual", {}),  # the hybrid: a residual on robust's push
}
SEED_TAG = "@seed"  # <name>@seed<S>: training seed S of a multi-seed shipped agent
#: The agents trained on the robust planner's information (its env, its actions): not a
#: ``learned`` agent of the arena's plain cells, named on their own.
PLANNER_INFORMATION = ("learned-calibrated", "learned-model", "learned-spread", "robust+residual")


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


def training_of(name: str) -> dict[str, Any]:
    """Which training runs shipped agent ``name`` is: its model file, every training seed and
    the seed whose model runs under ``name`` (for a multi-seed agent, the median seed)."""
    cfg = config_of(name)
    seeds = [int(s["seed"]) for s in cfg.get("seeds", [])] or [cfg.get("seed")]
    return {
        "model": model_path(name).name,
        "training_seeds": seeds,
        "shipped_seed": cfg.get("median_seed", cfg.get("seed")),
    }


def trained_for(name: str) -> tuple[tuple[str, ...], str]:
    """(shapes, observation) that shipped agent ``name`` was trained on."""
    cfg = config_of(name)
    return tuple(cfg["tasks"]["shapes"]), cfg["task"]["observation"]


class ModelFileChanged(ValueError):
    """A shipped model file whose SHA-256 is not the one :data:`MANIFEST` lists for it."""


def _digests(manifest: Path) -> dict[str, str]:
    """file name -> SHA-256 of a ``sha256sum`` manifest (``<hex>  <name>`` lines)."""
    out = {}
    for line in manifest.read_text().splitlines():
        digest, _, name = line.strip().partition("  ")
        if name:
            out[name.lstrip("*")] = digest
    return out


def verify(path: str | Path, manifest: str | Path | None = None) -> Path:
    """``path`` if its SHA-256 is the one the manifest (default :data:`MANIFEST`, beside it)
    lists for its name; :class:`ModelFileChanged` naming the file otherwise. Loading a model
    runs code (pickle), so a shipped file is checked before it is loaded."""
    path = Path(path)
    manifest = Path(manifest) if manifest is not None else path.parent / MANIFEST.name
    expected = _digests(manifest).get(path.name) if manifest.exists() else None
    if expected is None:
        raise ModelFileChanged(f"shipped model {path.name} is not listed in {manifest}")
    actual = hashlib.sha256(path.read_bytes()).hexdigest()
    if actual != expected:
        raise ModelFileChanged(
            f"shipped model {path} has SHA-256 {actual[:16]}..., not the {expected[:16]}... its "
            f"manifest {manifest.name} lists: refused (reinstall the package to restore it)"
        )
    return path


def write_manifest(folder: str | Path = PRETRAINED_DIR) -> Path:
    """Write ``folder``'s :data:`MANIFEST` (the SHA-256 of every ``*.zip`` there, ``sha256sum``
    format), as ``python -m agents.ship`` does after shipping; returns its path."""
    folder = Path(folder)
    lines = [
        f"{hashlib.sha256(p.read_bytes()).hexdigest()}  {p.name}"
        for p in sorted(folder.glob("*.zip"))
    ]
    path = folder / MANIFEST.name
    path.write_text("".join(f"{line}\n" for line in lines))
    return path


def _loader(
    path: str | Path, config: dict[str, Any] | None = None, *, shipped: bool = False
) -> Callable[[Any], Any]:
    """build(task) of a trained model at ``path`` (torch is imported when it is called); a
    ``shipped`` one is checked against its manifest first (:func:`verify`)."""

    def build(task: Any) -> Any:
        from agents.policy import load_policy

        if shipped:
            verify(path)
        return load_policy(path, task, config=config)

    return build


def _env_and_belief(
    name: str, env: dict[str, Any], config: dict[str, Any] | None = None
) -> tuple[dict[str, Any], Any]:
    """The env keywords and belief of shipped agent ``name`` (or of a run's ``config``):
    robust's for an agent trained on the planner's information."""
    config = config_of(name) if config is None else config
    information = config.get("env_kwargs", {}).get("information")
    if information is None:
        return env, None
    from agents.base_planner import recorded

    planner = registry.make(recorded(config["env_kwargs"]).name)  # its env: belief and actions
    if information == "belief":  # the planner's belief, the model's own action space
        return {**_action_of(config), **env}, planner.belief
    return {**planner.env, **env}, planner.belief


def _action_of(config: dict[str, Any]) -> dict[str, Any]:
    """The action keywords a model was trained with (its task's), for its env."""
    from agents.wrappers import ACTION_KEYS

    task = config.get("task", {})
    return {k: task[k] for k in ACTION_KEYS if k in task}


def spec_of(name: str) -> registry.PolicySpec:
    """The registry entry of shipped agent ``name``."""
    stem, env = AGENTS[name]
    env, belief = _env_and_belief(name, env)
    return registry.PolicySpec(
        name,
        f"shipped agent {stem}.zip (its training: {stem}.yml)",
        build=_loader(PRETRAINED_DIR / f"{stem}.zip", shipped=True),
        env=env,
        belief=belief,
        extra="rl",
        shapes=trained_for(name)[0],
    )


def training_runs(name: str) -> list[tuple[int | None, str]]:
    """(training seed, registry name) of every trained model of shipped agent ``name``: each
    seed's ``<name>@seed<S>`` for a multi-seed agent, else the one model under ``name``."""
    cfg = config_of(name)
    if "seeds" not in cfg:
        return [(cfg.get("seed"), name)]
    return [(int(s["seed"]), f"{name}{SEED_TAG}{s['seed']}") for s in cfg["seeds"]]


def resolve_seed(name: str) -> registry.PolicySpec | None:
    """The registry entry of ``<agent>@seed<S>``, training seed S of a multi-seed shipped agent
    (None for any other name)."""
    agent, tag, seed = name.partition(SEED_TAG)
    if not tag or agent not in available():
        return None
    cfg = config_of(agent)
    entry = next((s for s in cfg.get("seeds", []) if str(s["seed"]) == seed), None)
    if entry is None:
        return None
    stem, env = AGENTS[agent]
    env, belief = _env_and_belief(agent, env)
    return registry.PolicySpec(
        name,
        f"training seed {seed} of shipped agent {stem} ({entry['model']})",
        build=_loader(PRETRAINED_DIR / entry["model"], {**cfg, "seed": int(seed)}, shipped=True),
        env=env,
        belief=belief,
        extra="rl",
        shapes=trained_for(agent)[0],
    )


def shipped_file(name: str) -> Path | None:
    """The model file of shipped agent ``name`` or of its ``<name>@seed<S>`` (None: neither)."""
    agent, tag, seed = name.partition(SEED_TAG)
    if agent not in available():
        return None
    if not tag:
        return model_path(agent)
    entry = next((s for s in config_of(agent).get("seeds", []) if str(s["seed"]) == seed), None)
    return None if entry is None else PRETRAINED_DIR / entry["model"]


def check_model_file(name: str) -> None:
    """ValueError, before any episode runs, when policy ``name`` is a model path (a ``.zip`` or a
    run folder) with no model file there, or a shipped agent whose file fails :func:`verify`;
    another registered name passes."""
    shipped = shipped_file(name)
    if shipped is not None:
        verify(shipped)
        return
    if name in registry.names():
        return
    p = Path(name)
    if p.is_dir():
        if not (p / "model.zip").exists():
            raise ValueError(f"no model.zip in the folder {name!r}")
    elif name.endswith(".zip") and not p.exists():
        raise ValueError(f"no model file {name!r}")


def resolve_path(name: str) -> registry.PolicySpec | None:
    """A registry entry for a trained model's path (a run folder or a ``.zip``), or None."""
    if not (Path(name).exists() or name.endswith(".zip")):
        return None
    config: dict[str, Any] = {}
    if Path(name).exists():
        from agents.policy import resolve

        try:
            config = resolve(name)[1]
        except FileNotFoundError:
            pass  # load_policy says so when it is built
    env, belief = _env_and_belief(name, {}, config)
    return registry.PolicySpec(
        name, f"trained model {name}", build=_loader(name), env=env, belief=belief, extra="rl"
    )


for _name in available():
    registry.register(spec_of(_name), replace=True)
registry.register_resolver(resolve_seed)
registry.register_resolver(resolve_path)
