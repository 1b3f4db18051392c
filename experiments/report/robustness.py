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
from experiments.report.prior import prior_mark, prior_table, prior_text
from experiments.report.tables import (
    MEAN_INTERVAL,
    Results,
    bold,
    final_error_cells,
    m,
    ms,
    seeds_phrase,
    seeds_text,
    table,
)
from experiments.stats import CONFIDENCE
from experiments.targets import TARGETS, TASK_TARGETS
from push_env.config import RANDOMIZE_KEYS

RESULT = "robustness"  # its name in the manifest
FLOOR_M = 1e-4  # [m] final errors below this are drawn at it (log axis)
#: How the tables' intervals are made (from the episodes, whatever the document stored).
INTERVALS = f"{MEAN_INTERVAL} (mean), Wilson (success rate), {CONFIDENCE:.0%}"


def _cell(doc: dict[str, Any], policy: str, preset: str) -> dict[str, Any] | None:
    hits = [r for r in doc["rows"] if (r["policy"], r["preset"]) == (policy, preset)]
    return hits[0] if hits else None


def preset_list(doc: dict[str, Any]) -> str:
    """Each preset: the ``randomize`` it means, each key with what it draws
    (:data:`push_env.config.RANDOMIZE_KEYS`), and whether it lies inside ``robust``'s prior."""
    lines = []
    for name in doc["presets"]:
        value = doc["randomize"][name]
        mark = prior_mark(doc, name)
        where = ""
        if mark is not None:
            why = doc["inside_prior"][name]["outside"]
            where = f" — **{mark} prior**" + (f" ({'; '.join(why)})" if why else "")
        if not value:
            lines.append(f"- `{name}`: nothing drawn, the planners' own world{where}")
            continue
        parts = [f"`{k}` = {_value(v)} ({RANDOMIZE_KEYS[k]})" for k, v in value.items()]
        lines.append(f"- `{name}`: " + "; ".join(parts) + where)
    return "\n".join(lines)


def _value(v: Any) -> str:
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"
    return f"{v:.4g}"


def median_table(doc: dict[str, Any]) -> str:
    """Median final error [m] per policy (rows) and preset (columns); the best of each
    preset in bold; a first row marks each world inside or outside ``robust``'s prior."""
    presets = doc["presets"]
    best = {}
    for q in presets:
        values = [c["summary"]["final_error_median_m"] for c in doc["rows"] if c["preset"] == q]
        best[q] = min(values) if values else None
    rows = []
    marks = [prior_mark(doc, q) for q in presets]
    if any(mk is not None for mk in marks):
        rows.append(["*robust's prior*", *(f"*{mk or '–'}*" for mk in marks)])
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
    """Every (policy, preset): median, p90, mean [95 % interval], success [95 % interval]
    (and, when the document records it, whether the world lies inside ``robust``'s prior).
    The means, rates and intervals are computed anew from the episodes (:data:`INTERVALS`),
    whatever interval the document stored."""
    marked = "inside_prior" in doc
    rows = []
    for c in doc["rows"]:
        s = c["summary"] | final_error_cells(
            [e["final_error_m"] for e in c["episodes"]], doc["success_m"]
        )
        lo, hi = s["final_error_ci95_m"]
        slo, shi = s["success_ci95"]
        rows.append(
            [
                f"`{c['policy']}`",
                c["preset"],
                *([prior_mark(doc, c["preset"]) or "–"] if marked else []),
                m(s["final_error_median_m"]),
                m(s["final_error_p90_m"]),
                f"{m(s['final_error_mean_m'])} [{m(lo)}, {m(hi)}]",
                f"{100 * s['success_rate']:.0f} [{100 * slo:.0f}, {100 * shi:.0f}]",
                f"{c['pushes_mean']:.1f}",
            ]
        )
    head = ["policy", "preset", *(["robust's prior"] if marked else [])]
    head += ["median [m]", "p90 [m]", "mean [95 % CI] [m]"]
    return table([*head, f"success ≤ {doc['success_m']:g} m [%]", "pushes"], rows)


def provenance(doc: dict[str, Any], full_command: str | None = None) -> str:
    """What the document is: the command, the task, the seeds, quick or full."""
    task = ", ".join(f"{k} {v}" for k, v in doc["task"].items()) or "the default task"
    text = (
        f"`{doc['command']}`: {len(doc['policies'])} policies x {len(doc['presets'])} worlds, "
        f"{doc['episodes']} episodes each on {seeds_phrase(*doc['seeds'])}; {task}, observation "
        f"`{doc['observation']}`. Final error: distance of the true CoM from the path's end "
        f"when the episode ends; success: within {doc['success_m']:g} m. Intervals: "
        f"{INTERVALS}."
    )
    prior = prior_text(doc)
    if prior is not None:
        text += f" {prior}: every table marks each world inside or outside it."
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


def prior_section(r: Results) -> str:
    """:func:`prior_table` of the committed robustness run (a record from before the suite
    recorded the prior: says so)."""
    doc = _doc(r)
    if "inside_prior" not in doc:
        return (
            f"`docs/results/{RESULT}.json` does not record which worlds lie inside the prior "
            f"yet: `sensorless-push report --run {RESULT}` writes one that does."
        )
    return prior_text(doc) + ".\n\n" + prior_table(doc, (PLANNER, ABLATION))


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
        mark = prior_mark(doc, preset)
        ax.set_title(preset + ("" if mark is None else f" ({mark} prior)"))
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


# ------------------------------------------------------ robust's targets, from the results
PLANNER, ABLATION = "robust", "robust-nominal"  # with and without the physics prior
DECISIONS = "docs/robustness/decisions.json"  # benchmarks/bench_planners.py --json


def _met(value: float, bound: float | None) -> bool:
    return bound is None or value <= bound


def _bound(bound: float | None) -> str:
    return "–" if bound is None else f"≤ {bound:g}"


def targets_table(doc: dict[str, Any]) -> str:
    """The accuracy targets on the default task: robust (with the prior) against them, and the
    same planner without the prior (and whether each world lies inside that prior)."""
    marked = "inside_prior" in doc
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
        mark = prior_mark(doc, preset)
        rows.append(
            [
                preset,
                *([mark] if marked else []),
                f"{_bound(med_bound)} / {_bound(p90_bound)}",
                f"{m(med)} / {m(p90)}",
                "yes" if ok else "**no**",
                without,
            ]
        )
    head = [
        "world",
        *([f"`{PLANNER}`'s prior"] if marked else []),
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
    """The other tasks under ``all``: robust with and without the prior."""
    from experiments.report.manifest import PRIOR_POLICIES, PRIOR_PRESET, PRIOR_TASKS, prior_name
    from experiments.report.studies import TUNING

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
    mark = prior_mark(_doc(r), PRIOR_PRESET)  # as the robustness record has it
    where = ""
    if mark is not None:
        why = _doc(r)["inside_prior"][PRIOR_PRESET]["outside"]
        where = f" `{PRIOR_PRESET}` lies {mark} `{PLANNER}`'s prior" + (
            f" ({'; '.join(why)})." if why else "."
        )
    return (
        f"`sensorless-push evaluate --policy POLICY --randomize {PRIOR_PRESET} --seed {lo} "
        f"--episodes 20 ...` on {seeds_text(lo, hi)} (reporting seeds); every task but the "
        "shape or path named is the default one. robust's tuning (below) ran the box and the "
        f"tasks marked, on tuning seeds only; the others it never saw.{where}\n\n"
        + table(head, rows)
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
