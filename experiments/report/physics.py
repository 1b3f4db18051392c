"""docs/physics/README.md's generated parts: the fidelity summary (from
``docs/physics/fidelity.json``, written by ``benchmarks/fidelity.py``) and the sim-to-sim
transfer table and its reading, from the ``transfer/<task>`` results (``compare`` over both
physics, one run per task).

Every planner and shipped agent runs the same tasks and seeds in the pymunk world (where the
calibrated models were identified and the agents trained) and in the exact quasi-static world
(``physics="quasistatic"``, :mod:`push_env.quasistatic_world`), which none of them has seen. A
policy that only works in the simulator it was fitted to shows as a large ratio.
"""

from __future__ import annotations

from typing import Any

from experiments.report import manifest
from experiments.report.manifest import HELD_OUT_SEED
from experiments.report.tables import (
    SUCCESS_M,
    Results,
    median_p90,
    policy_tasks,
    row_iqm,
    row_median,
    seeds_text,
    table,
)

FIDELITY = "docs/physics/fidelity.json"

TRANSFER = "transfer/"  # prefix of the manifest's transfer results, one per task
PHYSICS = ("pymunk", "quasistatic")
#: quasistatic / pymunk median final error beyond which a policy that succeeds in both worlds
#: counts as degraded by the transfer
BOUND_RATIO = 2.0


def fidelity_summary(r: Results) -> str:
    """Worst (median) errors of each world of the fidelity run against the reference."""
    doc = r.source(FIDELITY)
    out = []
    for world, s in doc["summary"].items():
        out.append(
            [
                f"`{world}`",
                f"{100 * s['rotation_rel_max']:.1f} ({100 * s['rotation_rel_median']:.1f})",
                f"{100 * s['lateral_rel_max']:.1f} ({100 * s['lateral_rel_median']:.1f})",
                f"{1e3 * s['forward_abs_max']:.2f} ({1e3 * s['forward_abs_median']:.2f})",
            ]
        )
    head = ("world@speed [m/s]", "rotation [%]", "lateral [%]", "forward [mm]")
    return (
        f"Worst (median) error over {len(doc['rows'])} pushes against the reference on a "
        f"{doc['grid']} x {doc['grid']} grid, `{doc['command']}` ({FIDELITY}; every case in "
        "[fidelity.md](fidelity.md)). Relative errors where the reference turns >= 1 deg and "
        "moves >= 5 mm sideways.\n\n" + table(head, out)
    )


# --- Sim-to-sim transfer -------------------------------------------------------------------
def _cells(rows: list[dict[str, Any]]) -> tuple[list[str], list[str], dict[tuple, Any]]:
    """Tasks and agents in the order of the run, and each (task, agent, physics) row."""
    if not rows:
        raise ValueError("the transfer result has no rows")
    by = {(x["task"], x["agent"], x["physics"]): x for x in rows}
    tasks = list(dict.fromkeys(x["task"] for x in rows))
    agents = list(dict.fromkeys(x["agent"] for x in rows))
    return tasks, agents, by


def _ratio(a: dict[str, Any] | None, b: dict[str, Any] | None) -> str:
    x, y = row_median(a), row_median(b)
    if x is None or y is None or x <= 0:
        return "–"
    return f"{y / x:.1f}x"


def transfer_names() -> list[str]:
    """The manifest's transfer results (``transfer/<task>``), in manifest order."""
    return [n for n in manifest.names() if n.startswith(TRANSFER)]


def _transfer_rows(r: Results, names: list[str]) -> list[dict[str, Any]]:
    return [row for name in names for row in r.output(name)["rows"]]


def transfer_table(r: Results, names: list[str] | None = None) -> str:
    """Median / p90 and IQM final error [m] of every policy x task in each world, and the
    ratio of the medians (quasistatic / pymunk): one row per policy and task. ``names``: the
    results to read (default :func:`transfer_names`)."""
    names = transfer_names() if names is None else names
    tasks, agents, by = _cells(_transfer_rows(r, names))
    out = []
    for agent in agents:
        for task in tasks:
            a, b = (by.get((task, agent, p)) for p in PHYSICS)
            if a is None and b is None:
                continue  # a learned agent runs only on the task it was trained for
            out.append(
                [
                    f"`{agent}`",
                    task,
                    median_p90(a),
                    median_p90(b),
                    row_iqm(a),
                    row_iqm(b),
                    _ratio(a, b),
                ]
            )
    head = (
        "policy",
        "task",
        "pymunk median / p90",
        "quasistatic median / p90",
        "IQM pymunk",
        "IQM quasistatic",
        "ratio",
    )
    first = next(iter(by.values()))
    kind = (
        "the reporting seeds: none of them tuned anything"
        if first["seeds"][0] >= HELD_OUT_SEED
        else "the tuning seeds of the planners"
    )
    commands = "\n".join(f"- `{r.record(name)['command']}`" for name in names)
    return (
        f"Final error [m] over {first['episodes']} episodes per cell "
        f"({seeds_text(*first['seeds'])}, {kind}), sensorless. The calibrated models were "
        "identified and the agents trained in the pymunk world only; ratio = quasistatic / "
        "pymunk median. A learned agent runs only on the task it was trained for. The runs:"
        f"\n\n{commands}\n\n" + table(head, out)
    )


def transfer_verdicts(rows: list[dict[str, Any]]) -> dict[str, list[tuple[str, str]]]:
    """(policy, task) pairs sorted by what the quasi-static world does to their median final
    error: ``bound`` (within :data:`SUCCESS_M` in pymunk, beyond it in the quasi-static world:
    it only works where its models were identified), ``degrades`` (within it in both, but more
    than :data:`BOUND_RATIO` times larger), ``transfers`` (within it in both, at most that),
    ``fails`` (beyond :data:`SUCCESS_M` in pymunk already: nothing to transfer)."""
    tasks, agents, by = _cells(rows)
    out: dict[str, list[tuple[str, str]]] = {
        "bound": [],
        "degrades": [],
        "transfers": [],
        "fails": [],
    }
    for agent in agents:
        for task in tasks:
            x, y = (row_median(by.get((task, agent, p))) for p in PHYSICS)
            if x is None or y is None:
                continue
            if x > SUCCESS_M:
                verdict = "fails"
            elif y > SUCCESS_M:
                verdict = "bound"
            elif y > BOUND_RATIO * x:
                verdict = "degrades"
            else:
                verdict = "transfers"
            out[verdict].append((agent, task))
    return out


def transfer_reading(r: Results, names: list[str] | None = None) -> str:
    """Which policies only work in the world their models were identified in (from the JSON)."""
    names = transfer_names() if names is None else names
    v = transfer_verdicts(_transfer_rows(r, names))
    ok = f"{SUCCESS_M:g} m"
    return (
        f"Only in pymunk (median within {ok} there, beyond it in the quasi-static world): "
        f"{policy_tasks(v['bound'])}.\n\n"
        f"Within {ok} in both worlds, but more than {BOUND_RATIO:g}x the pymunk median in the "
        f"quasi-static one: {policy_tasks(v['degrades'])}.\n\n"
        f"Within {ok} in both worlds, at most {BOUND_RATIO:g}x: {policy_tasks(v['transfers'])}.\n\n"
        f"Beyond {ok} in pymunk already, nothing to transfer: {policy_tasks(v['fails'])}."
    )
