"""The robustness tables and figure, from a ``sensorless-push robustness`` document alone.

Used twice: by the command (``robustness.md`` and ``robustness.png`` in its ``--out``) and by
``sensorless-push report`` (the generated sections of ``docs/robustness/README.md``, from the
committed ``docs/results/robustness.json``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from experiments.report.manifest import EPISODES, HELD_OUT_SEED, get
from experiments.report.tables import Results, bold, m, ms, seeds_phrase, seeds_text, table
from push_env.config import RANDOMIZE_KEYS

RESULT = "robustness"  # its name in the manifest
FLOOR_M = 1e-4  # [m] final errors below this are drawn at it (log axis)


def _cell(doc: dict[str, Any], policy: str, preset: str) -> dict[str, Any] | None:
    hits = [r for r in doc["rows"] if (r["policy"], r["preset"]) == (policy, preset)]
    return hits[0] if hits else None


def preset_list(doc: dict[str, Any]) -> str:
    """Each preset: the ``randomize`` it means, each key with what it draws
    (:data:`push_env.config.RANDOMIZE_KEYS`)."""
    lines = []
    for name in doc["presets"]:
        value = doc["randomize"][name]
        if not value:
            lines.append(f"- `{name}`: nothing drawn, the planners' own world")
            continue
        parts = [f"`{k}` = {_value(v)} ({RANDOMIZE_KEYS[k]})" for k, v in value.items()]
        lines.append(f"- `{name}`: " + "; ".join(parts))
    return "\n".join(lines)


def _value(v: Any) -> str:
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"
    return f"{v:.4g}"


def median_table(doc: dict[str, Any]) -> str:
    """Median final error [m] per policy (rows) and preset (columns); the best of each
    preset in bold."""
    presets = doc["presets"]
    best = {}
    for q in presets:
        values = [c["summary"]["final_error_median_m"] for c in doc["rows"] if c["preset"] == q]
        best[q] = min(values) if values else None
    rows = []
    for p in doc["policies"]:
        line = [f"`{p}`"]
        for q in presets:
            c = _cell(doc, p, q)
            if c is None:
                line.append("–")
                continue
            v = c["summary"]["final_error_median_m"]
            line.append(bold(m(v), v == best[q]))
        rows.append(line)
    return table(["policy", *presets], rows)


def full_table(doc: dict[str, Any]) -> str:
    """Every (policy, preset): median, p90, mean [95 % interval], success [95 % interval]."""
    rows = []
    for c in doc["rows"]:
        s = c["summary"]
        lo, hi = s["final_error_ci95_m"]
        slo, shi = s["success_ci95"]
        rows.append(
            [
                f"`{c['policy']}`",
                c["preset"],
                m(s["final_error_median_m"]),
                m(s["final_error_p90_m"]),
                f"{m(s['final_error_mean_m'])} [{m(lo)}, {m(hi)}]",
                f"{100 * s['success_rate']:.0f} [{100 * slo:.0f}, {100 * shi:.0f}]",
                f"{c['pushes_mean']:.1f}",
            ]
        )
    head = ["policy", "preset", "median [m]", "p90 [m]", "mean [95 % CI] [m]"]
    return table([*head, f"success ≤ {doc['success_m']:g} m [%]", "pushes"], rows)


def provenance(doc: dict[str, Any], full_command: str | None = None) -> str:
    """What the document is: the command, the task, the seeds, quick or full."""
    task = ", ".join(f"{k} {v}" for k, v in doc["task"].items()) or "the default task"
    text = (
        f"`{doc['command']}`: {len(doc['policies'])} policies x {len(doc['presets'])} worlds, "
        f"{doc['episodes']} episodes each on {seeds_phrase(*doc['seeds'])}; {task}, observation "
        f"`{doc['observation']}`. Final error: distance of the true CoM from the path's end "
        f"when the episode ends; success: within {doc['success_m']:g} m. Intervals: "
        f"{doc['interval']}."
    )
    if doc["quick"]:
        text += (
            "\n\n**This is a `--quick` run** (a placeholder: few policies and seeds), not the "
            "full robustness table."
        )
        if full_command:
            text += (
                " The full one: drop `--quick` from its entry in experiments/report/manifest.py "
                f"and run `sensorless-push report --run robustness` (it runs `{full_command}`)."
            )
    return text


def markdown(doc: dict[str, Any], figure: str | None = None) -> str:
    """The command's ``robustness.md``: provenance, worlds, both tables, the figure."""
    parts = [
        "# Robustness: every policy in worlds it does not know",
        provenance(doc),
        "Worlds (`randomize` drawn at each reset from the episode seed):\n\n" + preset_list(doc),
        "## Median final error [m]",
        median_table(doc),
        "## Every cell",
        full_table(doc),
    ]
    if figure:
        parts.append(f"![Final error per world and policy]({figure})")
    return "\n\n".join(parts) + "\n"


# ------------------------------------------------------ sections of docs/robustness/README.md
def _doc(r: Results) -> dict[str, Any]:
    return r.output(RESULT)


def summary_section(r: Results) -> str:
    """How the committed document was made (and, for a quick one, how to make the full one)."""
    doc = _doc(r)
    full = get(RESULT).command.replace(" --quick", "") if doc["quick"] else None
    return provenance(doc, full) + "\n\nWorlds:\n\n" + preset_list(doc)


def median_section(r: Results) -> str:
    """The median table."""
    return median_table(_doc(r))


def cells_section(r: Results) -> str:
    """The full table."""
    return full_table(_doc(r))


# ------------------------------------------------------------------------------ the figure
def _boxes(ax: Any, data: list[np.ndarray], ys: list[int]) -> None:
    """Horizontal box plots (matplotlib 3.10 names it ``orientation``; before, ``vert``)."""
    kw = {"positions": ys, "widths": 0.6, "showfliers": False}
    try:
        ax.boxplot(data, orientation="horizontal", **kw)
    except TypeError:  # matplotlib < 3.10
        ax.boxplot(data, vert=False, **kw)


def figure(doc: dict[str, Any], path: str | Path) -> Path:
    """One panel per world: each policy's final errors (box and points, log axis), the success
    radius dashed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    presets, policies = doc["presets"], doc["policies"]
    cols = min(4, len(presets))
    rows = int(np.ceil(len(presets) / cols))
    height = 1.5 + 0.3 * len(policies)  # [in] per row of panels
    fig, axes = plt.subplots(
        rows, cols, figsize=(3.4 * cols + 1.2, height * rows), sharex=True, sharey=True
    )
    axes = np.atleast_1d(axes).ravel()
    finals = [e["final_error_m"] for c in doc["rows"] for e in c["episodes"]]
    lo, hi = max(min(finals), FLOOR_M), max(max(finals), 1.0)
    for ax, preset in zip(axes, presets, strict=False):
        data, ys = [], []
        for k, p in enumerate(policies):
            c = _cell(doc, p, preset)
            if c is None:
                continue
            v = np.maximum([e["final_error_m"] for e in c["episodes"]], FLOOR_M)
            data.append(v)
            ys.append(k)
        if data:
            _boxes(ax, data, ys)
        for k, v in zip(ys, data, strict=True):
            jitter = (np.arange(len(v)) % 5 - 2) * 0.07
            ax.plot(v, k + jitter, ".", color="C0", ms=4, alpha=0.7, zorder=3)
        ax.axvline(doc["success_m"], color="C3", ls="--", lw=1)
        ax.set_xscale("log")
        ax.set_xlim(lo * 0.5, hi * 2)
        ax.set_title(preset)
        ax.grid(axis="x", alpha=0.3)
    for ax in axes[len(presets) :]:
        ax.axis("off")
    axes[0].set_yticks(range(len(policies)))
    axes[0].set_yticklabels(policies)
    axes[0].invert_yaxis()
    for i, ax in enumerate(axes[: len(presets)]):
        if i + cols >= len(presets):  # no panel below: this one carries the axis
            ax.xaxis.set_tick_params(labelbottom=True)
            ax.set_xlabel("final error [m]")
    fig.suptitle(
        f"Final error per world, {doc['episodes']} episodes each ({seeds_text(*doc['seeds'])}); "
        f"dashed: success radius {doc['success_m']:g} m"
        + ("; --quick run" if doc["quick"] else ""),
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# ------------------------------------------------------ issue 12's targets, from the results
#: Issue 12's targets for robust on the default task: preset -> (median, p90) bounds [m]
#: (None: no bound). They are the issue's, not tuned to the results.
TARGETS: dict[str, tuple[float, float | None]] = {
    "nominal": (0.02, None),
    "floor": (0.03, 0.08),
    "contact": (0.03, 0.08),
    "com": (0.03, 0.08),
    "actuation": (0.03, 0.08),
    "patches": (0.03, 0.08),
    "all": (0.05, 0.12),
}
TASK_TARGETS: dict[str, float] = {"triangle": 0.08, "z_shape": 0.08}  # median under `all` [m]
PLANNER, ABLATION = "robust", "robust-nominal"  # with and without the physics prior
DECISIONS = "docs/robustness/decisions.json"  # benchmarks/bench_planners.py --json


def _met(value: float, bound: float | None) -> bool:
    return bound is None or value <= bound


def _bound(bound: float | None) -> str:
    return "–" if bound is None else f"≤ {bound:g}"


def targets_table(doc: dict[str, Any]) -> str:
    """Issue 12's targets on the default task: robust (with the prior) against them, and the
    same planner without the prior."""
    rows = []
    for preset, (med_bound, p90_bound) in TARGETS.items():
        c = _cell(doc, PLANNER, preset)
        if c is None:
            continue
        s = c["summary"]
        med, p90 = s["final_error_median_m"], s["final_error_p90_m"]
        ok = _met(med, med_bound) and _met(p90, p90_bound)
        a = _cell(doc, ABLATION, preset)
        without = "–"
        if a is not None:
            sa = a["summary"]
            without = f"{m(sa['final_error_median_m'])} / {m(sa['final_error_p90_m'])}"
        rows.append(
            [
                preset,
                f"{_bound(med_bound)} / {_bound(p90_bound)}",
                f"{m(med)} / {m(p90)}",
                "yes" if ok else "**no**",
                without,
            ]
        )
    head = [
        "world",
        "target median / p90 [m]",
        f"`{PLANNER}` median / p90 [m]",
        "met",
        f"`{ABLATION}` (no prior) median / p90 [m]",
    ]
    return table(head, rows)


def targets_section(r: Results) -> str:
    """:func:`targets_table` of the committed robustness run, with its seeds."""
    doc = _doc(r)
    return (
        f"Default task, sensorless, 20 episodes on {seeds_phrase(*doc['seeds'])}, from "
        f"`docs/results/{RESULT}.json`:\n\n" + targets_table(doc)
    )


def tasks_section(r: Results) -> str:
    """Issue 12's other tasks under ``all``: robust with and without the prior."""
    from experiments.report.manifest import PRIOR_POLICIES, PRIOR_PRESET, PRIOR_TASKS, prior_name

    tuned = set(r.source(TUNING)["tasks"])  # the tasks robust's tuning ran (its tuning seeds)
    rows = []
    seeds = None
    for task, opts in PRIOR_TASKS.items():
        cells = []
        for p in PRIOR_POLICIES:
            out = r.output(prior_name(p, task))
            s = out["summary"]
            seeds = seeds or (out["episodes"][0]["seed"], out["episodes"][-1]["seed"])
            cells.append((s["final_error_median_m"], s["final_error_p90_m"]))
        bound = TASK_TARGETS.get(task)
        met = "–" if bound is None else ("yes" if cells[0][0] <= bound else "**no**")
        custom = opts[1].startswith("[")  # a shape or path given as JSON: name it
        what = f"{opts[0]} {task}: {opts[1]}" if custom else " ".join(opts)
        seen = "yes" if task in tuned else "no"
        rows.append(
            [f"`{what}`", seen, *(f"{m(a)} / {m(b)}" for a, b in cells), _bound(bound), met]
        )
    head = [
        "task",
        "in robust's tuning",
        *(f"`{p}` median / p90 [m]" for p in PRIOR_POLICIES),
        "target median [m]",
        "met",
    ]
    lo, hi = seeds if seeds else (HELD_OUT_SEED, HELD_OUT_SEED + EPISODES - 1)
    return (
        f"`sensorless-push evaluate --policy POLICY --randomize {PRIOR_PRESET} --seed {lo} "
        f"--episodes 20 ...` on {seeds_text(lo, hi)} (reporting seeds); every task but the "
        "shape or path named is the default one. robust's tuning (below) ran the box and the "
        "tasks marked, on tuning seeds only; the others it never saw.\n\n" + table(head, rows)
    )


def decisions_section(r: Results) -> str:
    """Decision times of every planner (benchmarks/bench_planners.py's committed JSON)."""
    doc = r.source(DECISIONS)
    rows = []
    for name, v in doc["policies"].items():
        rows.append(
            [
                f"`{name}`",
                f"{v['setup_s']:.1f}",
                v["decisions"],
                ms(v["median_ms"]),
                ms(v["p99_ms"]),
            ]
        )
    return (
        f"`{doc['command']}`: the default task, seeds 0-{doc['episodes'] - 1}, {doc['cpus']} "
        f"CPUs, 1-minute load {doc['load_1min']:.1f} when it started (a load above 0 means "
        "other work shared the machine, and timings are noisy):\n\n"
        + table(["policy", "set-up s", "decisions", "median ms", "p99 ms"], rows)
    )


STUDY = "docs/robustness/contact_study.json"  # python -m experiments.prior_study --out ...


def study_section(r: Results) -> str:
    """What limits robust in the ``contact`` world (experiments.prior_study's committed JSON)."""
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


END_BIAS = "docs/robustness/end_bias.json"  # python -m experiments.end_bias --out ...


def end_section(r: Results) -> str:
    """Where robust ends in the nominal world (experiments.end_bias's committed JSON)."""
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


TUNING = "docs/robustness/tuning.json"  # python -m experiments.tune_robust --out ...
TUNING_SHOWN = 8  # the best candidates shown (the JSON has every one)


def _changes(row: dict[str, Any], base: dict[str, Any]) -> str:
    """What a tuning candidate changes from the settings before the tuning."""
    parts = [f"{k} {v:g}" for k, v in row["settings"].items() if base["settings"][k] != v]
    parts += [f"prior {k} {v:g}" for k, v in row["prior"].items() if base["prior"][k] != v]
    return ", ".join(parts) or "none (the settings before)"


def tuning_section(r: Results) -> str:
    """robust's tuning sweep on the tuning seeds (experiments.tune_robust's committed JSON)."""
    from experiments import tune_robust  # it reads this module's targets

    doc = r.source(TUNING)
    lo, hi = doc["seeds"]
    rows = sorted(doc["candidates"], key=tune_robust.rank)

    def box_only(x: dict[str, Any]) -> tuple[float, float]:  # the default task's targets alone
        return tune_robust.score(x["cells"], tasks=("default",))

    box = min(rows, key=box_only)
    shown = rows[:TUNING_SHOWN] + [
        x for x in rows[TUNING_SHOWN:] if x["name"] in ("shipped", box["name"])
    ]
    lines = []
    for x in shown:
        ratios = tune_robust.ratios(x["cells"])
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
        f"candidates ({plans} distinct plans of the default task), every target of issue 12 "
        "(the default task in the nominal world and every preset; the triangle and the Z under "
        f"`all`), {seeds_text(lo, hi)} each (tuning seeds; the reporting seeds 1000-1019 are "
        "never run). Each candidate is planned once per task and its plan replayed in the other "
        f"episodes, each observation checked against the plan's ({replanned} episodes "
        "differed and were planned again). A candidate's score is its worst ratio of value to "
        "bound over issue 12's targets; the least wins (bold). Median / p90 final error [m]; "
        "decision time of the planned episode, one core with the other busy (noisy: the same "
        "plan's times differ by several ms between candidates). Scored on the "
        f"default task's targets alone, the pick would be `{box['name']}` (worst ratio "
        f"{box_only(box)[0]:.2f} there, {box['worst_ratio']:.2f} over every "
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
