"""Decision time of ``robust`` as shipped against its settings before the tuning, in one run.

Run: ``python benchmarks/bench_robust_settings.py [--episodes 2]``. The tuning
(``studies/tune_robust``) changed robust's weights and its end's acceptance bar; this
times every ``predict`` of both on the default task, nominal world, the same episodes, and
prints each one's median and p99 [ms] and the ratio shipped / before: a ratio measured on one
machine in one run, where absolute times move with the machine (the decision-time target: a decision
under 50 ms).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install

from bench_planners import decision_times  # noqa: E402  (this folder: the script's own)

from baselines import registry  # noqa: E402
from studies.tune_robust import study as tune_robust  # noqa: E402

TARGET_MS = 50.0


def main(argv: list[str] | None = None) -> None:
    """Command line: time both settings and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=2)
    args = ap.parse_args(argv)
    if args.episodes < 1:
        raise ValueError(f"--episodes must be >= 1, got {args.episodes}")
    env = tune_robust.env("default", "nominal")
    task = env.unwrapped.task
    before = tune_robust.candidates(1)[0]  # "shipped" then: the settings before the tuning
    planners = {
        "before": tune_robust.build(task, before),
        "shipped": registry.make("robust").build(task),
    }
    stats = {}
    print(f"{'robust':10} {'decisions':>9} {'median ms':>10} {'p99 ms':>8}")
    for name, policy in planners.items():
        t = decision_times(policy, env, args.episodes)
        stats[name] = np.median(t), np.percentile(t, 99)
        flag = f"  (p99 over {TARGET_MS:.0f} ms)" if stats[name][1] > TARGET_MS else ""
        print(f"{name:10} {len(t):9d} {stats[name][0]:10.2f} {stats[name][1]:8.2f}{flag}")
    ratio = [s / b for s, b in zip(stats["shipped"], stats["before"], strict=True)]
    print(f"shipped / before: median {ratio[0]:.2f}x, p99 {ratio[1]:.2f}x")


if __name__ == "__main__":
    main()
