"""Which observation helps: one recipe trained on two observations (the calibrated
belief alone, and with the spread of the planner's particles), same training seeds, same
budget, compared by their validation curves, rendered from each run's committed
``trials.json`` (``python -m agents.ship RUN --seeds --logs ...``: a row per training seed with
its evaluation errors)."""

from __future__ import annotations

from dataclasses import dataclass
from statistics import mean
from typing import Any

from experiments.report.tables import Results, bold, table, wrap


@dataclass(frozen=True)
class Arm:
    """One observation of the comparison: its name, its runs' ``trials.json``, the command."""

    observation: str
    trials: str
    command: str


_PPO = (
    "python train.py --seeds 0,1,2 --workers 3 --algo ppo --observation {obs} --randomize all "
    "--hyperparams {hp}/ppo_search_calibrated_all/best.yml --timesteps {steps} --out "
    "runs/{out} --eval-freq 25000 --eval-episodes 20 --checkpoint-freq 25000 --vec-env dummy "
    "--torch-threads 1 --no-progress --resume"
)
#: The tuned PPO on the calibrated belief (its final runs, on the search's own copy of best.yml
#: under runs/) and the same on belief+spread (the committed copy: the same hyperparameters).
SPREAD = (
    Arm(
        "calibrated",
        "studies/ppo_tuned_all/trials.json",
        _PPO.format(obs="calibrated", hp="runs", steps=200000, out="ppo_tuned_all"),
    ),
    Arm(
        "belief+spread",
        "studies/ppo_spread_all/trials.json",
        _PPO.format(obs="belief+spread", hp="studies", steps=100000, out="ppo_spread_all"),
    ),
)
EVERY = 25000  # [pushes] between the evaluations of both arms (--eval-freq)


def curve_table(arms: tuple[Arm, ...], docs: list[list[dict[str, Any]]]) -> str:
    """Validation error per training seed at each evaluation both arms made, and the seeds'
    mean, the lower mean at each evaluation in bold."""
    n = min(len(r["evaluation_errors_m"]) for runs in docs for r in runs)
    seeds = sorted({r["seed"] for runs in docs for r in runs})
    means = [[mean(r["evaluation_errors_m"][k] for r in runs) for k in range(n)] for runs in docs]
    lowest = [min(column) for column in zip(*means, strict=True)]
    body = []
    for arm, runs, m in zip(arms, docs, means, strict=True):
        by_seed = {r["seed"]: r["evaluation_errors_m"] for r in runs}
        for s in seeds:
            body.append([f"`{arm.observation}`", s, *(f"{e:.3f}" for e in by_seed[s][:n])])
        cells = [bold(f"{v:.3f}", v == low) for v, low in zip(m, lowest, strict=True)]
        body.append([f"`{arm.observation}`", "mean", *cells])
    head = ["observation", "training seed", *(f"{EVERY * (k + 1):,}" for k in range(n))]
    commands = "; ".join(f"`{a.command}`" for a in arms)
    intro = wrap(
        f"{commands}. Mean final error [m] of the learned policy on the validation seeds "
        "10000-10019 (20 episodes, --randomize all) after each number of training pushes, the "
        f"first {n} evaluations of each run; seeds {', '.join(map(str, seeds))}."
    )
    return intro + "\n\n" + table(head, body)


def spread_section(r: Results) -> str:
    """The calibrated belief against belief+spread, the tuned PPO recipe (:data:`SPREAD`)."""
    return curve_table(SPREAD, [r.source(a.trials) for a in SPREAD])
