# DQN for the batched model world (train.py --physics model --n-envs 64 --observation
# calibrated) on a discrete contact and stroke (dqn_strokes.yml's 64 contacts x 4 strokes, the
# final approach needs a short push), with the tuned DQN of the pymunk search
# (studies/dqn_tuned_all: learning rate, batch, gamma, exploration) and its replay ratio kept at
# eight new transitions per gradient step (64 envs x 1 step, 8 gradient steps); a replay
# buffer of 1,000,000 pushes, the target network updated every 4,096 pushes.
SensorlessPush-v0:
  n_timesteps: 2000000
  policy: MlpPolicy
  n_envs: 64
  env_kwargs:
    action_type: discrete
    n_actions: 64
    n_push_lengths: 4
    max_episode_steps: 60  # see ppo.yml
  learning_rate: 0.00034700009621741243
  buffer_size: 1000000
  learning_starts: 10000
  batch_size: 256
  gamma: 0.9319223338757302
  train_freq: 1
  gradient_steps: 8
  target_update_interval: 4096
  exploration_fraction: 0.3858206320569363
  exploration_final_eps: 0.007620771444858443
  policy_kwargs:
    net_arch: [128, 128]
