"""docs/physics/README.md's generated part: the fidelity summary (from
``docs/physics/fidelity.json``, written by ``benchmarks/fidelity.py``)."""

from __future__ import annotations

import json

from experiments.report.tables import Results, table

FIDELITY = "docs/physics/fidelity.json"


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
