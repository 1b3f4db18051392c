# PPO for the batched model world with the path reward (push_env.step_terms.reward_terms,
# mode "path": the lateral error integrated over the progress, plus the final error at the
# end), ppo_model.yml otherwise. The weight prices the area between the path and the object's
# track: at 5 /m a 0.1 m detour held over the 4 m S-curve costs half of its 4 m of progress.
SensorlessPush-v0:
  n_timesteps: 20000000
  policy: MlpPolicy
  n_envs: 256
  env_kwargs:
    # as ppo.yml: training episodes stop after 60 pushes (a good policy needs ~23)
    max_episode_steps: 60
    reward_mode: path
    lateral_weight: 5.0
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
