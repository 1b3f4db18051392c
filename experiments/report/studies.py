"""The sections rendered from the one-off studies of ``robust`` (studies/): what limits it in
the ``contact`` world, where it ends in the nominal world, and its tuning sweep. Each reads the
study's committed JSON only."""

from __future__ import annotations

from typing import Any

import numpy as np

from experiments.report.tables import Results, bold, m, seeds_text, table

STUDY = "studies/contact_study/contact_study.json"  # python -m studies.contact_study.study


def study_section(r: Results) -> str:
    """What limits robust in the ``contact`` world (studies/contact_study's JSON)."""
    doc = r.source(STUDY)
    lo, hi = doc["seeds"]
    rows = doc["open_loop"]
    mu = np.array([x["contact_friction"] for x in rows])
    fit = doc["along_fit"]
    n_plans = len(doc["plans"])
    plans = "one plan" if n_plans == 1 else f"{n_plans} different plans"
    cover = []
    for name, values in doc["prior_contact_friction"].items():
        v = np.array(values)
        cover.append(f"`{name}` {v.min():.3f}-{v.max():.3f} (mean {v.mean():.3f})")
    settings = [
        [x["name"], m(x["median_m"]), m(x["p90_m"]), m(x["foreseen_median_m"])]
        for x in doc["settings"]
    ]
    acc = []
    for x in doc["accuracy"]:
        w = x["world"]
        com = "({:+.3f}, {:+.3f})".format(*w["com_offset"])
        acc.append(
            [
                f"CoM {com} m, contact {w['contact_friction']:g}, floor {w['floor_friction']:g}",
                f"{x['variant_mm']:.2f} / {x['variant_deg']:.3f}",
                f"{x['nominal_mm']:.2f} / {x['nominal_deg']:.3f}",
            ]
        )
    return (
        f"`{doc['command']}` ({doc['wall_s'] / 60:.0f} min), `--randomize {doc['preset']}`, "
        f"default task, {seeds_text(lo, hi)} (tuning seeds):\n\n"
        f"- **Open loop.** In the {len(rows)} episodes `robust` pushed {plans}. Where the "
        f"object ends along the path's last tangent follows the contact coefficient the world "
        f"drew ({mu.min():.2f}-{mu.max():.2f}): {fit['slope_m'] * 0.1 * 1e3:+.0f} mm per "
        f"+0.1 (correlation r = {fit['r']:.2f}).\n"
        f"- **The prior's worlds**, their contact coefficients: {'; '.join(cover)}.\n\n"
        "The same episodes with one setting changed (final error [m]; foreseen: the median "
        "distance of the planner's own particles from the path's end after its last push, "
        "one number per plan):\n\n"
        + table(["setting", "median", "p90", "foreseen median"], settings)
        + "\n\nSpearman rank correlation of the foreseen and the realized median over the "
        f"settings: {doc['foreseen_vs_realized_spearman']:.2f}."
        + "\n\nPer push (random pusher lines, never used to build either model), mean error "
        "of the prior's model of a world and of the nominal model, against pymunk pushes in "
        "that world:\n\n"
        + table(["world", "its prior model mm / deg", "nominal model mm / deg"], acc)
    )


END_BIAS = "studies/end_bias/end_bias.json"  # python -m studies.end_bias.study


def end_section(r: Results) -> str:
    """Where robust ends in the nominal world (studies/end_bias's JSON)."""
    doc = r.source(END_BIAS)
    lo, hi = doc["seeds"]
    rows = []
    for x in doc["variants"]:
        w0, w1 = x["worlds_along_range_m"]
        spread = "–" if w0 == w1 else f"{w0:+.3f} to {w1:+.3f}"
        rows.append(
            [
                x["name"],
                m(x["median_m"]),
                f"{x['truth_along_m']:+.3f}",
                f"{x['belief_along_m']:+.3f}",
                f"{x['particles_along_m']:+.3f}",
                spread,
            ]
        )
    return (
        f"`{doc['command']}` ({doc['wall_s'] / 60:.0f} min), the nominal world, default task, "
        f"{seeds_text(lo, hi)} (tuning seeds). Offsets along the path's last tangent from its "
        "end [m] (negative: short of it), means over the episodes: of the true object, of the "
        "env's belief (the calibrated model's point prediction of the same pushes: in the "
        "nominal world, the world's own model) and of the planner's particles (what it foresees "
        "after its last push); and the range of the prior's worlds, each world's particles' "
        "mean:\n\n"
        + table(
            [
                "planner",
                "median final error",
                "truth along",
                "belief along",
                "particles along",
                "the prior's worlds along",
            ],
            rows,
        )
    )


TUNING = "studies/tune_robust/tuning.json"  # python -m studies.tune_robust.study
TUNING_SHOWN = 8  # the best candidates shown (the JSON has every one)


def _changes(row: dict[str, Any], base: dict[str, Any]) -> str:
    """What a tuning candidate changes from the settings before the tuning."""
    parts = [f"{k} {v:g}" for k, v in row["settings"].items() if base["settings"][k] != v]
    parts += [f"prior {k} {v:g}" for k, v in row["prior"].items() if base["prior"][k] != v]
    return ", ".join(parts) or "none (the settings before)"


def tuning_section(r: Results) -> str:
    """robust's tuning sweep on the tuning seeds (studies/tune_robust's JSON: every score in
    it is written by the study, none recomputed here)."""
    doc = r.source(TUNING)
    lo, hi = doc["seeds"]
    rows = sorted(doc["candidates"], key=lambda x: (x["worst_ratio"], x["mean_ratio"]))
    box = min(rows, key=lambda x: (x["default_worst_ratio"], x["default_mean_ratio"]))
    shown = rows[:TUNING_SHOWN] + [
        x for x in rows[TUNING_SHOWN:] if x["name"] in ("shipped", box["name"])
    ]
    lines = []
    for x in shown:
        ratios = x["ratios"]
        worst = max(ratios, key=ratios.get)
        p = x["cells"]
        lines.append(
            [
                bold(f"`{x['name']}`", x["name"] == doc["picked"])
                + (" (before the tuning)" if x["name"] == "shipped" else ""),
                _changes(x, doc["shipped"]),
                f"{rows.index(x) + 1}",
                m(p["nominal"]["median_m"]),
                m(p["com"]["median_m"]),
                m(p["all"]["p90_m"]),
                m(p["triangle/all"]["median_m"]),
                m(p["z_shape/all"]["median_m"]),
                f"{x['worst_ratio']:.2f} ({worst})",
                f"{x['mean_ratio']:.2f}",
                f"{x['decision_ms']:.0f}",
            ]
        )
    plans = len({x["plans"]["default"] for x in doc["candidates"]})
    replanned = sum(x["replanned"] for x in doc["candidates"])
    return (
        f"`{doc['command']}` ({doc['wall_s'] / 60:.0f} min): {len(doc['candidates'])} "
        f"candidates ({plans} distinct plans of the default task), every accuracy target "
        "(the default task in the nominal world and every preset; the triangle and the Z under "
        f"`all`), {seeds_text(lo, hi)} each (tuning seeds; the reporting seeds 1000-1019 are "
        "never run). Each candidate is planned once per task and its plan replayed in the other "
        f"episodes, each observation checked against the plan's ({replanned} episodes "
        "differed and were planned again). A candidate's score is its worst ratio of value to "
        "bound over the targets; the least wins (bold). Median / p90 final error [m]; "
        "decision time of the planned episode, one core with the other busy (noisy: the same "
        "plan's times differ by several ms between candidates). Scored on the "
        f"default task's targets alone, the pick would be `{box['name']}` (worst ratio "
        f"{box['default_worst_ratio']:.2f} there, {box['worst_ratio']:.2f} over every "
        "target):\n\n"
        + table(
            [
                "candidate",
                "changes from robust's settings before",
                "rank",
                "nominal median",
                "com median",
                "all p90",
                "triangle, all, median",
                "Z, all, median",
                "worst ratio (target)",
                "mean ratio",
                "decision [ms]",
            ],
            lines,
        )
    )
