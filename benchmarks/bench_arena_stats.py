"""Time ``compare``'s statistics (:func:`experiments.arena_stats.with_statistics`) on rows the
size of a default run: 4 tasks x 2 observations x 13 policies of 20 episodes, the learned rows
pooling 3 training seeds. Prints the wall and CPU time.

    python benchmarks/bench_arena_stats.py
"""

from __future__ import annotations

import time

import numpy as np

from experiments import arena_stats

TASKS, OBSERVATIONS, PLANNERS, LEARNED, EPISODES, SEEDS = 4, 2, 12, 1, 20, 3


def rows() -> list[dict]:
    """Synthetic rows shaped as ``compare``'s (gamma-distributed final errors [m])."""
    rng = np.random.default_rng(0)
    out = []
    for t in range(TASKS):
        for o in range(OBSERVATIONS):
            for p in range(PLANNERS + LEARNED):
                learned = p >= PLANNERS
                n = EPISODES * (SEEDS if learned else 1)
                runs = [{"training_seed": s, "agent": f"a@seed{s}"} for s in range(SEEDS)]
                out.append(
                    {
                        "task": f"t{t}",
                        "observation": f"o{o}",
                        "randomize": "nominal",
                        "physics": "pymunk",
                        "agent": f"p{p}",
                        "kind": "learned" if learned else "planner",
                        "episodes": EPISODES,
                        "training_runs": runs if learned else [],
                        "per_episode": {
                            "final_error_m": rng.gamma(2.0, 0.05, n).tolist(),
                            "training_seed": [s for s in range(SEEDS) for _ in range(EPISODES)]
                            if learned
                            else [None] * n,
                        },
                    }
                )
    return out


if __name__ == "__main__":
    data = rows()
    arena_stats.iqm([0.1, 0.2])  # imports out of the timing
    t0, c0 = time.perf_counter(), time.process_time()
    arena_stats.with_statistics(data)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f"{len(data)} rows: statistics in {wall:.2f} s wall, {cpu:.2f} s CPU")
