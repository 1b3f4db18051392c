"""End-to-end PPO training throughput: pushes per second, gradient steps included.

PPO (Stable-Baselines3, MLP [64, 64]) learns on the batched model world
(``physics="model"``, ``--n-envs`` envs through :mod:`agents.vecenv`) and, in the same run
with the same hyperparameters and rollout size, on the pymunk env (SB3's ``DummyVecEnv`` of
``--pymunk-envs`` envs). Both on the default task, training episodes cut at 60 pushes as in
``agents/hyperparams/ppo.yml``.

    python benchmarks/bench_train.py [--n-envs 256] [--n-steps 16] [--batch-size 1024]
        [--n-epochs 10] [--rollouts 4] [--pymunk-envs 2] [--pymunk-rollouts 1] [--threads 1]
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym

import push_env

EPISODE_PUSHES = 60  # training episodes stop here (agents/hyperparams/ppo.yml)


def ppo_rate(venv, n_steps: int, batch_size: int, n_epochs: int, rollouts: int) -> float:
    """Pushes per second of ``rollouts`` PPO rollouts of ``n_steps`` per env on ``venv``,
    each followed by its ``n_epochs`` of minibatch gradient steps."""
    from stable_baselines3 import PPO

    model = PPO(
        "MlpPolicy",
        venv,
        n_steps=n_steps,
        batch_size=batch_size,
        n_epochs=n_epochs,
        policy_kwargs={"net_arch": [64, 64]},
        seed=0,
        device="cpu",
    )
    pushes = n_steps * venv.num_envs * rollouts
    t0 = time.perf_counter()
    model.learn(pushes)
    return model.num_timesteps / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n-envs", type=int, default=256, help="model-world envs")
    parser.add_argument("--n-steps", type=int, default=16, help="PPO rollout steps per env")
    parser.add_argument("--batch-size", type=int, default=1024)
    parser.add_argument("--n-epochs", type=int, default=10)
    parser.add_argument("--rollouts", type=int, default=4, help="model-world PPO rollouts")
    parser.add_argument("--pymunk-envs", type=int, default=2)
    parser.add_argument("--pymunk-rollouts", type=int, default=1)
    parser.add_argument(
        "--threads", type=int, default=1, help="torch threads (more thrash a shared machine)"
    )
    args = parser.parse_args()
    for name in (
        "n_envs", "n_steps", "batch_size", "n_epochs", "rollouts", "pymunk_envs",
        "pymunk_rollouts", "threads",
    ):  # fmt: skip
        if getattr(args, name) < 1:
            parser.error(f"--{name.replace('_', '-')} must be >= 1, got {getattr(args, name)}")
    import torch
    from stable_baselines3.common.env_util import make_vec_env

    from agents.vecenv import make_model_vec_env

    torch.set_num_threads(args.threads)
    rollout = args.n_steps * args.n_envs
    print(
        f"PPO end to end (MLP [64, 64], batch {args.batch_size}, {args.n_epochs} epochs, "
        f"rollouts of {rollout} pushes, {args.threads} torch threads):"
    )
    venv = make_model_vec_env(args.n_envs, seed=0, max_episode_steps=EPISODE_PUSHES)
    model = ppo_rate(venv, args.n_steps, args.batch_size, args.n_epochs, args.rollouts)
    print(f"  model world, {args.n_envs} envs   {model:10.0f} pushes/s   (target >= 8,000)")
    steps = max(1, rollout // args.pymunk_envs)  # the same rollout size
    ref = make_vec_env(
        lambda: gym.make(push_env.ENV_ID, max_episode_steps=EPISODE_PUSHES),
        n_envs=args.pymunk_envs,
        seed=0,
    )
    slow = ppo_rate(ref, steps, args.batch_size, args.n_epochs, args.pymunk_rollouts)
    print(f"  pymunk env, {args.pymunk_envs} envs       {slow:10.0f} pushes/s")
    print(f"  ratio                      {model / slow:10.1f}x")


if __name__ == "__main__":
    main()
