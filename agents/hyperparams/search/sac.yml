# Search ranges for SAC on SensorlessPush-v0 (python train.py --algo sac --search --trials N
# --seeds 0; see docs/sweeps.md and dqn.yml for the format). The other hyperparameters are
# those of ../sac.yml.
learning_rate: {loguniform: [1.0e-5, 1.0e-3]}
gamma: {uniform: [0.9, 0.999]}
tau: {loguniform: [0.001, 0.05]}
batch_size: {choice: [64, 128, 256, 512]}
train_freq: {choice: [1, 2, 4]}
# ent_coef: SAC's entropy weight, tuned online ("auto") from a start of 1 (SB3's default) or of
# the given value. A start of 1 weighs entropy against per-push rewards of a few centimetres, the
# regime in which PPO with a wide exploration std learned to stand still
# (studies/ppo_pilots_calibrated_all), so smaller starts are offered.
ent_coef: {choice: [auto, auto_0.1, auto_0.01]}
policy_kwargs: {choice: [{net_arch: [64, 64]}, {net_arch: [128, 128]}, {net_arch: [256, 256]}]}
# env_kwargs (the training env's keywords; ../sac.yml's max_episode_steps kept): the env's
# lateral_weight, the per-push charge for the CoM's distance from the path. PPO, with the same
# action and reward, learned to stand still (1 mm pushes) to keep that charge small; a smaller
# weight made it push (ppo.yml's ranges say more). The evaluations score the final error,
# whatever the training reward.
env_kwargs:
  choice:
    - {max_episode_steps: 60, lateral_weight: 1.0}
    - {max_episode_steps: 60, lateral_weight: 0.3}
    - {max_episode_steps: 60, lateral_weight: 0.1}
# reward_final (train.py's --reward-final, agents.wrappers.RewardWeights): charge the true final
# error [1/m] when a training episode ends. Every PPO trial that pushed ended on the calibrated
# belief's early termination 0.55-1.5 m short of the goal (studies/ppo_search_calibrated_all);
# this term charges that miss. One PPO pilot with 30 did worse
# (studies/ppo_pilots_calibrated_all), so 0 stays a choice.
reward_final: {choice: [0, 10, 30]}
