"""``results.md``: the reproduction's tables with what they show, rendered from ``results.json``.

:func:`render` is a pure function of the JSON document: every number in the prose is read from it
(or from the catalogue in :mod:`experiments.reproduce.plan` and :mod:`push_env.constants`, where
the task is stated once), so the committed Markdown can be regenerated from the committed JSON.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from experiments.reproduce.plan import (
    ACCURACY,
    ASSUMPTIONS,
    LITERAL_CRITERION,
    PAPER_FIG7_CAPTION_STEPS,
    PLANNERS,
)
from experiments.reproduce.report import tables
from push_env import constants as C
from push_env.mechanics.geometry import SHAPES

_NOTES = {a.name: a.note for a in ASSUMPTIONS}
_WORDS = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")


def _mean(values: list[float]) -> float:
    return float(np.mean(values))


def _ratio_range(rows: list[dict[str, Any]]) -> tuple[float, float]:
    """Smallest and largest paper / ours push-count ratio over the rows and planners."""
    r = [
        row["paper_pushes"] / row["planners"][m]["pushes"]["mean"] for row in rows for m in PLANNERS
    ]
    return min(r), max(r)


def _pushed_range(rep: dict[str, Any]) -> tuple[float, float]:
    """Smallest and largest distance pushed (pushes x step) in the step sweep [m]."""
    d = [
        row["planners"][m]["pushes"]["mean"] * row["step_size"]
        for row in rep["step_sweep"]
        for m in PLANNERS
    ]
    return min(d), max(d)


def _task_facts() -> dict[str, str]:
    """The default task in words, from the constants (the rows of the JSON vary only these)."""
    box = SHAPES["box"]
    noise_m, noise_rad = C.START_NOISE
    return {
        "box": f"{np.ptp(box[:, 0]):g} m",
        "noise": f"{100 * noise_m:g} cm / {math.degrees(noise_rad):g} deg",
        "friction": (
            f"{C.FLOOR_FRICTION:g}"
            if C.FLOOR_FRICTION == C.CONTACT_FRICTION
            else f"{C.FLOOR_FRICTION:g} and {C.CONTACT_FRICTION:g}"
        ),
        "gains": ", ".join(f"{k:.1f}" for k in C.CONTROLLER_GAINS),
    }


def _fig7_mapping(rep: dict[str, Any]) -> list[str]:
    """The paragraph that maps Fig. 7's panels to step sizes, from the step sweep's rows."""
    rows = rep["step_sweep"]
    by_panel = sorted(rows, key=lambda r: r["paper_panel"])
    by_step = sorted(rows, key=lambda r: r["step_size"])
    counts = [r["paper_pushes"] for r in by_panel]
    fig7c = next(r for r in rows if r["paper_panel"].endswith("c"))
    caption = [f"{s:g}" for s in PAPER_FIG7_CAPTION_STEPS]
    ranked = ", ".join(
        f"{r['step_size']:g} m -> {r['paper_pushes']} ({r['paper_panel']})"
        for r in sorted(rows, key=lambda r: -r["step_size"])
    )
    pushed = _mean([r["paper_pushes"] * r["step_size"] for r in rows])
    in_order = [s["step_size"] * p["paper_pushes"] for s, p in zip(by_step, by_panel, strict=True)]
    return [
        f"*Mapping to the paper.* Fig. 7's caption names step sizes {', '.join(caption[:-1])} and "
        f"{caption[-1]} m but has {_WORDS[len(rows)]} panels, {by_panel[0]['paper_panel']}-"
        f"{by_panel[-1]['paper_panel']}, finishing in {', '.join(map(str, counts[:-1]))} and "
        f"{counts[-1]} pushes, and the text places {fig7c['paper_panel']} "
        f"({fig7c['paper_pushes']} pushes) at {fig7c['step_size']:g} m. The panels are not in step "
        'order: since pushes fall as the step grows (the text: "roughly negatively linear"), we '
        f"map the counts by rank, {ranked}. With this mapping pushes x step is the same "
        f"{pushed:.1f} m in all {_WORDS[len(rows)]} runs (column *paper pushed*), which the panel "
        f"order ({by_step[0]['step_size']:g} -> {by_panel[0]['paper_pushes']} ... "
        f"{by_step[-1]['step_size']:g} -> {by_panel[-1]['paper_pushes']}: {min(in_order):.2g} m to "
        f"{max(in_order):.2g} m) does not give.",
    ]


def _randomized(meta: dict[str, Any]) -> str:
    """The sentence of a run in a randomized world (``--randomize``; none: nominal)."""
    randomize = meta.get("randomize")
    if not randomize:
        return ""
    return (
        f" **Every configuration runs in a randomized world**, `randomize={json.dumps(randomize)}` "
        "(the "
        "command's `--randomize`, drawn at each reset from the episode seed); an assumption's "
        "sweep sets its own keys on top."
    )


def render(doc: dict[str, Any]) -> str:
    """The Markdown of ``results.md`` from the JSON document ``results.json``."""
    meta = {k: v for k, v in doc["meta"].items()}
    rep = {k: v for k, v in doc.items() if k != "meta"}
    tabs = tables(rep)
    facts = _task_facts()
    lo, hi = _ratio_range(rep["step_sweep"])
    plo, phi = _pushed_range(rep)
    olo, ohi = _ratio_range(rep["objects"])
    lit_step = rep["literal_criterion"]["step_size"]
    lit = rep["literal_criterion"]["planners"]
    by_step = {
        row["step_size"]: [row["planners"][m] for m in PLANNERS] for row in rep["step_sweep"]
    }
    paper_at = {row["step_size"]: row for row in rep["step_sweep"]}
    nominal = by_step[C.STEP_SIZE]
    nominal_err = _mean([g["final_error_m"]["mean"] for g in nominal])
    nominal_in = _mean([g["within_0_5_m"] for g in nominal])
    errs = {k: _mean([g["final_error_m"]["mean"] for g in v]) for k, v in by_step.items()}
    best_step = min(errs, key=errs.__getitem__)
    paper_pushed = _mean([r["paper_pushes"] * r["step_size"] for r in rep["step_sweep"]])
    ratio = _mean([lo, hi])
    margins = rep["safety_margin"]
    coll = [sum(row["planners"][m]["transit_contacts"] for m in PLANNERS) for row in margins]
    first = margins[0]["planners"]
    pushes_total = round(sum(g["pushes"]["mean"] * g["pushes"]["n"] for g in first.values()))
    obj = {
        row["shape"]: _mean([row["planners"][m]["final_error_m"]["mean"] for m in PLANNERS])
        for row in rep["objects"]
    }
    box_obj = next(row for row in rep["objects"] if row["shape"] == "box")
    box_step = paper_at[box_obj["step_size"]]
    counts = (box_obj["paper_pushes"], box_step["paper_pushes"])
    spread = abs(counts[0] - counts[1]) / _mean(list(counts))
    sweeps = rep["assumptions"]
    length = rep["path_length_m"]
    n = meta["episodes"]
    interval = meta.get("interval", "normal approximation")
    md = [
        "# Reproduction of the paper's evaluation, and its weak assumptions",
        "",
        f"Made by `{meta['command']}` in {meta['wall_s'] / 60:.1f} min on {meta['workers']} "
        f"worker process(es) ({meta['machine']}; Python {meta['python']}, numpy "
        f"{meta['numpy']}, pymunk {meta['pymunk']}). "
        f"`results.json` holds every number below and each episode's seed, pushes and final "
        f"error.",
        "",
        f"Every configuration runs {n} episodes with seeds {meta['seeds'][0]}..{meta['seeds'][-1]}"
        " (each episode its own seed: the same seed gives the same start noise and the same "
        "randomized world), the same seeds for both planners. Cells are `mean [95% CI]` "
        f"({interval}). *Final error* is the distance from the true CoM to the path's "
        f"end when the episode ends; *within {ACCURACY:g} m* is the share of episodes inside the "
        f"paper's real-robot accuracy (IV.C.2: every final position within {ACCURACY:g} m).",
        "",
        f"Planners: Algorithm 1 with {C.N_CANDIDATES} candidate contacts and the progress-aware "
        '`lookahead` criterion; *paper model* is `SamplingPlanner.from_env(env, model="paper")` on '
        'an env with `belief_model="paper"` (Eq. 1/2), *limit surface* the same with '
        '`model="limit_surface"` on `belief_model="limit_surface"`. Task unless stated: the '
        f"{facts['box']} box on the {length:.1f} m S-curve, floor and contact friction "
        f"{facts['friction']}, start noise {facts['noise']} (default), teleport transit, "
        "sensorless (belief observation)." + _randomized(meta),
        "",
        "## 1. Step size (paper IV.A, Fig. 7)",
        "",
        tabs["step_sweep"],
        "",
        "*Pushes do not vary with the seed:* a sensorless plan depends only on the belief, which "
        "starts at the same pose in every episode and follows the model, so every seed executes "
        "the same pushes; only the world (start noise, randomized parameters) differs, and with "
        "it the final error.",
        "",
        f"*Final error.* With a start error of only {facts['noise']} (std), the box ends "
        f"{nominal_err:.2f} m from the goal at {C.STEP_SIZE:g} m (mean of both planners), "
        f"{nominal_in:.0%} of episodes within the paper's {ACCURACY:g} m: the open-loop plan "
        f"amplifies the start error. The smallest error is at step {best_step:g} m "
        f"({errs[best_step]:.2f} m): fewer pushes, less accumulated model error. The paper (III.B) "
        "expected large steps to accumulate *more* error; in this simulation the count of pushes "
        "matters more than the error of each.",
        "",
        *_fig7_mapping(rep),
        "",
        f"*Why the paper's counts are about {ratio:.0f}x ours* (paper / ours: {lo:.1f} to "
        f"{hi:.1f}): the paper's criterion pushes about {paper_pushed:.0f} m to move the box along "
        f"a {length:.0f} m path, while our planner pushes {plo:.1f} to {phi:.1f} m (about path "
        "length / step pushes). Its literal criterion (Algorithm 1: the predicted CoM closest to "
        "the path) rewards staying on the path, not moving along it, so most of its pushes are "
        "sideways or backwards; the progress-aware criterion aims each push one step ahead along "
        "the path. The *shape* of the result is reproduced: pushes scale as 1 / step.",
        "",
        "![Fig. 7 reproduced](step_sizes.png)",
        "",
        f'### The paper\'s literal criterion (`criterion="{LITERAL_CRITERION}"`, step '
        f"{lit_step:g} m)",
        "",
        tabs["literal_criterion"],
        "",
        "Read literally, Algorithm 1 has no notion of progress: the best push is the one whose "
        "predicted CoM stays closest to the path, mostly a push sideways or backwards along it. "
        "The believed CoM wanders along the path and reaches its end only by drift (*believed "
        f"progress*), after {lit['paper']['pushes']['mean']:.0f} (paper model) and "
        f"{lit['limit_surface']['pushes']['mean']:.0f} (limit surface) pushes on average; the real "
        "box, which the models predict worst for exactly these pushes, advances only "
        f"{lit['paper']['progress_m']['mean']:.2f} m and "
        f"{lit['limit_surface']['progress_m']['mean']:.2f} m of the {length:.1f} m path: once "
        "belief and box have parted, most pushes touch nothing (*missed pushes*: "
        f"{lit['paper']['misses']['mean']:.0f} and {lit['limit_surface']['misses']['mean']:.0f}). "
        "The episode ends when the belief arrives, hence final errors of about the path's "
        "length. So the literal criterion does not reproduce the paper's "
        f"{paper_at[lit_step]['paper_pushes']} pushes either: the paper's implementation "
        "presumably had a progress term that its text does not state.",
        "",
        "![literal criterion](literal_criterion.png)",
        "",
        "## 2. Objects (paper IV.B, Fig. 8)",
        "",
        tabs["objects"],
        "",
        f"Paper / ours: {olo:.1f} to {ohi:.1f}, the same factor as for the step sizes. Note that "
        f"the paper's box at {box_obj['step_size']:g} m takes {counts[0]} pushes in Fig. "
        f"{box_obj['paper_panel']} but {counts[1]} in Fig. {box_step['paper_panel'][0]} (our "
        f"mapping): its own counts vary by about {spread:.0%} between runs of one configuration.",
        "",
        f"Final errors: box {obj['box']:.2f} m, triangle {obj['triangle']:.2f} m, Z shape "
        f"{obj['z_shape']:.2f} m (mean of both planners). Once the belief has drifted from the "
        "real object by more than its size, the robot pushes where the object is not (*missed "
        "pushes*: pushes that touched nothing) and the real object stops while the belief goes "
        "on to the end; the figure shows it for seed "
        f"{meta['seeds'][0]}.",
        "",
        "![Fig. 8 reproduced](objects.png)",
        "",
        "## 3. Transit and the safety margin (paper III.C-D)",
        "",
        'With `transit="unicycle"` the robot drives from contact to contact with the paper\'s '
        f"tracking controller (k = {facts['gains']}) along the shortest path around the *believed* "
        "safety margin, approaches along the push normal, pushes and backs off; `teleport` puts "
        "it at the contact.",
        "",
        tabs["transit"],
        "",
        'Transit collisions (`info["transit_contact"]`: the robot touched the object while '
        "driving to the next contact), with no safety margin against the default "
        f"{margins[-1]['safety_margin']:g} m beyond the robot's radius:",
        "",
        tabs["safety_margin"],
        "",
        f"The margin cuts transit collisions from {coll[0]} to {coll[-1]} (both planners, "
        f"{pushes_total} pushes each way) but does not remove them: it is drawn round the "
        "*believed* outline, and the real box is not where the robot believes.",
        "",
        "## 4. The weak assumptions (paper V)",
        "",
        "Each is a world parameter the planners do not know (the env's `randomize` option, drawn "
        "at reset from the episode's seed); the planners keep assuming uniform floor friction "
        f"{sweeps['floor_friction']['nominal']:g}, the CoM at the centroid, contact friction "
        f"{sweeps['contact_friction']['nominal']:g} and a perfect actuator. The nominal value of "
        "each sweep is the default task. Summary (mean final error):",
        "",
        tabs["assumptions"],
        "",
    ]
    for name, sweep in sweeps.items():
        md += [
            f"### {sweep['title']}",
            "",
            _NOTES[name],
            "",
            tabs[name],
            "",
            f"![{sweep['title']}](assumption_{name}.png)",
            "",
        ]
    md += [f"All {_WORDS[len(sweeps)]} at a glance: ![assumptions](assumptions.png)", ""]
    return "\n".join(md)
