"""``sensorless-push reproduce``: the paper's section IV in simulation, and its weak assumptions.

One run builds every episode of the report as an :class:`EpisodeSpec` (planner model, seed,
task), runs each distinct spec once (serially or on worker processes: every episode is seeded on
its own, so the numbers do not depend on the number of workers), then writes ``results.md``,
``results.json`` and PNG figures into the output folder and prints the tables.

Sections: step-size sweep (paper Fig. 7), the paper's literal contact criterion, objects (Fig. 8),
transit by unicycle and the safety margin (III.C-D), and the weak assumptions of section V, each
swept over a range with both planners.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import time
from collections import OrderedDict
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path as FsPath
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from push_env import constants as C

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from baselines.sampling import SamplingPlanner

PLANNERS = ("paper", "limit_surface")  # planner model == env belief_model
PLANNER_LABELS = {"paper": "paper model (Eq. 1/2)", "limit_surface": "limit surface"}
STEP_SIZES = (0.1, 0.18, 0.2, 0.4)  # [m]
# Paper Fig. 7: 7a-7d finish in 41, 82, 91, 163 pushes; the caption names 0.1, 0.2, 0.4 m and the
# text says 7c is the 0.18 m run. Pushes fall with the step, so the counts map by rank (and then
# pushes x step is a constant 16.4 m): 0.4 m -> 41, 0.2 m -> 82, 0.18 m -> 91, 0.1 m -> 163.
PAPER_FIG7 = {0.4: ("7a", 41), 0.2: ("7b", 82), 0.18: ("7c", 91), 0.1: ("7d", 163)}
OBJECTS = ("triangle", "z_shape", "box")
OBJECT_STEP = 0.2  # [m] paper Fig. 8
PAPER_FIG8 = {"triangle": ("8a", 90), "z_shape": ("8b", 97), "box": ("8c", 91)}
LITERAL_STEP = 0.18  # [m] the paper's step, for its literal criterion
LITERAL_SEEDS = (10, 1)  # episodes of the literal criterion: full run, --quick
MARGINS = (0.0, C.SAFETY_MARGIN)  # [m] safety margins compared for transit collisions
PATCH_SIDE = 0.3  # [m] side of the floor's friction patches
ACCURACY = 0.5  # [m] the paper's real-robot claim (IV.C.2): all final positions within 0.5 m
DEFAULT_EPISODES = (50, 3)  # seeds per configuration: full run, --quick
DEFAULT_OUT = "out/reproduction"


@dataclass(frozen=True)
class Assumption:
    """A weak assumption of the paper (section V): a world parameter the planner does not know."""

    name: str
    title: str
    label: str  # x axis, with unit
    values: tuple[float, ...]  # full run
    quick: tuple[float, ...]  # --quick
    nominal: float  # what the planner assumes
    randomize: Callable[[float], dict[str, Any]]  # value -> the env's randomize option


ASSUMPTIONS: tuple[Assumption, ...] = (
    Assumption(
        "floor_friction",
        "Floor friction mis-estimated",
        "world floor friction mu (planner assumes 0.35)",
        (0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5),
        (0.2, 0.35, 0.5),
        C.FLOOR_FRICTION,
        lambda v: {"floor_friction": v},
    ),
    Assumption(
        "floor_patches",
        "Non-uniform floor friction",
        f"relative spread of mu over {PATCH_SIDE} m floor patches",
        (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6),
        (0.0, 0.3, 0.6),
        0.0,
        lambda v: {"floor_patches": (PATCH_SIDE, v)},
    ),
    Assumption(
        "com_offset",
        "Non-uniform density (CoM offset)",
        "radius of the CoM offset disc [m]",
        (0.0, 0.02, 0.04, 0.06, 0.08, 0.1),
        (0.0, 0.05, 0.1),
        0.0,
        lambda v: {"com_offset": v},
    ),
    Assumption(
        "push_angle_noise",
        "Imperfect actuator: push direction",
        "std of the push direction error [deg]",
        (0.0, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0),
        (0.0, 3.0, 10.0),
        0.0,
        lambda v: {"push_angle_noise": math.radians(v)},
    ),
    Assumption(
        "contact_noise",
        "Imperfect actuator: contact position",
        "std of the contact position error along the edge [cm]",
        (0.0, 0.5, 1.0, 2.0, 3.0, 5.0),
        (0.0, 2.0, 5.0),
        0.0,
        lambda v: {"contact_noise": v / 100.0},
    ),
    Assumption(
        "contact_friction",
        "Contact friction mis-estimated",
        "world pusher-object friction mu (planner assumes 0.35)",
        (0.1, 0.2, 0.35, 0.5, 0.65, 0.8),
        (0.1, 0.35, 0.8),
        C.CONTACT_FRICTION,
        lambda v: {"contact_friction": v},
    ),
)


# ---------------------------------------------------------------------------- episodes
def task(
    *,
    shape: str = "box",
    step_size: float = C.STEP_SIZE,
    transit: str = "teleport",
    safety_margin: float = C.SAFETY_MARGIN,
    randomize: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Env keywords of a task on the S-curve, every varied field explicit (so equal tasks
    have equal specs and run once)."""
    return {
        "shape": shape,
        "step_size": float(step_size),
        "transit": transit,
        "safety_margin": float(safety_margin),
        "randomize": dict(randomize or {}),
    }


@dataclass(frozen=True)
class EpisodeSpec:
    """One episode: planner model (also the env's belief model), criterion, seed and task."""

    model: str
    seed: int
    task_json: str  # env keywords as sorted JSON: hashable and picklable
    criterion: str = "lookahead"

    @classmethod
    def make(
        cls, model: str, seed: int, task_kwargs: dict[str, Any], criterion: str = "lookahead"
    ) -> EpisodeSpec:
        return cls(model, int(seed), json.dumps(task_kwargs, sort_keys=True), criterion)

    @property
    def env_kwargs(self) -> dict[str, Any]:
        return {**json.loads(self.task_json), "belief_model": self.model}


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


def run_specs(
    specs: Iterable[EpisodeSpec], *, workers: int = 1, progress: bool = True
) -> dict[EpisodeSpec, Outcome]:
    """Run each distinct spec once, on ``workers`` processes; same results for any ``workers``."""
    from tqdm.auto import tqdm

    unique = list(dict.fromkeys(specs))
    bar = tqdm(total=len(unique), desc="reproduce", unit="ep", disable=not progress)
    out: dict[EpisodeSpec, Outcome] = {}
    if workers <= 1:
        for spec in unique:
            out[spec] = run_spec(spec)
            bar.update()
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            for spec, res in zip(unique, pool.map(run_spec, unique, chunksize=4), strict=True):
                out[spec] = res
                bar.update()
    bar.close()
    return out


# ---------------------------------------------------------------------------- the plan
@dataclass(frozen=True)
class Plan:
    """Which episodes a run makes."""

    episodes: int
    seed: int = 0
    quick: bool = False

    @property
    def seeds(self) -> list[int]:
        return [self.seed + k for k in range(self.episodes)]

    @property
    def literal_seeds(self) -> list[int]:
        return self.seeds[: LITERAL_SEEDS[1] if self.quick else LITERAL_SEEDS[0]]

    def values(self, a: Assumption) -> tuple[float, ...]:
        return a.quick if self.quick else a.values

    def groups(self) -> dict[str, list[EpisodeSpec]]:
        """Named groups of specs (``section/variant/model``); per planner, expensive ones first."""
        g: dict[str, list[EpisodeSpec]] = {}

        def add(name: str, model: str, kw: dict[str, Any], seeds: list[int], **extra: Any) -> None:
            g[f"{name}/{model}"] = [EpisodeSpec.make(model, s, kw, **extra) for s in seeds]

        for model in PLANNERS:
            kw = task(step_size=LITERAL_STEP)
            add("literal", model, kw, self.literal_seeds, criterion="path_distance")
            for margin in MARGINS:
                add(
                    f"margin/{margin}",
                    model,
                    task(transit="unicycle", safety_margin=margin),
                    self.seeds,
                )
            for transit in ("teleport", "unicycle"):
                add(f"transit/{transit}", model, task(transit=transit), self.seeds)
            for step in STEP_SIZES:
                add(f"step/{step}", model, task(step_size=step), self.seeds)
            for shape in OBJECTS:
                add(f"object/{shape}", model, task(shape=shape, step_size=OBJECT_STEP), self.seeds)
            for a in ASSUMPTIONS:
                for v in self.values(a):
                    add(f"{a.name}/{v}", model, task(randomize=a.randomize(v)), self.seeds)
        return g


# ---------------------------------------------------------------------------- statistics
def stat(values: Sequence[float]) -> dict[str, Any]:
    """Mean and normal-approximation 95% CI of the mean."""
    from experiments.evaluation import ci95

    v = np.asarray(values, dtype=float)
    lo, hi = ci95(v)
    return {"mean": float(v.mean()), "ci95": [lo, hi], "n": int(len(v))}


def summarize_group(outcomes: Sequence[Outcome]) -> dict[str, Any]:
    """Statistics of a group of episodes, plus its per-episode numbers."""
    final = np.array([o.final_error_m for o in outcomes])
    return {
        "pushes": stat([o.pushes for o in outcomes]),
        "final_error_m": stat(final),
        "within_0_5_m": float(np.mean(final <= ACCURACY)),
        "terminated": float(np.mean([o.terminated for o in outcomes])),
        "misses": stat([o.misses for o in outcomes]),
        "progress_m": stat([o.progress_m for o in outcomes]),
        "belief_progress_m": stat([o.belief_progress_m for o in outcomes]),
        "transit_contacts": int(sum(o.transit_contacts for o in outcomes)),
        "episodes_with_transit_contact": int(sum(o.transit_contacts > 0 for o in outcomes)),
        "wall_s": float(np.mean([o.wall_s for o in outcomes])),
        "episodes": {
            "seed": [o.seed for o in outcomes],
            "pushes": [o.pushes for o in outcomes],
            "final_error_m": [round(o.final_error_m, 6) for o in outcomes],
            "progress_m": [round(o.progress_m, 6) for o in outcomes],
        },
    }


def build_report(
    plan: Plan, groups: dict[str, list[EpisodeSpec]], results: dict[EpisodeSpec, Outcome]
) -> dict[str, Any]:
    """The JSON report: one summary per group, arranged by section."""

    def s(name: str, model: str) -> dict[str, Any]:
        return summarize_group([results[spec] for spec in groups[f"{name}/{model}"]])

    from push_env.mechanics.paths import make_path

    length = make_path("s_curve").length
    rep: dict[str, Any] = {"path_length_m": length}
    rep["step_sweep"] = [
        {
            "step_size": step,
            "paper_panel": PAPER_FIG7[step][0],
            "paper_pushes": PAPER_FIG7[step][1],
            "planners": {m: s(f"step/{step}", m) for m in PLANNERS},
        }
        for step in STEP_SIZES
    ]
    rep["literal_criterion"] = {
        "step_size": LITERAL_STEP,
        "planners": {m: s("literal", m) for m in PLANNERS},
    }
    rep["objects"] = [
        {
            "shape": shape,
            "step_size": OBJECT_STEP,
            "paper_panel": PAPER_FIG8[shape][0],
            "paper_pushes": PAPER_FIG8[shape][1],
            "planners": {m: s(f"object/{shape}", m) for m in PLANNERS},
        }
        for shape in OBJECTS
    ]
    rep["transit"] = [
        {"transit": t, "planners": {m: s(f"transit/{t}", m) for m in PLANNERS}}
        for t in ("teleport", "unicycle")
    ]
    rep["safety_margin"] = [
        {"safety_margin": margin, "planners": {m: s(f"margin/{margin}", m) for m in PLANNERS}}
        for margin in MARGINS
    ]
    rep["assumptions"] = {
        a.name: {
            "title": a.title,
            "label": a.label,
            "nominal": a.nominal,
            "randomize_example": _jsonable(a.randomize(plan.values(a)[-1])),
            "values": list(plan.values(a)),
            "planners": {
                m: [{"value": v, **s(f"{a.name}/{v}", m)} for v in plan.values(a)] for m in PLANNERS
            },
        }
        for a in ASSUMPTIONS
    }
    return rep


def _jsonable(obj: Any) -> Any:
    return json.loads(json.dumps(obj))


# ---------------------------------------------------------------------------- tables
def fmt(st: dict[str, Any], digits: int = 3) -> str:
    """``mean [lo, hi]`` of a :func:`stat`."""
    lo, hi = st["ci95"]
    return f"{st['mean']:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"


def markdown_table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A GitHub markdown table."""
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def step_table(rep: dict[str, Any]) -> str:
    rows = []
    for row in rep["step_sweep"]:
        step, paper = row["step_size"], row["paper_pushes"]
        for m in PLANNERS:
            g = row["planners"][m]
            mean = g["pushes"]["mean"]
            rows.append(
                [
                    f"{step:g}",
                    f"{paper} ({row['paper_panel']})",
                    f"{paper * step:.1f}",
                    f"{rep['path_length_m'] / step:.1f}",
                    PLANNER_LABELS[m],
                    fmt(g["pushes"], 1),
                    f"{mean * step:.2f}",
                    f"{paper / mean:.1f}",
                    fmt(g["final_error_m"]),
                    f"{g['within_0_5_m']:.0%}",
                ]
            )
    headers = [
        "step [m]",
        "paper pushes (Fig.)",
        "paper pushed [m]",
        "path / step",
        "planner",
        "pushes",
        "pushed [m]",
        "paper / ours",
        "final error [m]",
        "within 0.5 m",
    ]
    return markdown_table(headers, rows)


def literal_table(rep: dict[str, Any]) -> str:
    lit = rep["literal_criterion"]
    rows = []
    for m in PLANNERS:
        g = lit["planners"][m]
        rows.append(
            [
                PLANNER_LABELS[m],
                g["pushes"]["n"],
                fmt(g["pushes"], 1),
                fmt(g["progress_m"], 2),
                fmt(g["belief_progress_m"], 2),
                fmt(g["final_error_m"]),
                f"{g['misses']['mean']:.1f}",
                f"{g['terminated']:.0%}",
            ]
        )
    headers = [
        "planner (criterion path_distance)",
        "episodes",
        "pushes",
        "true progress [m]",
        "believed progress [m]",
        "final error [m]",
        "missed pushes",
        "ended by belief",
    ]
    return markdown_table(headers, rows)


def object_table(rep: dict[str, Any]) -> str:
    rows = []
    for row in rep["objects"]:
        for m in PLANNERS:
            g = row["planners"][m]
            rows.append(
                [
                    row["shape"],
                    f"{row['paper_pushes']} ({row['paper_panel']})",
                    PLANNER_LABELS[m],
                    fmt(g["pushes"], 1),
                    f"{row['paper_pushes'] / g['pushes']['mean']:.1f}",
                    fmt(g["final_error_m"]),
                    f"{g['within_0_5_m']:.0%}",
                    f"{g['misses']['mean']:.1f}",
                ]
            )
    headers = [
        "object (step 0.2 m)",
        "paper pushes (Fig.)",
        "planner",
        "pushes",
        "paper / ours",
        "final error [m]",
        "within 0.5 m",
        "missed pushes",
    ]
    return markdown_table(headers, rows)


def transit_table(rep: dict[str, Any]) -> str:
    rows = []
    for row in rep["transit"]:
        for m in PLANNERS:
            g = row["planners"][m]
            rows.append(
                [
                    row["transit"],
                    PLANNER_LABELS[m],
                    fmt(g["pushes"], 1),
                    fmt(g["final_error_m"]),
                    f"{g['within_0_5_m']:.0%}",
                    f"{g['wall_s']:.2f}",
                ]
            )
    headers = ["transit", "planner", "pushes", "final error [m]", "within 0.5 m", "s / episode"]
    return markdown_table(headers, rows)


def margin_table(rep: dict[str, Any]) -> str:
    rows = []
    for row in rep["safety_margin"]:
        for m in PLANNERS:
            g = row["planners"][m]
            n, pushes = g["pushes"]["n"], g["pushes"]["mean"] * g["pushes"]["n"]
            rows.append(
                [
                    f"{row['safety_margin']:g}",
                    PLANNER_LABELS[m],
                    f"{g['transit_contacts']} / {pushes:.0f}",
                    f"{g['episodes_with_transit_contact']} / {n}",
                    fmt(g["final_error_m"]),
                ]
            )
    headers = [
        "safety margin [m] (unicycle)",
        "planner",
        "transit collisions / pushes",
        "episodes with a collision",
        "final error [m]",
    ]
    return markdown_table(headers, rows)


def assumption_table(sweep: dict[str, Any]) -> str:
    rows = []
    for i, v in enumerate(sweep["values"]):
        cells: list[Any] = [f"{v:g}" + (" (nominal)" if v == sweep["nominal"] else "")]
        for m in PLANNERS:
            g = sweep["planners"][m][i]
            cells += [fmt(g["final_error_m"]), f"{g['within_0_5_m']:.0%}"]
        rows.append(cells)
    headers = [sweep["label"]]
    for m in PLANNERS:
        headers += [f"{PLANNER_LABELS[m]}: final error [m]", "within 0.5 m"]
    return markdown_table(headers, rows)


def assumptions_summary_table(rep: dict[str, Any]) -> str:
    """One row per assumption: final error at the nominal value and at the sweep's worst."""
    rows = []
    for sweep in rep["assumptions"].values():
        cells: list[Any] = [sweep["title"], f"{sweep['values'][0]:g} .. {sweep['values'][-1]:g}"]
        for m in PLANNERS:
            runs = sweep["planners"][m]
            nominal = _nominal_row(sweep, m)
            worst = max(runs, key=lambda r: r["final_error_m"]["mean"])
            cells += [
                f"{nominal['final_error_m']['mean']:.3f}" if nominal else "-",
                f"{worst['final_error_m']['mean']:.3f} at {worst['value']:g}",
            ]
        rows.append(cells)
    headers = ["assumption broken", "swept"]
    for m in PLANNERS:
        headers += [f"{PLANNER_LABELS[m]}: nominal [m]", "worst mean [m]"]
    return markdown_table(headers, rows)


def tables(rep: dict[str, Any]) -> dict[str, str]:
    """Every table of the report, by name."""
    out = {
        "step_sweep": step_table(rep),
        "literal_criterion": literal_table(rep),
        "objects": object_table(rep),
        "transit": transit_table(rep),
        "safety_margin": margin_table(rep),
    }
    out["assumptions"] = assumptions_summary_table(rep)
    for name, sweep in rep["assumptions"].items():
        out[name] = assumption_table(sweep)
    return out


# ---------------------------------------------------------------------------- figures
def _new_figure(rows: int, cols: int, size: tuple[float, float]) -> tuple[Figure, np.ndarray]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    axes = np.atleast_2d(fig.subplots(rows, cols, squeeze=False))
    return fig, axes


def episode_panel(ax: Axes, outcome: Outcome, shape: str, title: str) -> None:
    """One Fig.-7-like panel: desired path, outline at every push, true and believed CoM."""
    from push_env.mechanics.geometry import make_shape, to_world
    from push_env.mechanics.paths import make_path
    from push_env.render import plot_episode

    poly = make_shape(shape)
    plot_episode(
        path=make_path("s_curve").waypoints,
        outlines=[to_world(p, poly.vertices) for p in outcome.true_poses],
        true_com=outcome.true_poses[:, :2],
        belief_com=outcome.belief_poses[:, :2],
        contacts=outcome.contacts,
        title=title,
        ax=ax,
    )
    legend = ax.get_legend()
    if legend is not None:
        legend.remove()
    ax.title.set_fontsize("small")


def _figure_legend(fig: Figure, ax: Axes, ncol: int | None = None) -> None:
    handles, labels = ax.get_legend_handles_labels()
    labels = [lab.split(" (")[0] if lab.startswith("object at") else lab for lab in labels]
    ncol = len(labels) if ncol is None else ncol
    fig.legend(handles, labels, loc="outside lower center", ncol=ncol, frameon=False)


def episode_grid(
    panels: Sequence[Sequence[tuple[Outcome, str, str]]], out: FsPath, suptitle: str
) -> None:
    """A grid of episode panels, ``panels[row][col] = (outcome, shape, title)``."""
    rows, cols = len(panels), len(panels[0])
    fig, axes = _new_figure(rows, cols, (6.0 * cols, 2.9 * rows + 0.8))
    for r, row in enumerate(panels):
        for c, (outcome, shape, title) in enumerate(row):
            episode_panel(axes[r, c], outcome, shape, title)
    _figure_legend(fig, axes[0, 0], None if cols > 1 else 3)
    fig.suptitle(suptitle)
    fig.savefig(out, dpi=100)


def sweep_panel(ax: Axes, sweep: dict[str, Any]) -> None:
    """Final error against the parameter, a line per planner with its 95% CI band."""
    x = np.asarray(sweep["values"], dtype=float)
    for m in PLANNERS:
        rows = sweep["planners"][m]
        mean = np.array([r["final_error_m"]["mean"] for r in rows])
        lo, hi = np.array([r["final_error_m"]["ci95"] for r in rows]).T
        (line,) = ax.plot(x, mean, marker="o", ms=4, label=PLANNER_LABELS[m])
        ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2, lw=0)
    ax.axvline(sweep["nominal"], color="0.5", ls=":", lw=1, label="planner's assumption")
    ax.set_xlabel(sweep["label"])
    ax.set_ylabel("final error [m]")
    ax.set_ylim(bottom=0)
    ax.set_title(sweep["title"], fontsize="medium")
    ax.grid(True, lw=0.4, alpha=0.4)


def write_figures(
    out: FsPath,
    plan: Plan,
    groups: dict[str, list[EpisodeSpec]],
    results: dict[EpisodeSpec, Outcome],
    rep: dict[str, Any],
) -> list[str]:
    """All PNG figures of the report; returns their file names."""
    first = plan.seeds[0]

    def ep(name: str, model: str) -> Outcome:
        spec = next(s for s in groups[f"{name}/{model}"] if s.seed == first)
        return results[spec]

    def title(o: Outcome, what: str, model: str, paper: str = "") -> str:
        t = f"{what}, {PLANNER_LABELS[model]}: {o.pushes} pushes, error {o.final_error_m:.2f} m"
        return t + (f" (paper {paper})" if paper else "")

    names = []
    panels = [
        [
            (
                ep(f"step/{step}", m),
                "box",
                title(
                    ep(f"step/{step}", m),
                    f"step {step:g} m",
                    m,
                    f"{PAPER_FIG7[step][0]}: {PAPER_FIG7[step][1]}",
                ),
            )
            for m in PLANNERS
        ]
        for step in STEP_SIZES
    ]
    episode_grid(panels, out / "step_sizes.png", f"Step sizes, box on the S-curve (seed {first})")
    names.append("step_sizes.png")
    panels = [
        [
            (
                ep(f"object/{shape}", m),
                shape,
                title(
                    ep(f"object/{shape}", m),
                    shape,
                    m,
                    f"{PAPER_FIG8[shape][0]}: {PAPER_FIG8[shape][1]}",
                ),
            )
            for m in PLANNERS
        ]
        for shape in OBJECTS
    ]
    episode_grid(panels, out / "objects.png", f"Objects at step 0.2 m (seed {first})")
    names.append("objects.png")
    panels = [
        [(ep("literal", m), "box", title(ep("literal", m), "path_distance", m))] for m in PLANNERS
    ]
    episode_grid(
        panels, out / "literal_criterion.png", f"The paper's literal criterion (seed {first})"
    )
    names.append("literal_criterion.png")
    sweeps = rep["assumptions"]
    for name, sweep in sweeps.items():
        fig, axes = _new_figure(1, 1, (6.0, 4.2))
        sweep_panel(axes[0, 0], sweep)
        axes[0, 0].legend(fontsize="small")
        fig.savefig(out / f"assumption_{name}.png", dpi=110)
        names.append(f"assumption_{name}.png")
    fig, axes = _new_figure(2, 3, (16.0, 8.5))
    for ax, sweep in zip(axes.flat, sweeps.values(), strict=True):
        sweep_panel(ax, sweep)
    _figure_legend(fig, axes[0, 0])
    fig.suptitle(f"Weak assumptions: final error, mean and 95% CI over {plan.episodes} seeds")
    fig.savefig(out / "assumptions.png", dpi=110)
    names.append("assumptions.png")
    return names


# ---------------------------------------------------------------------------- the document
def _ratio_range(rep: dict[str, Any], key: str) -> tuple[float, float]:
    rows = rep["step_sweep"] if key == "step_sweep" else rep["objects"]
    r = [
        row["paper_pushes"] / row["planners"][m]["pushes"]["mean"] for row in rows for m in PLANNERS
    ]
    return min(r), max(r)


def _pushed_range(rep: dict[str, Any]) -> tuple[float, float]:
    d = [
        row["planners"][m]["pushes"]["mean"] * row["step_size"]
        for row in rep["step_sweep"]
        for m in PLANNERS
    ]
    return min(d), max(d)


def _nominal_row(sweep: dict[str, Any], model: str) -> dict[str, Any] | None:
    for v, row in zip(sweep["values"], sweep["planners"][model], strict=True):
        if v == sweep["nominal"]:
            return row
    return None


def results_markdown(meta: dict[str, Any], rep: dict[str, Any], tabs: dict[str, str]) -> str:
    """``results.md``: the tables with what they show and how they were made."""
    lo, hi = _ratio_range(rep, "step_sweep")
    plo, phi = _pushed_range(rep)
    olo, ohi = _ratio_range(rep, "objects")
    lit = rep["literal_criterion"]["planners"]
    by_step = {
        row["step_size"]: [row["planners"][m] for m in PLANNERS] for row in rep["step_sweep"]
    }
    nominal_err = float(np.mean([g["final_error_m"]["mean"] for g in by_step[C.STEP_SIZE]]))
    nominal_in = float(np.mean([g["within_0_5_m"] for g in by_step[C.STEP_SIZE]]))
    errs = {k: float(np.mean([g["final_error_m"]["mean"] for g in v])) for k, v in by_step.items()}
    best_step = min(errs, key=errs.__getitem__)
    best_err = errs[best_step]
    margins = rep["safety_margin"]
    coll = [sum(row["planners"][m]["transit_contacts"] for m in PLANNERS) for row in margins]
    first = margins[0]["planners"]
    pushes_total = round(sum(g["pushes"]["mean"] * g["pushes"]["n"] for g in first.values()))
    obj = {
        row["shape"]: float(
            np.mean([row["planners"][m]["final_error_m"]["mean"] for m in PLANNERS])
        )
        for row in rep["objects"]
    }
    length = rep["path_length_m"]
    n = meta["episodes"]
    md = [
        "# Reproduction of the paper's evaluation, and its weak assumptions",
        "",
        f"Made by `{meta['command']}` in {meta['wall_s'] / 60:.1f} min on {meta['workers']} "
        f"worker process(es) ({meta['machine']}; Python {meta['python']}, numpy "
        f"{meta['numpy']}, pymunk {meta['pymunk']}). "
        f"`results.json` holds every number below and each episode's seed, pushes and final "
        f"error.",
        "",
        f"Every configuration runs {n} episodes with seeds {meta['seeds'][0]}..{meta['seeds'][-1]}"
        " (each episode its own seed: the same seed gives the same start noise and the same "
        "randomized world), the same seeds for both planners. Cells are `mean [95% CI]` "
        "(normal approximation). *Final error* is the distance from the true CoM to the path's "
        "end when the episode ends; *within 0.5 m* is the share of episodes inside the paper's "
        "real-robot accuracy (IV.C.2: every final position within 0.5 m).",
        "",
        "Planners: Algorithm 1 with 1000 candidate contacts and the progress-aware `lookahead` "
        'criterion; *paper model* is `SamplingPlanner.from_env(env, model="paper")` on an env '
        'with `belief_model="paper"` (Eq. 1/2), *limit surface* the same with '
        '`model="limit_surface"` on `belief_model="limit_surface"`. Task unless stated: the '
        f"0.7 m box on the {length:.1f} m S-curve, floor and contact friction 0.35, start noise "
        "1 cm / 1 deg (default), teleport transit, sensorless (belief observation).",
        "",
        "## 1. Step size (paper IV.A, Fig. 7)",
        "",
        tabs["step_sweep"],
        "",
        "*Pushes do not vary with the seed:* a sensorless plan depends only on the belief, which "
        "starts at the same pose in every episode and follows the model, so every seed executes "
        "the same pushes; only the world (start noise, randomized parameters) differs, and with "
        "it the final error.",
        "",
        f"*Final error.* With a start error of only 1 cm / 1 deg (std), the box ends "
        f"{nominal_err:.2f} m from the goal at 0.18 m (mean of both planners), "
        f"{nominal_in:.0%} of episodes within the paper's 0.5 m: the open-loop plan amplifies the "
        f"start error. The smallest error is at step {best_step:g} m ({best_err:.2f} m): fewer "
        "pushes, less accumulated model error. The paper (III.B) expected large steps to "
        "accumulate *more* error; in this simulation the count of pushes matters more than the "
        "error of each.",
        "",
        "*Mapping to the paper.* Fig. 7's caption names step sizes 0.1, 0.2 and 0.4 m but has four "
        "panels, 7a-7d, finishing in 41, 82, 91 and 163 pushes, and the text places 7c (91 pushes) "
        "at 0.18 m. The panels are not in step order: since pushes fall as the step grows (the "
        'text: "roughly negatively linear"), we map the counts by rank, 0.4 m -> 41 (7a), '
        "0.2 m -> 82 (7b), 0.18 m -> 91 (7c), 0.1 m -> 163 (7d). With this mapping pushes x step "
        "is the same 16.4 m in all four runs (column *paper pushed*), which the panel order "
        "(0.1 -> 41 ... 0.4 -> 163: 4.1 m to 65 m) does not give.",
        "",
        f"*Why the paper's counts are about 4x ours* (paper / ours: {lo:.1f} to {hi:.1f}): the "
        f"paper's criterion pushes about 16 m to move the box along a {length:.0f} m path, while "
        f"our planner pushes {plo:.1f} to {phi:.1f} m (about path length / step pushes). Its "
        "literal criterion (Algorithm 1: the predicted CoM closest to the path) rewards staying "
        "on the path, not moving along it, so most of its pushes are sideways or backwards; the "
        "progress-aware criterion aims each push one step ahead along the path. The *shape* of "
        "the result is reproduced: pushes scale as 1 / step.",
        "",
        "![Fig. 7 reproduced](step_sizes.png)",
        "",
        '### The paper\'s literal criterion (`criterion="path_distance"`, step 0.18 m)',
        "",
        tabs["literal_criterion"],
        "",
        "Read literally, Algorithm 1 has no notion of progress: the best push is the one whose "
        "predicted CoM stays closest to the path, mostly a push sideways or backwards along it. "
        "The believed CoM wanders along the path and reaches its end only by drift (*believed "
        f"progress*), after {lit['paper']['pushes']['mean']:.0f} (paper model) and "
        f"{lit['limit_surface']['pushes']['mean']:.0f} (limit surface) pushes on average; the real "
        "box, which the models predict worst for exactly these pushes, advances only "
        f"{lit['paper']['progress_m']['mean']:.2f} m and "
        f"{lit['limit_surface']['progress_m']['mean']:.2f} m of the {length:.1f} m path: once "
        "belief and box have parted, most pushes touch nothing (*missed pushes*: "
        f"{lit['paper']['misses']['mean']:.0f} and {lit['limit_surface']['misses']['mean']:.0f}). "
        "The episode ends when the belief arrives, hence final errors of about the path's "
        "length. So the literal criterion does not reproduce the paper's 91 pushes either: the "
        "paper's implementation presumably had a progress term that its text does not state.",
        "",
        "![literal criterion](literal_criterion.png)",
        "",
        "## 2. Objects (paper IV.B, Fig. 8)",
        "",
        tabs["objects"],
        "",
        f"Paper / ours: {olo:.1f} to {ohi:.1f}, the same factor as for the step sizes. Note that "
        "the paper's box at 0.2 m takes 91 pushes in Fig. 8c but 82 in Fig. 7 (our mapping): its "
        "own counts vary by about 10% between runs of one configuration.",
        "",
        f"Final errors: box {obj['box']:.2f} m, triangle {obj['triangle']:.2f} m, Z shape "
        f"{obj['z_shape']:.2f} m (mean of both planners). Once the belief has drifted from the "
        "real object by more than its size, the robot pushes where the object is not (*missed "
        "pushes*: pushes that touched nothing) and the real object stops while the belief goes "
        "on to the end; the figure shows it for seed "
        f"{meta['seeds'][0]}.",
        "",
        "![Fig. 8 reproduced](objects.png)",
        "",
        "## 3. Transit and the safety margin (paper III.C-D)",
        "",
        'With `transit="unicycle"` the robot drives from contact to contact with the paper\'s '
        "tracking controller (k = 3.0, 2.4, 2.4) along the shortest path around the *believed* "
        "safety margin, approaches along the push normal, pushes and backs off; `teleport` puts "
        "it at the contact.",
        "",
        tabs["transit"],
        "",
        'Transit collisions (`info["transit_contact"]`: the robot touched the object while '
        "driving to the next contact), with no safety margin against the default "
        f"{C.SAFETY_MARGIN} m beyond the robot's radius:",
        "",
        tabs["safety_margin"],
        "",
        f"The margin cuts transit collisions from {coll[0]} to {coll[1]} (both planners, "
        f"{pushes_total} pushes each way) but does not remove them: it is drawn round the "
        "*believed* outline, and the real box is not where the robot believes.",
        "",
        "## 4. The weak assumptions (paper V)",
        "",
        "Each is a world parameter the planners do not know (the env's `randomize` option, drawn "
        "at reset from the episode's seed); the planners keep assuming uniform floor friction "
        "0.35, the CoM at the centroid, contact friction 0.35 and a perfect actuator. The "
        "nominal value of each sweep is the default task. Summary (mean final error):",
        "",
        tabs["assumptions"],
        "",
    ]
    notes = {
        "floor_friction": '`randomize={"floor_friction": v}`.',
        "floor_patches": f'`randomize={{"floor_patches": ({PATCH_SIDE}, spread)}}`: square '
        f"{PATCH_SIDE} m patches with mu uniform in 0.35 x (1 +- spread).",
        "com_offset": '`randomize={"com_offset": r}`: the CoM (and the centre of the floor '
        "pressure under it) uniform in a disc of radius r round the centroid (so the mean offset "
        "is 2r/3).",
        "push_angle_noise": '`randomize={"push_angle_noise": radians(deg)}`: Gaussian error of '
        "each executed push direction.",
        "contact_noise": '`randomize={"contact_noise": cm / 100}`: Gaussian error of each '
        "executed contact along the edge.",
        "contact_friction": '`randomize={"contact_friction": v}`: the world\'s pusher-object '
        "friction; the planner's friction-cone filter and model keep 0.35.",
    }
    for name, sweep in rep["assumptions"].items():
        md += [
            f"### {sweep['title']}",
            "",
            notes[name],
            "",
            tabs[name],
            "",
            f"![{sweep['title']}](assumption_{name}.png)",
            "",
        ]
    md += ["All six at a glance: ![assumptions](assumptions.png)", ""]
    return "\n".join(md)


# ---------------------------------------------------------------------------- command
def command_line(out: str, quick: bool, episodes: int | None, seed: int, workers: int) -> str:
    """The canonical command that makes a run."""
    cmd = f"sensorless-push reproduce --out {out}"
    if quick:
        cmd += " --quick"
    if episodes is not None:
        cmd += f" --episodes {episodes}"
    return cmd + f" --seed {seed} --workers {workers}"


def reproduce(
    out: str | os.PathLike,
    *,
    quick: bool = False,
    episodes: int | None = None,
    seed: int = 0,
    workers: int = 1,
    progress: bool = True,
    echo: Callable[[str], None] | None = print,
) -> dict[str, Any]:
    """Run the reproduction into ``out``; returns the JSON document it writes."""
    import matplotlib
    import pymunk

    t0 = time.perf_counter()
    n = episodes if episodes is not None else DEFAULT_EPISODES[1 if quick else 0]
    if n < 1:
        raise ValueError(f"episodes must be at least 1, got {n}")
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    plan = Plan(episodes=n, seed=seed, quick=quick)
    groups = plan.groups()
    results = run_specs(
        [s for specs in groups.values() for s in specs], workers=workers, progress=progress
    )
    rep = build_report(plan, groups, results)
    folder = FsPath(out)
    folder.mkdir(parents=True, exist_ok=True)
    figures = write_figures(folder, plan, groups, results, rep)
    tabs = tables(rep)
    meta = {
        "command": command_line(os.fspath(out), quick, episodes, seed, workers),
        "quick": quick,
        "episodes": n,
        "seeds": plan.seeds,
        "workers": workers,
        "distinct_episodes": len(results),
        "wall_s": time.perf_counter() - t0,
        "machine": f"{platform.machine()}, {os.cpu_count()} cores",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "pymunk": pymunk.version,
        "matplotlib": matplotlib.__version__,
        "figures": figures,
    }
    doc = {"meta": meta, **rep}
    (folder / "results.json").write_text(json.dumps(doc, indent=1) + "\n")
    (folder / "results.md").write_text(results_markdown(meta, rep, tabs))
    if echo is not None:
        for name, table in tabs.items():
            echo(f"\n## {name}\n{table}")
        echo(
            f"\n{len(results)} episodes in {meta['wall_s']:.1f} s on {workers} worker(s); "
            f"wrote {folder / 'results.md'}, results.json and {len(figures)} figures"
        )
    return doc


def cmd_reproduce(args: argparse.Namespace) -> int:
    """The ``reproduce`` sub-command."""
    reproduce(
        args.out,
        quick=args.quick,
        episodes=args.episodes,
        seed=args.seed,
        workers=args.workers,
        progress=not args.no_progress,
    )
    return 0


def add_parser(subparsers: Any) -> None:
    """Register ``sensorless-push reproduce`` on the CLI's sub-parsers."""
    p = subparsers.add_parser(
        "reproduce",
        help="the paper's evaluation (step sizes, objects, transit) and its weak assumptions",
    )
    p.add_argument("--out", default=DEFAULT_OUT, help=f"output folder (default {DEFAULT_OUT})")
    p.add_argument(
        "--quick", action="store_true", help="fewer seeds and sweep points (under two minutes)"
    )
    p.add_argument(
        "--episodes",
        type=int,
        default=None,
        help=f"seeds per configuration (default {DEFAULT_EPISODES[0]}, "
        f"{DEFAULT_EPISODES[1]} with --quick)",
    )
    p.add_argument("--seed", type=int, default=0, help="first seed (default 0)")
    p.add_argument(
        "--workers",
        type=int,
        default=min(2, os.cpu_count() or 1),
        help="worker processes (default 2); results do not depend on it",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_reproduce)
