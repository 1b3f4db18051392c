"""How ``sensorless-push compare`` shows its rows (:func:`experiments.compare.compare`): the
Markdown table and the figure."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from experiments.compare import NOMINAL, OBSERVATIONS

LEGEND_COLUMNS = 6  # most policies per legend row (fewer when their names are long)


def group_name(row: dict[str, Any]) -> str:
    """``task`` with its world when that is not the nominal pymunk one: ``default, all``."""
    extra = [
        v for v, plain in ((row["randomize"], NOMINAL), (row["physics"], "pymunk")) if v != plain
    ]
    return ", ".join([row["task"], *extra])


def format_table(rows: Sequence[dict[str, Any]]) -> str:
    """The comparison as a Markdown table: mean [95% interval] over episodes (bootstrap; Wilson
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
            f"| {group_name(r)} | {r['observation']} | {r['agent']} | "
            f"{cell(s['final_error_m'], '.3f')} | {cell(s['mean_lateral_error_m'], '.3f')} | "
            f"{cell(s['max_lateral_error_m'], '.3f')} | {cell(s['pushes'], '.1f')} | "
            f"{cell(s['success'], '.0f', 100.0)} |"
        )
    return "\n".join(lines)


def colours_of(policies: Sequence[str]) -> dict[str, Any]:
    """One colour per policy, in order (matplotlib's tab20)."""
    from matplotlib import colormaps

    cmap = colormaps["tab20"]
    return {p: cmap(k % 20) for k, p in enumerate(policies)}


def episodes_label(n: int) -> str:
    """``1 episode``, ``20 episodes``."""
    return f"{n} episode{'s' * (n != 1)}"


def plot(rows: Sequence[dict[str, Any]], out: str | Path) -> Path:
    """:func:`figure` of ``rows`` as a PNG at ``out``."""
    import matplotlib.pyplot as plt

    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig = figure(rows)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def figure(rows: Sequence[dict[str, Any]]) -> Any:
    """Bars (mean final and mean lateral error with 95% intervals) per task and observation,
    and the true CoM path of the first episode of each policy on the default task (or on the
    first task, without it); the policies' legend above the bars, inside the figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = list(dict.fromkeys((group_name(r), r["observation"]) for r in rows))
    pols = list(dict.fromkeys(r["policy"] for r in rows))
    colours = colours_of(pols)
    fig = plt.figure(figsize=(14, 9))
    grid = fig.add_gridspec(2, 2, height_ratios=[1, 1.1])
    for col, metric in enumerate(("final_error_m", "mean_lateral_error_m")):
        ax = fig.add_subplot(grid[0, col])
        width = 0.8 / max(len(pols), 1)
        for j, p in enumerate(pols):
            xs, ys, lo, hi = [], [], [], []
            for i, g in enumerate(groups):
                hit = [
                    r for r in rows if (group_name(r), r["observation"]) == g and r["policy"] == p
                ]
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
        ax.set_title(f"{what}: mean and 95% interval, {episodes_label(rows[0]['episodes'])}")
        ax.grid(axis="y", alpha=0.3)
        if col == 0:
            legend = _fitted_legend(fig, *ax.get_legend_handles_labels())
    shown = "default" if any(group_name(r) == "default" for r in rows) else group_name(rows[0])
    path = np.asarray(next(r for r in rows if group_name(r) == shown)["example"]["path_xy"])
    for col, obs in enumerate(OBSERVATIONS):
        ax = fig.add_subplot(grid[1, col])
        ax.plot(path[:, 0], path[:, 1], color="0.6", lw=6, alpha=0.5, label="path")
        for r in rows:
            if group_name(r) != shown or r["observation"] != obs:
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
    top = 1 - legend.get_window_extent().height / fig.bbox.height
    fig.tight_layout(rect=(0, 0, 1, top))
    return fig


def _fitted_legend(fig: Any, handles: list[Any], labels: list[str]) -> Any:
    """The figure's legend at its top centre, in as many columns (at most
    :data:`LEGEND_COLUMNS`) as fit its width."""
    renderer = fig.canvas.get_renderer()
    for ncol in range(min(len(labels), LEGEND_COLUMNS), 0, -1):
        legend = fig.legend(handles, labels, loc="upper center", ncol=ncol)
        if ncol == 1 or legend.get_window_extent(renderer).width <= fig.bbox.width:
            return legend
        legend.remove()
    raise AssertionError("unreachable: one column always returns")
