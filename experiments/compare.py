"""``sensorless-push compare``: analytic planners, shipped learned agents and a random policy
on the same tasks and seeds, sensorless and sensing; a table, JSON, and a PNG.

Every policy of a task row runs on the same episode seeds ``seed, seed+1, ...`` (hence the same
start poses). Which learned agent runs on a task is the shipped agent trained for that shape
and observation (the single-shape one first); a task without one shows no learned row.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from agents import pretrained
from agents.tasks import RANDOM_START, StartPoses
from baselines import registry
from baselines.registry import PolicySpec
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
from push_env.mechanics.paths import make_path

POLICIES = ("analytic", "analytic-ls", "learned", "random")
OBSERVATIONS = ("belief", "true")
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


def learned_agent_for(shape: Any, observation: str) -> str | None:
    """The shipped agent to run on ``shape`` with ``observation`` (None if there is none)."""
    fits = []
    for name in pretrained.available():
        shapes, obs = pretrained.trained_for(name)
        if shape in shapes and obs == observation:
            fits.append((len(shapes), name))
    return min(fits)[1] if fits else None


def cell_policy(policy: str, shape: Any, observation: str) -> tuple[str, PolicySpec] | None:
    """(label, registry entry) of a comparison policy on a task; ``learned`` is the shipped agent
    for that shape and observation (None if there is none)."""
    if policy not in POLICIES:
        raise ValueError(f"unknown policy {policy!r}; known: {list(POLICIES)}")
    name = learned_agent_for(shape, observation) if policy == "learned" else policy
    return None if name is None else (name, registry.make(name))


def missing_extras(policies: Sequence[str]) -> list[str]:
    """The pip extras that ``policies`` need and that are not installed here."""
    names = [n for p in policies for n in (pretrained.available() if p == "learned" else [p])]
    return sorted({s.extra for s in map(registry.make, names) if not s.installed})


def check_names(observations: Sequence[str], policies: Sequence[str]) -> None:
    """ValueError naming a comparison observation or policy that does not exist."""
    for o in observations:
        if o not in OBSERVATIONS:
            raise ValueError(f"observations must be among {list(OBSERVATIONS)}, got {o!r}")
    for p in policies:
        if p not in POLICIES:
            raise ValueError(f"policies must be among {list(POLICIES)}, got {p!r}")


def interval(values: Sequence[float], proportion: bool = False) -> dict[str, float]:
    """Mean and 95% interval over episodes (Wilson's for a success rate), as a table cell."""
    mean, lo, hi = proportion_ci(values) if proportion else mean_ci(values)
    return {"mean": mean, "lo": lo, "hi": hi}


def cell_units(
    task: Task, observation: str, policy: str, episodes: int, seed: int
) -> tuple[str, list[EpisodeUnit]] | None:
    """(agent label, sweep units) of one task x observation x policy (None: no agent)."""
    cell = cell_policy(policy, task.shape, observation)
    if cell is None:
        return None
    label, _ = cell
    kw = {"shape": task.shape, "path": task.path, "observation": observation}
    return label, episode_units(label, kw, range(seed, seed + episodes), start=task.start)


def cell_row(
    task: Task,
    observation: str,
    policy: str,
    label: str,
    results: Sequence[EpisodeResult],
    seed: int,
) -> dict[str, Any]:
    """The row of one cell from its episodes: per-episode metrics, summary, the first episode
    (``wall_s``: the episodes' wall time, summed)."""
    episodes = len(results)
    per = {
        "final_error_m": [r.final_error_m for r in results],
        "mean_lateral_error_m": [r.mean_lateral_error_m for r in results],
        "max_lateral_error_m": [r.max_lateral_error_m for r in results],
        "pushes": [r.pushes for r in results],
        "success": [float(r.final_error_m <= SUCCESS_M) for r in results],
    }
    first = results[0]
    return {
        "task": task.name,
        "shape": task.shape,
        "observation": observation,
        "policy": policy,
        "agent": label,
        "episodes": episodes,
        "seeds": [seed, seed + episodes - 1],
        "wall_s": float(sum(r.wall_s for r in results)),
        "summary": {k: interval(v, proportion=k == "success") for k, v in per.items()},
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
    task: Task, observation: str, policy: str, episodes: int, seed: int
) -> dict[str, Any] | None:
    """One task x observation x policy, in this process (None: no agent for it)."""
    cu = cell_units(task, observation, policy, episodes, seed)
    if cu is None:
        return None
    label, units = cu
    results = run_episodes(units, progress=False)
    return cell_row(task, observation, policy, label, results, seed)


def compare(
    tasks: Sequence[str | Task] = tuple(TASKS),
    observations: Sequence[str] = OBSERVATIONS,
    policies: Sequence[str] = POLICIES,
    *,
    episodes: int = 20,
    seed: int = 0,
    progress: bool = True,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
) -> list[dict[str, Any]]:
    """Every cell of tasks (names of ``TASKS``, or :class:`Task` objects) x observations x
    policies (learned cells without an agent skipped). Every episode is a sweep unit on
    ``backend`` with ``workers`` (:mod:`experiments.sweep`): the rows are the same for any
    (timing aside). On Ctrl-C, :class:`CompareInterrupted` carries the complete rows."""
    for t in tasks:
        if not isinstance(t, Task) and t not in TASKS:
            raise ValueError(f"unknown task {t!r}; known: {list(TASKS)}")
    chosen = [t if isinstance(t, Task) else TASKS[t] for t in tasks]
    cells = []
    units: list[EpisodeUnit] = []
    for t, o, p in ((t, o, p) for t in chosen for o in observations for p in policies):
        cu = cell_units(t, o, p, episodes, seed)
        if cu is not None:
            cells.append((t, o, p, cu[0], range(len(units), len(units) + len(cu[1]))))
            units.extend(cu[1])
    if progress:
        print(f"{len(cells)} cells, {len(units)} units", file=sys.stderr, flush=True)

    def rows_of(per_unit: Sequence[Any]) -> list[dict[str, Any]]:
        rows = []
        for t, o, p, label, span in cells:
            if all(per_unit[i] is not None for i in span):
                results = [r for i in span for r in per_unit[i]]
                rows.append(cell_row(t, o, p, label, results, seed))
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


def format_table(rows: Sequence[dict[str, Any]]) -> str:
    """The comparison as a Markdown table: mean [95% interval] over episodes (Student t; Wilson
    interval for the success rate)."""

    def cell(s: dict[str, float], fmt: str, scale: float = 1.0) -> str:
        return f"{s['mean'] * scale:{fmt}} [{s['lo'] * scale:{fmt}}, {s['hi'] * scale:{fmt}}]"

    head = (
        "| task | obs | policy | final error m | mean lateral m | max lateral m | pushes | "
        "success % |\n|---|---|---|---|---|---|---|---|"
    )
    lines = [head]
    for r in rows:
        s = r["summary"]
        lines.append(
            f"| {r['task']} | {r['observation']} | {r['agent']} | "
            f"{cell(s['final_error_m'], '.3f')} | {cell(s['mean_lateral_error_m'], '.3f')} | "
            f"{cell(s['max_lateral_error_m'], '.3f')} | {cell(s['pushes'], '.1f')} | "
            f"{cell(s['success'], '.0f', 100.0)} |"
        )
    return "\n".join(lines)


def plot(rows: Sequence[dict[str, Any]], out: str | Path) -> Path:
    """Bars (mean final and mean lateral error with 95% intervals) per task and observation,
    and the true CoM path of the first episode of each policy on the default task (or on the
    first task, without it)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    groups = list(dict.fromkeys((r["task"], r["observation"]) for r in rows))
    pols = list(dict.fromkeys(r["policy"] for r in rows))
    colours = {p: c for p, c in zip(POLICIES, ("C0", "C2", "C3", "C7"), strict=True)}
    fig = plt.figure(figsize=(14, 9))
    grid = fig.add_gridspec(2, 2, height_ratios=[1, 1.1])
    for col, metric in enumerate(("final_error_m", "mean_lateral_error_m")):
        ax = fig.add_subplot(grid[0, col])
        width = 0.8 / max(len(pols), 1)
        for j, p in enumerate(pols):
            xs, ys, lo, hi = [], [], [], []
            for i, g in enumerate(groups):
                hit = [r for r in rows if (r["task"], r["observation"]) == g and r["policy"] == p]
                if not hit:
                    continue
                s = hit[0]["summary"][metric]
                xs.append(i + (j - (len(pols) - 1) / 2) * width)
                ys.append(s["mean"])
                lo.append(s["mean"] - s["lo"])
                hi.append(s["hi"] - s["mean"])
            ax.bar(xs, ys, width, yerr=[lo, hi], capsize=2, label=p, color=colours.get(p))
        ax.set_xticks(range(len(groups)))
        ax.set_xticklabels([f"{t}\n{o}" for t, o in groups], fontsize=7)
        ax.set_yscale("log")
        what = metric.removesuffix("_m").replace("_", " ")
        ax.set_ylabel(f"{what} [m] (log scale)")
        ax.set_title(f"{what}: mean and 95% interval, {rows[0]['episodes']} episodes")
        ax.grid(axis="y", alpha=0.3)
        if col == 0:
            fig.legend(*ax.get_legend_handles_labels(), loc="upper center", ncol=len(pols))
    shown = "default" if any(r["task"] == "default" for r in rows) else rows[0]["task"]
    path = np.asarray(next(r for r in rows if r["task"] == shown)["example"]["path_xy"])
    for col, obs in enumerate(OBSERVATIONS):
        ax = fig.add_subplot(grid[1, col])
        ax.plot(path[:, 0], path[:, 1], color="0.6", lw=6, alpha=0.5, label="path")
        for r in rows:
            if r["task"] != shown or r["observation"] != obs:
                continue
            xy = np.asarray(r["example"]["true_xy"])
            ax.plot(
                xy[:, 0],
                xy[:, 1],
                ".-",
                ms=3,
                color=colours.get(r["policy"]),
                label=f"{r['agent']} (this episode: final {r['example']['final_error_m']:.2f} m)",
            )
        ax.set_aspect("equal")
        ax.set_xlim(path[:, 0].min() - 1.5, path[:, 0].max() + 1.5)
        ax.set_ylim(path[:, 1].min() - 1.5, path[:, 1].max() + 1.5)
        ax.set_title(
            f"{shown} task, observation={obs}: true CoM, episode seed {rows[0]['seeds'][0]}"
        )
        ax.legend(fontsize=7, loc="best")
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
