"""Planning time per push decision for every planner, on the default task (ms per decision).

Run: ``python benchmarks/bench_planners.py`` (``--policies robust analytic`` for a subset,
``--episodes 2`` for more decisions). Each policy is built as ``sensorless-push evaluate``
builds it, from its :mod:`baselines.registry` entry; the one-off set-up (loading or building the
calibrated model's tables, which ``spec.env_kwargs`` starts for the env's belief) is timed
apart. Then one episode per seed is run and every
``predict`` call is timed. Target: a decision of ``robust`` under 50 ms.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install

import push_env  # noqa: E402
from baselines import registry  # noqa: E402

POLICIES = (
    "analytic",
    "analytic-ls",
    "calibrated",
    "particles",
    "robust",
    "robust-point",
    "robust-parametric",
    "robust-nominal",
    "world-model",
)
TARGET_MS = 50.0


def decision_times(policy: Any, env: gym.Env, episodes: int) -> np.ndarray:
    """[ms] every ``predict`` of ``policy`` over ``episodes`` episodes of ``env`` (seeds 0..)."""
    times = []
    for seed in range(episodes):
        obs, _ = env.reset(seed=seed)
        start = np.ones(1, dtype=bool)
        while True:
            t1 = time.perf_counter()
            action, _ = policy.predict(obs, episode_start=start, deterministic=True)
            times.append(time.perf_counter() - t1)
            start = np.zeros(1, dtype=bool)
            obs, _, term, trunc, _ = env.step(action)
            if term or trunc:
                break
    return 1e3 * np.array(times)


def bench(name: str, episodes: int) -> dict[str, float]:
    """Set-up time [s] and per-decision times [ms] of one policy."""
    spec = registry.make(name)
    t0 = time.perf_counter()
    env = gym.make(push_env.ENV_ID, **spec.env_kwargs())
    policy = spec.build(env.unwrapped.task)
    setup = time.perf_counter() - t0
    ms = decision_times(policy, env, episodes)
    env.close()
    return {
        "setup_s": setup,
        "decisions": len(ms),
        "median_ms": float(np.median(ms)),
        "mean_ms": float(ms.mean()),
        "p99_ms": float(np.percentile(ms, 99)),
        "max_ms": float(ms.max()),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policies", nargs="+", default=list(POLICIES))
    parser.add_argument("--episodes", type=int, default=1)
    parser.add_argument("--json", default=None, help="also write the figures to this file")
    args = parser.parse_args()
    print(
        f"{'policy':<18} {'set-up s':>8} {'decisions':>9} {'median ms':>9} {'mean ms':>8} "
        f"{'p99 ms':>8} {'max ms':>8}"
    )
    rows = {}
    for name in args.policies:
        rows[name] = r = bench(name, args.episodes)
        flag = "" if r["p99_ms"] < TARGET_MS else f"  (p99 over {TARGET_MS:.0f} ms)"
        print(
            f"{name:<18} {r['setup_s']:>8.2f} {r['decisions']:>9d} {r['median_ms']:>9.2f} "
            f"{r['mean_ms']:>8.2f} {r['p99_ms']:>8.2f} {r['max_ms']:>8.2f}{flag}",
            flush=True,
        )
    if args.json:
        import json
        import os

        doc = {
            "command": "python benchmarks/bench_planners.py " + " ".join(sys.argv[1:]),
            "episodes": args.episodes,
            "cpus": os.cpu_count(),
            "load_1min": os.getloadavg()[0],  # others' work on the machine as it started
            "policies": rows,
        }
        from experiments.provenance import provenance, stamp

        doc = stamp(doc, provenance(Path(__file__).resolve().parents[1]))
        Path(args.json).write_text(json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main()
