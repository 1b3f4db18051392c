"""Where ``robust`` ends in the nominal world, and why: a study on the tuning seeds.

``python -m studies.end_bias.study --out studies/end_bias/end_bias.json`` runs ``robust`` and its
variants on the default task in the nominal world, seeds 0-9 (tuning seeds, never the reporting
seeds), and records where each episode ends along and across the path's last tangent, for
three poses:

- the **truth** (read from the episode's record after it ends, for the study only);
- the env's **belief**: the calibrated model's point prediction of the same pushes, which in
  the nominal world is the world's own model (0.24 mm per push held out);
- the planner's **particles**: the mean of what it foresees after its last push (pose x the
  prior's worlds), and each world's particles' mean along the path.

Variants: the shipped planner (its last push puts the median of its particles on the goal)
and the same with the mean there, as it was before 2026-12-21; its prior with one parameter
known (its range a point, or no CoM offset); the prior's worlds designed otherwise
(``antithetic``; a share of the worlds at the prior's centre, ``nominal_share``); and the
planners without the prior (``robust-nominal``, ``robust-point``). ``docs/robustness/README.md``
renders it (``experiments.report.robustness.end_section``).
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Any

import gymnasium as gym
import numpy as np
from tqdm import tqdm

import push_env
from baselines import registry
from push_env.rollout import run_episode
from push_env.seeds import TUNING, check_not_reporting
from studies.common import Recorder, robust_env, robust_planner, stamped

__all__ = ["VARIANTS", "end_offsets", "study"]

TUNING_SEEDS = tuple(TUNING[:10])  # the first 10 seeds of the tuning block (push_env.seeds)
#: name -> (changes to ROBUST_SETTINGS, changes to PRIOR), or a registry name (a planner
#: without the prior)
VARIANTS: dict[str, tuple[dict[str, Any], dict[str, Any]] | str] = {
    "robust (shipped)": ({}, {}),
    "robust, last push on the mean (before 2026-12-21)": ({"end_statistic": "mean"}, {}),
    "floor coefficient known": ({}, {"floor_friction": (0.35, 0.35)}),
    "contact coefficient known": ({}, {"contact_friction": (0.35, 0.35)}),
    "CoM known (no offset)": ({}, {"com_offset": 0.0}),
    "antithetic worlds": ({}, {"design": "antithetic"}),
    "a quarter of the worlds nominal": ({}, {"nominal_share": 0.25}),
    "half of the worlds nominal": ({}, {"nominal_share": 0.5}),
    "robust-nominal (no prior)": "robust-nominal",
    "robust-point": "robust-point",
}


def _frame(path: Any) -> tuple[np.ndarray, np.ndarray]:
    return np.asarray(path.end), np.asarray(path.tangent_at(path.length - 1e-6))


def _offset(xy: np.ndarray, end: np.ndarray, tangent: np.ndarray) -> tuple[float, float]:
    """(along, across) of ``xy`` from the path's end, in its last tangent's frame [m]."""
    d = np.asarray(xy[:2], dtype=float) - end
    return float(d @ tangent), float(tangent[0] * d[1] - tangent[1] * d[0])


def end_offsets(
    variant: tuple[dict[str, Any], dict[str, Any]] | str, seeds: tuple[int, ...] = TUNING_SEEDS
) -> list[dict[str, Any]]:
    """Each episode of the variant in the nominal world: final error, and the truth's, the
    belief's and the particles' offsets from the path's end."""
    if isinstance(variant, str):
        spec = registry.make(variant)
        env = gym.make(push_env.ENV_ID, **spec.env_kwargs())
        policy = spec.build(env.unwrapped.task)
    else:
        env = robust_env(None)
        policy = robust_planner(env.unwrapped.task, *variant)
    task = env.unwrapped.task
    end, tangent = _frame(task.path)
    rows = []
    for seed in seeds:
        recorder = Recorder(policy)
        result = run_episode(env, recorder, seed)
        truth = _offset(result.true_poses[-1], end, tangent)
        belief = _offset(result.belief_poses[-1], end, tangent)
        foreseen = policy.foreseen
        particles = _offset(foreseen.mean(axis=0), end, tangent)
        worlds = [_offset(foreseen[g].mean(axis=0), end, tangent)[0] for g in policy._groups]
        rows.append(
            {
                "seed": seed,
                "pushes": result.pushes,
                "final_error_m": result.final_error_m,
                "truth_m": list(truth),
                "belief_m": list(belief),
                "particles_m": list(particles),
                "worlds_along_m": worlds,  # each prior world's particles, mean along
            }
        )
    env.close()
    return rows


def _summary(rows: list[dict[str, Any]]) -> dict[str, float]:
    e = np.array([r["final_error_m"] for r in rows])

    def mean(key: str, i: int) -> float:
        return float(np.mean([r[key][i] for r in rows]))

    return {
        "median_m": float(np.median(e)),
        "p90_m": float(np.percentile(e, 90)),
        "truth_along_m": mean("truth_m", 0),
        "truth_across_m": mean("truth_m", 1),
        "belief_along_m": mean("belief_m", 0),
        "particles_along_m": mean("particles_m", 0),
        # the spread of the prior's worlds' ends along the path (first episode; the plan is the
        # same in every episode)
        "worlds_along_range_m": [min(rows[0]["worlds_along_m"]), max(rows[0]["worlds_along_m"])],
    }


def study(seeds: tuple[int, ...] = TUNING_SEEDS, progress: bool = True) -> dict[str, Any]:
    """Every variant on ``seeds``: the JSON document."""
    check_not_reporting(seeds, "studies.end_bias")
    t0 = time.perf_counter()
    out = []
    for name, variant in tqdm(VARIANTS.items(), disable=not progress, desc="variants"):
        rows = end_offsets(variant, seeds)
        out.append(
            {
                "name": name,
                "variant": variant
                if isinstance(variant, str)
                else {"settings": variant[0], "prior": variant[1]},
                **_summary(rows),
                "episodes": rows,
            }
        )
    return {
        "command": "python -m studies.end_bias.study --out studies/end_bias/end_bias.json",
        "seeds": [seeds[0], seeds[-1]],
        "world": "nominal",
        "task": "default",
        "variants": out,
        "wall_s": time.perf_counter() - t0,
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="JSON file to write")
    p.add_argument("--episodes", type=int, default=len(TUNING_SEEDS), help="seeds 0..N-1")
    p.add_argument("--no-progress", action="store_true")
    args = p.parse_args(argv)
    if args.episodes < 1:
        p.error(f"--episodes must be >= 1, got {args.episodes}")
    doc = study(tuple(range(args.episodes)), progress=not args.no_progress)
    with open(args.out, "w") as f:
        json.dump(stamped(doc), f, indent=1)
        f.write("\n")
    print(f"wrote {args.out} ({doc['wall_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
