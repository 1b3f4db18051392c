"""The learned side's targets, judged in the arena (``compare_arena``): each target, the agent
that decides it, what it measured and whether it met the bound (docs/learned.md)."""

from __future__ import annotations

from typing import Any

import numpy as np

from experiments.report.arena import ARENA
from experiments.report.tables import Results, seeds_phrase, table
from experiments.targets import BUDGET_TARGETS

__all__ = ["HYBRID", "targets_section"]

HYBRID = "robust+residual"  # the planner plus a learned residual: not a pure learned agent
P90 = 90  # the hybrid's tail, as a percentile of the pooled final errors


def _cells(r: Results) -> dict[tuple[str, str, str], dict[str, Any]]:
    """(agent, observation, randomize) -> the arena's row."""
    rows = r.output(ARENA)["rows"]
    return {(x["agent"], x["observation"], x["randomize"]): x for x in rows}


def _iqm(row: dict[str, Any]) -> float:
    return float(row["iqm"]["final_error_m"]["point"])


def _p90(row: dict[str, Any]) -> float:
    return float(np.percentile(row["per_episode"]["final_error_m"], P90))


def _best(cells: dict, observation: str, world: str, hybrid: bool = False) -> str | None:
    """The learned agent of lowest IQM in a cell (the hybrid only if ``hybrid``)."""
    names = [
        a
        for (a, o, w), x in cells.items()
        if o == observation and w == world and x["training_runs"] and (a == HYBRID) == hybrid
    ]
    return min(names, key=lambda a: _iqm(cells[(a, observation, world)]), default=None)


def _verdict(ok: bool) -> str:
    return "met" if ok else "**missed**"


def targets_section(r: Results) -> str:
    """One row per target: sensorless nominal and ``all`` (the best pure learned agent against
    ``robust``), the closed loop (the best learned agent with the true pose) and the hybrid."""
    cells = _cells(r)
    ratio = BUDGET_TARGETS["sensorless_ratio"]
    head = ["target", "bound", "agent", "measured", "robust", "verdict"]
    body = []
    for world in ("nominal", "all"):
        best = _best(cells, "belief", world)
        robust = _iqm(cells[("robust", "belief", world)])
        if best is None:
            body.append([f"sensorless, {world}", f"<= {ratio}x robust", "none", "–",
                         f"{robust:.3f}", "not measured"])  # fmt: skip
            continue
        mine = _iqm(cells[(best, "belief", world)])
        body.append([f"sensorless, {world}", f"<= {ratio}x robust", f"`{best}`",
                     f"{mine:.3f} ({mine / robust:.2f}x)", f"{robust:.3f}",
                     _verdict(mine <= ratio * robust)])  # fmt: skip
    bound = BUDGET_TARGETS["closed_loop_iqm_m"]
    best = _best(cells, "true", "nominal")
    if best is None:
        body.append(["true pose, nominal", f"<= {bound:.3f} m", "none", "–", "–", "not measured"])
    else:
        mine = _iqm(cells[(best, "true", "nominal")])
        robust = _iqm(cells[("robust", "true", "nominal")])
        body.append(["true pose, nominal", f"<= {bound:.3f} m", f"`{best}`", f"{mine:.3f}",
                     f"{robust:.4f}", _verdict(mine <= bound)])  # fmt: skip
    hyb = BUDGET_TARGETS["hybrid_ratio_all"]
    robust_row = cells[("robust", "belief", "all")]
    target = f"<= {hyb}x robust, p{P90} <= robust's"
    row = cells.get((HYBRID, "belief", "all"))
    if row is None:
        body.append(["hybrid, all", target, f"`{HYBRID}`", "not shipped", f"{_iqm(robust_row):.3f}",
                     "not measured"])  # fmt: skip
    else:
        mine, robust = _iqm(row), _iqm(robust_row)
        ok = mine <= hyb * robust and _p90(row) <= _p90(robust_row)
        body.append(["hybrid, all", target, f"`{HYBRID}`",
                     f"{mine:.3f} ({mine / robust:.2f}x), p{P90} {_p90(row):.3f}",
                     f"{robust:.3f}, p{P90} {_p90(robust_row):.3f}", _verdict(ok)])  # fmt: skip
    seeds = r.output(ARENA)["rows"][0]["seeds"]
    intro = (
        f"IQM of the final error [m] in the arena (`{r.record(ARENA)['command']}`, "
        f"{seeds_phrase(seeds[0], seeds[-1])}, every training seed pooled); a pure learned "
        f"agent is any shipped agent but `{HYBRID}`."
    )
    return intro + "\n\n" + table(head, body)
