"""The generated parts of docs/robust-prior.md: the priors ``robust`` is told, read from
:mod:`baselines.registry` (its inputs, not a result)."""

from __future__ import annotations

from typing import Any

__all__ = ["priors_table"]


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
