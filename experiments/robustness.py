"""``sensorless-push robustness``: every policy in every mis-known world (every --randomize preset).

Each policy of the registry runs on one task in the nominal world and in each preset of
:data:`push_env.randomize.PRESETS` (a world the robot does not know: floor or contact friction,
a CoM offset, actuation errors, floor patches, all of them, and the worlds outside ``robust``'s
physics prior, :data:`push_env.randomize.OUT_OF_PRIOR`: materials and CoM offsets it was not
told of), on the same episode seeds. The document records whether each world lies inside that
prior (:func:`push_env.prior_check.prior_verdict` of ``baselines.registry.ROBUST_PRIOR``, the
envelope of the worlds ``robust`` judges its plans in). Every episode is a sweep unit
(:mod:`experiments.sweep`), so the document is the same on any backend and any number of
workers (its ``run`` part aside: timing and how it ran).

The document keeps every episode's final error (anyone can recompute any statistic) and, per
(policy, preset), the median, the 90th percentile, the mean with its bootstrap interval and the
success rate with its Wilson interval (:mod:`experiments.stats`); its ``run`` part, each cell's
median and 99th percentile of one decision's wall time.
"""

from __future__ import annotations

import os
import platform
import shlex
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from agents import pretrained
from agents.tasks import StartPoses
from baselines import registry
from experiments.compare import SLOW
from experiments.evaluation import SUCCESS_M, EpisodeUnit, episode_units, run_episode_unit
from experiments.stats import CONFIDENCE, MEAN_INTERVAL, mean_ci, proportion_ci
from experiments.sweep import SweepInterrupted, run_units
from push_env import constants as C
from push_env.config import OBSERVATIONS
from push_env.prior_check import prior_verdict
from push_env.randomize import OUT_OF_PRIOR, PRESETS, randomize_preset
from push_env.rollout import decision_ms

__all__ = [
    "NOMINAL",
    "QUICK",
    "RobustnessInterrupted",
    "Setup",
    "all_presets",
    "carry_error",
    "command_line",
    "default_policies",
    "default_presets",
    "out_of_prior_presets",
    "prior_of",
    "world_prior",
    "robustness",
    "untimed",
]

NOMINAL = "nominal"  # the world the robot's model assumes (randomize={})
PRIOR_POLICY = "robust"  # the planner told a physics prior: whose prior each world is checked in
DEFAULT_EPISODES = 20  # seeds per (policy, preset)


@dataclass(frozen=True)
class Quick:
    """What ``--quick`` runs: these policies in every world (in and out of robust's prior)."""

    policies: tuple[str, ...] = ("analytic", "robust")
    episodes: int = 5


QUICK = Quick()
#: What each episode keeps in the document (per-episode values: the statistics are made from
#: these; the wall time is in the ``run`` part).
EPISODE_KEYS = (
    "seed",
    "final_error_m",
    "pushes",
    "mean_lateral_error_m",
    "max_lateral_error_m",
    "terminated",
)


def all_presets() -> list[str]:
    """``nominal`` and every preset of :data:`push_env.randomize.PRESETS`, in order (the
    out-of-prior worlds last)."""
    return [NOMINAL, *PRESETS]


def out_of_prior_presets() -> list[str]:
    """``nominal`` (the reference) and the worlds of :data:`push_env.randomize.OUT_OF_PRIOR`."""
    return [NOMINAL, *OUT_OF_PRIOR]


def preset_randomize(name: str) -> dict[str, Any]:
    """The env's ``randomize`` of preset ``name`` (``nominal``: none); ValueError if unknown."""
    if name == NOMINAL:
        return {}
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}; known: {all_presets()}")
    return randomize_preset(name)


def prior_of() -> dict[str, Any]:
    """The prior :data:`PRIOR_POLICY` is told (``baselines.registry.ROBUST_PRIOR``: the envelope
    of the worlds it judges its plans in), as data."""
    prior = registry.ROBUST_PRIOR
    return {
        "policy": PRIOR_POLICY,
        "com_offset_m": prior.com_offset,
        "contact_friction": list(prior.contact_friction),
        "floor_friction": list(prior.floor_friction),
    }


def world_prior(preset: str, task: dict[str, Any] | None = None) -> dict[str, Any]:
    """Whether every world preset ``preset`` draws on ``task`` (``gym.make`` keywords: its
    nominal coefficients) lies inside ``robust``'s prior: ``{"inside": bool, "outside": [why]}``."""
    task = task or {}
    verdict = prior_verdict(
        preset_randomize(preset),
        registry.ROBUST_PRIOR,
        floor_friction=task.get("floor_friction", C.FLOOR_FRICTION),
        contact_friction=task.get("contact_friction", C.CONTACT_FRICTION),
    )
    return verdict.to_dict()


def carry_error(preset: str, task: dict[str, Any]) -> str | None:
    """Why the object of ``task`` cannot carry preset ``preset``'s CoM offset (None: it can):
    the env refuses an offset under which part of its floor pressure would turn negative."""
    if "com_offset" not in preset_randomize(preset):
        return None
    import gymnasium as gym

    import push_env

    try:
        gym.make(push_env.ENV_ID, **task, randomize=preset_randomize(preset)).close()
    except ValueError as exc:
        return f"world {preset!r} cannot be run on shape {task.get('shape', 'box')!r}: {exc}"
    return None


def default_presets(
    task: dict[str, Any] | None = None, presets: Sequence[str] | None = None
) -> list[str]:
    """The worlds of ``presets`` (default :func:`all_presets`) whose CoM offset the task's
    object can carry."""
    task = {k: v for k, v in (task or {}).items() if k != "randomize"}
    return [q for q in presets or all_presets() if carry_error(q, task) is None]


def _fits(name: str, shape: Any, observation: str) -> str | None:
    """Why policy ``name`` cannot run sensibly on ``shape`` with ``observation`` (None: it can).
    A shipped agent runs only on the shapes and the observation it was trained for."""
    spec = registry.make(name)
    needs = spec.env.get("observation")
    if needs is not None and needs != observation:
        return f"it needs observation {needs!r}"
    if name in pretrained.available():
        shapes, trained = pretrained.trained_for(name)
        if trained != observation:
            return f"it was trained with observation {trained!r}"
        if shape not in shapes:
            return f"it was trained on shapes {list(shapes)}"
    return None


def default_policies(shape: Any = "box", observation: str = "belief") -> list[str]:
    """Every registered policy whose extra is installed and that fits the task (a shipped
    agent only on its training shapes and observation), in registration order, but the slow
    ones of the arena (``experiments.compare.SLOW``: name them to run them)."""
    return [
        n for n in registry.installed() if n not in SLOW and _fits(n, shape, observation) is None
    ]


@dataclass(frozen=True)
class Setup:
    """What a run measures: policies x presets on one task, ``episodes`` seeds from ``seed``.

    ``task`` are ``gym.make`` keywords (shape, path, step_size, ...) without ``randomize`` and
    ``observation``; ``start`` the believed start poses (:class:`agents.tasks.StartPoses`)."""

    policies: tuple[str, ...]
    presets: tuple[str, ...]
    episodes: int
    seed: int
    observation: str = "belief"
    task: tuple[tuple[str, Any], ...] = ()
    start: StartPoses | None = None
    quick: bool = False

    def __post_init__(self) -> None:
        if self.episodes < 1:
            raise ValueError(f"episodes must be at least 1, got {self.episodes}")
        if self.observation not in OBSERVATIONS:
            raise ValueError(
                f"observation must be one of {list(OBSERVATIONS)}, got {self.observation!r}"
            )
        if not self.policies or not self.presets:
            raise ValueError("robustness needs at least one policy and one preset")
        for p in self.presets:
            preset_randomize(p)
            why = carry_error(p, dict(self.task))
            if why is not None:
                raise ValueError(why)
        shape = dict(self.task).get("shape", "box")
        for name in self.policies:
            why = _fits(name, shape, self.observation)
            if why is not None:
                raise ValueError(f"policy {name!r} cannot run on this task: {why}")

    @property
    def seeds(self) -> list[int]:
        """The episode seeds of every (policy, preset)."""
        return list(range(self.seed, self.seed + self.episodes))

    def task_of(self, preset: str) -> dict[str, Any]:
        """The ``gym.make`` keywords of the task in preset ``preset``'s world."""
        kw = {**dict(self.task), "observation": self.observation}
        randomize = preset_randomize(preset)
        return {**kw, "randomize": randomize} if randomize else kw

    def cells(self) -> list[tuple[str, str, list[EpisodeUnit]]]:
        """``(policy, preset, units)`` of every cell (a bad task raises gym.make's ValueError)."""
        return [
            (p, q, episode_units(p, self.task_of(q), self.seeds, start=self.start))
            for p in self.policies
            for q in self.presets
        ]


def command_line(setup: Setup, out: str | None = None) -> str:
    """The command that makes ``setup``'s document (without how it runs: backend, workers)."""
    args = ["sensorless-push", "robustness"]
    if setup.quick:
        args.append("--quick")
    args += ["--policies", ",".join(setup.policies), "--presets", ",".join(setup.presets)]
    args += ["--episodes", str(setup.episodes), "--seed", str(setup.seed)]
    if setup.observation != "belief":
        args += ["--observation", setup.observation]
    for key, value in setup.task:
        text = value if isinstance(value, str) else _json(value)
        args += [f"--{key.replace('_', '-')}", str(text)]
    if out is not None:
        args += ["--out", out]
    return shlex.join(args)


def _json(value: Any) -> str:
    import json

    return json.dumps(value, separators=(",", ":"))


def cell_summary(final: Sequence[float]) -> dict[str, Any]:
    """Median, p90, mean with its interval, and the success rate with its interval."""
    v = np.asarray(final, dtype=float)
    mean, lo, hi = mean_ci(v)
    rate, slo, shi = proportion_ci((v <= SUCCESS_M).astype(float))
    return {
        "final_error_median_m": float(np.median(v)),
        "final_error_p90_m": float(np.percentile(v, 90)),
        "final_error_mean_m": mean,
        "final_error_ci95_m": [lo, hi],
        "success_rate": rate,
        "success_ci95": [slo, shi],
    }


def _row(policy: str, preset: str, results: Sequence[Any], task: dict[str, Any]) -> dict[str, Any]:
    episodes = [{k: r.metrics()[k] for k in EPISODE_KEYS} for r in results]
    return {
        "policy": policy,
        "preset": preset,
        "randomize": preset_randomize(preset),
        "inside_prior": world_prior(preset, task)["inside"],
        "episodes": episodes,
        "pushes_mean": float(np.mean([e["pushes"] for e in episodes])),
        "summary": cell_summary([e["final_error_m"] for e in episodes]),
    }


class RobustnessInterrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`robustness`: ``doc`` holds the cells whose episodes all finished."""

    def __init__(self, doc: dict[str, Any]) -> None:
        super().__init__(f"robustness interrupted with {len(doc['rows'])} complete cells")
        self.doc = doc


def robustness(
    setup: Setup,
    *,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Run every cell of ``setup``; the JSON document (``rows`` in policy x preset order)."""
    t0 = time.perf_counter()
    cells = setup.cells()
    units = [u for _, _, us in cells for u in us]
    spans, at = [], 0
    for _, _, us in cells:
        spans.append(range(at, at + len(us)))
        at += len(us)

    def document(per_unit: Sequence[Any]) -> dict[str, Any]:
        rows, wall, ms = [], {}, {}
        for (policy, preset, _), span in zip(cells, spans, strict=True):
            if all(per_unit[i] is not None for i in span):
                results = [r for i in span for r in per_unit[i]]
                rows.append(_row(policy, preset, results, dict(setup.task)))
                wall.setdefault(policy, []).extend(r.wall_s for r in results)
                ms.setdefault(policy, {})[preset] = decision_ms(results)
        return _document(setup, rows, wall, ms, backend, workers, time.perf_counter() - t0)

    try:
        per_unit = run_units(
            run_episode_unit,
            units,
            backend=backend,
            workers=workers,
            address=address,
            progress=progress,
            desc="robustness",
        )
    except SweepInterrupted as exc:
        raise RobustnessInterrupted(document(exc.results)) from exc
    return document(per_unit)


def _document(
    setup: Setup,
    rows: list[dict[str, Any]],
    wall: dict[str, list[float]],
    ms: dict[str, dict[str, dict[str, float]]],
    backend: str,
    workers: int,
    wall_s: float,
) -> dict[str, Any]:
    return {
        "command": command_line(setup),
        "quick": setup.quick,
        "policies": list(setup.policies),
        # the shipped agents' training seeds, and which seed's model ran here (the median's)
        "training": {
            p: pretrained.training_of(p) for p in setup.policies if p in pretrained.available()
        },
        "presets": list(setup.presets),
        "randomize": {p: preset_randomize(p) for p in setup.presets},
        # robust's prior, and whether each world lies inside it (prior_verdict, computed)
        "prior": prior_of(),
        "inside_prior": {p: world_prior(p, dict(setup.task)) for p in setup.presets},
        "task": dict(setup.task),
        "start": None if setup.start is None else [setup.start.xy, setup.start.theta],
        "observation": setup.observation,
        "episodes": setup.episodes,
        "seeds": [setup.seeds[0], setup.seeds[-1]],
        "success_m": SUCCESS_M,
        "interval": f"{MEAN_INTERVAL} (mean), Wilson (success rate), {CONFIDENCE:.0%}",
        "rows": rows,
        "run": {  # how it ran: the only part that differs between backends and runs
            "backend": backend,
            "workers": workers,
            "wall_s": wall_s,
            "episode_wall_s": {p: float(np.mean(w)) for p, w in wall.items()},
            "decision_ms": ms,  # policy -> preset -> median, p99 of one decision [ms]
            "machine": f"{platform.machine()}, {os.cpu_count()} cores",
            "python": platform.python_version(),
        },
    }


def untimed(doc: dict[str, Any]) -> dict[str, Any]:
    """``doc`` without its ``run`` part: what any backend and worker count must reproduce."""
    return {k: v for k, v in doc.items() if k != "run"}
