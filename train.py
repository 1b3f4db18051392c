"""Train a Stable-Baselines3 agent on SensorlessPush-v0 (a thin shim over ``agents.training``).

    python train.py --algo {ppo,sac,dqn} --timesteps N [--n-envs K] [--seed S]
        [--shape box [triangle z_shape]] [--path s_curve] [--observation belief|true]
        [--start-xy M] [--start-theta DEG] [--randomize PRESET_OR_JSON] [--out DIR]
        [--resume RUN_OR_ZIP]

    python train.py --seeds 0,1,2 [--grid KEY=V1,V2] [--backend local|ray] ...   (one run per
        seed and grid point: ``experiments.trials``, Ray Tune trials with --backend ray)
    python train.py --search [RANGES.yml] --trials N [--seeds 0] [--backend local|ray] ...
        (a seeded Optuna/Tune search over hyperparameter ranges: docs/sweeps.md)

``python train.py --help`` lists every option, the trial options included. Ctrl-C saves the
model before exiting.
"""

from __future__ import annotations

import sys

from agents.training import build_parser, main


def print_help() -> None:
    """train.py's options, then the trial options that ``experiments.trials`` parses."""
    from experiments.trials import add_trial_options

    p = build_parser()
    add_trial_options(
        p.add_argument_group(
            "trials",
            "several runs (one per training seed, grid point or search trial) with the options "
            "above, as experiments.trials units or Ray Tune trials; each run's folder is "
            "OUT/<name>, OUT/trials.json lists them",
        )
    )
    p.print_help()


def _main(argv: list[str]) -> int:
    """Several training seeds (``--seeds 0,1,2 [--backend ray]``) or a hyperparameter search
    (``--search``) run as trials; else one run."""
    if "-h" in argv or "--help" in argv:
        print_help()
        return 0
    trial_flags = ("--seeds", "--search")
    if any(a in trial_flags or a.startswith(tuple(f + "=" for f in trial_flags)) for a in argv):
        from experiments.trials import main as trials

        return trials(argv)
    return main(argv)


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
