# Best of 10 search trials: trial 8, mean final error 0.6008 m over training seeds 100
# at the last 2 evaluations (their mean) of 200704 steps (evaluation episodes: the training callback's seeds, 10000 on).
# Searched: learning_rate, gamma, gae_lambda, n_steps, batch_size, n_epochs, clip_range, ent_coef, policy_kwargs, env_kwargs.
# n_timesteps is the base YAML's. Train with
# python train.py --algo ppo --hyperparams runs/ppo_search_calibrated_all/best.yml
SensorlessPush-v0:
  n_timesteps: 300000
  policy: MlpPolicy
  n_envs: 2
  env_kwargs:
    lateral_weight: 0.1
    max_episode_steps: 60
  n_steps: 512
  batch_size: 64
  n_epochs: 19
  gamma: 0.9169913380488827
  gae_lambda: 0.8989969551787846
  learning_rate: 0.0002883906161101794
  clip_range: 0.31132432057705983
  ent_coef: 1.552507036362893e-08
  policy_kwargs:
    log_std_init: -1.0
    net_arch:
    - 128
    - 128
