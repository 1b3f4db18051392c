"""Run policies on SensorlessPush tasks and collect the metrics users compare planners by."""

from __future__ import annotations

import importlib.util
import json
from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym

import push_env  # noqa: F401  (registers the env)
from experiments.stats import mean_ci
from experiments.sweep import run_units
from push_env.rollout import METRICS, SUCCESS_M, EpisodeResult, run_episode
from push_env.rollout import summarize as rollout_summary

__all__ = [
    "CHAINED",
    "METRICS",
    "SUCCESS_M",
    "EpisodeResult",
    "EpisodeUnit",
    "EvaluateRequest",
    "episode_units",
    "evaluate",
    "evaluate_request",
    "evaluate_spec",
    "run_episode",
    "run_episode_unit",
    "run_episodes",
    "summarize",
]

#: Policies whose state carries from one episode to the next (the random policy's generator):
#: their episodes run in order on one policy, as one unit, so that the numbers stay those of
#: one sequential run whichever backend runs them.
CHAINED = ("random",)
VIDEO_MODULE = "moviepy"  # what Gymnasium's RecordVideo writes its files with


@dataclass(frozen=True)
class EpisodeUnit:
    """Episodes of a registered policy on a task: one sweep unit (picklable, pure).

    ``task_json`` is the task's ``gym.make`` keywords as JSON (before the policy's own);
    ``seeds`` the episode seeds, run in order on one env and policy; ``start`` the believed
    start poses (:class:`agents.tasks.StartPoses`; None: the task's start)."""

    policy: str
    task_json: str
    seeds: tuple[int, ...]
    start: Any = None

    @property
    def task(self) -> dict[str, Any]:
        """The task's ``gym.make`` keywords."""
        return json.loads(self.task_json)

    @property
    def name(self) -> str:
        """How errors name the unit."""
        seeds = f"seed {self.seeds[0]}" if len(self.seeds) == 1 else f"seeds {list(self.seeds)}"
        return f"{self.policy} on {self.task_json}, {seeds}"


def episode_units(
    policy: str, task: dict[str, Any], seeds: Sequence[int], start: Any = None
) -> list[EpisodeUnit]:
    """One unit per seed, or one unit of every seed for a :data:`CHAINED` policy. A bad task
    raises the env's ValueError here, before any unit runs."""
    from push_env.config import PushTaskConfig

    PushTaskConfig(**task)
    task_json = json.dumps(task, sort_keys=True)
    if policy in CHAINED:
        return [EpisodeUnit(policy, task_json, tuple(seeds), start)]
    return [EpisodeUnit(policy, task_json, (s,), start) for s in seeds]


_CACHE: OrderedDict[tuple[str, str], tuple[gym.Env, Any]] = OrderedDict()
_CACHE_SIZE = 4  # envs and policies kept per process (units arrive grouped by task)
#: Policies kept per process by the task without its drawn world: a policy is built from the
#: public task alone (never the world ``randomize`` draws), so the presets of one task share it.
_BUILT: OrderedDict[tuple[str, str], Any] = OrderedDict()
WORLD_KEYS = ("randomize",)  # task keywords that only draw the world, hidden from the policy


def forget_policies() -> None:
    """Close and forget the envs and policies this process keeps (:func:`_env_and_policy`):
    after a new calibration of a world whose models they were built with."""
    while _CACHE:
        _CACHE.popitem(last=False)[1][0].close()
    _BUILT.clear()


def _keep(cache: OrderedDict, key: Any, value: Any) -> None:
    """Store ``value`` under ``key``, forgetting the oldest entries beyond :data:`_CACHE_SIZE`
    (an env among them is closed)."""
    cache[key] = value
    while len(cache) > _CACHE_SIZE:
        old = cache.popitem(last=False)[1]
        if isinstance(old, tuple):
            old[0].close()


def _env_and_policy(unit: EpisodeUnit) -> tuple[gym.Env, Any]:
    """The env and policy of a unit: kept per process for one-seed units (a reused env and
    policy give the same episode as fresh ones), fresh for a chained unit."""
    import agents.pretrained  # noqa: F401  (registers the learned policies; imports no torch)
    from baselines import registry

    key = (unit.policy, unit.task_json)
    if len(unit.seeds) == 1 and key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    spec = registry.make(unit.policy)
    env = gym.make(push_env.ENV_ID, **spec.env_kwargs(**unit.task))
    if len(unit.seeds) != 1:
        return env, spec.build(env.unwrapped.task)
    public = {k: v for k, v in unit.task.items() if k not in WORLD_KEYS}
    built = (unit.policy, json.dumps(public, sort_keys=True))
    if built in _BUILT:
        _BUILT.move_to_end(built)
        policy = _BUILT[built]
    else:
        policy = spec.build(env.unwrapped.task)
        _keep(_BUILT, built, policy)
    _keep(_CACHE, key, (env, policy))
    return env, policy


def run_episode_unit(unit: EpisodeUnit) -> list[EpisodeResult]:
    """The episodes of ``unit`` (module level, so that workers can run it)."""
    env, policy = _env_and_policy(unit)
    out = []
    for seed in unit.seeds:
        options = None if unit.start is None else unit.start.options(seed, env.unwrapped.path.start)
        out.append(run_episode(env, policy, seed, options=options))
    if len(unit.seeds) > 1:
        env.close()
    return out


def run_episodes(
    units: Sequence[EpisodeUnit],
    *,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
    progress: bool = True,
    desc: str = "episodes",
) -> list[EpisodeResult]:
    """Every episode of ``units`` (in their order) through :func:`experiments.sweep.run_units`."""
    per_unit = run_units(
        run_episode_unit,
        units,
        backend=backend,
        workers=workers,
        address=address,
        progress=progress,
        desc=desc,
    )
    return [r for rs in per_unit for r in rs]


def evaluate(
    make_policy: Callable[[gym.Env], Any],
    env_kwargs: dict[str, Any] | None = None,
    *,
    episodes: int = 20,
    seed: int = 0,
    progress: bool = True,
    desc: str = "episodes",
) -> list[EpisodeResult]:
    """Run ``episodes`` episodes with seeds ``seed, seed+1, ...`` on one env of the task."""
    from tqdm.auto import tqdm

    env = gym.make(push_env.ENV_ID, **(env_kwargs or {}))
    policy = make_policy(env)
    results = []
    for k in tqdm(range(episodes), desc=desc, disable=not progress, leave=False):
        results.append(run_episode(env, policy, seed + k))
    env.close()
    return results


def summarize(results: Sequence[EpisodeResult]) -> dict[str, Any]:
    """:func:`push_env.rollout.summarize` with the 95 % bootstrap interval of the mean final
    error (:func:`experiments.stats.mean_ci`: it never leaves the range of the errors)."""
    return rollout_summary(results, interval=lambda v: mean_ci(v)[1:])


def evaluate_spec(
    name: str,
    spec: Any,
    task: dict[str, Any] | None = None,
    *,
    episodes: int = 20,
    seed: int = 0,
    progress: bool = True,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
) -> dict[str, Any]:
    """``sensorless-push evaluate``'s document for the registry entry ``spec`` of policy
    ``name`` on ``task`` (gym.make keywords): ``policy``, ``task`` (the env keywords, a model
    object as belief omitted), ``episodes`` (seed and :data:`METRICS` of each) and ``summary``.

    The episodes are sweep units (:func:`episode_units`) on ``backend`` with ``workers``; the
    document is the same for any of them (timing fields aside)."""
    task = task or {}
    env_kwargs = spec.env_kwargs(**task)
    units = episode_units(name, task, range(seed, seed + episodes))
    results = run_episodes(
        units, backend=backend, workers=workers, address=address, progress=progress, desc=name
    )
    return episodes_document(name, env_kwargs, results)


def episodes_document(
    name: str, env_kwargs: dict[str, Any], results: Sequence[EpisodeResult]
) -> dict[str, Any]:
    """The evaluate document of ``results`` (also of the episodes a Ctrl-C left)."""
    shown = {k: v for k, v in env_kwargs.items() if k != "belief_model" or isinstance(v, str)}
    return {
        "policy": name,
        "task": shown,
        "episodes": [{k: r.metrics()[k] for k in ("seed", *METRICS)} for r in results],
        "summary": summarize(results),
    }


@dataclass(frozen=True)
class EvaluateRequest:
    """One evaluation, as ``sensorless-push evaluate`` asks for it: a policy (registry name or
    model path) on a task (``gym.make`` keywords the user gave, as JSON: the world included)
    for the episode ``seeds``, on ``backend`` with ``workers``; ``video`` (a folder: Gymnasium's
    ``RecordVideo`` of every episode) or ``render`` (a window) watch the episodes in this
    process. ValueError naming a bad field."""

    policy: str
    task_json: str = "{}"
    seeds: tuple[int, ...] = tuple(range(20))
    backend: str = "local"
    workers: int = 1
    address: str | None = None
    video: str | None = None
    render: bool = False
    progress: bool = True

    def __post_init__(self) -> None:
        if not self.seeds:
            raise ValueError("an evaluation needs at least 1 episode, got 0")
        if self.workers < 1:
            raise ValueError(f"workers must be at least 1, got {self.workers}")
        if self.video is not None and self.render:
            raise ValueError("--video records frames off screen: it cannot go with --render")

    @classmethod
    def of(
        cls, policy: str, task: dict[str, Any], *, episodes: int, seed: int = 0, **rest: Any
    ) -> EvaluateRequest:
        """The request of ``episodes`` episodes from ``seed`` on ``task`` (ValueError below 1)."""
        if episodes < 1:
            raise ValueError(f"episodes must be at least 1, got {episodes}")
        seeds = tuple(range(seed, seed + episodes))
        return cls(policy, json.dumps(task, sort_keys=True), seeds, **rest)

    @property
    def task(self) -> dict[str, Any]:
        """The task's ``gym.make`` keywords, as the user gave them."""
        return json.loads(self.task_json)

    @property
    def watched(self) -> bool:
        """Whether the episodes are recorded or shown (then they run here, in order)."""
        return self.video is not None or self.render


def evaluate_request(request: EvaluateRequest) -> dict[str, Any]:
    """``sensorless-push evaluate``'s document (:func:`episodes_document`) of ``request``: the
    policy's needs checked against the options given (:meth:`PolicySpec.check`, a ValueError
    naming both), then every episode. On Ctrl-C, the document of the episodes that finished
    (no summary if none did), with ``"interrupted": true``; a unit that failed twice raises
    :class:`experiments.sweep.SweepFailed`."""
    import agents.pretrained  # noqa: F401  (registers the learned policies; imports no torch)
    from baselines import registry
    from experiments.sweep import SweepInterrupted

    if request.video is not None and importlib.util.find_spec(VIDEO_MODULE) is None:
        raise ValueError(
            f"--video needs {VIDEO_MODULE} (Gymnasium's RecordVideo writes with it): "
            f"pip install {VIDEO_MODULE}"
        )
    spec = registry.make(request.policy)
    agents.pretrained.check_model_file(request.policy)
    task = request.task
    spec.check(task)
    env_kwargs = spec.env_kwargs(**task)
    if request.watched:
        return episodes_document(request.policy, env_kwargs, _watched(request, spec))
    units = episode_units(request.policy, task, request.seeds)
    try:
        results = run_episodes(
            units,
            backend=request.backend,
            workers=request.workers,
            address=request.address,
            progress=request.progress,
            desc=request.policy,
        )
    except SweepInterrupted as exc:  # Ctrl-C: the episodes that finished
        done = [r for i in sorted(exc.done) for r in exc.results[i]]
        if not done:
            return {"policy": request.policy, "episodes": [], "interrupted": True}
        return {**episodes_document(request.policy, env_kwargs, done), "interrupted": True}
    return episodes_document(request.policy, env_kwargs, results)


def _watched(request: EvaluateRequest, spec: Any) -> list[EpisodeResult]:
    """The episodes of ``request`` on one env and policy in this process, each recorded into
    ``request.video`` (``RecordVideo``) or shown in a window (render mode ``human``). A reused
    env and policy give the same episodes as fresh ones, so the numbers are the sweep's."""
    from gymnasium.wrappers import RecordVideo

    mode = "human" if request.render else "rgb_array"
    env = gym.make(push_env.ENV_ID, render_mode=mode, **spec.env_kwargs(**request.task))
    policy = spec.build(env.unwrapped.task)
    if request.video is not None:
        prefix = request.policy.replace("/", "_")
        env = RecordVideo(env, request.video, episode_trigger=lambda _: True, name_prefix=prefix)
    try:
        return [run_episode(env, policy, seed) for seed in request.seeds]
    finally:
        env.close()
