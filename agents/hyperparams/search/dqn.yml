# Search ranges for DQN on SensorlessPush-v0 (python train.py --algo dqn --search --trials N
# --seeds 0; see docs/sweeps.md). One range per hyperparameter: uniform / loguniform [low, high],
# int / logint [low, high] (inclusive), or choice [values]. The other hyperparameters are those
# of ../dqn.yml (or of --hyperparams), and -params may fix any key not searched here.
learning_rate: {loguniform: [1.0e-5, 1.0e-3]}
gamma: {uniform: [0.9, 0.999]}
batch_size: {choice: [32, 64, 128, 256]}
target_update_interval: {logint: [250, 5000]}
exploration_fraction: {uniform: [0.05, 0.5]}
exploration_final_eps: {loguniform: [0.005, 0.1]}
train_freq: {choice: [1, 2, 4]}
policy_kwargs: {choice: [{net_arch: [64, 64]}, {net_arch: [128, 128]}, {net_arch: [256, 256]}]}
