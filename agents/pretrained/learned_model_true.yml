# Shipped agent 'learned-model-true': the median of 3 training seeds (best_model.zip of train.py runs); see 'command'.
algo: ppo
env_id: SensorlessPush-v0
env_kwargs:
  path: s_curve
  observation: 'true'
  max_episode_steps: 60
  physics: model
  shape: box
task:
  shape: box
  path: s_curve
  step_size: 0.18
  floor_friction: 0.35
  contact_friction: 0.35
  mass: 5.0
  max_pushes: 300
  start_noise:
  - 0.01
  - 0.017453292519943295
  observation: 'true'
  belief_model: paper
  transit: teleport
  safety_margin: 0.1
  push_length_action: false
  action_type: continuous
  n_actions: 64
  n_push_lengths: 1
  lateral_weight: 1.0
  reward_mode: shaped
  final_weight: 1.0
  unreachable_penalty: 0.5
  goal_tolerance: null
  lookahead:
  - 0.0
  - 0.25
  - 0.5
  - 1.0
  - 2.0
  randomize: {}
  physics: pymunk
  solver_iterations: 5
tasks:
  shapes:
  - box
  start_xy: 0.0
  start_theta: 0.0
hyperparams:
  n_timesteps: 20000000
  policy: MlpPolicy
  n_envs: 256
  env_kwargs:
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
    net_arch:
    - 64
    - 64
seed: 1
timesteps: 5000000
n_envs: 256
vec_env: subproc
versions:
  python: 3.11.7
  torch: 2.13.0+cpu
  stable_baselines3: 2.9.2
  gymnasium: 1.4.0
  sensorless_push: 0.1.0
training:
  num_timesteps: 5001216
  wall_s: 977.8
  sessions:
  - steps: 5001216
    wall_s: 977.8
    steps_per_s: 5114.8
    interrupted: false
command: python train.py --algo ppo --hyperparams agents/hyperparams/ppo_model.yml
  --physics model --n-envs 256 --observation true --timesteps 5000000 --seed 1 --out
  runs/ppo_model_true/seed1 --eval-freq 250000 --checkpoint-freq 500000 --no-progress
shipped_model: best_model.zip
evaluations:
- timesteps: 0
  wall_s: 3.3
  task: box
  policy: analytic
  final_error_m: 0.01518
  mean_lateral_error_m: 0.01988
  pushes: 23.0
- timesteps: 250112
  wall_s: 94.3
  task: box
  policy: learned
  final_error_m: 0.24558
  mean_lateral_error_m: 0.12613
  pushes: 27.3
- timesteps: 500224
  wall_s: 143.9
  task: box
  policy: learned
  final_error_m: 0.05723
  mean_lateral_error_m: 0.10259
  pushes: 25.0
- timesteps: 750080
  wall_s: 181.1
  task: box
  policy: learned
  final_error_m: 0.063
  mean_lateral_error_m: 0.0816
  pushes: 24.7
- timesteps: 1000192
  wall_s: 217.3
  task: box
  policy: learned
  final_error_m: 0.06679
  mean_lateral_error_m: 0.07921
  pushes: 24.0
- timesteps: 1250048
  wall_s: 249.7
  task: box
  policy: learned
  final_error_m: 0.04267
  mean_lateral_error_m: 0.07868
  pushes: 24.3
- timesteps: 1500160
  wall_s: 295.7
  task: box
  policy: learned
  final_error_m: 0.04348
  mean_lateral_error_m: 0.06535
  pushes: 24.2
- timesteps: 1750016
  wall_s: 402.0
  task: box
  policy: learned
  final_error_m: 0.04324
  mean_lateral_error_m: 0.05361
  pushes: 24.0
- timesteps: 2000128
  wall_s: 451.2
  task: box
  policy: learned
  final_error_m: 0.0378
  mean_lateral_error_m: 0.04172
  pushes: 24.5
- timesteps: 2250240
  wall_s: 485.5
  task: box
  policy: learned
  final_error_m: 0.04114
  mean_lateral_error_m: 0.04806
  pushes: 24.6
- timesteps: 2500096
  wall_s: 547.7
  task: box
  policy: learned
  final_error_m: 0.01331
  mean_lateral_error_m: 0.03799
  pushes: 25.0
- timesteps: 2750208
  wall_s: 588.1
  task: box
  policy: learned
  final_error_m: 0.0068
  mean_lateral_error_m: 0.02987
  pushes: 25.0
- timesteps: 3000064
  wall_s: 620.1
  task: box
  policy: learned
  final_error_m: 0.00711
  mean_lateral_error_m: 0.02568
  pushes: 25.0
- timesteps: 3250176
  wall_s: 648.2
  task: box
  policy: learned
  final_error_m: 0.00372
  mean_lateral_error_m: 0.02618
  pushes: 25.0
- timesteps: 3500032
  wall_s: 692.3
  task: box
  policy: learned
  final_error_m: 0.00399
  mean_lateral_error_m: 0.03535
  pushes: 25.0
- timesteps: 3750144
  wall_s: 764.4
  task: box
  policy: learned
  final_error_m: 0.00752
  mean_lateral_error_m: 0.02929
  pushes: 25.0
- timesteps: 4000000
  wall_s: 826.2
  task: box
  policy: learned
  final_error_m: 0.01161
  mean_lateral_error_m: 0.02829
  pushes: 25.0
- timesteps: 4250112
  wall_s: 892.4
  task: box
  policy: learned
  final_error_m: 0.0038
  mean_lateral_error_m: 0.02376
  pushes: 25.0
- timesteps: 4500224
  wall_s: 926.9
  task: box
  policy: learned
  final_error_m: 0.0022
  mean_lateral_error_m: 0.025
  pushes: 25.0
- timesteps: 4750080
  wall_s: 957.7
  task: box
  policy: learned
  final_error_m: 0.03433
  mean_lateral_error_m: 0.04934
  pushes: 25.0
- timesteps: 5000192
  wall_s: 977.3
  task: box
  policy: learned
  final_error_m: 0.01172
  mean_lateral_error_m: 0.03276
  pushes: 25.3
shipped_timesteps: 4500224
median_seed: 1
seeds:
- seed: 0
  model: learned_model_true_seed0.zip
  score_final_error_m: 0.00135
  score_timesteps: 3000064
  training_pushes: 5001216
  wall_s: 519.6
  sessions: 1
- seed: 1
  model: learned_model_true_seed1.zip
  score_final_error_m: 0.0022
  score_timesteps: 4500224
  training_pushes: 5001216
  wall_s: 977.8
  sessions: 1
- seed: 2
  model: learned_model_true_seed2.zip
  score_final_error_m: 0.00311
  score_timesteps: 3500032
  training_pushes: 5001216
  wall_s: 491.4
  sessions: 1
compute:
  training_pushes: 15003648
  wall_s: 1988.8
