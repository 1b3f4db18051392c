"""Statistics, tables and the JSON report of the reproduction.

:func:`build_report` turns the episodes of a run into the JSON document (one summary per group
of episodes, arranged by section); every table is rendered from that JSON alone.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

import numpy as np

from experiments.reproduce.plan import (
    ACCURACY,
    ASSUMPTIONS,
    LITERAL_CRITERION,
    LITERAL_STEP,
    MARGINS,
    OBJECT_STEP,
    OBJECTS,
    PAPER_FIG7,
    PAPER_FIG8,
    PLANNER_LABELS,
    PLANNERS,
    STEP_SIZES,
    TRANSITS,
    EpisodeSpec,
    Plan,
)
from experiments.reproduce.run import Outcome
from experiments.stats import mean_ci

WITHIN = f"within {ACCURACY:g} m"  # the column of the share within the paper's accuracy


def stat(values: Sequence[float]) -> dict[str, Any]:
    """Mean and 95% interval of the mean (:func:`experiments.stats.mean_ci`), and the count."""
    mean, lo, hi = mean_ci(values)
    return {"mean": mean, "ci95": [lo, hi], "n": len(values)}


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
        {"transit": t, "planners": {m: s(f"transit/{t}", m) for m in PLANNERS}} for t in TRANSITS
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
        WITHIN,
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
        f"planner (criterion {LITERAL_CRITERION})",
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
        f"object (step {rep['objects'][0]['step_size']:g} m)",
        "paper pushes (Fig.)",
        "planner",
        "pushes",
        "paper / ours",
        "final error [m]",
        WITHIN,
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
    headers = ["transit", "planner", "pushes", "final error [m]", WITHIN, "s / episode"]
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
        headers += [f"{PLANNER_LABELS[m]}: final error [m]", WITHIN]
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


def _nominal_row(sweep: dict[str, Any], model: str) -> dict[str, Any] | None:
    """The summary of ``model`` at the sweep's nominal value (None if it was not swept)."""
    for v, row in zip(sweep["values"], sweep["planners"][model], strict=True):
        if v == sweep["nominal"]:
            return row
    return None
