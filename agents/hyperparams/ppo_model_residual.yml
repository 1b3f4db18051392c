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
# What changes, after a first run of this recipe with gamma 0.99, 1,024-push rollouts and
# ppo_residual.yml's bounds left the planner within 25,000 pushes on the validation seeds
# (0.052-0.066 m against robust-plan's 0.022, its mean contact residual drifting to -0.05):
# - gamma 1: the env's shaping (path progress and lateral error, potential-based) telescopes to
#   the episode's end state only when undiscounted; discounted, it pays for progress early and
#   biases the residual away from the final error it is there to cut;
# - 16 envs x 128 steps, a rollout of 2,048 pushes (about 30 episodes), minibatches of 512:
#   an episode's return is mostly the world's draw, so fewer, larger updates;
# - train with --residual-contact 0.02 --residual-stroke 0.1 (ppo_residual.yml's runs: 0.05 and
#   0.25): a contact 1.4 cm off robust's cost it three times its error, so the bounds are those
#   of a correction. A decision of the planner costs the same batched or not (its particles'
#   lookups are one numpy call either way, benchmarks/bench_hybrid.py): the envs are few.
# Not tuned beyond that.
SensorlessPush-v0:
  n_timesteps: 1000000
  policy: MlpPolicy
  n_envs: 16
  env_kwargs:
    max_episode_steps: 100
    final_weight: 30.0
  zero_init_action: true
  n_steps: 128
  batch_size: 512
  n_epochs: 10
  gamma: 1.0
  gae_lambda: 0.95
  learning_rate: 0.00005
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -2.0
