"""Learning curves from a run's ``evaluations.csv`` (the periodic evaluation of train.py).

python -m agents.curves RUN_DIR [RUN_DIR ...] --out docs/figures/learned_curve.png
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents.base_planner import BASES

#: the reference rows of evaluations.csv: the paper's planner, or a run's base planner
REFERENCES = ("analytic", *BASES)


def read_curve(run: str | Path) -> dict[str, dict[str, np.ndarray]]:
    """``{task: {"timesteps", "wall_s", "final_error_m", ..., "analytic_final_error_m"}}``: the
    model's rows, and the reference planner's final error (``analytic``, or ``robust`` for a
    model with the planner's information) under ``analytic_final_error_m``."""
    rows: dict[str, list[dict[str, str]]] = defaultdict(list)
    analytic: dict[str, float] = {}
    with open(Path(run) / "evaluations.csv") as f:
        for r in csv.DictReader(f):
            if r["policy"] in REFERENCES:
                analytic[r["task"]] = float(r["final_error_m"])
            else:
                rows[r["task"]].append(r)
    out = {}
    for task, rs in rows.items():
        cols = {
            k: np.array([float(r[k]) for r in rs]) for k in rs[0] if k not in ("task", "policy")
        }
        cols["analytic_final_error_m"] = np.array(analytic.get(task, np.nan))
        out[task] = cols
    return out


LOG_SPAN = 5  # the training pushes axis is logarithmic when budgets differ more than this


def _kind(cfg: dict[str, Any]) -> tuple[str, str]:
    """A run's algorithm and the information it observes (its seeds share both)."""
    return cfg["algo"], str(cfg.get("env_kwargs", {}).get("information", "belief"))


def plot_curves(runs: list[str | Path], out: str | Path, labels: list[str] | None = None) -> Path:
    """Final error of each run's periodic evaluation against training steps, one panel per
    observation mode present: colour = task (shape), line style = run; dotted = the reference
    planner on the same seeds (``analytic``, or ``robust`` for the planner's information)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    configs = [yaml.safe_load((Path(run) / "config.yml").read_text()) for run in runs]
    seen = list(dict.fromkeys(c["task"]["observation"] for c in configs))
    fig, axes = plt.subplots(1, len(seen), figsize=(6.5 * len(seen), 4.6), sharey=True)
    panels = dict(zip(seen, np.atleast_1d(axes), strict=True))
    worlds = {c["task"]["observation"]: c["task"].get("randomize") for c in configs}
    colours = {"box": "C0", "triangle": "C1", "z_shape": "C2"}
    styles = ["-", "--", "-.", (0, (5, 1, 1, 1))]
    count: dict[Any, int] = defaultdict(int)
    curves = [read_curve(run) for run in runs]
    one_task = len({t for c in curves for t in c}) == 1
    # one task: colour = algorithm and information (a run's seeds share it), style = seed
    kinds = list(dict.fromkeys(_kind(c) for c in configs))
    for i, (run, cfg) in enumerate(zip(runs, configs, strict=True)):
        obs = cfg["task"]["observation"]  # the planner's information is a belief
        ax = panels[obs]
        group = _kind(cfg) if one_task else obs
        style = styles[count[group] % len(styles)]
        count[group] += 1
        name = labels[i] if labels else Path(run).name
        wall = cfg.get("training", {}).get("wall_s")
        for task, c in curves[i].items():
            colour = f"C{kinds.index(_kind(cfg)) % 10}" if one_task else colours.get(task, "C7")
            tag = f"{name} ({cfg['algo'].upper()}, {wall / 60:.0f} min) / {task}" if wall else name
            ax.plot(c["timesteps"], c["final_error_m"], ls=style, marker="o", ms=3,
                    color=colour, label=tag)  # fmt: skip
            ref = float(c["analytic_final_error_m"])
            if np.isfinite(ref):
                ax.axhline(ref, ls=":", color=colour, lw=1.2)
    ends = [float(c["timesteps"][-1]) for cs in curves for c in cs.values() if len(c["timesteps"])]
    wide = bool(ends) and max(ends) > LOG_SPAN * min(ends)  # budgets apart: a log axis
    for obs, ax in panels.items():
        world = "randomized world" if worlds[obs] else "nominal world"
        ax.set_title(f"observation={obs}, {world}\n(dotted: reference planner, same seeds)")
        if wide:
            ax.set_xscale("log")
        else:
            ax.set_xlim(left=0)
        ax.set_xlabel("training pushes (env steps)")
        ax.set_yscale("log")
        ax.grid(alpha=0.3)
        if ax.lines:
            ax.legend(fontsize=7)
    np.atleast_1d(axes)[0].set_ylabel("final error [m], mean of the periodic evaluation")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m agents.curves", description=__doc__)
    p.add_argument("runs", nargs="+")
    p.add_argument("--labels", nargs="+", default=None)
    p.add_argument("--out", default="out/learned_curve.png")
    args = p.parse_args(argv)
    print(plot_curves(args.runs, args.out, args.labels))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
