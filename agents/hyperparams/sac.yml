# SAC for SensorlessPush-v0 (continuous contact). rl-baselines3-zoo format (see ppo.yml).
# Smoke-tested only: no full SAC run was made (133-306 steps/s here, see docs/learned.md).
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
