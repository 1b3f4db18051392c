"""docs/physics/README.md's generated parts: the fidelity summary (from
``docs/physics/fidelity.json``, written by ``benchmarks/fidelity.py``) and issue 11's sim-to-sim
transfer table, from ``transfer`` (``compare`` over both physics).

Every planner and shipped agent runs the same tasks and seeds in the pymunk world (where the
calibrated models were identified and the agents trained) and in the exact quasi-static world
(``physics="quasistatic"``, :mod:`push_env.quasistatic_world`), which none of them has seen. A
policy that only works in the simulator it was fitted to shows as a large ratio.
"""

from __future__ import annotations

import json
from typing import Any

from experiments.report.tables import Results, table

FIDELITY = "docs/physics/fidelity.json"

TRANSFER = "transfer"
PHYSICS = ("pymunk", "quasistatic")


def _cell(row: dict[str, Any] | None) -> str:
    if row is None:
        return "–"
    return f"{row['iqm']['final_error_m']['point']:.3f}"


def _ratio(a: dict[str, Any] | None, b: dict[str, Any] | None) -> str:
    if a is None or b is None:
        return "–"
    x, y = a["iqm"]["final_error_m"]["point"], b["iqm"]["final_error_m"]["point"]
    return f"{y / x:.1f}x" if x > 0 else "–"


def transfer_table(r: Results) -> str:
    """IQM final error [m] of every policy per task in each world, and quasistatic / pymunk."""
    record = r.record(TRANSFER)
    rows = r.output(TRANSFER)["rows"]
    by = {(x["task"], x["agent"], x["physics"]): x for x in rows}
    tasks = list(dict.fromkeys(x["task"] for x in rows))
    agents = list(dict.fromkeys(x["agent"] for x in rows))
    out = []
    for agent in agents:
        cells = []
        for task in tasks:
            a, b = (by.get((task, agent, p)) for p in PHYSICS)
            cells += [_cell(a), _cell(b), _ratio(a, b)]
        out.append([f"`{agent}`", *cells])
    head = ["policy"]
    for task in tasks:
        head += [f"{task}: pymunk", f"{task}: quasistatic", f"{task}: ratio"]
    first = rows[0]
    return (
        f"IQM final error [m] over {first['episodes']} episodes (seeds {first['seeds'][0]}-"
        f"{first['seeds'][1]}), sensorless, `{record['command']}`. The calibrated models were "
        "identified and the agents trained in the pymunk world only; ratio = quasistatic / "
        "pymunk. A learned agent runs only on the shapes it was trained for.\n\n" + table(head, out)
    )


def fidelity_summary(r: Results) -> str:
    """Worst (median) errors of each world of the fidelity run against the reference."""
    doc = json.loads((r.root / FIDELITY).read_text())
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
