"""docs/physics/README.md's *How much a result owes to the solver*: the world-ensemble studies
(``studies/world_ensemble``), each policy's median final error across pymunk worlds of other
solver iteration counts and calibration seeds, from the studies' JSON."""

from __future__ import annotations

import statistics
from typing import Any

import numpy as np

from experiments.report.tables import Results, m, seeds_phrase, table
from experiments.targets import TARGETS

FOLDER = "studies/world_ensemble"
#: The ensembles, in the order they were run: JSON file -> what ``robust`` was in it.
STUDIES = {
    f"{FOLDER}/world_ensemble.json": "before its tuning, last push on the particles' mean",
    f"{FOLDER}/world_ensemble_median.json": "before its tuning, last push on their median",
    f"{FOLDER}/world_ensemble_tuned.json": "as shipped (tuned)",
}
SAME_M = 5e-4  # [m] two medians that round to the same millimetre count as equal


def _medians(doc: dict[str, Any], policy: str, start: str) -> list[float]:
    return [float(np.median(w["policies"][policy][start])) for w in doc["worlds"]]


def _shipped(doc: dict[str, Any], policy: str, start: str) -> float:
    (w,) = [w for w in doc["worlds"] if w["shipped"]]
    return float(np.median(w["policies"][policy][start]))


def _other_calibrations(doc: dict[str, Any], policy: str, start: str) -> str:
    values = [
        float(np.median(w["policies"][policy][start]))
        for w in doc["worlds"]
        if w["iterations"] == doc["shipped_iterations"] and not w["shipped"]
    ]
    return f"{m(min(values))}–{m(max(values))}" if values else "–"


def _seeds(doc: dict[str, Any], start: str) -> str:
    first = int(start)
    return seeds_phrase(first, first + doc["episodes"] - 1).split(" (")[0]


def ensemble_table(r: Results) -> str:
    """Per ensemble, policy and seed block: the smallest, median and largest of the worlds'
    medians, the widest bootstrap interval of one world's median over its seeds, the shipped
    world, the shipped world identified from other calibration seeds, and (``robust``) how
    many worlds miss the nominal target."""
    bound = TARGETS["nominal"][0]
    rows = []
    n_worlds = 0
    for path, what in STUDIES.items():
        doc = r.source(path)
        n_worlds = len(doc["worlds"])
        for policy in doc["policies"]:
            for start in map(str, doc["seed_starts"]):
                q = doc["summary"][policy][start]
                medians = _medians(doc, policy, start)
                over = sum(v > bound for v in medians) if policy == "robust" else None
                rows.append(
                    [
                        f"`{policy}`" + (f" {what}" if policy == "robust" else ""),
                        _seeds(doc, start),
                        f"{m(q['min_m'])} / {m(q['median_m'])} / {m(q['max_m'])}",
                        m(q["seed_interval_width_max_m"]),
                        m(_shipped(doc, policy, start)),
                        _other_calibrations(doc, policy, start),
                        "–" if over is None else f"{over} of {len(medians)}",
                    ]
                )
    head = [
        "policy",
        "seeds",
        "worlds' medians: smallest / median / largest [m]",
        "widest seed interval [m]",
        "shipped world [m]",
        "shipped world, other calibration seeds [m]",
        f"worlds over the nominal target ({bound:g} m)",
    ]
    return (
        f"Default task, sensorless, nominal world; {n_worlds} pymunk worlds per ensemble (solver "
        "iteration counts, and the shipped world identified from other calibration seeds), "
        f"each with its own calibration; the median final error of each world over its "
        f"{r.source(path)['episodes']} episodes, and the widest 95 % bootstrap interval of "
        "one world's median over its seeds. From "
        + ", ".join(f"`{p}`" for p in STUDIES)
        + ".\n\n"
        + table(head, rows)
    )


def _compare(before: dict[str, Any], after: dict[str, Any]) -> tuple[int, int, int, int]:
    lower = same = higher = 0
    for start in map(str, before["seed_starts"]):
        for a, b in zip(
            _medians(before, "robust", start), _medians(after, "robust", start), strict=True
        ):
            if abs(b - a) < SAME_M:
                same += 1
            elif b < a:
                lower += 1
            else:
                higher += 1
    return lower, same, higher, lower + same + higher


def changes(r: Results) -> str:
    """How each change of ``robust`` moved its median world by world."""
    paths = list(STUDIES)
    docs = [r.source(p) for p in paths]
    out = []
    for label, a, b in (
        ("the median end against the mean end", docs[0], docs[1]),
        ("the tuning against the median end", docs[1], docs[2]),
    ):
        lower, same, higher, n = _compare(a, b)
        spread = [
            statistics.pstdev(_medians(d, "robust", str(s)))
            for d in (a, b)
            for s in a["seed_starts"]
        ]
        half = len(spread) // 2
        out.append(
            f"{label}: of the {n} medians (worlds x seed blocks), {lower} lower, {same} equal "
            f"to the millimetre, {higher} higher; the spread between worlds (standard deviation "
            f"of the medians) {m(statistics.mean(spread[:half]))} -> "
            f"{m(statistics.mean(spread[half:]))} m"
        )
    return "- " + ";\n- ".join(out) + "."
