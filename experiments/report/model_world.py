"""docs/model-world.md's generated parts: the model world's one-push error against pymunk and
the size of its model-error noise (from ``ONE_PUSH``, written by
``benchmarks/model_fidelity.py``), and the transfer table and its reading, from the
``transfer_model/<task>`` results (``compare`` over pymunk and the model world, one run per
task, on the validation seeds).

Every planner and shipped agent runs the same tasks and seeds in the pymunk world and in the
model world (``physics="model"``: the object moved by the calibrated push model, with its
model-error noise). A world for training is only as good as the verdicts it gives: a policy
that does well in one world and not in the other shows as a large ratio.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from experiments.report import manifest
from experiments.report.tables import (
    SUCCESS_M,
    Results,
    median_p90,
    policy_tasks,
    row_errors,
    row_iqm,
    row_median,
    table,
)
from push_env.model_world import MODEL_ERROR_STD
from push_env.seeds import block_of, describe

ONE_PUSH = "docs/results/transfer_model/one_push.json"  # benchmarks/model_fidelity.py --out
WORLDS = ("pymunk", "model")
#: model / pymunk median final error beyond which (either way) the model world's verdict on a
#: policy and task counts as off
RATIO_BOUND = 2.0
#: relative difference between MODEL_ERROR_STD and its refit beyond which the page says the
#: constant is stale (the refit runs the same pushes: only a changed model moves it)
NOISE_RTOL = 0.01


# --- One push -------------------------------------------------------------------------------
def one_push_table(r: Results) -> str:
    """Median / p90 / max one-push position and orientation error of every shape."""
    doc = r.source(ONE_PUSH)
    rows = []
    for s in doc["shapes"]:
        p, o = s["position_m"], s["orientation_rad"]
        rows.append(
            [
                s["shape"],
                " / ".join(f"{1e3 * p[k]:.2f}" for k in ("p50", "p90", "max")),
                " / ".join(f"{np.degrees(o[k]):.3f}" for k in ("p50", "p90", "max")),
            ]
        )
    head = ("shape", "position p50 / p90 / max [mm]", "orientation p50 / p90 / max [deg]")
    return (
        f"One push from rest, model (no noise) against pymunk, {doc['pushes']} held-out pushes "
        f"per shape (seed {doc['seed']} of the push sampler): `{doc['command']}` ({ONE_PUSH})."
        "\n\n" + table(head, rows)
    )


def _std_text(std: Any) -> str:
    x, y, th = (float(v) for v in std)
    return f"({1e3 * x:.3f} mm, {1e3 * y:.3f} mm, {1e3 * th:.3f} mrad)"


def noise_sentence(r: Results) -> str:
    """``MODEL_ERROR_STD`` as the code holds it, and whether the record's refit on the pushes
    it was sized on still gives it."""
    refit = r.source(ONE_PUSH)["noise_refit"]
    have, want = MODEL_ERROR_STD, np.asarray(refit["std"], dtype=float)
    same = np.allclose(have, want, rtol=NOISE_RTOL, atol=0.0)
    state = (
        "which the record's refit on those pushes gives again"
        if same
        else f"but the record's refit on those pushes gives {_std_text(want)}: the constant is "
        "stale"
    )
    return (
        f"std {_std_text(have)} per full step, scaled by the stroke "
        f"(`push_env.model_world.MODEL_ERROR_STD`, the least-squares size of the model's "
        f"one-push error against pymunk on {refit['pushes']} pushes of the default task, push "
        f"seed {refit['seed']}), {state}"
    )


# --- Transfer -------------------------------------------------------------------------------
def transfer_names() -> list[str]:
    """The manifest's model-world transfer results (``transfer_model/<task>``), in order."""
    return [n for n in manifest.names() if n.startswith(manifest.MODEL_TRANSFER)]


def transfer_cells(rows: list[dict[str, Any]]) -> tuple[list[str], list[str], dict[tuple, Any]]:
    """Tasks and agents in the order of the runs and each (task, agent, physics) row;
    ValueError for a row of another world, one that appears twice, or a (task, agent) whose
    two worlds ran different seeds or episode counts (the table compares like with like)."""
    if not rows:
        raise ValueError("the model-world transfer results have no rows")
    by: dict[tuple, Any] = {}
    for x in rows:
        key = (x["task"], x["agent"], x["physics"])
        if x["physics"] not in WORLDS:
            raise ValueError(f"a transfer row ran physics {x['physics']!r}, not one of {WORLDS}")
        if key in by:
            raise ValueError(f"the transfer results hold {key} twice")
        by[key] = x
    for task, agent, _ in by:
        a, b = (by.get((task, agent, w)) for w in WORLDS)
        if a is None or b is None:
            continue
        sa, sb = (tuple(y["seeds"]) + (len(row_errors(y)),) for y in (a, b))
        if sa != sb:
            raise ValueError(
                f"{agent} on {task} ran seeds {list(a['seeds'])} ({len(row_errors(a))} runs) in "
                f"pymunk but {list(b['seeds'])} ({len(row_errors(b))} runs) in the model world: "
                "the transfer compares the same seeds only"
            )
    tasks = list(dict.fromkeys(x["task"] for x in rows))
    agents = list(dict.fromkeys(x["agent"] for x in rows))
    return tasks, agents, by


def _rows(r: Results, names: list[str]) -> list[dict[str, Any]]:
    return [row for name in names for row in r.output(name)["rows"]]


def _ratio(x: float | None, y: float | None) -> float | None:
    return None if x is None or y is None or x <= 0 else y / x


def seed_block(rows: list[dict[str, Any]]) -> str:
    """``seeds 10000-10019 (validation block)``: every row's episode seeds and their block."""
    seeds = sorted({s for x in rows for s in range(x["seeds"][0], x["seeds"][1] + 1)})
    blocks = sorted({str(block_of(s)) for s in seeds})
    return f"seeds {describe(seeds)} ({', '.join(blocks)} block)"


def transfer_table(r: Results, names: list[str] | None = None) -> str:
    """Median / p90 and IQM final error [m] of every policy x task in each world and the
    ratio of the medians (model / pymunk); ``names``: the results (default: the manifest's)."""
    names = transfer_names() if names is None else names
    rows = _rows(r, names)
    tasks, agents, by = transfer_cells(rows)
    out = []
    for agent in agents:
        for task in tasks:
            a, b = (by.get((task, agent, w)) for w in WORLDS)
            if a is None and b is None:
                continue  # a learned agent runs only on the shapes it was trained on
            q = _ratio(row_median(a), row_median(b))
            ratio = "–" if q is None else f"{q:.1f}x"
            out.append(
                [f"`{agent}`", task, median_p90(a), median_p90(b), row_iqm(a), row_iqm(b), ratio]
            )
    head = (
        "policy",
        "task",
        "pymunk median / p90",
        "model median / p90",
        "IQM pymunk",
        "IQM model",
        "ratio",
    )
    first = next(iter(by.values()))
    commands = "\n".join(f"- `{r.record(name)['command']}`" for name in names)
    return (
        f"Final error [m] over {first['episodes']} episodes per cell, {seed_block(rows)}, "
        "sensorless, the same seeds in both worlds (hence the same start poses). The "
        "calibrated models were identified and the agents trained in the pymunk world; "
        "ratio = model / pymunk median. A learned agent runs only on the shapes it was "
        f"trained on. The runs:\n\n{commands}\n\n" + table(head, out)
    )


def transfer_verdicts(rows: list[dict[str, Any]]) -> dict[str, list[tuple[str, str]]]:
    """(policy, task) pairs by the model world's verdict against pymunk's: ``agrees`` (the
    medians within :data:`RATIO_BOUND` of each other, or both beyond :data:`SUCCESS_M`),
    ``optimistic`` (the model world's median more than that times smaller), ``pessimistic``
    (more than that times larger)."""
    tasks, agents, by = transfer_cells(rows)
    out: dict[str, list[tuple[str, str]]] = {"agrees": [], "optimistic": [], "pessimistic": []}
    for agent in agents:
        for task in tasks:
            x, y = (row_median(by.get((task, agent, w))) for w in WORLDS)
            if x is None or y is None:
                continue
            if min(x, y) > SUCCESS_M or max(x, y) <= RATIO_BOUND * min(x, y):
                verdict = "agrees"
            else:
                verdict = "optimistic" if y < x else "pessimistic"
            out[verdict].append((agent, task))
    return out


def rank_agreement(rows: list[dict[str, Any]]) -> tuple[float, int]:
    """Spearman's rank correlation of the two worlds' medians over the (policy, task) cells
    run in both, and the number of cells."""
    from scipy.stats import spearmanr

    tasks, agents, by = transfer_cells(rows)
    pairs = [
        (row_median(by[(t, a, WORLDS[0])]), row_median(by[(t, a, WORLDS[1])]))
        for a in agents
        for t in tasks
        if all((t, a, w) in by for w in WORLDS)
    ]
    if len(pairs) < 3:
        raise ValueError(f"{len(pairs)} cells ran in both worlds: too few to rank")
    x, y = np.array(pairs).T
    return float(spearmanr(x, y).statistic), len(pairs)


def transfer_reading(r: Results, names: list[str] | None = None) -> str:
    """How far the model world's verdicts are from pymunk's (from the JSON)."""
    names = transfer_names() if names is None else names
    rows = _rows(r, names)
    v = transfer_verdicts(rows)
    rho, n = rank_agreement(rows)
    k = f"{RATIO_BOUND:g}x"
    return (
        f"The model world orders the policies as pymunk does to a Spearman rank correlation of "
        f"{rho:.2f} over the {n} policy x task cells run in both, on {seed_block(rows)}.\n\n"
        f"Medians within {k} of each other (or both beyond {SUCCESS_M:g} m): "
        f"{policy_tasks(v['agrees'])}.\n\n"
        f"The model world more than {k} kinder than pymunk (a policy could learn to exploit "
        f"it): {policy_tasks(v['optimistic'])}.\n\n"
        f"The model world more than {k} harsher than pymunk: {policy_tasks(v['pessimistic'])}."
    )
