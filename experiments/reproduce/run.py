"""Running the reproduction's episodes: one :class:`Outcome` per :class:`EpisodeSpec`.

Every episode is seeded on its own (a sweep unit of :mod:`experiments.sweep`), and a worker
keeps a few envs and planners between episodes of one task (a reused env gives the same episode
as a fresh one), so the results depend neither on the backend nor on the number of workers.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from experiments.reproduce.plan import EpisodeSpec

if TYPE_CHECKING:  # pragma: no cover
    from baselines.sampling import SamplingPlanner


@dataclass
class Outcome:
    """What the report keeps of one episode."""

    seed: int
    pushes: int
    final_error_m: float
    terminated: bool
    progress_m: float  # true CoM's final progress along the path
    belief_progress_m: float  # believed CoM's final progress
    mean_lateral_error_m: float
    transit_contacts: int  # pushes whose transit touched the object (unicycle transit)
    misses: int  # pushes that touched nothing (the object was not where the robot believed)
    wall_s: float
    true_poses: np.ndarray
    belief_poses: np.ndarray
    contacts: np.ndarray

    def same_as(self, other: Outcome) -> bool:
        """Equal in everything but wall time."""
        scalars = (
            "seed",
            "pushes",
            "final_error_m",
            "terminated",
            "progress_m",
            "transit_contacts",
            "misses",
        )
        return all(getattr(self, k) == getattr(other, k) for k in scalars) and all(
            np.array_equal(getattr(self, k), getattr(other, k))
            for k in ("true_poses", "belief_poses", "contacts")
        )


_CACHE: OrderedDict[tuple[str, str, str], tuple[gym.Env, SamplingPlanner]] = OrderedDict()
_CACHE_SIZE = 4  # envs kept per process (specs arrive grouped by task)


def _env_and_planner(spec: EpisodeSpec) -> tuple[gym.Env, SamplingPlanner]:
    import push_env
    from baselines.sampling import SamplingPlanner

    key = (spec.model, spec.task_json, spec.criterion)
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    env = _TransitContacts(gym.make(push_env.ENV_ID, **spec.env_kwargs))
    planner = SamplingPlanner.from_env(env, model=spec.model, criterion=spec.criterion)
    _CACHE[key] = (env, planner)
    while len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)[1][0].close()
    return env, planner


class _TransitContacts(gym.Wrapper):
    """Counts the pushes whose transit touched the object (``info["transit_contact"]``)."""

    count = 0

    def reset(self, **kwargs: Any) -> Any:
        self.count = 0
        return self.env.reset(**kwargs)

    def step(self, action: Any) -> Any:
        out = self.env.step(action)
        self.count += bool(out[4].get("transit_contact", False))
        return out


def run_spec(spec: EpisodeSpec) -> Outcome:
    """Run one episode (module level, so worker processes can run it)."""
    from experiments.evaluation import run_episode

    env, planner = _env_and_planner(spec)
    res = run_episode(env, planner, spec.seed)
    path = env.unwrapped.path
    return Outcome(
        seed=spec.seed,
        pushes=res.pushes,
        final_error_m=res.final_error_m,
        terminated=res.terminated,
        progress_m=float(path.project(res.true_poses[-1, :2])[0]),
        belief_progress_m=float(path.project(res.belief_poses[-1, :2])[0]),
        mean_lateral_error_m=res.mean_lateral_error_m,
        transit_contacts=int(env.count),
        misses=int(res.misses),
        wall_s=res.wall_s,
        true_poses=res.true_poses,
        belief_poses=res.belief_poses,
        contacts=res.contacts,
    )


class ReproduceInterrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`run_specs`: ``done`` maps each finished spec to its outcome."""

    def __init__(self, done: dict[EpisodeSpec, Outcome], total: int) -> None:
        super().__init__(f"reproduce interrupted after {len(done)} of {total} episodes")
        self.done = done
        self.total = total


def run_specs(
    specs: Iterable[EpisodeSpec],
    *,
    workers: int = 1,
    progress: bool = True,
    backend: str = "local",
    address: str | None = None,
) -> dict[EpisodeSpec, Outcome]:
    """Run each distinct spec once, as units of :func:`experiments.sweep.run_units` on
    ``backend`` with ``workers``; the same results for any backend and ``workers``."""
    from experiments.sweep import SweepInterrupted, run_units

    unique = list(dict.fromkeys(specs))
    try:
        outcomes = run_units(
            run_spec,
            unique,
            backend=backend,
            workers=workers,
            address=address,
            progress=progress,
            desc="reproduce",
        )
    except SweepInterrupted as exc:
        done = {unique[i]: exc.results[i] for i in sorted(exc.done)}
        raise ReproduceInterrupted(done, len(unique)) from exc
    return dict(zip(unique, outcomes, strict=True))
