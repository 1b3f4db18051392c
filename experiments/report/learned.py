"""Generated sections of ``docs/learned.md`` and the README's comparison table: ``compare``'s
rows, with ``robust`` (from ``evaluate`` on the same tasks and seeds) beside them."""

from __future__ import annotations

from typing import Any

import numpy as np

from experiments.report.robust import BEST
from experiments.report.tables import (
    MEAN_INTERVAL,
    SUCCESS_M,
    Results,
    bold,
    compare_cells,
    interval,
    m,
    minutes,
    table,
)

COMPARE = "compare"
#: Comparison task -> the ``evaluate`` variant of the same task (the default start poses).
ROBUST_VARIANTS = {"default": "", "triangle": "triangle", "z_shape": "z_shape"}
#: The policies of the comparison tables (learned.md's and the README's), in column order.
COLUMNS = ("analytic", "analytic-ls", BEST, "learned", "learned-calibrated", "random")


def _rows(r: Results) -> list[dict[str, Any]]:
    return r.output(COMPARE)["rows"]


def _cell(r: Results, task: str, observation: str, policy: str) -> dict[str, Any] | None:
    """The summary cells of one task x observation x policy (``robust`` from evaluate)."""
    if policy == BEST:
        if task not in ROBUST_VARIANTS:
            return None
        return r.ev(BEST, observation, ROBUST_VARIANTS[task]).cells()
    hits = [
        compare_cells(row)
        for row in _rows(r)
        if (row["task"], row["observation"], row["policy"]) == (task, observation, policy)
    ]
    return hits[0] if hits else None


def _agent(r: Results, task: str, observation: str) -> str:
    hits = [
        row["agent"]
        for row in _rows(r)
        if (row["task"], row["observation"], row["policy"]) == (task, observation, "learned")
    ]
    return hits[0] if hits else "learned"


def _groups(r: Results) -> list[tuple[str, str]]:
    return list(dict.fromkeys((row["task"], row["observation"]) for row in _rows(r)))


def full_table(r: Results) -> str:
    """learned.md's table: every comparison row, and ``robust`` after the planners."""
    rec = r.record(COMPARE)
    rows = []
    for task, obs in _groups(r):
        for policy in COLUMNS:
            s = _cell(r, task, obs, policy)
            if s is None:
                continue
            name = _agent(r, task, obs) if policy == "learned" else policy
            rows.append(
                [
                    task,
                    obs,
                    bold(name, policy == BEST),
                    interval(s["final_error_m"], ".3f"),
                    interval(s["mean_lateral_error_m"], ".3f"),
                    interval(s["max_lateral_error_m"], ".3f"),
                    interval(s["pushes"], ".1f"),
                    interval(s["success"], ".0f", 100.0),
                ]
            )
    first, last = _rows(r)[0]["seeds"]
    head = (
        "task",
        "obs",
        "policy",
        "final error m",
        "mean lateral m",
        "max lateral m",
        "pushes",
        "success %",
    )
    return (
        f"Mean [95% interval] over the {last - first + 1} episodes ({MEAN_INTERVAL}; Wilson "
        f"interval for the success rate, success = final error <= {SUCCESS_M:g} m). `{BEST}` is "
        "not a policy of `compare`: its rows are `sensorless-push evaluate --policy robust` on "
        "the same tasks and seeds (the random-start task is compare's own). `compare` ran in "
        f"{minutes(rec['wall_s'])}.\n\n" + table(head, rows)
    )


def _mean(r: Results, task: str, obs: str, policy: str, key: str = "final_error_m") -> float:
    c = _cell(r, task, obs, policy)
    assert c is not None, (task, obs, policy)
    return float(c[key]["mean"])


def summary(r: Results) -> str:
    """learned.md's two opening bullets, with ``robust`` beside them."""
    c = _cell(r, "default", "belief", "learned")
    a = _cell(r, "default", "belief", "analytic")
    assert c is not None and a is not None
    shapes = [
        _mean(r, t, "belief", p)
        for t in ("triangle", "z_shape")
        for p in ("analytic", "analytic-ls")
    ]
    fe = c["final_error_m"]
    tri, z = (_mean(r, t, "belief", "learned") for t in ("triangle", "z_shape"))
    z_pushes = _mean(r, "z_shape", "belief", "learned", "pushes")
    sensing = [
        _mean(r, t, "true", p)
        for t, o in _groups(r)
        if o == "true"
        for p in ("analytic", "analytic-ls", "learned")
    ]
    planners_true = [
        _mean(r, t, "true", p)
        for t, o in _groups(r)
        if o == "true"
        for p in ("analytic", "analytic-ls")
    ]
    b = r.ev(BEST)
    return (
        '- **Sensorless** (`observation="belief"`, the paper\'s setting): the shipped DQN agent '
        f"ends the default task (0.7 m box, 4 m S-curve, 0.18 m pushes) **{m(fe['mean'])} m** "
        f"from the goal on average (95% interval {m(fe['lo'])}–{m(fe['hi'])}) against "
        f"**{m(a['final_error_m']['mean'])} m** ({m(a['final_error_m']['lo'])}–"
        f"{m(a['final_error_m']['hi'])}) for the paper-model planner and "
        f"{m(_mean(r, 'default', 'belief', 'analytic-ls'))} m for the limit-surface planner, "
        f"with a mean lateral error of {m(c['mean_lateral_error_m']['mean'])} m against "
        f"{m(a['mean_lateral_error_m']['mean'])} m. It takes {c['pushes']['mean']:.0f} pushes "
        f"where the planner takes {a['pushes']['mean']:.0f}. On the triangle and the Z shape, "
        f"where the planners' open-loop prediction ends {min(shapes):.1f}–{max(shapes):.1f} m "
        f"away, the multi-shape agent ends {tri:.2f} m and {z:.2f} m away, but on the Z shape "
        f"only after {z_pushes:.0f} pushes (see *Reading the table*). The sensorless planner "
        f"`{BEST}` ([robust.md](robust.md): calibrated model, particle belief) ends the default "
        f"task {m(b.mean)} m away in {b.pushes:.0f} pushes, ahead of both.\n"
        '- **Sensing** (`observation="true"`, closed loop): every method ends within '
        f"{100 * max(sensing):.0f} cm; the planners are at {100 * min(planners_true):.0f}–"
        f"{100 * max(planners_true):.0f} cm and the learned agents are at "
        f"{m(_mean(r, 'default', 'true', 'learned'))} m against "
        f"{m(_mean(r, 'default', 'true', 'analytic'))} m for the paper-model planner on the "
        "default task."
    )


def reading(r: Results) -> str:
    """learned.md's *Reading the table* bullets that state measured numbers."""
    belief = [(t, p) for t, o in _groups(r) if o == "belief" for p in ("analytic", "analytic-ls")]
    plan_b = [_mean(r, t, "belief", p) for t, p in belief]
    plan_t = [_mean(r, t, "true", p) for t, p in belief]
    tasks = [t for t, o in _groups(r) if o == "belief"]
    learn_b = [_mean(r, t, "belief", "learned") for t in tasks]
    learn_t = [_mean(r, t, "true", "learned") for t in tasks]
    c = _cell(r, "default", "belief", "learned")
    a = _cell(r, "default", "belief", "analytic")
    assert c is not None and a is not None
    tri = np.sort(
        [
            row
            for row in _rows(r)
            if (row["task"], row["observation"], row["policy"]) == ("triangle", "belief", "learned")
        ][0]["per_episode"]["final_error_m"]
    )
    gap = int(np.argmax(np.diff(tri))) + 1
    near, far = tri[:gap], tri[gap:]
    inside = int(np.sum(tri <= SUCCESS_M))
    pushes = {t: _mean(r, t, "belief", "learned", "pushes") for t in tasks}
    plan_pushes = [_mean(r, t, "belief", p, "pushes") for t, p in belief]
    tri_ci = _cell(r, "triangle", "belief", "learned")
    assert tri_ci is not None
    far_text = ", ".join(f"{v:.2f}" for v in far)
    z_ratio = _mean(r, "z_shape", "belief", "analytic") / _mean(r, "z_shape", "belief", "learned")
    return (
        f"- **What sensing is worth.** The planners go from {min(plan_b):.2f}–{max(plan_b):.1f} m "
        f"(sensorless) to {100 * min(plan_t):.0f}–{100 * max(plan_t):.0f} cm (sensing): their "
        "error is almost all model error accumulated open-loop. For the learned agents it is "
        f"{min(learn_b):.2f}–{max(learn_b):.2f} m to {100 * min(learn_t):.0f}–"
        f"{100 * max(learn_t):.0f} cm. The learned sensorless agent recovers part of what "
        "sensing gives, without sensing.\n"
        "- **The learned sensorless agent is consistent, not exact.** Its final error has a "
        f"narrow interval ({m(c['final_error_m']['lo'])}–{m(c['final_error_m']['hi'])} m) "
        + (
            f"but it never reaches the {SUCCESS_M:g} m success radius; "
            if c["success"]["mean"] == 0
            else f"and {c['success']['mean']:.0%} of its episodes reach the {SUCCESS_M:g} m "
            "success radius; "
        )
        + f"the planner's error is spread ({a['success']['mean']:.0%} of its episodes succeed by "
        "luck, others end over 1 m away). The agent's episodes end when its *belief* reaches "
        "the goal (the env's sensorless termination), and it has learned to make the belief "
        f"arrive with the true box about {c['final_error_m']['mean']:.2f} m off.\n"
        f"- **It pushes more:** {pushes['default']:.0f} pushes on the default task, "
        f"{pushes['triangle']:.0f} on the triangle, against {min(plan_pushes):.0f}–"
        f"{max(plan_pushes):.0f} for the planners. The reward does not charge for pushes, only "
        "for lateral error per push.\n"
        f"- **Z shape, sensorless: a partial failure.** The multi-shape agent's episodes end "
        f"after {pushes['z_shape']:.0f} pushes, when its belief crosses the goal, "
        f"{_mean(r, 'z_shape', 'belief', 'learned'):.2f} m from it. Its final error is still "
        f"{z_ratio:.0f}x "
        f"smaller than the paper planner's, but an agent that takes {pushes['z_shape']:.0f} "
        "pushes for a 4 m path is not usable as is.\n"
        f"- **Triangle, sensorless:** {len(near)} of the {len(tri)} episodes end "
        f"{near.min():.3f}–{near.max():.3f} m from the goal ({inside} inside the "
        f"{SUCCESS_M:g} m success radius), {len(far)} end {far_text} m away, hence the interval "
        f"({m(tri_ci['final_error_m']['lo'])}–{m(tri_ci['final_error_m']['hi'])} m).\n"
        "- **Start-pose randomization** (±10 cm, ±10 deg) costs the learned agent "
        f"{_mean(r, 'default', 'belief', 'learned'):.3f} -> "
        f"{_mean(r, 'random-start', 'belief', 'learned'):.3f} m (it was trained with it); it "
        f"costs the planner {_mean(r, 'default', 'belief', 'analytic'):.2f} -> "
        f"{_mean(r, 'random-start', 'belief', 'analytic'):.2f} m."
    )
