"""How far a constant residual moves the hybrid from its planner: robust-plan with every push's
contact (or stroke) offset by the same residual, in pymunk.

    python -m studies.model_world_agents.sensitivity \
        --out studies/model_world_agents/residual_all/sensitivity.json

The hybrid ``robust+residual`` executes the planner's push moved by its residual
(:func:`agents.wrappers.combine`). A residual policy starts at zero (the planner, bit for bit)
and its mean drifts as it learns; this measures what a drift costs. Each row runs the same
episodes (the default task under ``--randomize all``, validation seeds from 10100, which no
model selection used) with the residual held constant at one value: contact residuals move
the contact along the perimeter by ``bound * r`` of it (shown in mm of the box's perimeter),
stroke residuals the stroke by ``bound * r`` steps (clipped to a step). The document holds each
row's IQM, median and mean final error and the episodes' errors, stamped with the tree.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import calibrate  # noqa: F401  (the planner's calibrated models)
import push_env
from agents.base_planner import BasePlanner
from agents.policy import PlannerInfoPolicy
from agents.wrappers import ResidualBounds
from experiments.arena_stats import iqm
from experiments.provenance import provenance, stamp
from push_env.randomize import PRESETS
from push_env.seeds import VALIDATION, check_not_reporting
from push_env.tasks import Task

FIRST_SEED = VALIDATION.start + 100  # validation seeds no periodic evaluation used
EPISODES = 20
BOUNDS = ResidualBounds(contact=0.02, stroke=0.1)  # the model-world run's (residual_all)
CONTACT = (0.003, 0.01, 0.03, 0.1, 0.3, 1.0)  # |r| of the contact rows, both signs
STROKE = (-1.0, -0.3, -0.03, 0.03)  # r of the stroke rows (a full step cannot grow)


class _Constant:
    """A "model" whose every action is ``residual`` (SB3's ``predict``)."""

    def __init__(self, residual: tuple[float, float]) -> None:
        self.residual = np.asarray(residual, dtype=np.float32)

    def predict(self, features: np.ndarray, deterministic: bool = True) -> tuple[Any, None]:
        return self.residual, None


def final_errors(residual: tuple[float, float], episodes: int, base: BasePlanner) -> list[float]:
    """The final error [m] of each episode with the constant ``residual``."""
    env = gym.make(push_env.ENV_ID, **base.env_kwargs(randomize=PRESETS["all"]))
    task = env.unwrapped.task
    out = []
    for k in range(episodes):
        policy = PlannerInfoPolicy(
            _Constant(residual), task, information="residual", bounds=BOUNDS, base=base
        )
        obs, _ = env.reset(seed=FIRST_SEED + k)
        done, start, info = False, True, {}
        while not done:
            action, _ = policy.predict(obs, episode_start=np.array([start]))
            obs, _, terminated, truncated, info = env.step(action)
            done, start = terminated or truncated, False
        out.append(float(info["final_error"]))
    env.close()
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=EPISODES)
    p.add_argument("--out", type=Path, required=True, help="the document (JSON)")
    args = p.parse_args(argv)
    check_not_reporting(range(FIRST_SEED, FIRST_SEED + args.episodes), "the sensitivity check")
    found = provenance()
    base = BasePlanner.current("robust-plan")
    perimeter = Task.make().polygon.perimeter
    rows = []
    residuals = [(0.0, 0.0)] + [(s * r, 0.0) for r in CONTACT for s in (-1, 1)]
    residuals += [(0.0, r) for r in STROKE]
    for residual in residuals:
        errors = final_errors(residual, args.episodes, base)
        row = {
            "residual": list(residual),
            "contact_offset_mm": 1e3 * BOUNDS.contact * residual[0] * perimeter,
            "stroke_offset_steps": BOUNDS.stroke * residual[1],
            "iqm_m": iqm(errors),
            "median_m": float(np.median(errors)),
            "mean_m": float(np.mean(errors)),
            "final_errors_m": errors,
        }
        rows.append(row)
        print(
            f"residual {residual}: contact {row['contact_offset_mm']:+.2f} mm, stroke "
            f"{row['stroke_offset_steps']:+.3f} steps: IQM {row['iqm_m']['point']:.4f} m"
        )
    doc = {
        "command": "python -m studies.model_world_agents.sensitivity --out " + str(args.out),
        "base": base.to_dict(),
        "bounds": {"contact": BOUNDS.contact, "stroke": BOUNDS.stroke},
        "seeds": [FIRST_SEED, FIRST_SEED + args.episodes - 1],
        "randomize": "all",
        "rows": rows,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(stamp(doc, found), indent=1) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
