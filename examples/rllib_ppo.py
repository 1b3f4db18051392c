"""RLlib's PPO (new API stack) on SensorlessPush-v0: distributed RL on the env, in a few lines.

    pip install -e ".[ray]" dm-tree lz4 ormsgpack   # RLlib's own dependencies, see docs/sweeps.md
    python examples/rllib_ppo.py [--iterations 5] [--env-runners 1] [--address HEAD:6379]

The env is registered for RLlib under ``sensorless_push`` (a creator that makes
``SensorlessPush-v0`` with the ``env_config`` keywords, so every env runner builds its own);
each iteration collects ``--batch`` pushes with ``--env-runners`` workers and runs PPO's update.
Prints, per iteration, the mean episode return, the pushes per episode and the wall time.
With ``--address`` the same script trains on a Ray cluster (``ray start --head`` ...).
"""

from __future__ import annotations

import argparse
import time
from typing import Any


def env_creator(env_config: dict[str, Any]) -> Any:
    """``SensorlessPush-v0`` with ``env_config`` as ``gym.make`` keywords."""
    import gymnasium as gym

    import push_env

    return gym.make(push_env.ENV_ID, **env_config)


def train(
    iterations: int = 5,
    *,
    env_runners: int = 1,
    batch: int = 400,
    max_pushes: int = 60,
    seed: int = 0,
    address: str | None = None,
) -> list[dict[str, float]]:
    """Train PPO for ``iterations``; one row (iteration, return, pushes, wall s) each."""
    import ray
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.tune.registry import register_env

    if not ray.is_initialized():
        if address is not None:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=env_runners + 1, include_dashboard=False, log_to_driver=False)
    register_env("sensorless_push", env_creator)
    config = (
        PPOConfig()
        .environment("sensorless_push", env_config={"max_pushes": max_pushes})
        .env_runners(num_env_runners=env_runners, num_envs_per_env_runner=1)
        .training(train_batch_size_per_learner=batch, minibatch_size=100, num_epochs=4, lr=3e-4)
        .debugging(seed=seed)
    )
    algo = config.build_algo()
    rows = []
    t0 = time.perf_counter()
    try:
        for i in range(iterations):
            result = algo.train()
            runners = result.get("env_runners", {})
            rows.append(
                {
                    "iteration": i + 1,
                    "episode_return_mean": float(runners.get("episode_return_mean", float("nan"))),
                    "episode_len_mean": float(runners.get("episode_len_mean", float("nan"))),
                    "wall_s": time.perf_counter() - t0,
                }
            )
            r = rows[-1]
            print(
                f"iteration {r['iteration']}: return {r['episode_return_mean']:.2f}, "
                f"{r['episode_len_mean']:.0f} pushes per episode, {r['wall_s']:.0f} s"
            )
    finally:
        algo.stop()
    return rows


def main() -> None:
    """Parse the options and train."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--iterations", type=int, default=5)
    ap.add_argument("--env-runners", type=int, default=1)
    ap.add_argument("--batch", type=int, default=400, help="pushes per iteration")
    ap.add_argument("--max-pushes", type=int, default=60, help="episode truncation")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--address", default=None, help="an existing Ray cluster")
    a = ap.parse_args()
    train(
        a.iterations,
        env_runners=a.env_runners,
        batch=a.batch,
        max_pushes=a.max_pushes,
        seed=a.seed,
        address=a.address,
    )


if __name__ == "__main__":
    main()
