# PPO for SensorlessPush-v0 (continuous contact: a in [-1, 1] -> perimeter fraction (a + 1) / 2).
# Not tuned: with these values 150k pushes reached 0.95 m final error on the default task
# (DQN: 0.29 m after 120k), see docs/learned.md.
# rl-baselines3-zoo format: `python -m rl_zoo3.train --algo ppo --env SensorlessPush-v0
# --gym-packages push_env -conf agents/hyperparams/ppo.yml` reads the same entry as train.py.
SensorlessPush-v0:
  n_timesteps: 300000
  policy: MlpPolicy
  n_envs: 2
  env_kwargs:
    # Training episodes stop after 60 pushes (a good policy needs ~23, a bad one runs to the
    # env's max_pushes=300), so that bad early episodes do not dominate the samples. The
    # env's max_pushes stays 300, so the pushes/max_pushes observation is the evaluation one.
    max_episode_steps: 60
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.0003
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [64, 64]
