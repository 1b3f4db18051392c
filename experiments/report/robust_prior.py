"""The generated parts of docs/robust-prior.md: the priors ``robust`` is told, read from
:mod:`baselines.registry` (its inputs, not a result), and the evidence beyond that prior,
rendered from the ``robust_prior/`` records: ``robust`` against ``robust-narrow`` in every world
of the robustness suite and on the tails of the other tasks, each cell met or missed against
:data:`experiments.targets.PRIOR_TARGETS`."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from experiments.report import manifest
from experiments.report.tables import Results, m, ms, table
from experiments.targets import PRIOR_DECISION_MS, PRIOR_TARGETS
from push_env.randomize import OUT_OF_PRIOR
from push_env.seeds import block_of

__all__ = ["kind", "met", "priors_table", "seed_block", "tails_section", "worlds_section"]

#: The tail tasks' labels (keys of :data:`manifest.PRIOR_TASKS`).
TASK_LABELS = {
    "triangle": "triangle",
    "z_shape": "Z",
    "l_shape": "L",
    "pentagon": "pentagon",
    "straight": "straight path",
    "arc": "arc path",
}
MISSED = "**missed**"


def priors_table(r: Any) -> str:
    """The core and the wide prior robust judges its plans in (``CORE_PRIOR``, ``WIDE_PRIOR``):
    CoM disc, both coefficients' ranges and the number of worlds."""
    from baselines import registry

    lines = [
        "| prior | centre of mass within | contact friction | floor friction | worlds |",
        "|---|---|---|---|---|",
    ]
    for name, p in (("core", registry.CORE_PRIOR), ("wide", registry.WIDE_PRIOR)):
        (c0, c1), (f0, f1) = p.contact_friction, p.floor_friction
        lines.append(
            f"| {name} | {p.com_offset * 100:g} cm of the centroid | {c0:g}-{c1:g} | "
            f"{f0:g}-{f1:g} | {p.n_variants} |"
        )
    return "\n".join(lines)


def kind(preset: str) -> str:
    """Which targets a world of the suite is held to (a key of :data:`PRIOR_TARGETS`)."""
    if preset in OUT_OF_PRIOR:
        return "out_of_prior"
    return preset if preset in ("nominal", "all") else "preset"


def stats(final: Sequence[float]) -> tuple[float, float, float]:
    """Median, p90 and worst of final errors [m]."""
    v = np.asarray(final, dtype=float)
    return float(np.median(v)), float(np.percentile(v, 90)), float(v.max())


def met(values: Sequence[float], bounds: Sequence[float | None]) -> bool:
    """Whether every value is within its bound (None: no bound)."""
    return all(b is None or v <= b for v, b in zip(values, bounds, strict=True))


def _verdict(ok: bool) -> str:
    return "met" if ok else MISSED


def _bounds(bounds: Sequence[float | None]) -> str:
    return " / ".join("-" if b is None else f"<= {b:g}" for b in bounds)


def seed_block(first: int, last: int) -> str:
    """``seeds 10000-10049 (the validation block)``: the seeds and the block they lie in."""
    blocks = {block_of(first), block_of(last)}
    name = blocks.pop() if len(blocks) == 1 else None
    where = f"the {name} block" if name else "outside one seed block"
    return f"seeds {first}-{last} ({where})"


def worlds_section(r: Results) -> str:
    """Every world of the suite, robust-narrow then robust: final error against its targets,
    decision time against :data:`PRIOR_DECISION_MS`, each world marked in or out of the prior."""
    record = r.record(manifest.PRIOR_EVIDENCE_WORLDS)
    doc = record["output"]
    rows = {(row["policy"], row["preset"]): row for row in doc["rows"]}
    timing = doc["run"]["decision_ms"]
    lo, hi = doc["seeds"]
    policies = [p for p in reversed(manifest.PRIOR_EVIDENCE_POLICIES) if p in doc["policies"]]
    out, counts, quick = [], dict.fromkeys(policies, 0), dict.fromkeys(policies, 0)
    for preset in doc["presets"]:
        bounds = PRIOR_TARGETS[kind(preset)]
        inside = "inside" if doc["inside_prior"][preset]["inside"] else "outside"
        group = "out-of-prior world" if kind(preset) == "out_of_prior" else "in-prior preset"
        for policy in policies:
            values = stats([e["final_error_m"] for e in rows[(policy, preset)]["episodes"]])
            ok = met(values[:2], bounds[:2])
            counts[policy] += ok
            t = timing[policy][preset]
            fast = met((t["median"], t["p99"]), PRIOR_DECISION_MS)
            quick[policy] += fast
            out.append(
                (f"`{preset}`", group, inside, f"`{policy}`", *(m(v) for v in values))
                + (_bounds(bounds[:2]), _verdict(ok), ms(t["median"]), ms(t["p99"]))
                + (_verdict(fast),)
            )
    n = len(doc["presets"])
    tally = ", ".join(f"`{p}` {counts[p]} of {n}" for p in policies)
    fast_tally = ", ".join(f"`{p}` {quick[p]} of {n}" for p in policies)
    head = (
        f"`{record['command']}`: {doc['episodes']} episodes a cell, {seed_block(lo, hi)}. "
        f"Final error targets met: {tally}. Decision targets: median <= "
        f"{PRIOR_DECISION_MS[0]:g} ms, p99 <= {PRIOR_DECISION_MS[1]:g} ms of one decision, "
        f"met: {fast_tally} (timings move with the machine's load)."
    )
    headers = (
        ("world", "suite's group", "inside robust's prior", "planner")
        + ("median m", "p90 m", "worst m", "target median / p90 m", "error")
        + ("decision median ms", "p99 ms", "decision")
    )
    return f"{head}\n\n{table(headers, out)}"


def tails_section(r: Results) -> str:
    """The other tasks under ``--randomize all``, robust-narrow then robust: median, p90 and
    worst against the tail targets."""
    bounds = PRIOR_TARGETS["tails"]
    out, seeds, episodes = [], set(), set()
    policies = list(reversed(manifest.PRIOR_EVIDENCE_POLICIES))
    counts = dict.fromkeys(policies, 0)
    for task in manifest.PRIOR_TASKS:
        for policy in policies:
            doc = r.output(manifest.prior_evidence_tail(policy, task))
            final = [e["final_error_m"] for e in doc["episodes"]]
            seeds |= {e["seed"] for e in doc["episodes"]}
            episodes.add(len(final))
            values = stats(final)
            ok = met(values, bounds)
            counts[policy] += ok
            label = TASK_LABELS.get(task, task)
            out.append((label, f"`{policy}`", *(m(v) for v in values), _verdict(ok)))
    n = len(manifest.PRIOR_TASKS)
    tally = ", ".join(f"`{p}` {counts[p]} of {n}" for p in policies)
    count = "/".join(str(e) for e in sorted(episodes))
    head = (
        f"`sensorless-push evaluate --policy P --episodes {count} --randomize "
        f"{manifest.PRIOR_PRESET} --seed {min(seeds)}` with each task's `--shape` or `--path` "
        f"({manifest.PRIOR_EVIDENCE}* records): {count} episodes a cell, "
        f"{seed_block(min(seeds), max(seeds))}. Targets: median / p90 / worst "
        f"{_bounds(bounds)} m. Met: {tally}."
    )
    headers = ("task", "planner", "median m", "p90 m", "worst m", "targets")
    return f"{head}\n\n{table(headers, out)}"
