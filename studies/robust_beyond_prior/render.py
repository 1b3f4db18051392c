"""The tables of ``studies/robust_beyond_prior/README.md``, rendered from the study's JSON.

``python -m studies.robust_beyond_prior.render`` rewrites the block between the README's
``<!-- study:tables -->`` markers from ``study.json`` (every number is read from it)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
BEGIN, END = "<!-- study:tables -->", "<!-- /study:tables -->"
#: what each candidate of the record is (the ablation's rows)
MEANING = {
    "robust-narrow": "robust before: one plan in the presets' prior (16 worlds)",
    "robust": "robust now: the best foreseen of 10 plans, judged in 8 core + 24 wide worlds, "
    "tail price 0.3",
    "judged-t0": "robust without the tail price (the core's median end alone)",
    "select-narrow": "robust with only the two narrow plans to choose from",
    "mix-core8": "one plan over the 8 core + 24 wide worlds (end on the core), no selection",
    "mix-core8-cvar": "that plan with a CVaR price (2) on the squared error of every push",
}
KINDS = ("nominal", "preset", "all", "out_of_prior", "tails")


def ratio(cell: dict[str, Any], targets: dict[str, list[float | None]]) -> float:
    """A cell's worst ratio of value to bound (median, p90, worst; 1 or less meets them)."""
    bounds = targets[cell["kind"]]
    values = (cell["median_m"], cell["p90_m"], cell["worst_m"])
    return max(v / b for v, b in zip(values, bounds, strict=True) if b is not None)


def _fmt(c: dict[str, Any]) -> str:
    return f"{c['median_m']:.3f} / {c['p90_m']:.3f} / {c['worst_m']:.3f}"


def _bounds(b: list[float | None]) -> str:
    return " / ".join("-" if v is None else f"{v:g}" for v in b)


def tables(doc: dict[str, Any]) -> str:
    """The README's tables: before and after per cell, then the ablation."""
    rows = {r["name"]: r for r in doc["candidates"]}
    targets = doc["targets"]
    before, after = rows["robust-narrow"], rows["robust"]
    lo, hi = doc["seeds"]
    out = [
        f"Tuning seeds {lo}-{hi} ({hi - lo + 1} per cell), final error [m] median / p90 / worst;"
        " a cell meets its targets (bounds in the same order, - none) or not:",
        "",
        "| cell | bounds | robust-narrow | met | robust | met |",
        "|---|---|---|---|---|---|",
    ]
    for name, c in after["cells"].items():
        b = before["cells"][name]
        out.append(
            f"| {name} | {_bounds(targets[c['kind']])} | {_fmt(b)} | {'yes' if b['met'] else 'no'}"
            f" | {_fmt(c)} | {'yes' if c['met'] else 'no'} |"
        )
    out += [
        "",
        "The ablation: each row's mean over the cells of a kind of the worst ratio of value to "
        "bound (1 or less meets every bound), the cells met of "
        f"{len(after['cells'])}, and the decision times of the planned episodes (one core, the "
        "other busy) with the build time of the default task's planner (a selector foresees its "
        "plans then):",
        "",
        "| candidate | what it is | "
        + " | ".join(KINDS)
        + " | met | decision median / p99 [ms] | build [s] |",
        "|---|---|" + "---|" * (len(KINDS) + 3),
    ]
    for name, r in rows.items():
        by_kind = {
            k: np.mean([ratio(c, targets) for c in r["cells"].values() if c["kind"] == k])
            for k in KINDS
        }
        d = r["decision_ms"]
        out.append(
            f"| `{name}` | {MEANING.get(name, '')} | "
            + " | ".join(f"{by_kind[k]:.2f}" for k in KINDS)
            + f" | {r['cells_met']} | {d['median']:.0f} / {d['p99']:.0f} | "
            f"{r['built']['default']['build_s']:.0f} |"
        )
    plans = {t: v["plan"] for t, v in after["built"].items()}
    out += ["", f"The plan robust chose per task (index into ROBUST_PLANS): {plans}."]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> None:
    """Rewrite the README's tables from the study's JSON."""
    argv = sys.argv[1:] if argv is None else argv
    doc = json.loads((HERE / "study.json").read_text())
    readme = HERE / "README.md"
    text = readme.read_text()
    head, rest = text.split(BEGIN)
    _, tail = rest.split(END)
    readme.write_text(f"{head}{BEGIN}\n\n{tables(doc)}\n\n{END}{tail}")


if __name__ == "__main__":
    main()
