"""Held-out check of the closed-loop PPO agents trained in the model world, in pymunk.

    python -m studies.ppo_model_true.heldout --runs runs/ppo_model_true --out \
        studies/ppo_model_true/heldout.json
    python -m studies.ppo_model_true.heldout --runs runs/ppo_model_path_true --out \
        studies/ppo_model_true/heldout_path.json

Each training seed's ``best_model.zip`` (picked by its periodic evaluation on the validation
seeds 10000-10009) and the planners ``robust`` and ``analytic``, all with the true pose
(``--observation true``), on 20 episodes of the default task in the pymunk world, on the
validation seeds 10100-10119: a part of the validation block that no model selection used.
The reporting seeds are not read here: they are kept for the final numbers. Every episode is
``sensorless-push evaluate ... --json``, run as its own process; the document is stamped with
the provenance of the tree it ran from.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

from experiments.provenance import provenance, stamp
from push_env.seeds import VALIDATION, check_not_reporting

FIRST_SEED = VALIDATION.start + 100  # validation seeds no periodic evaluation used
EPISODES = 20
PLANNERS = ("robust", "analytic")


def evaluate(policy: str) -> dict[str, Any]:
    """``sensorless-push evaluate`` of ``policy`` with the true pose: its JSON document."""
    args = ["evaluate", "--policy", policy, "--observation", "true", "--episodes", str(EPISODES)]
    args += ["--seed", str(FIRST_SEED), "--json", "--no-progress"]
    out = subprocess.run(
        [sys.executable, "-m", "sensorless_push", *args], capture_output=True, text=True, check=True
    )
    return {"command": "sensorless-push " + " ".join(args), **json.loads(out.stdout)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", default="runs/ppo_model_true", help="the training seeds' folders")
    p.add_argument("--out", default="studies/ppo_model_true/heldout.json", help="the document")
    args = p.parse_args(argv)
    check_not_reporting(range(FIRST_SEED, FIRST_SEED + EPISODES), "the held-out check")
    found = provenance()
    seeds = sorted(Path(args.runs).glob("seed*/best_model.zip"))
    rows = [evaluate(str(z)) for z in seeds] + [evaluate(name) for name in PLANNERS]
    for r in rows:
        s = r["summary"]
        print(
            f"{r['policy']}: final error {s['final_error_m']:.4f} m (median "
            f"{s['final_error_median_m']:.4f}, p90 {s['final_error_p90_m']:.4f}), mean lateral "
            f"{s['mean_lateral_error_m']:.3f} m, {s['pushes']:.1f} pushes"
        )
    doc = {"seeds": [FIRST_SEED, FIRST_SEED + EPISODES - 1], "block": "validation", "rows": rows}
    Path(args.out).write_text(json.dumps(stamp(doc, found), indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
