"""The reproduction's figures: episode panels like the paper's Fig. 7/8, and the sweeps.

The episode panels need the runs' trajectories (``Outcome``); the sweep figures are drawn from
the JSON report alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path as FsPath
from typing import TYPE_CHECKING, Any

import numpy as np

from experiments.reproduce.plan import (
    LITERAL_CRITERION,
    OBJECT_STEP,
    OBJECTS,
    PAPER_FIG7,
    PAPER_FIG8,
    PLANNER_LABELS,
    PLANNERS,
    STEP_SIZES,
    EpisodeSpec,
    Plan,
)
from experiments.reproduce.run import Outcome

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

Panel = tuple[Outcome, str, str]  # an episode, its shape name and the panel's title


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


def episode_grid(panels: Sequence[Sequence[Panel]], out: FsPath, suptitle: str) -> None:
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

    def panel(group: str, model: str, shape: str, what: str, paper: str = "") -> Panel:
        o = ep(group, model)
        t = f"{what}, {PLANNER_LABELS[model]}: {o.pushes} pushes, error {o.final_error_m:.2f} m"
        return o, shape, t + (f" (paper {paper})" if paper else "")

    def fig(value: tuple[str, int]) -> str:
        return f"{value[0]}: {value[1]}"

    grids = {
        "step_sizes.png": (
            [
                [
                    panel(f"step/{v}", m, "box", f"step {v:g} m", fig(PAPER_FIG7[v]))
                    for m in PLANNERS
                ]
                for v in STEP_SIZES
            ],
            f"Step sizes, box on the S-curve (seed {first})",
        ),
        "objects.png": (
            [
                [panel(f"object/{v}", m, v, v, fig(PAPER_FIG8[v])) for m in PLANNERS]
                for v in OBJECTS
            ],
            f"Objects at step {OBJECT_STEP:g} m (seed {first})",
        ),
        "literal_criterion.png": (
            [[panel("literal", m, "box", LITERAL_CRITERION)] for m in PLANNERS],
            f"The paper's literal criterion (seed {first})",
        ),
    }
    for name, (panels, suptitle) in grids.items():
        episode_grid(panels, out / name, suptitle)
    names = list(grids)
    return names + write_sweep_figures(out, rep, plan.episodes)


def write_sweep_figures(out: FsPath, rep: dict[str, Any], episodes: int) -> list[str]:
    """The weak assumptions' figures, from the JSON report alone; returns their file names."""
    names = []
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
    fig.suptitle(f"Weak assumptions: final error, mean and 95% CI over {episodes} seeds")
    fig.savefig(out / "assumptions.png", dpi=110)
    names.append("assumptions.png")
    return names
