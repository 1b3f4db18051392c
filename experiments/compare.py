"""``sensorless-push compare``, the arena: every policy of the registry (planners, the robust
ones included, and the shipped learned agents) on the same tasks and seeds, over observations x
``randomize`` presets x physics; rows of per-episode metrics (JSON), a table and a PNG. The
statistics of the rows (IQM, profiles, probability of improvement) are
:mod:`experiments.arena_stats`.

Every policy of a task row runs on the same episode seeds ``seed, seed+1, ...`` (hence the same
start poses and, randomized, the same drawn worlds). ``learned`` is the shipped agent trained
for the task's shape and observation (the single-shape one first); a task without one shows no
learned row. A learned row's runs are its training seeds (:func:`training_runs`: one model per
seed), each over the same episodes; a planner's are its episodes.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from agents import pretrained
from agents.tasks import RANDOM_START, StartPoses
from baselines import registry
from baselines.registry import PolicySpec
from experiments import arena_stats
from experiments.compare_world import check_world
from experiments.evaluation import (
    SUCCESS_M,
    EpisodeResult,
    EpisodeUnit,
    episode_units,
    run_episode_unit,
    run_episodes,
)
from experiments.stats import mean_ci, proportion_ci
from experiments.sweep import SweepInterrupted, run_units
from push_env.config import PHYSICS
from push_env.mechanics.paths import make_path
from push_env.randomize import PRESETS, randomize_preset

LEARNED = "learned"  # the shipped agent for each task's shape and observation
SLOW = ("world-model",)  # ~1 s per decision: hours as a default; name it to run it
OBSERVATIONS = ("belief", "true")
NOMINAL = "nominal"  # no randomization: the world the planners were built for
RANDOMIZE = (NOMINAL, *PRESETS)
METRICS = ("final_error_m", "mean_lateral_error_m", "max_lateral_error_m", "pushes", "success")


@dataclass(frozen=True)
class Task:
    """A comparison task: shape, path and believed start poses (the rest is the default task).

    ``shape`` and ``path`` are names or, for a custom task, vertices and waypoints [m]."""

    name: str
    shape: Any = "box"  # a name or a list of (x, y) vertices
    start: StartPoses = field(default_factory=StartPoses)
    path: Any = "s_curve"  # a name or a list of (x, y) waypoints

    @classmethod
    def custom(cls, shape: Any = None, path: Any = None) -> Task:
        """The task ``custom``: a shape and/or path given as names or point lists (passed to
        gym.make as they are, so its validation and errors apply)."""
        return cls(
            "custom",
            shape="box" if shape is None else shape,
            path="s_curve" if path is None else path,
        )


TASKS: dict[str, Task] = {
    "default": Task("default"),
    "random-start": Task("random-start", start=RANDOM_START),
    "triangle": Task("triangle", shape="triangle"),
    "z_shape": Task("z_shape", shape="z_shape"),
}


def planners() -> list[str]:
    """The registry's planners (every name but the shipped agents), ``random`` last."""
    names = [n for n in registry.names() if n not in pretrained.AGENTS]
    return [n for n in names if n != "random"] + ["random"] * ("random" in names)


def default_policies() -> list[str]:
    """What ``compare`` runs by default: every planner but :data:`SLOW` ones, ``learned``, and
    the shipped agents on the planner's information that are installed (the hybrid
    ``robust+residual``, ``learned-spread``), before ``random``."""
    names = [n for n in planners() if n not in SLOW]
    installed = set(registry.installed())
    informed = [n for n in pretrained.PLANNER_INFORMATION if n in installed]
    tail = ["random"] * ("random" in names)
    return [n for n in names if n != "random"] + [LEARNED, *informed] + tail


def is_learned(policy: str) -> bool:
    """Whether ``policy`` is a learned agent (``learned``, a shipped one or a model path)."""
    return policy == LEARNED or registry.make(policy).extra == "rl"


SEED_RUN = "seed"  # a folder of train.py --seeds runs holds seed<S>/ folders


def seed_folders(path: str | Path) -> list[tuple[int, Path]]:
    """(seed, folder) of the ``seed<S>/`` runs in ``path`` (``train.py --seeds``), by seed."""
    p = Path(path)
    if not p.is_dir():
        return []
    found = []
    for f in p.iterdir():
        tail = f.name.removeprefix(SEED_RUN)
        if f.is_dir() and f.name.startswith(SEED_RUN) and tail.isdigit():
            if (f / "config.yml").exists():
                found.append((int(tail), f))
    return sorted(found)


def training_runs(agent: str) -> list[tuple[int | None, str]]:
    """(training seed, registry name) of every trained model of ``agent``: one per seed, all
    pooled in its row (runs = training seeds x episodes). A shipped multi-seed agent names
    every seed (:func:`agents.pretrained.training_runs`); a folder of ``train.py --seeds`` runs
    (``DIR``, or ``DIR/best_model.zip`` for the models chosen on the validation seeds) is its
    seeds' ``model.zip`` (or ``best_model.zip``); a single run or zip is one model. A planner
    has none."""
    if agent in pretrained.AGENTS:
        return pretrained.training_runs(agent)
    p = Path(agent)
    model = None
    if p.name in ("model.zip", "best_model.zip") and not p.exists():
        p, model = p.parent, p.name
    seeds = seed_folders(p)
    if seeds:
        return [(s, str(f / (model or "model.zip"))) for s, f in seeds]
    return [(None, agent)] if is_learned(agent) else []


def learned_agent_for(shape: Any, observation: str) -> str | None:
    """The shipped agent to run on ``shape`` with ``observation`` (None: none): of those trained
    for the fewest shapes, the last listed in :data:`agents.pretrained.AGENTS` (the newest)."""
    order = list(pretrained.AGENTS)
    fits = []
    for name in pretrained.available():
        if name in pretrained.PLANNER_INFORMATION:  # robust's env and actions: named on its own
            continue
        shapes, obs = pretrained.trained_for(name)
        if shape in shapes and obs == observation:
            fits.append((len(shapes), -order.index(name), name))
    return min(fits)[2] if fits else None


def cell_policy(policy: str, shape: Any, observation: str) -> tuple[str, PolicySpec] | None:
    """(label, registry entry) of a comparison policy on a task; ``learned`` is the shipped agent
    for that shape and observation, a named agent runs only with the observation it needs and a
    shipped one on the shapes it was trained on (None: no agent for the cell)."""
    check_names([observation], [policy])
    name = learned_agent_for(shape, observation) if policy == LEARNED else policy
    if name is None:
        return None
    agent = name.partition(pretrained.SEED_TAG)[0]
    if agent in pretrained.available() and shape not in pretrained.trained_for(agent)[0]:
        return None  # a shipped agent runs on the shapes it was trained on only
    runs = training_runs(name)
    spec = registry.make(runs[0][1] if runs else name)  # a seeds folder: its first run's env
    return None if spec.env.get("observation", observation) != observation else (name, spec)


def missing_extras(policies: Sequence[str]) -> list[str]:
    """The pip extras that ``policies`` need and that are not installed here (``arena``, for
    the statistics, included)."""
    names = [n for p in policies for n in (pretrained.available() if p == LEARNED else [p])]
    extras = {s.extra for s in map(registry.make, names) if not s.installed}
    return sorted(extras) + ([] if arena_stats.installed() else [arena_stats.ARENA_EXTRA])


def check_names(
    observations: Sequence[str],
    policies: Sequence[str],
    randomize: Sequence[str] = (NOMINAL,),
    physics: Sequence[str] = ("pymunk",),
) -> None:
    """ValueError naming a comparison observation, policy, randomize preset or physics that
    does not exist, a model file that is missing or fails its manifest, or a policy that
    cannot run in a world (:func:`experiments.compare_world.check_world`)."""
    for what, given, known in (
        ("observations", observations, OBSERVATIONS),
        ("randomize", randomize, RANDOMIZE),
        ("physics", physics, PHYSICS),
    ):
        for v in given:
            if v not in known:
                raise ValueError(f"{what} must be among {list(known)}, got {v!r}")
    for p in policies:
        if p != LEARNED:
            registry.make(p)  # ValueError naming the known policies
            for _, name in training_runs(p) or [(None, p)]:  # a seeds folder: each seed's
                pretrained.check_model_file(name)  # a model path with no file, a changed one
    shipped = [n for n in pretrained.available() if n not in pretrained.PLANNER_INFORMATION]
    for ph, p in ((ph, p) for ph in physics if ph != "pymunk" for p in policies):
        for name in shipped if p == LEARNED else [p]:  # learned: any agent it may stand for
            runs = training_runs(name)
            check_world(name, registry.make(runs[0][1] if runs else name).env, ph)


def interval(values: Sequence[float], proportion: bool = False) -> dict[str, float]:
    """Mean and 95% interval over episodes (Wilson's for a success rate), as a table cell."""
    mean, lo, hi = proportion_ci(values) if proportion else mean_ci(values)
    return {"mean": mean, "lo": lo, "hi": hi}


@dataclass(frozen=True)
class Cell:
    """One row of the arena: a task, an observation, a world (``randomize`` preset or
    ``nominal``, ``physics``) and a policy."""

    task: Task
    observation: str
    policy: str
    randomize: str = NOMINAL
    physics: str = "pymunk"

    @property
    def env(self) -> dict[str, Any]:
        """The task's gym.make keywords (nominal pymunk worlds as before the arena had axes)."""
        kw: dict[str, Any] = {
            "shape": self.task.shape,
            "path": self.task.path,
            "observation": self.observation,
        }
        if self.randomize != NOMINAL:
            kw["randomize"] = randomize_preset(self.randomize)
        if self.physics != "pymunk":
            kw["physics"] = self.physics
        return kw


def cell_units(
    task: Task,
    observation: str,
    policy: str,
    episodes: int,
    seed: int,
    randomize: str = NOMINAL,
    physics: str = "pymunk",
) -> tuple[str, list[EpisodeUnit]] | None:
    """(agent label, sweep units) of one cell (None: no agent): the episodes of every training
    run of a learned agent, run after run; a planner's episodes."""
    cell = cell_policy(policy, task.shape, observation)
    if cell is None:
        return None
    label, _ = cell
    kw = Cell(task, observation, policy, randomize, physics).env
    names = [name for _, name in training_runs(label)] or [label]
    seeds = range(seed, seed + episodes)
    return label, [u for n in names for u in episode_units(n, kw, seeds, start=task.start)]


def cell_row(
    task: Task,
    observation: str,
    policy: str,
    label: str,
    results: Sequence[EpisodeResult],
    seed: int,
    randomize: str = NOMINAL,
    physics: str = "pymunk",
) -> dict[str, Any]:
    """The row of one cell from its episodes: per-episode metrics (a learned agent's training
    runs one after the other, ``training_seed`` beside them), summary, the first episode
    (``wall_s``: the episodes' wall time, summed)."""
    runs = training_runs(label)
    episodes = len(results) // max(len(runs), 1)
    per: dict[str, list[Any]] = {
        "final_error_m": [r.final_error_m for r in results],
        "mean_lateral_error_m": [r.mean_lateral_error_m for r in results],
        "max_lateral_error_m": [r.max_lateral_error_m for r in results],
        "pushes": [r.pushes for r in results],
        "success": [float(r.final_error_m <= SUCCESS_M) for r in results],
    }
    if runs:
        per["training_seed"] = [s for s, _ in runs for _ in range(episodes)]
    first = results[0]
    return {
        "task": task.name,
        "shape": task.shape,
        "observation": observation,
        "randomize": randomize,
        "physics": physics,
        "policy": policy,
        "agent": label,
        "kind": "learned" if runs else "planner",
        "training_runs": [{"training_seed": s, "agent": n} for s, n in runs],
        "episodes": episodes,
        "seeds": [seed, seed + episodes - 1],
        "wall_s": float(sum(r.wall_s for r in results)),
        "summary": {
            k: interval(v, proportion=k == "success") for k, v in per.items() if k in METRICS
        },
        "per_episode": per,
        "example": {
            "seed": first.seed,
            "final_error_m": first.final_error_m,
            "true_xy": first.true_poses[:, :2].tolist(),
            "belief_xy": first.belief_poses[:, :2].tolist(),
            "path_xy": make_path(task.path).waypoints.tolist(),
        },
    }


def run_cell(
    task: Task,
    observation: str,
    policy: str,
    episodes: int,
    seed: int,
    randomize: str = NOMINAL,
    physics: str = "pymunk",
) -> dict[str, Any] | None:
    """One cell, in this process (None: no agent for it)."""
    cu = cell_units(task, observation, policy, episodes, seed, randomize, physics)
    if cu is None:
        return None
    label, units = cu
    results = run_episodes(units, progress=False)
    return cell_row(task, observation, policy, label, results, seed, randomize, physics)


def compare(
    tasks: Sequence[str | Task] = tuple(TASKS),
    observations: Sequence[str] = OBSERVATIONS,
    policies: Sequence[str] | None = None,
    *,
    episodes: int = 20,
    seed: int = 0,
    randomize: Sequence[str] = (NOMINAL,),
    physics: Sequence[str] = ("pymunk",),
    progress: bool = True,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
) -> list[dict[str, Any]]:
    """Every cell of tasks (names of ``TASKS``, or :class:`Task` objects) x observations x
    randomize presets x physics x policies (:func:`default_policies` if None; learned cells
    without an agent skipped). Every episode is a sweep unit on ``backend`` with ``workers``
    (:mod:`experiments.sweep`): the rows are the same for any (timing aside). On Ctrl-C,
    :class:`CompareInterrupted` carries the complete rows."""
    for t in tasks:
        if not isinstance(t, Task) and t not in TASKS:
            raise ValueError(f"unknown task {t!r}; known: {list(TASKS)}")
    if episodes < 1:
        raise ValueError(f"episodes must be at least 1, got {episodes}")
    policies = default_policies() if policies is None else list(policies)
    check_names(observations, policies, randomize, physics)
    chosen = [t if isinstance(t, Task) else TASKS[t] for t in tasks]
    cells = []
    units: list[EpisodeUnit] = []
    for t, o, r, ph, p in (
        (t, o, r, ph, p)
        for t in chosen
        for o in observations
        for r in randomize
        for ph in physics
        for p in policies
    ):
        cu = cell_units(t, o, p, episodes, seed, r, ph)
        if cu is not None:
            cells.append((t, o, p, cu[0], range(len(units), len(units) + len(cu[1])), r, ph))
            units.extend(cu[1])
    if progress:
        print(f"{len(cells)} cells, {len(units)} units", file=sys.stderr, flush=True)

    def rows_of(per_unit: Sequence[Any]) -> list[dict[str, Any]]:
        rows = []
        for t, o, p, label, span, r, ph in cells:
            if all(per_unit[i] is not None for i in span):
                results = [x for i in span for x in per_unit[i]]
                rows.append(cell_row(t, o, p, label, results, seed, r, ph))
        return rows

    try:
        per_unit = run_units(
            run_episode_unit,
            units,
            backend=backend,
            workers=workers,
            address=address,
            progress=progress,
            desc="compare",
        )
    except SweepInterrupted as exc:
        raise CompareInterrupted(rows_of(exc.results)) from exc
    return rows_of(per_unit)


class CompareInterrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`compare`: ``rows`` are the cells whose episodes all finished."""

    def __init__(self, rows: list[dict[str, Any]]) -> None:
        super().__init__(f"compare interrupted with {len(rows)} complete rows")
        self.rows = rows
