"""docs/physics/README.md's sections on the pymunk world's floor and pusher: the fidelity
bounds against ``docs/physics/fidelity.json``, the quadrature study
(``docs/physics/quadrature.json``, ``benchmarks/quadrature.py``) and the long fuzz
(``docs/physics/fuzz/fuzz_100k.json``, ``benchmarks/fuzz.py``)."""

from __future__ import annotations

from typing import Any

from experiments.report.tables import Results, table

FIDELITY = "docs/physics/fidelity.json"
QUADRATURE = "docs/physics/quadrature.json"
FUZZ = "docs/physics/fuzz/fuzz_100k.json"
#: The fidelity bounds set for the Coulomb floor at quasi-static speed, before it was built:
#: worst relative error in rotation and in lateral motion [-], worst forward error [m].
FIDELITY_BOUNDS = {"rotation_rel": 0.03, "lateral_rel": 0.03, "forward_abs": 1e-3}
SHIPPED = "pymunk@0.02"  # the fidelity run's world: the shipped floor at quasi-static speed
OVERLAP_BOUND_M = 1e-3  # [m] the fuzz's bound on how deep the pusher may sit in the object
SHAPES = ("box", "triangle", "z_shape")


def _pct(value: float) -> str:
    return f"{100 * value:.1f}%"


def _mm(value: float, digits: int = 2) -> str:
    return f"{1e3 * value:.{digits}f} mm"


def fidelity_bounds(r: Results) -> str:
    """How the shipped floor at quasi-static speed stands against the fidelity bounds."""
    s = r.source(FIDELITY)["summary"][SHIPPED]
    b = FIDELITY_BOUNDS
    parts = []
    for key, what, fmt in (
        ("rotation_rel", "rotation", _pct),
        ("lateral_rel", "lateral motion", _pct),
        ("forward_abs", "forward motion", _mm),
    ):
        worst = s[f"{key}_max"]
        verdict = "met" if worst <= b[key] else f"missed by {fmt(worst - b[key])}"
        parts.append(f"{what} {fmt(worst)} against {fmt(b[key])}: {verdict}")
    return (
        f"The fidelity bounds ask for at most {_pct(b['rotation_rel'])} in rotation and lateral "
        f"motion and {_mm(b['forward_abs'], 0)} forward. The shipped floor (`{SHIPPED}`, worst "
        "push): " + "; ".join(parts) + "."
    )


def _row(rows: list[dict[str, Any]], layout: str, asked: int, shape: str) -> dict[str, Any]:
    (hit,) = [x for x in rows if (x["layout"], x["asked"], x["shape"]) == (layout, asked, shape)]
    return hit


def quadrature_table(r: Results) -> str:
    """Worst error of each layout's cells against the fine reference: rows the cells asked
    for, one column per shape and layout (rotation % / lateral % / forward mm, and the cells
    the shape got), bounds met in bold."""
    doc = r.source(QUADRATURE)
    rows = doc["rows"]
    layouts = list(dict.fromkeys(x["layout"] for x in rows))
    asked = sorted({x["asked"] for x in rows})
    b = FIDELITY_BOUNDS
    out = []
    for n in asked:
        line = [str(n)]
        for shape in SHAPES:
            for layout in layouts:
                x = _row(rows, layout, n, shape)
                ok = all(x[k] <= b[k] for k in b)
                text = (
                    f"{100 * x['rotation_rel']:.2f} / {100 * x['lateral_rel']:.2f} / "
                    f"{1e3 * x['forward_abs']:.2f} ({x['cells']})"
                )
                line.append(f"**{text}**" if ok else text)
        out.append(line)
    head = ["cells asked", *(f"{s}, {layout}" for s in SHAPES for layout in layouts)]
    return (
        f"`{doc['command']}`: worst error over the fidelity work's pushes of the quasi-static "
        f"reference on each layout's cells against the {doc['grid']} x {doc['grid']} "
        "reference, rotation [%] / lateral [%] / forward [mm] (the cells the shape got). "
        f"**Bold**: every bound met ({_pct(b['rotation_rel'])}, {_pct(b['lateral_rel'])}, "
        f"{_mm(b['forward_abs'], 0)}).\n\n" + table(head, out)
    )


def fuzz_sentence(r: Results) -> str:
    """The long fuzz of the pymunk world after both pusher fixes, in one sentence."""
    d = r.source(FUZZ)
    rate = d["pushes"] / d["wall_s"]
    return (
        f"{d['pushes']:,} pushes in {d['episodes']:,} episodes ({d['rejected_tasks']:,} random "
        f"tasks rejected with a ValueError), {d['exceptions']} exceptions, {d['non_finite']} "
        f"non-finite values, {d['outside_space']} observations outside the space, **max "
        f"overlap {_mm(d['max_overlap_m'], 3)}** (bound {_mm(OVERLAP_BOUND_M, 0)}), "
        f"{rate:.0f} pushes/s on one worker ({FUZZ})"
    )
