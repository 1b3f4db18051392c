# Best of 6 search trials: trial 5, mean final error 0.9761 m over training seeds 100
# at the last 2 evaluations (their mean) of 100000 steps (evaluation episodes: the training callback's seeds, 10000 on).
# Searched: learning_rate, gamma, tau, batch_size, train_freq, ent_coef, policy_kwargs, env_kwargs, reward_final.
# n_timesteps is the base YAML's. Train with
# python train.py --algo sac --hyperparams runs/sac_search_calibrated_all/best.yml
SensorlessPush-v0:
  n_timesteps: 100000
  policy: MlpPolicy
  n_envs: 2
  env_kwargs:
    lateral_weight: 0.1
    max_episode_steps: 60
  learning_rate: 7.838821177219166e-05
  buffer_size: 100000
  learning_starts: 2000
  batch_size: 512
  gamma: 0.9837944585746417
  tau: 0.015431008390966805
  train_freq: 2
  gradient_steps: 1
  policy_kwargs:
    net_arch:
    - 64
    - 64
  ent_coef: auto_0.01
  reward_final: 10
