"""``robust`` beyond its prior: out-of-prior worlds, in-prior presets and the tails on other tasks.

``python -m studies.robust_beyond_prior.study --out studies/robust_beyond_prior/study.json``
runs each configuration of :data:`CANDIDATES` (changes to robust's settings and prior before
this study, :data:`BASE_SETTINGS` and :data:`BASE_PRIOR`) on every cell of :data:`CELLS`: the
default task in the nominal world, under every in-prior preset of
:data:`push_env.randomize.PRESETS` (``all`` included) and in every world of
:data:`push_env.randomize.OUT_OF_PRIOR`; and the tails tasks (the triangle, the Z, an L, a
pentagon, the straight and the arc paths: ``experiments.report.manifest.PRIOR_TASKS``) under
``--randomize all``. Only **tuning seeds** run here (``--seeds``, default 0-49).

It reuses the tuning study's replay (``studies.tune_robust.study.PlanReplay``): a sensorless
planner sees the same observations in every episode of a task, so each configuration is
planned once per task (an ordinary episode in the nominal world) and the plan is replayed in
every other episode, each observation checked against the plan's (an episode whose
observations differ is run again with the planner: ``replanned``). Each cell reports the
median, p90 and worst final error; the decision times are those of the planned episodes (one
core, the other busy), median and p99 over every decision.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import asdict, replace
from typing import Any

import numpy as np

from baselines import registry
from baselines.particles import ParticlePlanner, ParticleSettings
from baselines.plan_selection import PlanSelector
from calibrate.task_models import TaskModels
from calibrate.variants import PhysicsPrior, variant_models
from push_env.randomize import OUT_OF_PRIOR, PRESETS
from push_env.rollout import run_episode
from push_env.seeds import TUNING, check_not_reporting
from studies.common import Recorder, digest, robust_env, stamped
from studies.tune_robust.study import PlanReplay, replayed_errors

__all__ = [
    "BASE_PRIOR",
    "BASE_SETTINGS",
    "CANDIDATES",
    "CELLS",
    "TARGETS",
    "TASKS",
    "run_candidate",
    "study",
]

#: robust's settings and prior before this study (fixed here: the study reruns the same after
#: robust moves); a candidate is a change to these
BASE_SETTINGS = ParticleSettings(
    orientation_weight=80.0, lateral_weight=2.0, accept_error=0.015, end_statistic="median"
)
BASE_PRIOR = PhysicsPrior()
#: the tasks (gym.make keywords): the default box task and the tails tasks
#: (experiments.report.manifest.PRIOR_TASKS, as keywords)
TASKS: dict[str, dict[str, Any]] = {
    "default": {},
    "triangle": {"shape": "triangle"},
    "z_shape": {"shape": "z_shape"},
    "l_shape": {"shape": [[0, 0], [0.6, 0], [0.6, 0.2], [0.2, 0.2], [0.2, 0.5], [0, 0.5]]},
    "pentagon": {
        "shape": [[0.0, 0.3], [-0.285, 0.093], [-0.176, -0.243], [0.176, -0.243], [0.285, 0.093]]
    },
    "straight": {"path": "straight"},
    "arc": {"path": "arc"},
}
IN_PRIOR = ["nominal", *(p for p in PRESETS if p not in OUT_OF_PRIOR)]
TAILS_PRESET = "all"
#: the cells: (task, preset)
CELLS: list[tuple[str, str]] = [
    *(("default", p) for p in IN_PRIOR),
    *(("default", p) for p in OUT_OF_PRIOR),
    *((t, TAILS_PRESET) for t in TASKS if t != "default"),
]
#: the targets: (median, p90, worst) bounds [m] of each kind of cell (None: no bound)
TARGETS: dict[str, tuple[float, float | None, float | None]] = {
    "out_of_prior": (0.05, 0.12, None),
    "nominal": (0.015, None, None),
    "preset": (0.03, 0.08, None),
    "all": (0.05, 0.12, None),
    "tails": (0.06, 0.15, 0.30),
}
DECISION_TARGETS_MS = (50.0, 100.0)  # median, p99 of one decision on one core
DEFAULT_SEEDS = tuple(TUNING[:50])
#: the wide prior's ranges: what ordinary materials and the box's floor span
#: (push_env.randomize: CONTACT_SLIPPERY..CONTACT_GRIPPY, FLOOR_SLIPPERY..FLOOR_GRIPPY, COM_FAR)
WIDE = {
    "com_offset": 0.08,
    "contact_friction": (0.1, 0.8),
    "floor_friction": (0.1, 0.6),
    "slide_rotation_exponent": 0.5,
}
K05 = {"slide_rotation_exponent": 0.5}
#: the plans a selector chooses among: orientation prices x targets ahead
SELECT6 = {
    "plans": [
        {"orientation_weight": w, "lookahead_steps": a}
        for w in (40.0, 80.0)
        for a in (0.3, 0.5, 0.7)
    ],
    "core_worlds": 8,
}
MIX8 = [{**K05, "n_variants": 8}, {**WIDE, "n_variants": 24}]
#: name -> (ParticleSettings changes, PhysicsPrior changes from the base, or a list of them:
#: a mixture whose worlds are those of each prior in turn)
CANDIDATES: dict[str, tuple[dict[str, Any], dict[str, Any] | list[dict[str, Any]]]] = {
    "narrow": ({}, {}),
    "narrow-k05": ({}, K05),
    "wide16": ({}, WIDE),
    "wide32": ({}, {**WIDE, "n_variants": 32}),
    "wide64": ({}, {**WIDE, "n_variants": 64}),
    "wide32-nominal": ({}, {**WIDE, "n_variants": 32, "nominal_share": 0.25}),
    "mix16+16": ({}, [K05, WIDE]),
    "wide32-cvar": ({"risk_weight": 1.0}, {**WIDE, "n_variants": 32}),
    "wide32-cvar-end": ({"risk_weight": 1.0, "end_risk_weight": 1.0}, {**WIDE, "n_variants": 32}),
    "wide32-end": ({"end_risk_weight": 1.0}, {**WIDE, "n_variants": 32}),
    "mix-core": ({"end_worlds": 16}, [K05, WIDE]),
    "mix-core8": ({"end_worlds": 8}, [{**K05, "n_variants": 8}, {**WIDE, "n_variants": 24}]),
    "mix-core-cvar": ({"end_worlds": 16, "risk_weight": 1.0}, [K05, WIDE]),
    "mix8-end": ({"end_worlds": 8, "end_risk_weight": 0.5}, MIX8),
    "mix8-end1": ({"end_worlds": 8, "end_risk_weight": 1.0}, MIX8),
    "mix8-cvar": ({"end_worlds": 8, "risk_weight": 1.0}, MIX8),
    "mix8-cvar-end": ({"end_worlds": 8, "risk_weight": 1.0, "end_risk_weight": 0.5}, MIX8),
    "mix8-all": ({}, MIX8),
    "mix8-cvar-all": ({"risk_weight": 1.0}, MIX8),
    "select6": ({"end_worlds": 8, "select": {**SELECT6, "tail_weight": 0.2}}, MIX8),
    "select6-t0": ({"end_worlds": 8, "select": {**SELECT6, "tail_weight": 0.0}}, MIX8),
    "select6-t1": ({"end_worlds": 8, "select": {**SELECT6, "tail_weight": 1.0}}, MIX8),
    "judged": ({}, {}),  # filled below
}
#: the plans of the judged selector: robust's narrow plan and the mixture's
JUDGED_PLANS = [
    {"prior": {}},
    {"prior": K05},
    *(
        {"prior": MIX8, "orientation_weight": w, "lookahead_steps": a, "end_worlds": e}
        for w in (40.0, 80.0)
        for a in (0.3, 0.5)
        for e in (8, 0)
    ),
]
for _t in (0.0, 0.1, 0.3):
    CANDIDATES[f"judged-t{_t:g}"] = (
        {"select": {"plans": JUDGED_PLANS, "judge": MIX8, "core_worlds": 8, "tail_weight": _t}},
        {},
    )
del CANDIDATES["judged"]
CANDIDATES.update({n: ({"registry": n}, {}) for n in ("robust", "robust-narrow")})
CANDIDATES["mix-core8-cvar"] = ({"end_worlds": 8, "risk_weight": 2.0}, MIX8)
CANDIDATES["select-narrow"] = (
    {
        "select": {
            "plans": JUDGED_PLANS[:2],
            "judge": MIX8,
            "core_worlds": 8,
            "tail_weight": 0.3,
        }
    },
    {},
)
#: the record's candidates (the ablation): robust before, robust, and each part of it alone
RECORD = (
    "robust-narrow",
    "robust",
    "judged-t0",
    "select-narrow",
    "mix-core8",
    "mix-core8-cvar",
)


def kind(task: str, preset: str) -> str:
    """Which targets a cell is held to (a key of :data:`TARGETS`)."""
    if task != "default":
        return "tails"
    if preset in OUT_OF_PRIOR:
        return "out_of_prior"
    return preset if preset in ("nominal", "all") else "preset"


def cell_name(task: str, preset: str) -> str:
    """A cell's key in the JSON: the preset for the default task, else ``task/preset``."""
    return preset if task == "default" else f"{task}/{preset}"


class _Timed(Recorder):
    """A recorder of the observations, actions and each decision's wall time [s]."""

    def __init__(self, policy: Any) -> None:
        super().__init__(policy)
        self.observations: list[np.ndarray] = []
        self.times: list[float] = []

    def predict(self, observation: Any, **kwargs: Any) -> tuple[Any, Any]:
        self.observations.append(np.array(observation, copy=True))
        t0 = time.perf_counter()
        out = super().predict(observation, **kwargs)
        self.times.append(time.perf_counter() - t0)
        return out


def models_of(task: Any, prior: Any) -> list[Any]:
    """The worlds' models of ``prior`` (changes to the base prior, or a list: a mixture)."""
    priors = prior if isinstance(prior, list) else [prior]
    tm = TaskModels.of_task(task)
    return [m for p in priors for m in variant_models(tm, replace(BASE_PRIOR, **p))]


def build(task: Any, settings: dict[str, Any], prior: Any) -> Any:
    """The planner of the configuration (changes to the base) for ``task``; with a
    ``select`` entry in ``settings`` ({"plans": [settings changes, each with its own "prior"
    or the candidate's], "judge": a prior or None, "core_worlds", "tail_weight"}) a
    :class:`PlanSelector` over one planner per plan."""
    if "registry" in settings:  # a registered planner as it ships
        return registry.make(settings["registry"]).build(task)
    settings = dict(settings)
    select = settings.pop("select", None)
    base = replace(BASE_SETTINGS, **settings)
    if select is None:
        return ParticlePlanner.from_task(task, models_of(task, prior), base)
    select = dict(select)
    plans = []
    for p in select.pop("plans"):
        p = dict(p)
        models = models_of(task, p.pop("prior", prior))
        plans.append(ParticlePlanner.from_task(task, models, replace(base, **p)))
    judge = select.pop("judge", None)
    if judge is not None:
        judge = ParticlePlanner.from_task(task, models_of(task, judge), BASE_SETTINGS)
    return PlanSelector(plans, task, judge=judge, **select)


def stats(errors: list[float]) -> dict[str, float]:
    """Median, p90 and worst of final errors [m]."""
    e = np.asarray(errors)
    return {
        "median_m": float(np.median(e)),
        "p90_m": float(np.percentile(e, 90)),
        "worst_m": float(e.max()),
    }


def verdict(task: str, preset: str, s: dict[str, float]) -> bool:
    """Whether a cell's statistics meet its targets."""
    bounds = TARGETS[kind(task, preset)]
    values = (s["median_m"], s["p90_m"], s["worst_m"])
    return all(b is None or v <= b for v, b in zip(values, bounds, strict=True))


def run_candidate(
    name: str,
    settings: dict[str, Any],
    prior: Any,
    seeds: tuple[int, ...] = DEFAULT_SEEDS,
    cells: list[tuple[str, str]] = CELLS,
) -> dict[str, Any]:
    """Plan the configuration once per task, replay it in every cell x seed."""
    check_not_reporting(seeds, "studies.robust_beyond_prior")
    out: dict[str, Any] = {}
    plans: dict[str, str] = {}
    foreseen: dict[str, list[float]] = {}  # each particle's distance from the end, foreseen
    built: dict[str, dict[str, Any]] = {}  # build time [s] (a selector's choice) per task
    times: list[float] = []
    replanned = 0
    for task in dict.fromkeys(t for t, _ in cells):
        nominal = robust_env(None, **TASKS[task])
        t0 = time.perf_counter()
        policy = build(nominal.unwrapped.task, settings, prior)
        built[task] = {"build_s": time.perf_counter() - t0, "plan": getattr(policy, "choice", None)}
        recorder = _Timed(policy)
        run_episode(nominal, recorder, seeds[0])
        end = np.asarray(nominal.unwrapped.task.path.end)
        foreseen[task] = np.hypot(*(policy.foreseen[:, :2] - end).T).tolist()
        times += recorder.times
        plans[task] = digest(recorder.actions)
        replay = PlanReplay(recorder.observations, recorder.actions)
        for preset in (p for t, p in cells if t == task):
            world = robust_env(None if preset == "nominal" else preset, **TASKS[task])
            errors, again = replayed_errors(world, replay, policy, seeds)
            replanned += again
            s = stats(errors)
            out[cell_name(task, preset)] = {
                **s,
                "kind": kind(task, preset),
                "met": verdict(task, preset, s),
                "final_errors_m": errors,
            }
    ms = 1e3 * np.asarray(times)
    return {
        "name": name,
        "settings": settings,
        "prior": prior,
        "plans": plans,
        "foreseen_m": foreseen,
        "built": built,
        "decision_ms": {"median": float(np.median(ms)), "p99": float(np.percentile(ms, 99))},
        "replanned": replanned,
        "cells_met": sum(c["met"] for c in out.values()),
        "cells": out,
    }


def summary_line(row: dict[str, Any]) -> str:
    """One line per cell: median / p90 / worst, and whether it meets its targets."""
    lines = [f"{row['name']}: {row['cells_met']}/{len(row['cells'])} met, {row['decision_ms']}"]
    for k, c in row["cells"].items():
        mark = "ok" if c["met"] else "--"
        lines.append(f"  {k:20s} {c['median_m']:.3f} {c['p90_m']:.3f} {c['worst_m']:.3f} {mark}")
    return "\n".join(lines)


def study(names: list[str], seeds: tuple[int, ...] = DEFAULT_SEEDS) -> dict[str, Any]:
    """Every named candidate's row, as one JSON document."""
    check_not_reporting(seeds, "studies.robust_beyond_prior")
    t0 = time.perf_counter()
    rows = []
    for n in names:
        settings, prior = CANDIDATES[n]
        rows.append(run_candidate(n, settings, prior, seeds))
        print(summary_line(rows[-1]), flush=True)
    return {
        "command": "python -m studies.robust_beyond_prior.study --out "
        f"studies/robust_beyond_prior/study.json --seeds {seeds[0]}-{seeds[-1]} "
        f"--candidates {','.join(names)}",
        "seeds": [seeds[0], seeds[-1]],
        "base": {"settings": asdict(BASE_SETTINGS), "prior": asdict(BASE_PRIOR)},
        "tasks": TASKS,
        "targets": {k: list(v) for k, v in TARGETS.items()},
        "decision_targets_ms": list(DECISION_TARGETS_MS),
        "candidates": rows,
        "wall_s": time.perf_counter() - t0,
    }


def _seeds(text: str) -> tuple[int, ...]:
    lo, hi = (int(x) for x in text.split("-"))
    return tuple(range(lo, hi + 1))


def main(argv: list[str] | None = None) -> None:
    """Command line: run the candidates and write the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="the JSON file to write")
    ap.add_argument("--seeds", default="0-49", help="tuning seeds LOW-HIGH (inclusive)")
    ap.add_argument("--candidates", default=",".join(RECORD))
    args = ap.parse_args(argv)
    doc = stamped(study(args.candidates.split(","), _seeds(args.seeds)))  # before --out exists
    with open(args.out, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
