"""``sensorless-push reproduce``: the paper's section IV in simulation, and its weak assumptions.

One run builds every episode of the report as an :class:`~.plan.EpisodeSpec` (planner model,
seed, task), runs each distinct spec once (serially or on worker processes: every episode is
seeded on its own, so the numbers do not depend on the number of workers), then writes
``results.json``, PNG figures and ``results.md`` (rendered from the JSON alone) into the output
folder, and returns the JSON document.

- :mod:`.plan`: the catalogue (step sizes, objects, transit, the weak assumptions' sweeps);
- :mod:`.run`: episodes and worker processes;
- :mod:`.report`: statistics, the JSON report and its tables;
- :mod:`.document`: ``results.md`` from ``results.json``;
- :mod:`.figures`: the PNG figures.

Sections: step-size sweep (paper Fig. 7), the paper's literal contact criterion, objects (Fig. 8),
transit by unicycle and the safety margin (III.C-D), and the weak assumptions of section V, each
swept over a range with both planners.
"""

from __future__ import annotations

import json
import os
import platform
import shlex
import time
from collections.abc import Callable
from pathlib import Path as FsPath
from typing import Any

import numpy as np

from experiments.provenance import provenance, stamp
from experiments.reproduce.document import render
from experiments.reproduce.figures import write_figures
from experiments.reproduce.plan import DEFAULT_EPISODES, OBJECTS, Plan
from experiments.reproduce.report import build_report, tables
from experiments.reproduce.run import run_specs
from experiments.stats import MEAN_INTERVAL

__all__ = ["DEFAULT_EPISODES", "DEFAULT_OUT", "command_line", "render", "render_file", "reproduce"]

DEFAULT_OUT = "out/reproduction"


def command_line(
    out: str,
    quick: bool,
    episodes: int | None,
    seed: int,
    workers: int,
    backend: str = "local",
    randomize: dict[str, Any] | None = None,
) -> str:
    """The canonical command that makes a run."""
    cmd = f"sensorless-push reproduce --out {out}"
    if quick:
        cmd += " --quick"
    if episodes is not None:
        cmd += f" --episodes {episodes}"
    if randomize:
        cmd += " --randomize " + shlex.quote(json.dumps(randomize, separators=(",", ":")))
    cmd += f" --seed {seed} --workers {workers}"
    return cmd if backend == "local" else cmd + f" --backend {backend}"


def reproduce(
    out: str | os.PathLike,
    *,
    quick: bool = False,
    episodes: int | None = None,
    seed: int = 0,
    workers: int = 1,
    progress: bool = True,
    echo: Callable[[str], None] | None = print,
    backend: str = "local",
    address: str | None = None,
    randomize: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Run the reproduction into ``out``; returns the JSON document it writes. The episodes run
    as sweep units on ``backend`` (:mod:`experiments.sweep`): the results do not depend on it.
    ``randomize`` (the env's option, validated as gym.make does) is the world under every
    configuration; each assumption's sweep sets its own keys on top."""
    import matplotlib
    import pymunk

    from push_env.config import PushTaskConfig

    t0 = time.perf_counter()
    n = episodes if episodes is not None else DEFAULT_EPISODES[1 if quick else 0]
    if n < 1:
        raise ValueError(f"episodes must be at least 1, got {n}")
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    randomize = PushTaskConfig(randomize=dict(randomize or {})).to_dict()["randomize"]
    if randomize:  # what gym.make refuses for a shape (a CoM offset its floor cannot carry)
        import gymnasium as gym

        import push_env

        for shape in OBJECTS:
            gym.make(push_env.ENV_ID, shape=shape, randomize=randomize).close()
    plan = Plan(episodes=n, seed=seed, quick=quick, randomize=randomize)
    groups = plan.groups()
    results = run_specs(
        [s for specs in groups.values() for s in specs],
        workers=workers,
        progress=progress,
        backend=backend,
        address=address,
    )
    rep = build_report(plan, groups, results)
    folder = FsPath(out)
    folder.mkdir(parents=True, exist_ok=True)
    figures = write_figures(folder, plan, groups, results, rep)
    meta = {
        "command": command_line(os.fspath(out), quick, episodes, seed, workers, backend, randomize),
        "quick": quick,
        "randomize": randomize,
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
        "interval": MEAN_INTERVAL,
    }
    doc = stamp({"meta": meta, **rep}, provenance())
    (folder / "results.json").write_text(json.dumps(doc, indent=1) + "\n")
    (folder / "results.md").write_text(render(doc))
    stamp_figures(folder, figures)
    if echo is not None:
        for name, table in tables(rep).items():
            echo(f"\n## {name}\n{table}")
        echo(
            f"\n{len(results)} episodes in {meta['wall_s']:.1f} s on {workers} worker(s); "
            f"wrote {folder / 'results.md'}, results.json and {len(figures)} figures"
        )
    return doc


def stamp_figures(folder: FsPath, names: list[str]) -> None:
    """Stamp each figure in ``folder`` with the digest of the ``results.json`` beside it, so
    ``sensorless-push report --check`` can tell a figure drawn from another run."""
    from experiments.report.figures import Figure, digest, stamp_png

    value = digest(Figure("figure", ("results.json",)), folder)
    for name in names:
        stamp_png(folder / name, value)


def render_file(results_json: str | os.PathLike) -> str:
    """The Markdown of a committed ``results.json`` (what ``results.md`` beside it should be)."""
    return render(json.loads(FsPath(results_json).read_text()))
