# SAC for SensorlessPush-v0 (continuous contact). rl-baselines3-zoo format (see ppo.yml).
# The base of the SAC search (keys not searched keep these values): its pick is
# studies/sac_search_calibrated_all/best.yml, trained in studies/sac_tuned_all.
SensorlessPush-v0:
  n_timesteps: 100000
  policy: MlpPolicy
  n_envs: 2
  env_kwargs:
    max_episode_steps: 60  # see ppo.yml
  learning_rate: 0.0003
  buffer_size: 100000
  learning_starts: 2000
  batch_size: 256
  gamma: 0.98
  tau: 0.01
  train_freq: 2
  gradient_steps: 1
  policy_kwargs:
    net_arch: [128, 128]
