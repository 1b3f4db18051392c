# SAC for the batched model world (train.py --physics model --n-envs 64 --observation
# calibrated): the tuned SAC of the pymunk search (studies/sac_search_calibrated_all: learning
# rate, batch, gamma, tau, entropy, net), sixteen new transitions per gradient step (64 envs x
# 1 step, 4 gradient steps: 125,000 gradient steps in 2,000,000 pushes, five times the search's
# 100,000-push runs; at its four per step SAC would spend hours a seed on the 2 cores) and a
# replay buffer of 1,000,000 pushes.
# The model world's env reward (reward_mode "shaped": a final-error term at the episode's end)
# stands for the search's reward_final wrapper, which wraps one pymunk env.
SensorlessPush-v0:
  n_timesteps: 2000000
  policy: MlpPolicy
  n_envs: 64
  env_kwargs:
    max_episode_steps: 60  # see ppo.yml
  learning_rate: 7.838821177219166e-05
  buffer_size: 1000000
  learning_starts: 10000
  batch_size: 512
  gamma: 0.9837944585746417
  tau: 0.015431008390966805
  train_freq: 1
  gradient_steps: 4
  ent_coef: auto_0.01
  policy_kwargs:
    net_arch: [64, 64]
