"""Why ``robust`` misses its ``contact`` target: a study on the tuning seeds.

``python -m studies.contact_study.study --out studies/contact_study/contact_study.json`` runs three
measurements, all on the default task and the tuning seeds 0-19 (never the reporting seeds):

- **open loop**: ``robust`` under ``--randomize contact``. A sensorless planner sees the same
  observations in every episode, so it pushes the same plan every time; the study records each
  episode's plan digest, the contact coefficient the world drew (read from the env *after* the
  episode, for the study only: the policy never sees it) and where the object ended, along and
  across the path's last tangent;
- **settings**: the same episodes with one of robust's settings, or its prior's, changed;
- **variant accuracy**: per push, how far the prior's world models (:mod:`calibrate.variants`)
  are from pymunk pushes in worlds with those parameters, beside the nominal model.

``docs/robustness/README.md`` renders it (``experiments.report.robustness.study_section``).
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import asdict, replace
from typing import Any

import numpy as np
from scipy.stats import spearmanr
from tqdm import tqdm

from calibrate.pushes import random_lines
from calibrate.task_models import TaskModels
from calibrate.variants import PhysicsPrior, Variant, variant_model, world_pushes
from push_env.rollout import run_episode
from push_env.seeds import TUNING, check_not_reporting
from studies.common import Recorder, digest, robust_env, robust_planner, stamped

__all__ = ["SETTINGS", "WORLDS", "open_loop", "settings_sweep", "study", "variant_accuracy"]

TUNING_SEEDS = tuple(TUNING[:20])  # the first 20 seeds of the tuning block (push_env.seeds)
PRESET = "contact"
#: name -> (changes to ROBUST_SETTINGS, changes to PRIOR): what the sweep tries
SETTINGS: dict[str, tuple[dict[str, Any], dict[str, Any]]] = {
    "shipped": ({}, {}),
    "orientation price 60": ({"orientation_weight": 60.0}, {}),
    "orientation price 100": ({"orientation_weight": 100.0}, {}),
    "lateral weight 0.5": ({"lateral_weight": 0.5}, {}),
    "lateral weight 2": ({"lateral_weight": 2.0}, {}),
    "target 0.3 steps ahead": ({"lookahead_steps": 0.3}, {}),
    "target 1 step ahead": ({"lookahead_steps": 1.0}, {}),
    "128 particles": ({"n_particles": 128}, {}),
    "32 worlds": ({}, {"n_variants": 32}),
    "worlds on a Latin hypercube": ({}, {"design": "lhs"}),
}
#: worlds of the accuracy check: (CoM offset [m], contact, floor coefficient)
WORLDS = (
    Variant((0.0, 0.0), 0.35, 0.35),  # the nominal world: the models' floor
    Variant((0.0, 0.0), 0.25, 0.35),
    Variant((0.0, 0.0), 0.45, 0.35),
    Variant((0.03, 0.0), 0.35, 0.35),
    Variant((0.0, -0.03), 0.45, 0.45),
)
ACCURACY_PUSHES = 150


def open_loop(
    seeds: tuple[int, ...] = TUNING_SEEDS,
    preset: str = PRESET,
    settings: dict[str, Any] | None = None,
    prior: dict[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """Each episode of robust (with these changes): plan digest, drawn world, final offset,
    and what the planner itself foresaw: the median distance of its particles (pose x prior
    world) from the path's end after its last push."""
    check_not_reporting(seeds, "studies.contact_study")
    env = robust_env(preset)
    task = env.unwrapped.task
    policy = robust_planner(task, settings or {}, prior or {})
    path = task.path
    tangent = np.asarray(path.tangent_at(path.length - 1e-6))
    rows = []
    for seed in seeds:
        recorder = Recorder(policy)
        result = run_episode(env, recorder, seed)
        truth = env.unwrapped.world_truth  # after the episode, for the study only
        off = np.asarray(result.true_poses[-1][:2]) - np.asarray(path.end)
        rows.append(
            {
                "seed": seed,
                "plan": digest(recorder.actions),
                "pushes": result.pushes,
                "contact_friction": truth.get("contact_friction"),
                "final_error_m": result.final_error_m,
                "along_m": float(off @ tangent),
                "across_m": float(tangent[0] * off[1] - tangent[1] * off[0]),
                "foreseen_median_m": float(
                    np.median(np.hypot(*(policy.foreseen[:, :2] - np.asarray(path.end)).T))
                ),
            }
        )
    return rows


def _stats(rows: list[dict[str, Any]]) -> dict[str, float]:
    e = np.array([r["final_error_m"] for r in rows])
    return {
        "median_m": float(np.median(e)),
        "p90_m": float(np.percentile(e, 90)),
        "foreseen_median_m": rows[0]["foreseen_median_m"],
    }


def settings_sweep(
    seeds: tuple[int, ...] = TUNING_SEEDS, preset: str = PRESET, progress: bool = True
) -> list[dict[str, Any]]:
    """:data:`SETTINGS` on the same episodes: median and p90 of the final error."""
    out = []
    for name, (settings, prior) in tqdm(SETTINGS.items(), disable=not progress, desc="settings"):
        rows = open_loop(seeds, preset, settings, prior)
        out.append({"name": name, "settings": settings, "prior": prior, **_stats(rows)})
    return out


def variant_accuracy(worlds: tuple[Variant, ...] = WORLDS) -> list[dict[str, Any]]:
    """Per push, the mean error of the prior's model of each world and of the nominal model,
    against pymunk pushes in that world (random pusher lines, never used to build either)."""
    env = robust_env(None)
    task = env.unwrapped.task
    models = TaskModels.of_task(task)
    c, d, length = random_lines(
        task.polygon, task.world_params.pusher_radius, ACCURACY_PUSHES, seed=3, step_size=0.18
    )
    out = []
    for v in worlds:
        truth = world_pushes(task.polygon, task.world_params, v, c, d, length)
        row: dict[str, Any] = {"world": asdict(v)}
        for name, model in (("variant", variant_model(models, v)), ("nominal", models.calibrated)):
            e = model.predict(np.zeros(3), c, d, length) - truth
            row[f"{name}_mm"] = float(1e3 * np.hypot(e[:, 0], e[:, 1]).mean())
            row[f"{name}_deg"] = float(np.degrees(np.abs(e[:, 2]).mean()))
        out.append(row)
    return out


def study(progress: bool = True) -> dict[str, Any]:
    """The whole study as one JSON document."""
    t0 = time.perf_counter()
    accuracy = variant_accuracy()
    rows = open_loop()
    mu = np.array([r["contact_friction"] for r in rows])
    along = np.array([r["along_m"] for r in rows])
    slope, intercept = np.polyfit(mu, along, 1)
    prior = PhysicsPrior()
    coverage = {
        name: [v.contact_friction for v in replace(prior, design=name).variants()]
        for name in ("r2", "lhs")
    }
    sweep = settings_sweep(progress=progress)
    return {
        "command": "python -m studies.contact_study.study "
        "--out studies/contact_study/contact_study.json",
        "preset": PRESET,
        "seeds": [TUNING_SEEDS[0], TUNING_SEEDS[-1]],
        "open_loop": rows,
        "plans": sorted({r["plan"] for r in rows}),
        "along_fit": {
            "slope_m": float(slope),
            "intercept_m": float(intercept),
            "r": float(np.corrcoef(mu, along)[0, 1]),
        },
        "prior_contact_friction": coverage,
        "settings": sweep,
        "foreseen_vs_realized_spearman": float(
            spearmanr([x["foreseen_median_m"] for x in sweep], [x["median_m"] for x in sweep])[0]
        ),
        "accuracy": accuracy,
        "wall_s": time.perf_counter() - t0,
    }


def main(argv: list[str] | None = None) -> None:
    """Command line: run the study and write its JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="the JSON file to write")
    ap.add_argument("--no-progress", action="store_true")
    args = ap.parse_args(argv)
    doc = study(progress=not args.no_progress)
    with open(args.out, "w") as f:
        json.dump(stamped(doc), f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
