# Search ranges for PPO on SensorlessPush-v0 (python train.py --algo ppo --search --trials N
# --seeds 0; see docs/sweeps.md and dqn.yml for the format). The other hyperparameters are
# those of ../ppo.yml. batch_size must divide n_steps * n_envs (2048 with ../ppo.yml).
learning_rate: {loguniform: [1.0e-5, 1.0e-3]}
gamma: {uniform: [0.9, 0.999]}
gae_lambda: {uniform: [0.8, 0.99]}
n_steps: {choice: [256, 512, 1024]}
batch_size: {choice: [64, 128, 256]}
n_epochs: {int: [3, 20]}
clip_range: {uniform: [0.1, 0.4]}
ent_coef: {loguniform: [1.0e-8, 1.0e-2]}
# log_std_init: the exploration std starts at e^x of the action's half-range. ppo.yml's 0 (std 1,
# the whole range) on the calibrated belief with the push-length action makes PPO learn to stand
# still: its random pushes wander off the path, whose lateral term it pays every push, so it
# shortens every push to the 1 mm minimum (3.2-3.5 m from the goal, of 3.6, after 150,000-200,000
# pushes in the four trials of the first search, stopped). Pilots (training seed 100, ppo.yml
# otherwise; studies/ppo_pilots_calibrated_all): log_std_init -1 reached 0.88 m on the
# validation seeds at 75,000 pushes (0.62 m at 100,000); with 0 and --reward-final 10 or 30
# (which charges standing still) PPO wandered 6-21 m away at 20,000-60,000.
policy_kwargs:
  choice:
    - {net_arch: [64, 64], log_std_init: -0.5}
    - {net_arch: [64, 64], log_std_init: -1.0}
    - {net_arch: [64, 64], log_std_init: -2.0}
    - {net_arch: [128, 128], log_std_init: -0.5}
    - {net_arch: [128, 128], log_std_init: -1.0}
    - {net_arch: [128, 128], log_std_init: -2.0}
# env_kwargs (the training env's keywords; ../ppo.yml's max_episode_steps kept): the env's
# lateral_weight, the per-push charge for the CoM's distance from the path. In the first search
# with log_std_init -1, trial 0 reached 0.55 m at 100,000 pushes and then stood still again
# (3.48 m at 150,000 and 200,000): a small exploration std only delays standing still, because
# every push pays the lateral term and a 1 mm push keeps it small. A smaller weight makes
# progress worth more than the lateral risk. The evaluations score the final error, whatever the
# training reward.
env_kwargs:
  choice:
    - {max_episode_steps: 60, lateral_weight: 1.0}
    - {max_episode_steps: 60, lateral_weight: 0.3}
    - {max_episode_steps: 60, lateral_weight: 0.1}
