"""How much a result owes to the solver: the same task in numerically different pymunk worlds.

pymunk's solver runs ``SOLVER_ITERATIONS`` iterations a substep and is not converged on every
push (docs/physics/README.md: 10 iterations still differ from 40 by up to 0.4 deg a push). Each
iteration count is therefore a world of its own, as faithful to the physics as the shipped one
(the quasi-static fidelity is the same from 5 iterations up), with its own calibration,
identified in that world exactly as ``python -m calibrate.ship`` identifies the shipped one.

A sensorless planner pushes the same plan in every episode of a world (its observations do not
depend on the start-pose draw), so the spread of its final error over the seeds of one world
is small, and says nothing about the spread between equally good worlds. This study measures
that second spread::

    python -m studies.world_ensemble.study --out studies/world_ensemble/world_ensemble.json \\
        --markdown studies/world_ensemble/world_ensemble.md

For each iteration count it builds the world's calibration (into ``--cache``, a folder of its
own, never the user's cache), then evaluates each policy on the tuning seeds (0-19) and on the
reporting seeds (1000-1019). Every episode's final error is in the JSON.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

import agents.pretrained  # noqa: F401  (registers the learned policies; imports no torch)
from baselines import registry
from calibrate.report import calibration_report, save_report
from calibrate.ship import SHIPPED_SEED
from calibrate.storage import CACHE_ENV
from calibrate.task_models import forget_task_models
from experiments.evaluation import evaluate_spec, forget_policies
from push_env import constants as C
from push_env.world_params import WorldParams
from studies.common import stamped

ITERATIONS = (4, 5, 6, 7, 8, 9, 10, 12, 15, 20)  # [-] solver iterations of the worlds studied
#: identification seeds tried in the shipped world besides the shipped one (calibrate.ship's 0):
#: the same world, calibrated from other random pushes
CALIBRATION_SEEDS = (1, 2, 3)
POLICIES = ("robust", "particles", "calibrated", "analytic")
SEED_STARTS = (0, 1000)  # the tuning seeds 0.. and the reporting seeds 1000..
EPISODES = 20
COMMAND = (
    "python -m studies.world_ensemble.study --out studies/world_ensemble/world_ensemble.json "
    "--markdown studies/world_ensemble/world_ensemble.md"
)

__all__ = ["ITERATIONS", "POLICIES", "ensemble", "markdown", "summarize"]


def _median(values: Sequence[float]) -> float:
    return float(np.median(np.asarray(values, dtype=float)))


def _p90(values: Sequence[float]) -> float:
    return float(np.quantile(np.asarray(values, dtype=float), 0.9))


def ensemble(
    policies: Sequence[str] = POLICIES,
    iterations: Sequence[int] = ITERATIONS,
    calibration_seeds: Sequence[int] = CALIBRATION_SEEDS,
    *,
    episodes: int = EPISODES,
    seed_starts: Sequence[int] = SEED_STARTS,
    workers: int = 2,
    cache: str | Path | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Every policy on the default task in the world of each iteration count (identified
    with calibrate.ship's seed), and in the shipped world identified with each of
    ``calibration_seeds``: per world, per seed range, every episode's final error [m]; the
    calibrations go to ``cache``."""
    from tqdm.auto import tqdm

    for n in iterations:
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise ValueError(f"iterations must be integers >= 1, got {n!r}")
    for n in calibration_seeds:
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise ValueError(f"calibration seeds must be integers >= 0, got {n!r}")
    for name in policies:
        if name not in registry.names():
            raise ValueError(f"unknown policy {name!r}; known: {registry.names()}")
    folder = Path(cache) if cache is not None else Path(tempfile.mkdtemp(prefix="ensemble-"))
    folder.mkdir(parents=True, exist_ok=True)
    before = os.environ.get(CACHE_ENV)
    os.environ[CACHE_ENV] = str(folder)  # the worker processes inherit it
    rows: list[dict[str, Any]] = []
    worlds = [(n, SHIPPED_SEED) for n in iterations]
    worlds += [(C.SOLVER_ITERATIONS, s) for s in calibration_seeds if s != SHIPPED_SEED]
    bar = tqdm(total=len(worlds) * len(policies) * len(seed_starts), disable=not progress)
    try:
        for n, calibration_seed in worlds:
            t0 = time.perf_counter()
            # the world's calibration, as calibrate.ship identifies the shipped one, into the
            # study's cache (the workers read it from there)
            world = WorldParams(iterations=n)
            save_report(calibration_report("box", seed=calibration_seed, world=world), folder)
            # this process may hold the models of an earlier calibration of the same world (the
            # shipped world's other seeds), and the evaluation workers fork from it; with one
            # worker the evaluations run here, where the planners built with them are kept too
            forget_task_models()
            forget_policies()
            row: dict[str, Any] = {
                "iterations": n,
                "calibration_seed": calibration_seed,
                "shipped": n == C.SOLVER_ITERATIONS and calibration_seed == SHIPPED_SEED,
                "calibration_s": round(time.perf_counter() - t0, 1),
                "policies": {},
            }
            for name in policies:
                spec = registry.make(name)
                runs = {}
                for start in seed_starts:
                    bar.set_description(f"{n} it., cal. {calibration_seed}, {name}, {start}..")
                    doc = evaluate_spec(
                        name,
                        spec,
                        {"solver_iterations": n},
                        episodes=episodes,
                        seed=start,
                        workers=workers,
                        progress=False,
                    )
                    runs[str(start)] = [e["final_error_m"] for e in doc["episodes"]]
                    bar.update(1)
                row["policies"][name] = runs
            rows.append(row)
    finally:
        bar.close()
        if before is None:
            os.environ.pop(CACHE_ENV, None)
        else:
            os.environ[CACHE_ENV] = before
    return {
        "command": COMMAND,
        "policies": list(policies),
        "iterations": list(iterations),
        "calibration_seeds": list(calibration_seeds),
        "seed_starts": list(seed_starts),
        "episodes": episodes,
        "shipped_iterations": C.SOLVER_ITERATIONS,
        "worlds": rows,
        "summary": summarize(rows, policies, seed_starts),
    }


def summarize(
    rows: Sequence[dict[str, Any]], policies: Sequence[str], seed_starts: Sequence[int]
) -> dict[str, Any]:
    """Per policy and seed range: each world's median final error, their smallest, median and
    largest, and the largest spread of a median over the seeds of one world (the bootstrap's
    95 % interval width, 2000 resamples, seed 0)."""
    rng = np.random.default_rng(0)
    out: dict[str, Any] = {}
    for name in policies:
        out[name] = {}
        for start in map(str, seed_starts):
            medians = [_median(r["policies"][name][start]) for r in rows]
            widths = []
            for r in rows:
                v = np.asarray(r["policies"][name][start], dtype=float)
                boot = np.median(rng.choice(v, size=(2000, v.size)), axis=1)
                lo, hi = np.quantile(boot, [0.025, 0.975])
                widths.append(float(hi - lo))
            out[name][start] = {
                "world_medians_m": medians,
                "min_m": min(medians),
                "median_m": statistics.median(medians),
                "max_m": max(medians),
                "seed_interval_width_max_m": max(widths),
            }
    return out


def markdown(doc: dict[str, Any]) -> str:
    """The study as a Markdown page: per world, each policy's median / p90 over each seed
    range, then the spread of the medians across worlds."""
    starts = [str(s) for s in doc["seed_starts"]]
    n_ep = doc["episodes"]
    ranges = [f"{s}-{int(s) + n_ep - 1}" for s in starts]
    head = ["solver iterations"] + [f"{p}, seeds {r}" for p in doc["policies"] for r in ranges]
    lines = [
        "# How much a result owes to the solver",
        "",
        "<!-- generated by studies/world_ensemble/study.py from "
        f"{doc.get('json', 'world_ensemble.json')}; do not edit -->",
        "",
        f"`{doc['command']}`. Default task, sensorless, nominal world; each row is a pymunk "
        "world with that many solver iterations and its own calibration (identified in it as "
        "the shipped one is). Final error median / p90 [m] over "
        f"{n_ep} episodes. **Bold**: the shipped world ({doc['shipped_iterations']} "
        "iterations, calibration seed 0 as shipped). A row with another calibration seed is the "
        "shipped world identified from other random pushes.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for row in doc["worlds"]:
        label = str(row["iterations"])
        if row["calibration_seed"] != SHIPPED_SEED:
            label += f", calibration seed {row['calibration_seed']}"
        cells = []
        for p in doc["policies"]:
            for s in starts:
                v = row["policies"][p][s]
                cells.append(f"{_median(v):.3f} / {_p90(v):.3f}")
        if row["shipped"]:
            label, cells = f"**{label}**", [f"**{c}**" for c in cells]
        lines.append("| " + " | ".join([label, *cells]) + " |")
    lines += [
        "",
        "Across the worlds: the smallest, median and largest of the per-world medians, and the "
        "widest 95 % bootstrap interval of one world's median over its seeds.",
        "",
        "| policy | seeds | smallest | median | largest | widest seed interval |",
        "|---|---|---|---|---|---|",
    ]
    for p in doc["policies"]:
        for s, r in zip(starts, ranges, strict=True):
            q = doc["summary"][p][s]
            lines.append(
                f"| {p} | {r} | {q['min_m']:.3f} | {q['median_m']:.3f} | {q['max_m']:.3f} | "
                f"{q['seed_interval_width_max_m']:.3f} |"
            )
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: run the study, write the JSON and the Markdown page."""
    ap = argparse.ArgumentParser(prog="python -m studies.world_ensemble.study", description=__doc__)
    ap.add_argument("--policies", nargs="+", default=list(POLICIES))
    ap.add_argument("--iterations", nargs="+", type=int, default=list(ITERATIONS))
    ap.add_argument(
        "--calibration-seeds",
        nargs="*",
        type=int,
        default=list(CALIBRATION_SEEDS),
        help="identification seeds also tried in the shipped world",
    )
    ap.add_argument("--episodes", type=int, default=EPISODES)
    ap.add_argument("--seeds", nargs="+", type=int, default=list(SEED_STARTS), help="first seeds")
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--cache", default=None, help="calibration folder (default: a new temp dir)")
    ap.add_argument("--out", type=Path, default=None, help="JSON file")
    ap.add_argument("--markdown", type=Path, default=None, help="Markdown file")
    ap.add_argument("--no-progress", action="store_true")
    args = ap.parse_args(argv)
    if args.episodes < 2:
        ap.error(f"--episodes must be >= 2, got {args.episodes}")
    try:
        doc = ensemble(
            args.policies,
            args.iterations,
            args.calibration_seeds,
            episodes=args.episodes,
            seed_starts=args.seeds,
            workers=args.workers,
            cache=args.cache,
            progress=not args.no_progress,
        )
    except ValueError as exc:
        ap.error(str(exc))
    # what made this document (the options that change it; --workers and --cache do not)
    words = ["python -m studies.world_ensemble.study"]
    if list(args.policies) != list(POLICIES):
        words += ["--policies", *args.policies]
    if args.out:
        words += ["--out", str(args.out)]
        doc["json"] = args.out.name
    if args.markdown:
        words += ["--markdown", str(args.markdown)]
    doc["command"] = " ".join(words)
    text = json.dumps(stamped(doc), indent=1) + "\n"
    if args.out:
        args.out.write_text(text)
    else:
        sys.stdout.write(text)
    if args.markdown:
        args.markdown.write_text(markdown(doc))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
