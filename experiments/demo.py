"""``sensorless-push demo``: the paper's planner on one task, with a plot of the episode."""

from __future__ import annotations

import os
from pathlib import Path as FsPath
from typing import Any

import gymnasium as gym

import push_env
from baselines import registry
from experiments.evaluation import EpisodeResult, run_episode

DEMO_POLICY = "analytic"  # the paper's planner with the paper's model


def demo(out: str | os.PathLike, *, seed: int = 0, **task: Any) -> tuple[EpisodeResult, FsPath]:
    """Run one episode of the paper's planner on ``task`` (gym.make keywords) and plot it into
    ``out/demo.png``; returns the episode and the PNG's path."""
    from push_env import render
    from push_env.mechanics.frames import to_world

    spec = registry.make(DEMO_POLICY)
    env = gym.make(push_env.ENV_ID, **spec.env_kwargs(**task))
    t = env.unwrapped.task
    res = run_episode(env, spec.build(t), seed=seed)
    env.close()
    folder = FsPath(out)
    folder.mkdir(parents=True, exist_ok=True)
    png = folder / "demo.png"
    shape = t.shape if isinstance(t.shape, str) else "custom shape"
    path = t.path_spec if isinstance(t.path_spec, str) else "custom path"
    render.plot_episode(
        path=t.path.waypoints,
        outlines=[to_world(p, t.polygon.vertices) for p in res.true_poses],
        true_com=res.true_poses[:, :2],
        belief_com=res.belief_poses[:, :2],
        contacts=res.contacts,
        title=(
            f"paper planner, {shape} on {path}: {res.pushes} pushes, "
            f"final error {res.final_error_m:.3f} m"
        ),
        out=png,
    )
    return res, png
