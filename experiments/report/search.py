"""The hyperparameter searches of the learned agents (``train.py --search``), rendered from
the ``trials.json`` each committed with its logs: a row per trial, its values, its validation
errors and its objective, the chosen trial in bold."""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from experiments.report.tables import Results, bold, minutes, sourced, table, wrap
from experiments.search import TPE_STARTUP, best_trial


@dataclass(frozen=True)
class Search:
    """A committed search: its trial table (``trials.json``, beside its ``best.yml``) and the
    command that made it."""

    trials: str
    command: str


#: algorithm -> its search on the calibrated belief under --randomize all (section
#: ``learned-search-<algo>``)
SEARCHES: dict[str, Search] = {
    "dqn": Search(
        "studies/dqn_search_calibrated_all/trials.json",
        "python train.py --algo dqn --observation calibrated --randomize all --search --trials "
        "24 --seeds 100 --workers 2 --timesteps 80000 --eval-freq 20000 --eval-episodes 20 "
        "--search-last 2 --vec-env dummy --torch-threads 1 --no-progress "
        "--out runs/dqn_search_calibrated_all",
    ),
    "ppo": Search(
        "studies/ppo_search_calibrated_all/trials.json",
        "python train.py --algo ppo --observation calibrated --randomize all --search --trials "
        "10 --seeds 100 --workers 2 --timesteps 200000 --eval-freq 50000 --eval-episodes 20 "
        "--search-last 2 --vec-env dummy --torch-threads 1 --no-progress "
        "--out runs/ppo_search_calibrated_all",
    ),
    "sac": Search(
        "studies/sac_search_calibrated_all/trials.json",
        "python train.py --algo sac --observation calibrated --randomize all --search --trials "
        "10 --seeds 100 --workers 2 --timesteps 100000 --eval-freq 25000 --eval-episodes 20 "
        "--search-last 2 --vec-env dummy --torch-threads 1 --no-progress "
        "--out runs/sac_search_calibrated_all",
    ),
}
#: short column names of the searched hyperparameters (others keep their own)
SHORT = {
    "learning_rate": "lr",
    "batch_size": "batch",
    "target_update_interval": "target every",
    "exploration_fraction": "explore frac.",
    "exploration_final_eps": "final eps",
    "train_freq": "train every",
    "policy_kwargs": "net",
    "gae_lambda": "GAE lambda",
    "n_epochs": "epochs",
    "clip_range": "clip",
    "ent_coef": "entropy",
    "log_std_init": "log std",
    "env_kwargs": "training env",
    "lateral_weight": "lateral weight",
    "reward_final": "final-error weight",
}


#: keys of a searched dict not shown beside it (the net, shown first; the base YAML's time limit)
UNSHOWN = ("net_arch", "max_episode_steps")


def _value(key: str, v: Any) -> str:
    """A searched value as the table shows it."""
    if isinstance(v, dict):  # policy or env keywords
        net = ["x".join(str(n) for n in v["net_arch"])] if "net_arch" in v else []
        rest = [f"{SHORT.get(k, k)} {x:g}" for k, x in v.items() if k not in UNSHOWN]
        return ", ".join([*net, *rest])
    if isinstance(v, float):
        return f"{v:.2e}" if key in ("learning_rate", "ent_coef") else f"{v:.3g}"
    return str(v)


def _drawn(n: int) -> str:
    """How the ``n`` trials of a search were chosen."""
    if n <= TPE_STARTUP:
        return (
            f"All {n} trials are TPE's random start-up draws (it would suggest from the next one)."
        )
    return (
        f"The first {TPE_STARTUP} trials are TPE's random start-up draws, the rest its suggestions."
    )


def _ran(n: int, command: str) -> str:
    """``n`` trials, and the ``--trials`` asked for if the search was stopped before them."""
    asked = re.search(r"--trials (\d+)", command)
    if asked is None or int(asked[1]) == n:
        return f"{n} trials"
    return f"{n} trials (of the {asked[1]} asked for: the search was stopped after them)"


def search_table(rows: list[dict[str, Any]], command: str) -> str:
    """The trials of one search (one training seed each), the best in bold."""
    seeds = sorted({r["seed"] for r in rows})
    if len(seeds) != 1:
        raise ValueError(f"a search table is of one training seed a trial, got {seeds}")
    keys = list(rows[0]["params"])
    best = best_trial(rows)[0]
    steps, last = rows[0]["num_timesteps"], rows[0]["last"]
    n_eval = len(rows[0]["evaluation_errors_m"])
    body = []
    for r in sorted(rows, key=lambda r: r["trial"]):
        on = r["trial"] == best
        errs = " / ".join(f"{e:.3f}" for e in r["evaluation_errors_m"])
        cells = [r["trial"], *(_value(k, r["params"][k]) for k in keys), errs]
        body.append([*cells, bold(f"{r['objective_m']:.3f}", on)])
    wall = sum(r["wall_s"] for r in rows)
    head = ["trial", *(SHORT.get(k, k) for k in keys), "validation error at each evaluation [m]"]
    intro = wrap(
        f"`{command}`: {_ran(len(rows), command)}, each one run of {steps:,} pushes (training seed "
        f"{seeds[0]}), evaluated {n_eval} times on the validation seeds 10000-10019 (neither the "
        "tuning seeds 0-19 nor the reporting seeds 1000-1019) in the training world; the "
        f"objective is the mean of the last {last} evaluations. {_drawn(len(rows))} Compute: "
        f"{minutes(wall)} of process "
        "time over all trials, 2 at a time on 2 cores."
    )
    return intro + "\n\n" + table([*head, f"objective [m], mean of last {last}"], body)


def section(algo: str) -> Callable[[Results], str]:
    """The renderer of ``algo``'s search table (:data:`SEARCHES`)."""
    found = SEARCHES[algo]
    doc = f"The {algo.upper()} search on the calibrated belief under --randomize all."
    return sourced(search_table, found.trials, found.command, doc)
