"""Held-out check, in pymunk, of agents trained in the batched model world, beside the planners.

    python -m studies.model_world_agents.heldout --runs runs/ppo_model_calibrated_all \
        --randomize all --out studies/model_world_agents/ppo_heldout_all.json

Each training seed's ``best_model.zip`` (picked by its periodic evaluation on the validation
seeds 10000-10009) and the planners ``robust`` and ``analytic`` (same observation, same world)
on ``--episodes`` episodes of the default task in the pymunk world, on the validation seeds from
10100: a part of the validation block that no model selection used. The reporting seeds are
not read: they are kept for the final arena. Per policy: the IQM of the final error (the arena's
statistic, with rliable's stratified-bootstrap interval, :func:`experiments.arena_stats.iqm`),
the median and p90; for the agents, also the IQM pooled over every training seed (the issue's
target statistic: three seeds x 20 episodes). Every evaluation is ``sensorless-push evaluate
... --json``, run as its own process; the document is stamped with the tree's provenance.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

from experiments.arena_stats import iqm
from experiments.provenance import provenance, stamp
from push_env.seeds import VALIDATION, check_not_reporting

FIRST_SEED = VALIDATION.start + 100  # validation seeds no periodic evaluation used
EPISODES = 20
PLANNERS = ("robust", "analytic")


def evaluate(policy: str, observation: str, randomize: str, episodes: int) -> dict[str, Any]:
    """``sensorless-push evaluate`` of ``policy``: its JSON document and command."""
    args = ["evaluate", "--policy", policy, "--observation", observation]
    args += ["--episodes", str(episodes), "--seed", str(FIRST_SEED), "--json", "--no-progress"]
    if randomize != "nominal":
        args += ["--randomize", randomize]
    out = subprocess.run(
        [sys.executable, "-m", "sensorless_push", *args], capture_output=True, text=True, check=True
    )
    return {"command": "sensorless-push " + " ".join(args), **json.loads(out.stdout)}


def errors(row: dict[str, Any]) -> list[float]:
    """The final error of every episode of an evaluation document [m]."""
    return [float(e["final_error_m"]) for e in row["episodes"]]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", default="", help="the training seeds' folders (seed*/)")
    p.add_argument("--observation", default="belief", choices=["belief", "true"])
    p.add_argument("--randomize", default="nominal", help="nominal or a randomize preset")
    p.add_argument("--episodes", type=int, default=EPISODES)
    p.add_argument(
        "--also",
        default="",
        help="comma list of registered agents to run beside them (e.g. a shipped agent's "
        "training seeds, learned-calibrated@seed0,...), pooled as one more agent",
    )
    p.add_argument("--out", required=True, help="the document (JSON)")
    args = p.parse_args(argv)
    check_not_reporting(range(FIRST_SEED, FIRST_SEED + args.episodes), "the held-out check")
    found = provenance()
    zips = sorted(Path(args.runs).glob("seed*/best_model.zip")) if args.runs else []
    also = [a for a in args.also.split(",") if a]
    if args.runs and not zips:
        p.error(f"no seed*/best_model.zip in {args.runs}")
    if not zips and not also:
        p.error("nothing to check: give --runs or --also")
    policies = [str(z) for z in zips] + also + list(PLANNERS)
    rows = [evaluate(x, args.observation, args.randomize, args.episodes) for x in policies]
    for r in rows:
        r["iqm_m"] = iqm(errors(r))
        s = r["summary"]
        print(
            f"{r['policy']}: IQM {r['iqm_m']['point']:.4f} m [{r['iqm_m']['lo']:.4f}, "
            f"{r['iqm_m']['hi']:.4f}], median {s['final_error_median_m']:.4f}, p90 "
            f"{s['final_error_p90_m']:.4f}, mean lateral {s['mean_lateral_error_m']:.3f} m, "
            f"{s['pushes']:.1f} pushes"
        )
    pooled = iqm([e for r in rows[: len(zips)] for e in errors(r)]) if zips else None
    if pooled:
        print(f"agents pooled over {len(zips)} seeds: IQM {pooled['point']:.4f} m")
    also_rows = rows[len(zips) : len(zips) + len(also)]
    also_pooled = iqm([e for r in also_rows for e in errors(r)]) if also else None
    if also_pooled:
        print(f"{','.join(also)} pooled: IQM {also_pooled['point']:.4f} m")
    doc = {
        "seeds": [FIRST_SEED, FIRST_SEED + args.episodes - 1],
        "block": "validation",
        "observation": args.observation,
        "randomize": args.randomize,
        "rows": rows,
        "agents_pooled_iqm_m": pooled,
        "also": also,
        "also_pooled_iqm_m": also_pooled,
    }
    Path(args.out).write_text(json.dumps(stamp(doc, found), indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
