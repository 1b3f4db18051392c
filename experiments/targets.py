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
#: The first targets of the sensorless planners (docs/robust.md), set before ``robust`` existed:
#: on the default task, the final error's median and p90 [m], the mean lateral error [m] and the
#: time of one decision [ms]; on the other shapes, the median [m].
PLANNER_TARGETS: dict[str, float] = {
    "median_m": 0.10,
    "p90_m": 0.20,
    "mean_lateral_m": 0.05,
    "decision_ms": 50.0,
}
PLANNER_SHAPE_MEDIAN_M = 0.15
#: The learned agents' targets (docs/learned.md), set before training: the best pure learned
#: agent's IQM final error on the default task, nominal world [m], and its IQM under
#: ``--randomize all`` as a multiple of ``robust``'s [-].
LEARNED_TARGETS: dict[str, float] = {"iqm_nominal_m": 0.05, "ratio_to_robust_all": 1.5}
#: The planner-plus-residual hybrid's target: its nominal IQM as a multiple of ``robust``'s [-].
HYBRID_NOMINAL_RATIO = 1.2
#: The learned side's targets with the model world's budget (docs/learned.md), set before the
#: model-world runs, judged in the arena (default task, pymunk, reporting seeds, every training
#: seed pooled): the best pure learned agent's IQM as a multiple of ``robust``'s, sensorless,
#: in each world [-]; the best learned agent's IQM with the true pose, nominal [m]; the hybrid's
#: IQM under ``--randomize all`` as a multiple of ``robust``'s [-] (and its p90 no worse).
BUDGET_TARGETS: dict[str, float] = {
    "sensorless_ratio": 1.2,
    "closed_loop_iqm_m": 0.010,
    "hybrid_ratio_all": 0.8,
}
#: ``robust`` beyond its prior (docs/robust-prior.md), set before its plan selection was
#: measured: a cell's kind -> bounds [m] on its final error's (median, p90, worst) (None: no
#: bound). ``nominal``, ``preset`` (each other in-prior preset) and ``all`` are the worlds inside
#: robust's prior, ``out_of_prior`` those outside it, ``tails`` the other tasks under
#: ``--randomize all``.
PRIOR_TARGETS: dict[str, tuple[float, float | None, float | None]] = {
    "nominal": (0.015, None, None),
    "preset": (0.03, 0.08, None),
    "all": (0.05, 0.12, None),
    "out_of_prior": (0.05, 0.12, None),
    "tails": (0.06, 0.15, 0.30),
}
#: ... and on the time of one decision [ms]: (median, p99)
PRIOR_DECISION_MS = (50.0, 100.0)
