# PPO for the batched model world with the path reward (push_env.step_terms.reward_terms,
# mode "path": the change of the lateral error plus the lateral error integrated over the
# progress, and the final error at the end), ppo_model.yml otherwise. The weight prices the area between the path and the object's
# track: at 1 /m a 0.1 m detour held over the 4 m S-curve costs a tenth of its 4 m of progress.
# At 5 /m the first pushes (0.6 m off the path) cost more than their progress, and three seeds
# learned to stand still within 500,000 pushes (studies/ppo_model_true/README.md).
SensorlessPush-v0:
  n_timesteps: 20000000
  policy: MlpPolicy
  n_envs: 256
  env_kwargs:
    # as ppo.yml: training episodes stop after 60 pushes (a good policy needs ~23)
    max_episode_steps: 60
    reward_mode: path
    lateral_weight: 1.0
  n_steps: 16
  batch_size: 1024
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 0.0003
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [64, 64]
