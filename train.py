"""Train a Stable-Baselines3 agent on SensorlessPush-v0 (a thin shim over ``agents.training``).

    python train.py --algo {ppo,sac,dqn} --timesteps N [--n-envs K] [--seed S]
        [--shape box [triangle z_shape]] [--path s_curve] [--observation belief|true]
        [--start-xy M] [--start-theta DEG] [--out DIR] [--resume RUN_OR_ZIP]

``python train.py --help`` lists every option. Ctrl-C saves the model before exiting. Without
the ``rl`` extra (torch, stable-baselines3) it says so in one line and exits 2.
"""

from __future__ import annotations

import sys

from sensorless_push.commands._common import MissingExtra, extra_of


def main() -> int:
    """Run ``agents.training.main``; a missing extra is one line and exit code 2."""
    try:
        from agents.training import main as train

        return int(train() or 0)
    except ModuleNotFoundError as exc:
        extra = extra_of(exc)
        if extra is None:
            raise
        print(MissingExtra("train.py", extra), file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
