# PPO for the hybrid robust+residual in the batched model world (train.py --physics model
# --residual robust-plan): ppo_residual.yml's recipe with a model-world rollout. What it keeps:
# - zero_init_action: the policy's mean starts at exactly zero, i.e. at the planner, bit for bit
#   (train.py then evaluates the untrained model too: the planner is a model-selection candidate);
# - log_std_init -2: exploration std e^-2 = 0.14 of the residual's bounds;
# - learning rate 5e-5: Adam moves the zero-initialized mean by about the learning rate per
#   gradient step whatever the signal (studies/residual_diagnosis);
# - 100 training pushes per episode (robust takes 40-56 under --randomize all);
# - the final error priced at 30 per metre when an episode ends (ppo_residual.yml's
#   --reward-final 30, here the env's own final_weight: the model world has no reward wrapper).
# What the model world changes: 16 envs x 64 steps is a rollout of 1,024 pushes (ppo_residual.yml:
# 2 x 512), a minibatch of 256 keeps four gradient steps an epoch. A decision of the planner
# costs the same batched or not (its particles' lookups are one numpy call either way,
# benchmarks/bench_hybrid.py), so the envs are few: rollouts stay short and updates frequent.
# Not tuned beyond that: one setting, chosen before the run.
SensorlessPush-v0:
  n_timesteps: 1000000
  policy: MlpPolicy
  n_envs: 16
  env_kwargs:
    max_episode_steps: 100
    final_weight: 30.0
  zero_init_action: true
  n_steps: 64
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.00005
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -2.0
