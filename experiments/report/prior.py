"""Which worlds of a ``sensorless-push robustness`` document lie inside ``robust``'s prior,
as the document records it (``prior``, ``inside_prior``: experiments.robustness), rendered
for the robustness tables (:mod:`experiments.report.robustness`)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from experiments.report.tables import m, table

__all__ = ["prior_mark", "prior_table", "prior_text"]


def _cell(doc: dict[str, Any], policy: str, preset: str) -> dict[str, Any] | None:
    hits = [r for r in doc["rows"] if (r["policy"], r["preset"]) == (policy, preset)]
    return hits[0] if hits else None


def prior_mark(doc: dict[str, Any], preset: str) -> str | None:
    """``inside`` or ``outside``: whether world ``preset`` lies inside ``robust``'s prior, as
    the document records it (None: a document from before it recorded that)."""
    verdict = doc.get("inside_prior", {}).get(preset)
    if verdict is None:
        return None
    return "inside" if verdict["inside"] else "outside"


def prior_text(doc: dict[str, Any]) -> str | None:
    """The prior the worlds are checked against, as the document records it."""
    prior = doc.get("prior")
    if prior is None:
        return None
    (c0, c1), (f0, f1) = prior["contact_friction"], prior["floor_friction"]
    return (
        f"`{prior['policy']}`'s physics prior (an input it is told, `baselines.registry.PRIOR`): "
        f"the CoM within {prior['com_offset_m']:g} m of the centroid, the contact coefficient in "
        f"{c0:g}-{c1:g}, the floor coefficient in {f0:g}-{f1:g}; no actuation error, one uniform "
        "floor. A world lies inside it when every value it can draw does"
    )


def prior_table(doc: dict[str, Any], policies: Sequence[str]) -> str:
    """Each world outside ``robust``'s prior: why, and each of ``policies`` there
    (median / p90 [m])."""
    rows = []
    for q in doc["presets"]:
        if prior_mark(doc, q) != "outside":
            continue
        cells = []
        for p in policies:
            c = _cell(doc, p, q)
            s = None if c is None else c["summary"]
            cells.append("–" if s is None else f"{m(s['final_error_median_m'])} / "
                         f"{m(s['final_error_p90_m'])}")  # fmt: skip
        rows.append([q, "; ".join(doc["inside_prior"][q]["outside"]), *cells])
    head = [
        "world",
        "outside the prior by",
        *(f"`{p}` median / p90 [m]" for p in policies),
    ]
    return table(head, rows)
