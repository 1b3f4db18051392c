"""The hybrid's training envs: planner decisions and pushes per second, batched and not.

Two measurements in one run, on the default task under ``--randomize all`` with random
residuals:

1. the base planner's decisions per second, each env's planner deciding alone
   (:class:`baselines.particles.ParticlePlanner`, the reference) and K envs' decisions batched
   (:class:`baselines.planner_batch.PlannerBatch`), at K = 1, 16 and 64;
2. the hybrid's training env, pushes per second: the batched model world
   (:class:`agents.vec_residual.ResidualVectorAction`, ``--n-envs`` envs) against the one-env
   wrapper on the pymunk env (:class:`agents.wrappers.ResidualAction`, the reference: how the
   hybrid trained before the model world had it).

    python benchmarks/bench_hybrid.py [--base robust-plan] [--n-envs 16] [--steps 20]
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import calibrate  # noqa: F401  (registers the model world's push models)
import push_env
from agents.base_planner import BASES, BasePlanner
from agents.vec_residual import ResidualVectorAction
from agents.wrappers import ResidualAction, information_env_kwargs
from baselines.planner_batch import PlannerBatch
from push_env.randomize import PRESETS

BATCHES = (1, 16, 64)  # envs whose decisions are batched
EPISODE_PUSHES = 100  # training episodes stop here (agents/hyperparams/ppo_model_residual.yml)


def decisions_per_s(planner, k: int, steps: int) -> tuple[float, float]:
    """(alone, batched) decisions per second of ``k`` envs' planners over ``steps`` decisions
    each, from beliefs spread around the task's start."""
    rng = np.random.default_rng(0)
    beliefs = np.array([*planner.path.start, 0.0]) + rng.normal(0, 0.02, (k, 3))
    rows = np.arange(k)
    batch = PlannerBatch(planner, k)
    alone = [PlannerBatch._copy(planner) for _ in range(k)]
    batch.reset(rows, beliefs)
    for p, b in zip(alone, beliefs, strict=True):
        p.reset(b)
    t0 = time.perf_counter()
    for _ in range(steps):
        for p, b in zip(alone, beliefs, strict=True):
            p.plan(b)
            p._advance()
    t1 = time.perf_counter()
    for _ in range(steps):
        batch.plan(rows, beliefs)
        batch.advance(rows)
    t2 = time.perf_counter()
    return k * steps / (t1 - t0), k * steps / (t2 - t1)


def hybrid_pushes_per_s(base: BasePlanner, n_envs: int, steps: int) -> tuple[float, float]:
    """(pymunk one env, model world ``n_envs``) pushes per second of the hybrid's training env
    with uniformly random residuals."""
    kw = information_env_kwargs("residual", base, randomize=PRESETS["all"])
    rng = np.random.default_rng(0)
    one = ResidualAction(
        gym.make(push_env.ENV_ID, max_episode_steps=EPISODE_PUSHES, **kw), base=base
    )
    one.reset(seed=0)
    t0 = time.perf_counter()
    for _ in range(steps):
        _, _, term, trunc, _ = one.step(rng.uniform(-1, 1, 2).astype(np.float32))
        if term or trunc:
            one.reset()
    slow = steps / (time.perf_counter() - t0)
    inner = gym.make_vec(
        push_env.ENV_ID,
        num_envs=n_envs,
        vectorization_mode="vector_entry_point",
        physics="model",
        autoreset_mode=gym.vector.AutoresetMode.SAME_STEP,
        max_episode_steps=EPISODE_PUSHES,
        **kw,
    )
    venv = ResidualVectorAction(inner, base=base)
    venv.reset(seed=0)
    t0 = time.perf_counter()
    for _ in range(steps):
        venv.step(rng.uniform(-1, 1, (n_envs, 2)).astype(np.float32))
    fast = n_envs * steps / (time.perf_counter() - t0)
    return slow, fast


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", choices=BASES, default="robust-plan", help="the base planner")
    parser.add_argument("--n-envs", type=int, default=16, help="model-world envs of the hybrid")
    parser.add_argument("--steps", type=int, default=20, help="decisions (steps) per env")
    args = parser.parse_args()
    for name in ("n_envs", "steps"):
        if getattr(args, name) < 1:
            parser.error(f"--{name.replace('_', '-')} must be >= 1, got {getattr(args, name)}")
    base = BasePlanner.current(args.base)
    env = gym.make(push_env.ENV_ID, **base.env_kwargs())
    planner = base.build(env.unwrapped.task)
    print(f"base planner {args.base} ({base.digest}), {args.steps} decisions per env:")
    for k in BATCHES:
        alone, batched = decisions_per_s(planner, k, args.steps)
        print(
            f"  {k:3d} envs   alone {alone:7.0f} decisions/s   batched {batched:7.0f}"
            f"   ratio {batched / alone:5.2f}x"
        )
    slow, fast = hybrid_pushes_per_s(base, args.n_envs, args.steps)
    print("hybrid training env, random residuals, --randomize all:")
    print(f"  pymunk, one env            {slow:7.0f} pushes/s")
    ratio = fast / slow
    print(f"  model world, {args.n_envs:3d} envs      {fast:7.0f} pushes/s   ratio {ratio:5.2f}x")


if __name__ == "__main__":
    main()
