# DQN for SensorlessPush-v0 on the discrete contact: action k pushes at perimeter fraction
# (k + 0.5) / n_actions. rl-baselines3-zoo format (see ppo.yml). The shipped agents
# (agents/pretrained/*.yml) were trained with these values; see docs/learned.md.
SensorlessPush-v0:
  n_timesteps: 200000
  policy: MlpPolicy
  n_envs: 2
  env_kwargs:
    action_type: discrete
    n_actions: 64
    max_episode_steps: 60  # see ppo.yml
  learning_rate: 0.0005
  buffer_size: 100000
  learning_starts: 2000
  batch_size: 128
  gamma: 0.98
  train_freq: 2
  gradient_steps: 1
  target_update_interval: 1000
  exploration_fraction: 0.3
  exploration_final_eps: 0.02
  policy_kwargs:
    net_arch: [128, 128]
