"""Throughput of SensorlessPush-v0 under a random policy, against a Push-T-style reference.

Prints pushes per second, simulated seconds per wall second, pymunk substeps per second and
the share of the time spent stepping pymunk. The reference, measured in the same run when
``--pusht-python`` names an interpreter with gym-pusht, is gym-pusht's PushT-v0, the closest
pymunk peer (it needs pymunk 6, so it runs in its own virtual environment); without it the
peer is skipped. Then the batched model world (``physics="model"``, ``gym.make_vec``) at 1, 16
and 256 envs on each backend of its kernels (``numba``, compiled, when installed: the ``fast``
extra; ``numpy``: the same bits), each as a ratio to the pymunk env measured in the same run
just before it.

    python benchmarks/bench_env.py [--pushes 3000] [--pusht-python PYTHON]
        [--floor-model {joints,coulomb}] [--physics {pymunk,quasistatic}] [--iterations N]
        [--model-envs 1 16 256] [--model-seconds 2] [--model-backends numba numpy]

``--floor-model`` runs the env's world with ``push_env.world_params.floor_params(..., MODEL)``
(its cells and substep): ``coulomb``, the default world, or ``joints``, the
older floor model (for the before/after figures). ``--iterations`` overrides the pymunk solver's
iterations (the speed study; the world ships with ``SOLVER_ITERATIONS``).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import time
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pymunk

import calibrate  # noqa: F401  (registers the model world's push models)
import push_env
from push_env import world as W
from push_env.config import PHYSICS
from push_env.mechanics.models._kernels import BACKENDS, use_backend
from push_env.world_params import FLOOR_MODELS, floor_params


def bench_push_env(
    pushes: int, floor_model: str = "coulomb", iterations: int | None = None, **env_kwargs
) -> dict[str, float]:
    env = gym.make(push_env.ENV_ID, **env_kwargs).unwrapped
    # the world of every episode is built from env.world_params (the env has no floor option)
    env.world_params = floor_params(env.world_params, floor_model)
    if iterations is not None:
        env.world_params = replace(env.world_params, iterations=iterations)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, size=(pushes, 1)).astype(np.float32)
    stepping = [0.0]
    plain = W._run_steps

    def timed(space: pymunk.Space, dt: float, n: int) -> None:
        t = time.perf_counter()
        plain(space, dt, n)
        stepping[0] += time.perf_counter() - t

    W._run_steps = timed
    try:
        env.reset(seed=0)
        substeps = 0
        sim = 0.0
        t0 = time.perf_counter()
        for a in actions:
            _, _, term, trunc, info = env.step(a)
            substeps += info["substeps"]
            sim += info["sim_time"]
            if term or trunc:
                env.reset()
        wall = time.perf_counter() - t0
    finally:
        W._run_steps = plain
    return {
        "pushes_per_s": pushes / wall,
        "sim_s_per_wall_s": sim / wall,
        "substeps_per_s": substeps / wall,
        "step_share": stepping[0] / wall,
        "substeps_per_push": substeps / pushes,
    }


def bench_model(num_envs: int, seconds: float, **env_kwargs) -> tuple[float, float]:
    """Pushes per second of ``num_envs`` model-world envs stepped together (random actions,
    autoreset), over at least ``seconds`` of wall time after one warm-up step: per wall
    second and per second of this process's CPU time (what a core of its own would give)."""
    envs = gym.make_vec(
        push_env.ENV_ID,
        num_envs=num_envs,
        physics="model",
        vectorization_mode="vector_entry_point",
        **env_kwargs,
    )
    envs.reset(seed=0)
    rng = np.random.default_rng(0)
    shape = (num_envs, *envs.single_action_space.shape)
    actions = [rng.uniform(-1, 1, size=shape).astype(np.float32) for _ in range(64)]
    envs.step(actions[0])
    steps, t0, c0 = 0, time.perf_counter(), time.process_time()
    while steps < 20 or time.perf_counter() - t0 < seconds:
        envs.step(actions[steps % len(actions)])
        steps += 1
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return steps * num_envs / wall, steps * num_envs / cpu


_PUSHT_SCRIPT = """
import json, time, gymnasium as gym, gym_pusht
env = gym.make("gym_pusht/PushT-v0", obs_type="state")
env.reset(seed=0)
env.action_space.seed(0)
n = {n}
t0 = time.perf_counter()
for _ in range(n):
    _, _, term, trunc, _ = env.step(env.action_space.sample())
    if term or trunc:
        env.reset()
wall = time.perf_counter() - t0
print(json.dumps({{"env_steps_per_s": n / wall, "sim_s_per_wall_s": n * 0.1 / wall}}))
"""


def bench_pusht(python: str, env_steps: int) -> dict[str, float]:
    """gym-pusht's PushT-v0 (state observations, random actions; 10 substeps of 10 ms a step),
    run by another interpreter because it needs pymunk 6 and pygame."""
    out = subprocess.run(
        [python, "-c", _PUSHT_SCRIPT.format(n=env_steps)],
        check=True,
        capture_output=True,
        text=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pushes", type=int, default=3000)
    parser.add_argument(
        "--pusht-python",
        default=None,
        help="a Python with gym-pusht installed (python -m venv VENV && VENV/bin/pip install "
        "gym-pusht), to measure it in the same run",
    )
    parser.add_argument("--floor-model", choices=FLOOR_MODELS, default="coulomb")
    parser.add_argument("--physics", choices=PHYSICS, default="pymunk")
    parser.add_argument("--iterations", type=int, default=None, help="pymunk solver iterations")
    parser.add_argument(
        "--model-envs", type=int, nargs="*", default=[1, 16, 256], help="model-world batch sizes"
    )
    parser.add_argument(
        "--model-seconds", type=float, default=2.0, help="wall time per model-world batch size"
    )
    parser.add_argument(
        "--model-backends",
        nargs="*",
        choices=BACKENDS,
        default=list(BACKENDS),
        help="the model world's kernels: numba (compiled, the fast extra) and/or numpy",
    )
    args = parser.parse_args()
    if args.iterations is not None and args.iterations < 1:
        parser.error(f"--iterations must be >= 1, got {args.iterations}")
    if any(n < 1 for n in args.model_envs):
        parser.error(f"--model-envs must be >= 1, got {args.model_envs}")
    if not args.model_seconds > 0:
        parser.error(f"--model-seconds must be > 0, got {args.model_seconds}")
    ours = bench_push_env(args.pushes, args.floor_model, args.iterations, physics=args.physics)
    print(
        f"SensorlessPush-v0, random policy, {args.pushes} pushes (one core), "
        f"physics={args.physics}, floor_model={args.floor_model}, "
        f"iterations={args.iterations or 'default'}:"
    )
    print(f"  pushes per second          {ours['pushes_per_s']:10.0f}   (target >= 500)")
    print(f"  simulated s per wall s     {ours['sim_s_per_wall_s']:10.0f}")
    print(f"  pymunk substeps per second {ours['substeps_per_s']:10.0f}")
    print(f"  substeps per push          {ours['substeps_per_push']:10.1f}")
    print(f"  share of time in stepping  {ours['step_share']:10.0%}")
    if args.model_envs:
        # on a shared machine the load drifts: each ratio is to a pymunk run just before it
        print("model world (physics='model', gym.make_vec), random policy, one core:")
        print("  backend  num_envs     pushes/s   pymunk env just before   ratio   per CPU-s")
        for wanted in args.model_backends:
            with use_backend(wanted) as name:  # numpy if numba is missing or inexact here
                for n in args.model_envs:
                    ref = bench_push_env(max(300, args.pushes // 5))["pushes_per_s"]
                    rate, cpu = bench_model(n, args.model_seconds)
                    print(
                        f"  {name:7s} {n:8d} {rate:12.0f} {ref:17.0f} {rate / ref:13.0f}x "
                        f"{cpu:11.0f}"
                    )
        print("  (targets at 256 envs: >= 100,000 pushes/s and >= 150x the pymunk env;")
        print("  per CPU-s: pushes per second of the process's CPU time, on a shared machine)")
    if args.pusht_python is None:
        print("gym-pusht reference: skipped (pass --pusht-python, see --help)")
        return
    ref = bench_pusht(args.pusht_python, args.pushes)
    print("gym-pusht PushT-v0 reference (same run):")
    print(f"  env steps per second       {ref['env_steps_per_s']:10.0f}")
    print(f"  simulated s per wall s     {ref['sim_s_per_wall_s']:10.0f}")
    ratio = ours["sim_s_per_wall_s"] / ref["sim_s_per_wall_s"]
    print(f"simulated-time rate, ours / gym-pusht: {ratio:.2f}x   (target >= 2)")


if __name__ == "__main__":
    main()
