"""Train a Stable-Baselines3 agent on SensorlessPush-v0 (a thin shim over ``agents.training``).

    python train.py --algo {ppo,sac,dqn} --timesteps N [--n-envs K] [--seed S]
        [--shape box [triangle z_shape]] [--path s_curve] [--observation belief|true]
        [--start-xy M] [--start-theta DEG] [--out DIR] [--resume RUN_OR_ZIP]

``python train.py --help`` lists every option. Ctrl-C saves the model before exiting.
"""

from __future__ import annotations

import sys

from agents.training import main

if __name__ == "__main__":
    sys.exit(main())
