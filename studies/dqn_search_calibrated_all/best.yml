# Best of 24 search trials: trial 12, mean final error 0.0978 m over training seeds 100
# at the last 2 evaluations (their mean) of 80000 steps (evaluation episodes: the training callback's seeds, 10000 on).
# Searched: learning_rate, gamma, batch_size, target_update_interval, exploration_fraction, exploration_final_eps, train_freq, policy_kwargs.
# n_timesteps is the base YAML's. Train with
# python train.py --algo dqn --hyperparams runs/dqn_search_calibrated_all/best.yml
SensorlessPush-v0:
  n_timesteps: 200000
  policy: MlpPolicy
  n_envs: 2
  env_kwargs:
    action_type: discrete
    n_actions: 64
    max_episode_steps: 60
  learning_rate: 0.00034700009621741243
  buffer_size: 100000
  learning_starts: 2000
  batch_size: 256
  gamma: 0.9319223338757302
  train_freq: 4
  gradient_steps: 1
  target_update_interval: 416
  exploration_fraction: 0.3858206320569363
  exploration_final_eps: 0.007620771444858443
  policy_kwargs:
    net_arch:
    - 128
    - 128
