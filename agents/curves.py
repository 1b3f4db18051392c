"""Learning curves from a run's ``evaluations.csv`` (the periodic evaluation of train.py).

python -m agents.curves RUN_DIR [RUN_DIR ...] --out docs/figures/learned_curve.png
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path

import numpy as np
import yaml


def read_curve(run: str | Path) -> dict[str, dict[str, np.ndarray]]:
    """``{task: {"timesteps", "wall_s", "final_error_m", ..., "analytic_final_error_m"}}``."""
    rows: dict[str, list[dict[str, str]]] = defaultdict(list)
    analytic: dict[str, float] = {}
    with open(Path(run) / "evaluations.csv") as f:
        for r in csv.DictReader(f):
            if r["policy"] == "analytic":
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


def plot_curves(runs: list[str | Path], out: str | Path, labels: list[str] | None = None) -> Path:
    """Final error (and mean lateral error) of each run's periodic evaluation against steps,
    with the analytic planner's on the same seeds as a dashed line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for i, run in enumerate(runs):
        cfg_path = Path(run) / "config.yml"
        cfg = yaml.safe_load(cfg_path.read_text()) if cfg_path.exists() else {}
        name = labels[i] if labels else f"{cfg.get('algo', '?')} {Path(run).name}"
        for task, c in read_curve(run).items():
            colour = f"C{i}"
            tag = name if len(read_curve(run)) == 1 else f"{name} / {task}"
            axes[0].plot(c["timesteps"], c["final_error_m"], "o-", ms=3, color=colour, label=tag)
            ref = float(c["analytic_final_error_m"])
            if np.isfinite(ref):
                axes[0].axhline(ref, ls="--", color=colour, alpha=0.6, lw=1)
            axes[1].plot(c["timesteps"], c["mean_lateral_error_m"], "o-", ms=3, color=colour)
    axes[0].set_ylabel("final error [m] (dashed: analytic planner, same seeds)")
    axes[1].set_ylabel("mean lateral error [m]")
    for ax in axes:
        ax.set_xlabel("training pushes (env steps)")
        ax.set_yscale("log")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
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
