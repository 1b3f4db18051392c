# PPO for the batched model world (train.py --physics model --n-envs 256): ppo.yml with the
# rollout and minibatch sized for 256 envs stepped in one numpy call. 16 steps x 256 envs is a
# rollout of 4,096 pushes; a minibatch of 1,024 keeps four gradient steps an epoch. The other
# values are ppo.yml's (not tuned for the model world yet).
SensorlessPush-v0:
  n_timesteps: 20000000
  policy: MlpPolicy
  n_envs: 256
  env_kwargs:
    # as ppo.yml: training episodes stop after 60 pushes (a good policy needs ~23)
    max_episode_steps: 60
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
