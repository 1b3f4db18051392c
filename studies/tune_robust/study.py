"""Tuning ``robust`` on the tuning seeds, every accuracy target at once.

``python -m studies.tune_robust.study --out studies/tune_robust/tuning.json --workers 2`` tries a
seeded sample of ``robust``'s settings (:data:`GRID`) on every accuracy target: the default
task in the nominal world and under every ``--randomize`` preset, and the triangle and the Z
under ``all`` (:data:`CELLS`), on the **tuning seeds** 0-49 only (the reporting seeds 1000-1019
are never run here). It picks the candidate whose worst target ratio is least: each cell's
median over its median bound and its p90 over its p90 bound, where the issue sets one
(:mod:`experiments.targets`); the candidate's score is the
largest of these, ties broken by their mean. The L-shape, the pentagon, the straight path and
the arc stay out of it: they are the shapes and paths the tuning never saw.

A sensorless planner sees the same observations in every episode of a task, whatever the
world or the start pose draws: the belief does not depend on them. So each candidate is
planned once (an ordinary episode in the nominal world) and its plan, the actions with the
observations they answered, is **replayed** in every other episode; at every step the
replayed observation must equal the planned one bit for bit, or the episode is run again
with the planner itself (``replanned`` counts those). A replay is then exactly the episode
the planner would have pushed, 100 times cheaper (one plan per task). The planner's decision
time is the planned default-task episode's (one core, the machine's other core busy).

``n_particles`` stays at robust's 64 (the decision-time budget of 50 ms, p99 28.9 ms now);
the prior's ranges stay as stated (they are what the robot is told, not a knob).
``docs/robustness/README.md`` renders the result (``experiments.report.robustness``).
"""

from __future__ import annotations

import argparse
import itertools
import json
import time
from dataclasses import asdict, dataclass, replace
from typing import Any

import gymnasium as gym
import numpy as np

from baselines.particles import ParticlePlanner, ParticleSettings
from calibrate.task_models import TaskModels
from calibrate.variants import PhysicsPrior, variant_models
from experiments.sweep import run_units
from experiments.targets import TARGETS, TASK_TARGETS
from push_env.rollout import run_episode
from push_env.seeds import TUNING, check_not_reporting
from studies.common import Recorder, digest, robust_env, stamped

__all__ = [
    "BASE_PRIOR",
    "CELLS",
    "BASE_SETTINGS",
    "GRID",
    "TUNING_SEEDS",
    "Candidate",
    "PlanReplay",
    "ReplayMismatch",
    "replayed_errors",
    "build",
    "candidates",
    "rank",
    "run_candidate",
    "score",
    "annotate",
    "study",
]

#: robust's settings before this tuning (2026-12-21): the candidates are changes to these, and
#: "shipped" is these unchanged (fixed here, so the sweep reruns the same after robust moves)
BASE_SETTINGS = ParticleSettings(orientation_weight=30.0, end_statistic="median")
BASE_PRIOR = PhysicsPrior()
TUNING_SEEDS = tuple(TUNING[:50])  # the first 50 seeds of the tuning block (push_env.seeds)
#: the task keywords of the tasks tuned on (their names are those of TASK_TARGETS)
TASKS: dict[str, dict[str, Any]] = {
    "default": {},
    "triangle": {"shape": "triangle"},
    "z_shape": {"shape": "z_shape"},
}
#: (task, preset) -> (median bound, p90 bound or None) [m]: the accuracy targets
CELLS: dict[tuple[str, str], tuple[float, float | None]] = {
    **{("default", preset): bounds for preset, bounds in TARGETS.items()},
    **{(task, "all"): (bound, None) for task, bound in TASK_TARGETS.items()},
}
#: robust's settings that the sample draws from: ParticleSettings fields, then PhysicsPrior
#: fields prefixed "prior." (the prior's design, never its ranges)
GRID: dict[str, tuple[Any, ...]] = {
    "orientation_weight": (20.0, 30.0, 45.0, 60.0, 80.0),
    "lateral_weight": (0.5, 1.0, 2.0),
    "lookahead_steps": (0.3, 0.5, 0.7),
    "accept_error": (0.005, 0.01, 0.015),
    "prior.n_variants": (16, 32),
    "prior.nominal_share": (0.0, 0.25),
}
PRIOR_KEY = "prior."  # GRID's prefix of PhysicsPrior fields
N_CANDIDATES = 48  # the shipped settings and 47 drawn without replacement from GRID
SAMPLE_SEED = 12


@dataclass(frozen=True)
class Candidate:
    """One setting of robust: changes to :data:`BASE_SETTINGS` and to :data:`BASE_PRIOR`."""

    name: str
    settings: tuple[tuple[str, Any], ...]
    prior: tuple[tuple[str, Any], ...]
    seeds: tuple[int, ...] = TUNING_SEEDS


class ReplayMismatch(RuntimeError):
    """The replayed episode saw an observation the plan was not made on."""


class PlanReplay:
    """A policy that pushes a recorded plan, checking each observation against the recording."""

    def __init__(self, observations: list[np.ndarray], actions: list[np.ndarray]) -> None:
        self.observations, self.actions = observations, actions
        self.i = 0

    def predict(self, observation: Any, **kwargs: Any) -> tuple[Any, None]:
        start = kwargs.get("episode_start")
        if start is not None and bool(np.asarray(start).any()):
            self.i = 0
        i = self.i
        if i >= len(self.actions) or not np.array_equal(observation, self.observations[i]):
            raise ReplayMismatch(f"step {i}: the observation differs from the plan's")
        self.i += 1
        return self.actions[i].copy(), None


def replayed_errors(
    world: gym.Env, replay: PlanReplay, policy: Any, seeds: Any
) -> tuple[list[float], int]:
    """Final errors [m] of ``replay`` on each seed in ``world``, each episode whose
    observations leave the plan run again with ``policy``; and how many were."""
    errors, replanned = [], 0
    for seed in seeds:
        try:
            result = run_episode(world, replay, seed)
        except ReplayMismatch:
            replanned += 1
            result = run_episode(world, policy, seed)
        errors.append(result.final_error_m)
    return errors, replanned


class _Observing(Recorder):
    """A recorder that keeps the observations too."""

    def __init__(self, policy: Any) -> None:
        super().__init__(policy)
        self.observations: list[np.ndarray] = []

    def predict(self, observation: Any, **kwargs: Any) -> tuple[Any, Any]:
        self.observations.append(np.array(observation, copy=True))
        return super().predict(observation, **kwargs)


def candidates(n: int = N_CANDIDATES, seed: int = SAMPLE_SEED) -> list[Candidate]:
    """The settings before the tuning first ("shipped"), then ``n - 1`` distinct grid points
    (seeded)."""
    keys = list(GRID)
    grid = list(itertools.product(*GRID.values()))
    shipped = BASE_SETTINGS, BASE_PRIOR
    rng = np.random.default_rng(seed)
    out = [Candidate("shipped", (), ())]
    for j in rng.permutation(len(grid)):
        if len(out) == n:
            break
        point = dict(zip(keys, grid[j], strict=True))
        settings = tuple((k, v) for k, v in point.items() if not k.startswith(PRIOR_KEY))
        prior = tuple(
            (k.removeprefix(PRIOR_KEY), v) for k, v in point.items() if k.startswith(PRIOR_KEY)
        )
        same = replace(shipped[0], **dict(settings)) == shipped[0] and (
            replace(shipped[1], **dict(prior)) == shipped[1]
        )
        if not same:
            out.append(Candidate(f"c{len(out):02d}", settings, prior))
    return out


def cell_name(task: str, preset: str) -> str:
    """A cell's key in the JSON: the preset for the default task, else ``task/preset``."""
    return preset if task == "default" else f"{task}/{preset}"


def env(task: str, preset: str) -> gym.Env:
    """robust's env of ``task`` (a key of :data:`TASKS`) in the world of ``preset``."""
    return robust_env(None if preset == "nominal" else preset, **TASKS[task])


def build(task: Any, c: Candidate) -> ParticlePlanner:
    """The planner of candidate ``c`` for ``task``."""
    models = variant_models(TaskModels.of_task(task), replace(BASE_PRIOR, **dict(c.prior)))
    return ParticlePlanner.from_task(task, models, replace(BASE_SETTINGS, **dict(c.settings)))


def _stats(errors: np.ndarray) -> dict[str, float]:
    return {"median_m": float(np.median(errors)), "p90_m": float(np.percentile(errors, 90))}


def ratios(
    cells: dict[str, dict[str, float]], tasks: tuple[str, ...] = tuple(TASKS)
) -> dict[str, float]:
    """Each target's ratio, value / bound, by target (``cells``: :func:`cell_name` -> stats),
    over the targets of ``tasks``."""
    out = {}
    for (task, preset), (med_bound, p90_bound) in CELLS.items():
        if task not in tasks:
            continue
        name = cell_name(task, preset)
        out[f"{name} median"] = cells[name]["median_m"] / med_bound
        if p90_bound is not None:
            out[f"{name} p90"] = cells[name]["p90_m"] / p90_bound
    return out


def score(
    cells: dict[str, dict[str, float]], tasks: tuple[str, ...] = tuple(TASKS)
) -> tuple[float, float]:
    """(worst, mean) target ratio over the accuracy targets of ``tasks`` (:func:`ratios`): the
    pick is the candidate of least score."""
    r = list(ratios(cells, tasks).values())
    return float(max(r)), float(np.mean(r))


def rank(row: dict[str, Any]) -> tuple[float, float]:
    """A candidate row's place in the ranking (least first): its recorded score."""
    return row["worst_ratio"], row["mean_ratio"]


def _plan(task: str, c: Candidate) -> tuple[ParticlePlanner, _Observing, Any, float]:
    """Candidate ``c``'s planner on ``task``, its recorded episode in the nominal world (the
    first seed), and that episode's wall time [s]."""
    nominal = env(task, "nominal")
    policy = build(nominal.unwrapped.task, c)
    recorder = _Observing(policy)
    t0 = time.perf_counter()
    planned = run_episode(nominal, recorder, c.seeds[0])
    return policy, recorder, planned, time.perf_counter() - t0


def run_candidate(c: Candidate) -> dict[str, Any]:
    """Plan ``c`` once per task, replay it in every cell x seed: final errors and the plans'
    facts."""
    cells: dict[str, Any] = {}
    plans: dict[str, str] = {}
    replanned = 0
    for task in TASKS:
        policy, recorder, planned, plan_s = _plan(task, c)
        if task == "default":
            default, default_s = planned, plan_s  # the decision time reported
        plans[task] = digest(recorder.actions)
        replay = PlanReplay(recorder.observations, recorder.actions)
        for preset in (p for t, p in CELLS if t == task):
            errors, again = replayed_errors(env(task, preset), replay, policy, c.seeds)
            replanned += again
            cells[cell_name(task, preset)] = {**_stats(np.array(errors)), "final_errors_m": errors}
    return annotate(
        {
            "name": c.name,
            "settings": dict(c.settings),
            "prior": dict(c.prior),
            "plans": plans,
            "pushes": default.pushes,
            "decision_ms": 1e3 * default.decision_s / default.pushes,
            "plan_s": default_s,
            "replanned": replanned,
            "cells": cells,
        }
    )


def annotate(row: dict[str, Any]) -> dict[str, Any]:
    """``row`` with every score the report shows written in, recomputed from its cells: each
    target's ratio, the score over every target and over the default task's alone."""
    cells = row["cells"]
    row = {**row, "ratios": ratios(cells)}
    row["worst_ratio"], row["mean_ratio"] = score(cells)
    row["default_worst_ratio"], row["default_mean_ratio"] = score(cells, tasks=("default",))
    return row


def study(
    n: int = N_CANDIDATES,
    workers: int = 1,
    seeds: tuple[int, ...] = TUNING_SEEDS,
    progress: bool = True,
) -> dict[str, Any]:
    """Every candidate's row and the one picked, as one JSON document."""
    check_not_reporting(seeds, "studies.tune_robust")
    t0 = time.perf_counter()
    units = [replace(c, seeds=seeds) for c in candidates(n)]
    rows = run_units(run_candidate, units, workers=workers, progress=progress, desc="candidates")
    best = min(rows, key=rank)
    return {
        "command": f"python -m studies.tune_robust.study --out studies/tune_robust/tuning.json "
        f"--candidates {n} --workers {workers}",
        "seeds": [seeds[0], seeds[-1]],
        "shipped": {
            "settings": asdict(BASE_SETTINGS),
            "prior": asdict(BASE_PRIOR),
        },
        "grid": {k: list(v) for k, v in GRID.items()},
        "sample_seed": SAMPLE_SEED,
        "tasks": TASKS,
        "targets": {cell_name(*k): list(v) for k, v in CELLS.items()},
        "candidates": rows,
        "picked": best["name"],
        "wall_s": time.perf_counter() - t0,
    }


def main(argv: list[str] | None = None) -> None:
    """Command line: run the sweep and write its JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="the JSON file to write")
    ap.add_argument("--candidates", type=int, default=N_CANDIDATES)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--no-progress", action="store_true")
    args = ap.parse_args(argv)
    if args.candidates < 1:
        raise ValueError(f"--candidates must be >= 1, got {args.candidates}")
    doc = study(args.candidates, args.workers, progress=not args.no_progress)
    with open(args.out, "w") as f:
        json.dump(stamped(doc), f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
