"""Whether a ``randomize`` world lies inside a planner's physics prior, computed from both.

A prior (``calibrate.variants.PhysicsPrior``: a CoM disc, a contact and a floor coefficient
range) says which worlds a planner is told it may face. :func:`prior_verdict` reads a
``randomize`` value and says whether every world it can draw lies inside such a prior: every
coefficient it can draw within the prior's range, every CoM offset within its disc, and
nothing drawn that the prior does not describe (actuation errors, a floor that varies from
patch to patch: the prior's planner pushes as planned on one uniform floor). What
``randomize`` does not draw is the task's nominal value, checked too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from push_env import constants as C

__all__ = ["PriorVerdict", "prior_verdict"]

#: What a prior does not describe: each key ``randomize`` can draw that no prior range holds.
NOT_IN_PRIOR = {
    "push_angle_noise": "an actuation error (the prior's planner pushes as planned)",
    "contact_noise": "an actuation error (the prior's planner pushes as planned)",
    "floor_patches": "a floor that varies from patch to patch (the prior's floor is uniform)",
}


class Prior(Protocol):
    """What :func:`prior_verdict` reads of a prior (``calibrate.variants.PhysicsPrior``)."""

    com_offset: float
    contact_friction: tuple[float, float]
    floor_friction: tuple[float, float]


@dataclass(frozen=True)
class PriorVerdict:
    """``inside``: every world drawn lies inside the prior; ``outside``: why not (one phrase
    per parameter beyond it)."""

    inside: bool
    outside: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON form: ``{"inside": bool, "outside": [phrase, ...]}``."""
        return {"inside": self.inside, "outside": list(self.outside)}


def _span(value: Any) -> tuple[float, float]:
    """(lowest, highest) a value or a (low, high) range can draw."""
    v = np.atleast_1d(np.asarray(value, dtype=float))
    return float(v.min()), float(v.max())


def prior_verdict(
    randomize: dict[str, Any],
    prior: Prior,
    *,
    floor_friction: float = C.FLOOR_FRICTION,
    contact_friction: float = C.CONTACT_FRICTION,
) -> PriorVerdict:
    """Whether every world ``randomize`` can draw lies inside ``prior``; ``floor_friction``
    and ``contact_friction`` [-] are the task's nominal values (what is not drawn)."""
    why = []
    for key, nominal in (
        ("contact_friction", contact_friction),
        ("floor_friction", floor_friction),
    ):
        lo, hi = _span(randomize.get(key, nominal))
        a, b = getattr(prior, key)
        if lo < a or hi > b:
            drawn = f"{lo:g}" if lo == hi else f"{lo:g}-{hi:g}"
            why.append(f"{key} {drawn} beyond the prior's {a:g}-{b:g}")
    reach = _span(randomize.get("com_offset", 0.0))[1]
    if reach > prior.com_offset:
        why.append(f"com_offset {reach:g} m beyond the prior's {prior.com_offset:g} m")
    for key, what in NOT_IN_PRIOR.items():
        if np.any(np.asarray(randomize.get(key, 0.0), dtype=float) != 0):
            why.append(f"{key}: {what}")
    return PriorVerdict(not why, tuple(why))
