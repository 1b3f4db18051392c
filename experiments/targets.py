"""The accuracy targets set for ``robust`` before any result was seen: the robustness tables
mark each cell met or not, and the tuning study (studies/tune_robust) scores candidates
against them. They are requirements, not tuned to the results."""

from __future__ import annotations

#: robust on the default task, sensorless: ``--randomize`` preset -> (median, p90) bounds [m]
#: of the final error (None: no bound)
TARGETS: dict[str, tuple[float, float | None]] = {
    "nominal": (0.02, None),
    "floor": (0.03, 0.08),
    "contact": (0.03, 0.08),
    "com": (0.03, 0.08),
    "actuation": (0.03, 0.08),
    "patches": (0.03, 0.08),
    "all": (0.05, 0.12),
}
#: robust on the other shapes under ``--randomize all``: shape -> median bound [m]
TASK_TARGETS: dict[str, float] = {"triangle": 0.08, "z_shape": 0.08}
