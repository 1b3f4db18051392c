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
policy_kwargs: {choice: [{net_arch: [64, 64]}, {net_arch: [128, 128]}, {net_arch: [256, 256]}]}
