# PPO for the hybrid robust+residual: ppo.yml with the changes that keep early
# training near the planner (studies/residual_diagnosis/README.md says why):
# - zero_init_action: the policy's mean starts at exactly zero, i.e. at the planner, bit for bit
#   (train.py then evaluates the untrained model too: the planner is a model-selection candidate);
# - log_std_init -2: exploration std e^-2 = 0.14 of the residual's bounds (ppo.yml's 1.0 is the
#   whole bound: the first residual runs explored pushes up to 5 % of the perimeter away);
# - 100 training pushes per episode (robust takes 40-56 under --randomize all; the final-error
#   term of --reward-final is charged at the time limit too);
# - 512 steps per env per update (2 envs: 1024), so an 8192-push chunk is 8 updates, not 4;
# - learning rate 5e-5 (ppo.yml: 3e-4): Adam moves the zero-initialized mean by about the
#   learning rate per gradient step whatever the signal, and every residual run drifted off the
#   planner within 2048 pushes. Chosen from five 8192-push pilots (studies/residual_diagnosis):
#   on 30 validation episodes, IQM 0.038 m against robust's 0.039 (3e-4: 0.060).
# Not tuned beyond that: one setting, chosen before the run (there was no time for a search).
SensorlessPush-v0:
  n_timesteps: 300000
  policy: MlpPolicy
  n_envs: 2
  env_kwargs:
    max_episode_steps: 100
  zero_init_action: true
  n_steps: 512
  batch_size: 128
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.00005
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -2.0
