"""Generated sections of the README: the default-task results, the comparison of the arena
(``compare`` and ``compare_arena``, robust included), and the reproduction in short (from
``docs/reproduction/results.json``, the reproduction's own committed result)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from experiments.report import arena
from experiments.report.learned import COLUMNS, COMPARE, ROBUST_VARIANTS
from experiments.report.manifest import MissingResult
from experiments.report.robust import BEST, MODEL_BOUND
from experiments.report.tables import (
    Results,
    bold,
    compare_cells,
    m,
    minutes,
    seeds_text,
    table,
)

REPRODUCTION = "docs/reproduction/results.json"
PLANNER_STEP = 0.18  # [m] the step of the reproduction row the README quotes (the default)
RESULT_ROWS = (  # policy, observation, label
    ("analytic", "belief", "analytic (paper model)"),
    ("analytic-ls", "belief", "analytic-ls (limit surface)"),
    (BEST, "belief", "robust (calibrated model, particles, physics prior)"),
    (MODEL_BOUND, "belief", "world-model (cloned pymunk worlds)"),
    ("analytic", "true", "analytic (paper model)"),
    ("analytic-ls", "true", "analytic-ls (limit surface)"),
    (BEST, "true", "robust (calibrated model, particles, physics prior)"),
)
OBSERVATION = {"belief": "sensorless", "true": "true pose"}


def results_table(r: Results) -> str:
    """The README's first results table: mean, median, p90 final error and lateral error."""
    rows = []
    for policy, obs, label in RESULT_ROWS:
        e = r.ev(policy, obs)
        rows.append(
            [
                bold(label, policy == BEST),
                OBSERVATION[obs],
                f"{e.pushes:.1f}",
                *(m(v) for v in (e.mean, e.median, e.p90, e.lateral)),
            ]
        )
    first, last = r.ev("analytic").seeds
    head = (
        "policy",
        "observation",
        "pushes",
        "final error mean [m]",
        "median",
        "p90",
        "mean lateral [m]",
    )
    return (
        "Default task (0.7 m box, 4 m S-curve, step 0.18 m, start noise 1 cm / 1 deg), "
        f"{last - first + 1} seeds ({seeds_text(first, last)}), "
        "`sensorless-push evaluate --policy P [--observation true] --episodes "
        f"{last - first + 1}`. This table, and every other one made by `evaluate` or `compare`, is "
        "rendered from the JSON in docs/results by `sensorless-push report` (`--run` reruns "
        "the commands, `--check` says which documents are stale):\n\n" + table(head, rows)
    )


def _reproduction(root: Path) -> dict[str, Any]:
    file = root / REPRODUCTION
    if not file.is_file():
        raise MissingResult(f"{REPRODUCTION} is missing: run sensorless-push reproduce")
    return json.loads(file.read_text())


def _span(values: list[float], digits: int, unit: str = " m") -> str:
    lo, hi = f"{min(values):.{digits}f}", f"{max(values):.{digits}f}"
    return f"{lo}{unit}" if lo == hi else f"{lo} to {hi}{unit}"


def reproduction_time(r: Results) -> str:
    """Inline: how long the committed reproduction took."""
    meta = _reproduction(r.root)["meta"]
    return f"about {minutes(meta['wall_s'])} on {meta['workers']} worker processes"


def reproduction(r: Results) -> str:
    """The reproduction in short: pushes, final errors, share within the paper's 0.5 m."""
    doc = _reproduction(r.root)
    row = next(x for x in doc["step_sweep"] if abs(x["step_size"] - PLANNER_STEP) < 1e-9)
    paper, ls = row["planners"]["paper"], row["planners"]["limit_surface"]
    within = [p["within_0_5_m"] for p in (paper, ls)]
    others = [
        p["final_error_m"]["mean"]
        for x in doc["objects"]
        if x["shape"] != "box"
        for p in x["planners"].values()
    ]
    return (
        f"The committed run, {doc['meta']['episodes']} seeds per point: "
        "[reproduction/results.md](reproduction/results.md), with figures like the "
        "paper's Fig. 7 ([step sizes](reproduction/step_sizes.png)) and Fig. 8 "
        "([objects](reproduction/objects.png)), and "
        "[one panel per assumption](reproduction/assumptions.png). In short: our "
        "progress-aware planner needs about path length / step pushes "
        f"({paper['pushes']['mean']:.0f} at {PLANNER_STEP:g} m, the paper {row['paper_pushes']}: "
        f"its criterion pushes ~{row['paper_pushes'] * PLANNER_STEP:.0f} m for "
        f"{doc['path_length_m']:.0f} m of path); sensorless, the box ends "
        f"{paper['final_error_m']['mean']:.2f} m (paper model) to "
        f"{ls['final_error_m']['mean']:.2f} m (limit surface) from the goal on average, only "
        f"{_span([100 * w for w in within], 0, ' %')} of episodes inside the paper's 0.5 m; the "
        f"triangle and Z end {_span(others, 1)} away."
    )


COMPARISON_COLUMNS = COLUMNS
COMPARISON_OBSERVATION = {"belief": "sensorless", "true": "sensing"}


def comparison(r: Results) -> str:
    """The README's comparison: mean final error per task of the arena's nominal rows (best of
    each row in bold, robust included), then the IQM table and the profile figure of
    ``compare_arena``."""
    rows = [x for x in r.output(COMPARE)["rows"] if x.get("randomize", "nominal") == "nominal"]
    cells = {(x["task"], x["observation"], x["policy"]): compare_cells(x) for x in rows}
    groups = list(dict.fromkeys((x["task"], x["observation"]) for x in rows))
    ran_robust = any(x["policy"] == BEST for x in rows)
    if not ran_robust:  # a compare.json from before the arena: robust from evaluate, said so
        for task, obs in groups:
            if task in ROBUST_VARIANTS:
                cells[task, obs, BEST] = r.ev(BEST, obs, ROBUST_VARIANTS[task]).cells()
    out = []
    for task, obs in groups:
        if obs == "true" and task != "default":
            continue
        present = {p: cells[task, obs, p] for p in COMPARISON_COLUMNS if (task, obs, p) in cells}
        best = min(present, key=lambda p: present[p]["final_error_m"]["mean"])
        ref = present["analytic"]["pushes"]["mean"] if "analytic" in present else None
        line = [f"{task.replace('_', ' ')}, {COMPARISON_OBSERVATION[obs]}"]
        for p in COMPARISON_COLUMNS:
            if p not in present:
                line.append("–")
                continue
            text = bold(m(present[p]["final_error_m"]["mean"]), p == best)
            pushes = present[p]["pushes"]["mean"]
            if p != "random" and ref is not None and pushes > 1.25 * ref:
                text += f" ({pushes:.0f} pushes)"
            line.append(text)
        out.append(line)
    first, last = rows[0]["seeds"]
    policies = list(dict.fromkeys(x["policy"] for x in rows))
    robust = (
        ""
        if ran_robust
        else f"; `{BEST}` from `sensorless-push evaluate --policy {BEST}` on the same seeds (this "
        "compare.json predates the arena, whose default runs robust too; no random-start run)"
    )
    return (
        f"`sensorless-push compare --episodes {last - first + 1}` (about "
        f"{minutes(r.record(COMPARE)['wall_s'])}, {len(policies)} policies on the same "
        f"episodes: {', '.join(policies)}), seeds {first}-{last}, mean final error "
        f"[m]{robust}, pushes where a policy needs over 1.25x the paper planner's "
        "([learned.md](learned.md) has the full table, lateral errors, pushes, "
        "success rates and 95 % intervals):\n\n"
        + table(("task", *COMPARISON_COLUMNS), out)
        + "\n\nThe same policies on the default task, nominal and with every world parameter "
        "randomized (`--randomize all`), with the statistics of "
        "[rliable](https://github.com/google-research/rliable): "
        + arena.iqm_table(r)
        + "\n\n![Performance profiles of the arena](results/compare_arena.png)\n\n"
        "*Performance profiles (rliable): the share of episodes that end within tau of the "
        "goal, tau from 5 mm to 1 m on a log axis, with 95 % stratified-bootstrap bands.*"
    )
