"""The arena's generated parts, from ``compare_arena`` (the default task, nominal and
``--randomize all``): the IQM table and the performance-profile figure.

The figure is a file beside its JSON, ``docs/results/compare_arena.png``, drawn with
``rliable.plot_utils`` from the profiles stored in the JSON (nothing is recomputed). It carries
the SHA-256 of the data it was drawn from in a PNG text chunk (``Source``), so
``sensorless-push report --check`` can say it is stale without comparing pixels, which differ
between matplotlib versions.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from experiments.report.manifest import RESULTS_DIR
from experiments.report.tables import Results, seeds_phrase, sourced, table

ARENA = "compare_arena"
FIGURE = f"{RESULTS_DIR}/{ARENA}.png"
DRAWING = 1  # bump when the drawing changes, so that every committed figure is stale
PANELS = (  # (observation, randomize) of each panel, row by row
    ("belief", "nominal"),
    ("belief", "all"),
    ("true", "nominal"),
    ("true", "all"),
)
OBSERVATION = {"belief": "sensorless", "true": "sensing"}
WORLD = {"nominal": "nominal world", "all": "--randomize all"}


def _rows(r: Results) -> list[dict[str, Any]]:
    return r.output(ARENA)["rows"]


def figure_source(r: Results) -> dict[str, Any]:
    """What the figure shows: the thresholds and, per panel, each policy's profile (``learned``:
    the shipped agent for the panel's observation)."""
    doc = r.output(ARENA)
    panels = []
    for obs, world in PANELS:
        rows = [x for x in _rows(r) if (x["observation"], x["randomize"]) == (obs, world)]
        if rows:
            panels.append(
                {
                    "observation": obs,
                    "randomize": world,
                    "episodes": rows[0]["episodes"],
                    "profiles": {x["policy"]: x["profile"] for x in rows},
                }
            )
    return {"drawing": DRAWING, "taus_m": doc["statistics"]["taus_m"], "panels": panels}


def digest(r: Results) -> str:
    """SHA-256 of :func:`figure_source`."""
    text = json.dumps(figure_source(r), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def figure_digest(path: Path) -> str | None:
    """The ``Source`` digest a committed figure was drawn from (None: no file or none)."""
    if not path.is_file():
        return None
    from PIL import Image

    with Image.open(path) as image:
        return image.info.get("Source")


def write_figure(r: Results, path: Path) -> Path:
    """Draw the performance profiles (share of episodes within tau, log tau, 95 % bootstrap
    band), one panel per observation and world; the PNG holds the data's digest."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from rliable import plot_utils

    source = figure_source(r)
    taus = np.asarray(source["taus_m"])
    panels = source["panels"]
    names = list(dict.fromkeys(a for p in panels for a in p["profiles"]))
    cmap = plt.get_cmap("tab10" if len(names) <= 10 else "tab20")
    colours = {a: cmap(k % cmap.N) for k, a in enumerate(names)}
    cols = 2
    nrows = -(-len(panels) // cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(12, 4.6 * nrows), squeeze=False)
    for ax, panel in zip(axes.flat, panels, strict=False):
        profiles = {a: np.asarray(p["share"]) for a, p in panel["profiles"].items()}
        cis = {a: np.asarray([p["lo"], p["hi"]]) for a, p in panel["profiles"].items()}
        plot_utils.plot_performance_profiles(
            profiles,
            taus,
            performance_profile_cis=cis,
            ax=ax,
            colors=colours,
            xlabel=r"final error $\tau$ [m] (log scale)",
            ylabel=r"share of episodes with final error $\leq \tau$",
            labelsize="medium",
            ticklabelsize="small",
        )
        ax.set_xscale("log")
        ax.set_xlim(taus[0], taus[-1])
        ax.set_title(
            f"default task, {OBSERVATION[panel['observation']]}, {WORLD[panel['randomize']]}: "
            f"{panel['episodes']} episodes",
            fontsize="medium",
        )
    for ax in list(axes.flat)[len(panels) :]:
        ax.set_visible(False)
    handles = [plt.Line2D([], [], color=colours[a], lw=2) for a in names]
    fig.legend(handles, names, loc="upper center", ncol=min(len(names), 6), fontsize="small")
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100, metadata={"Software": None, "Source": digest(r)})
    plt.close(fig)
    return path


def _iqm(row: dict[str, Any] | None) -> str:
    if row is None:
        return "–"
    q = row["iqm"]["final_error_m"]
    return f"{q['point']:.3f} [{q['lo']:.3f}, {q['hi']:.3f}]"


def iqm_table(r: Results, observation: str = "belief") -> str:
    """IQM final error [95 % stratified-bootstrap interval] of every policy on the default task,
    nominal and ``--randomize all``; the runs each is over; for a learned agent, the probability
    that it ends closer than the best planner (rliable)."""
    return compare_table(r.output(ARENA), r.record(ARENA)["command"], observation)


def headline(r: Results) -> str:
    """The arena's verdict in one sentence: the best learned agent (lowest nominal IQM) against
    ``robust`` and against the best planner, sensorless, nominal and ``--randomize all``."""
    rows = [x for x in _rows(r) if x["observation"] == "belief"]
    iqm = {(x["agent"], x["randomize"]): x["iqm"]["final_error_m"]["point"] for x in rows}
    runs = {x["agent"]: len(x["training_runs"]) for x in rows}
    learned = [a for a, n in runs.items() if n]
    planners = [a for a, n in runs.items() if not n and a != "random"]
    best = min(learned, key=lambda a: iqm[(a, "nominal")])
    top = min(planners, key=lambda a: iqm[(a, "nominal")])
    n = runs[best]

    def vs(world: str) -> str:
        mine, theirs = iqm[(best, world)], iqm[("robust", world)]
        return f"{mine:.3f} m against {theirs:.3f} m ({mine / theirs:.1f}x)"

    return (
        f"the best learned agent, `{best}` ({n} training seed{'s' * (n != 1)}), ends the default "
        f"task at an IQM of {vs('nominal')} for `robust` in the nominal world and "
        f"{vs('all')} under `--randomize all`; the best planner in the nominal world is "
        f"`{top}` ({iqm[(top, 'nominal')]:.3f} m)"
    )


@dataclass(frozen=True)
class HeldOut:
    """A held-out arena committed with a run's logs: its ``compare --json`` document and the
    command that made it (reporting seeds 1000-1019)."""

    source: str
    command: str


def _compare(policies: str, workers: int = 2) -> str:
    """The held-out ``compare`` command of ``policies`` (default task, sensorless, nominal and
    --randomize all, 20 episodes from seed 1000)."""
    return (
        f"sensorless-push compare --policies {policies} --tasks default --observations belief "
        f"--randomize nominal,all --episodes 20 --seed 1000 --workers {workers} --no-plot --json"
    )


#: section name -> its held-out arena, none of them shipped (docs/learned.md)
HELD_OUT: dict[str, HeldOut] = {
    # the hybrid retrained on the tuned robust (studies/residual_ppo_all_v3/README.md)
    "learned-hybrid-v3": HeldOut(
        "studies/residual_ppo_all_v3/arena_heldout.json",
        _compare("robust,runs/residual_ppo_all_v3,runs/residual_ppo_all_v3/best_model.zip", 1),
    ),
    # learned-calibrated's recipe trained under --randomize all (studies/dqn_calibrated_all)
    "learned-randomized": HeldOut(
        "studies/dqn_calibrated_all/arena_heldout.json",
        _compare("robust,runs/dqn_calibrated_all/best_model.zip"),
    ),
    # DQN in robust's action space (contact x stroke, agents/hyperparams/dqn_strokes.yml), trained
    # in the nominal world and under --randomize all (studies/dqn_strokes_*): one arena
    "learned-strokes": HeldOut(
        "studies/dqn_strokes_nominal/arena_heldout.json",
        _compare(
            "robust,runs/dqn_strokes_nominal/best_model.zip,runs/dqn_strokes_all/best_model.zip"
        ),
    ),
    # DQN with the searched hyperparameters (studies/dqn_search_calibrated_all/best.yml) on
    # the calibrated belief, trained under --randomize all (studies/dqn_tuned_all)
    "learned-tuned": HeldOut(
        "studies/dqn_tuned_all/arena_heldout.json",
        _compare("robust,learned-calibrated,runs/dqn_tuned_all/best_model.zip,runs/dqn_tuned_all"),
    ),
    # PPO with its searched hyperparameters (studies/ppo_search_calibrated_all/best.yml),
    # trained likewise (studies/ppo_tuned_all), beside the tuned DQN's picked models
    "learned-tuned-ppo": HeldOut(
        "studies/ppo_tuned_all/arena_heldout.json",
        _compare(
            "robust,learned-calibrated,runs/dqn_tuned_all/best_model.zip,"
            "runs/ppo_tuned_all/best_model.zip,runs/ppo_tuned_all"
        ),
    ),
    # SAC with its searched hyperparameters (studies/sac_search_calibrated_all/best.yml),
    # trained likewise (studies/sac_tuned_all), beside the tuned DQN's and PPO's picks
    "learned-tuned-sac": HeldOut(
        "studies/sac_tuned_all/arena_heldout.json",
        _compare(
            "robust,learned-calibrated,runs/dqn_tuned_all/best_model.zip,"
            "runs/ppo_tuned_all/best_model.zip,runs/sac_tuned_all/best_model.zip,"
            "runs/sac_tuned_all"
        ),
    ),
}


def held_out_section(name: str) -> Callable[[Results], str]:
    """The renderer of the held-out arena ``name`` (:data:`HELD_OUT`)."""
    found = HELD_OUT[name]
    doc = f"The held-out arena of section {name} (docs/learned.md)."
    return sourced(compare_table, found.source, found.command, doc)


def compare_table(doc: dict[str, Any], command: str, observation: str = "belief") -> str:
    """:func:`iqm_table` of any ``compare --json`` document made by ``command``."""
    rows = [x for x in doc["rows"] if x["observation"] == observation]
    by = {(x["agent"], x["randomize"]): x for x in rows}
    worlds = list(dict.fromkeys(x["randomize"] for x in rows))
    better = {
        (i["agent"], i["randomize"]): i
        for i in doc["improvement"]
        if i["observation"] == observation
    }
    out = []
    for agent in dict.fromkeys(x["agent"] for x in rows):
        first = next(x for x in rows if x["agent"] == agent)
        n = len(first["training_runs"])
        ep = f"{first['episodes']} episodes"
        runs = f"{n} training seed{'s' * (n != 1)} x {ep}" if n else ep
        cells = [_iqm(by.get((agent, w))) for w in worlds]
        p = [better.get((agent, w)) for w in worlds]
        odds = [
            "–" if i is None else f"{i['probability']['point']:.2f} vs {i['best_planner']}"
            for i in p
        ]
        out.append([f"`{agent}`", runs, *cells, *odds])
    head = (
        "policy",
        "runs",
        *(f"IQM final error [m], {WORLD[w]}" for w in worlds),
        *(f"P(closer than best planner), {WORLD[w]}" for w in worlds),
    )
    s = doc["statistics"]
    return (
        f"IQM [95 % interval] over {rows[0]['episodes']} episodes, "
        f"{seeds_phrase(*rows[0]['seeds'])}, {OBSERVATION[observation]}, `{command}`: "
        f"{s['library']}, stratified bootstrap ({s['reps']} reps, {s['method']}, "
        f"seeded: reproducible). A learned agent's runs are its training seeds x episodes (its "
        "interval covers both); an agent of one training seed has an interval over episodes only. "
        "P(closer than best planner): the probability that the agent ends closer to the goal "
        "than the planner of lowest IQM on the same episodes (ties 1/2).\n\n" + table(head, out)
    )
