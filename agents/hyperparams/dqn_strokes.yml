# DQN for SensorlessPush-v0 on a discrete contact and stroke: action k pushes at perimeter
# fraction (k // 4 + 0.5) / n_actions with a stroke of (k % 4 + 1) / 4 steps (the push-length
# action that robust uses, as a discrete choice). dqn.yml otherwise, unchanged (not re-tuned for
# the 4x larger action space); see docs/learned.md.
SensorlessPush-v0:
  n_timesteps: 200000
  policy: MlpPolicy
  n_envs: 2
  env_kwargs:
    action_type: discrete
    n_actions: 64
    n_push_lengths: 4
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
