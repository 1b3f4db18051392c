"""One validation episode (seed 10000, the first of the search's validation seeds) of a search
trial's final SAC model: its pushes, mean actions, and where the box and the belief end.

python studies/sac_search_calibrated_all/probe.py RUN
(RUN: runs/sac_search_calibrated_all/trial00K_seed100)
"""

import sys

import gymnasium as gym
import numpy as np
import torch
import yaml
from stable_baselines3 import SAC

from agents.training import eval_tasks

torch.set_num_threads(1)
run = sys.argv[1]
config = yaml.safe_load(open(f"{run}/config.yml"))
(task,) = eval_tasks(config)
env = gym.make(task.env_id, **task.env_kwargs)
model = SAC.load(f"{run}/model.zip", device="cpu")
obs, info = env.reset(seed=10000)
actions = []
for _ in range(300):
    a, _ = model.predict(obs, deterministic=True)
    actions.append(np.asarray(a).ravel())
    obs, _, terminated, truncated, info = env.step(a)
    if terminated or truncated:
        break
actions = np.array(actions)
print(
    f"{run}: {len(actions)} pushes, terminated {terminated}; mean action (contact, length) "
    f"{actions.mean(0).round(2)}; final error {info['final_error']:.2f} m, true progress "
    f"{info['progress']:.2f} m; true CoM {np.round(info['true_pose'][:2], 2)}, believed "
    f"{np.round(info['belief_pose'][:2], 2)}"
)
