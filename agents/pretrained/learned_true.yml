# Shipped agent 'learned-true': best_model.zip of a train.py run; see 'command'.
algo: dqn
env_id: SensorlessPushTasks-v0
env_kwargs:
  action_type: discrete
  n_actions: 64
  path: s_curve
  observation: 'true'
  max_episode_steps: 60
  shapes:
  - box
  start_xy: 0.1
  start_theta: 0.17453292519943295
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
  action_type: discrete
  n_actions: 64
  lateral_weight: 1.0
  unreachable_penalty: 0.5
  goal_tolerance: null
  lookahead:
  - 0.0
  - 0.25
  - 0.5
  - 1.0
  - 2.0
  randomize: {}
tasks:
  shapes:
  - box
  start_xy: 0.1
  start_theta: 0.17453292519943295
hyperparams:
  n_timesteps: 120000
  policy: MlpPolicy
  n_envs: 2
  env_kwargs:
    action_type: discrete
    n_actions: 64
    max_episode_steps: 60
  learning_rate: 0.0005
  buffer_size: 100000
  learning_starts: 2000
  batch_size: 128
  gamma: 0.98
  train_freq: 2
  gradient_steps: 1
  target_update_interval: 1000
  exploration_fraction: 0.3
  exploration_final_eps: 0.02
  policy_kwargs:
    net_arch:
    - 128
    - 128
seed: 0
timesteps: 200000
n_envs: 2
vec_env: subproc
versions:
  python: 3.11.7
  torch: 2.13.0+cpu
  stable_baselines3: 2.9.2
  gymnasium: 1.4.0
  sensorless_push: 0.1.0
training:
  num_timesteps: 200000
  wall_s: 598.4
  sessions:
  - steps: 200000
    wall_s: 598.4
    steps_per_s: 334.2
    interrupted: false
command: python train.py --algo dqn --timesteps 200000 --observation true --start-xy
  0.1 --start-theta 10 --out runs/dqn_box_true_rs --no-progress
shipped_model: best_model.zip
evaluations:
- timesteps: 0
  wall_s: 0.4
  task: box
  policy: analytic
  final_error_m: 0.04445
  mean_lateral_error_m: 0.01327
  pushes: 22.8
- timesteps: 20000
  wall_s: 76.0
  task: box
  policy: learned
  final_error_m: 0.083
  mean_lateral_error_m: 0.0577
  pushes: 25.3
- timesteps: 40000
  wall_s: 163.9
  task: box
  policy: learned
  final_error_m: 0.61516
  mean_lateral_error_m: 0.04255
  pushes: 300.0
- timesteps: 60000
  wall_s: 234.9
  task: box
  policy: learned
  final_error_m: 0.26942
  mean_lateral_error_m: 0.03438
  pushes: 298.2
- timesteps: 80000
  wall_s: 286.7
  task: box
  policy: learned
  final_error_m: 0.08171
  mean_lateral_error_m: 0.02038
  pushes: 50.0
- timesteps: 100000
  wall_s: 356.6
  task: box
  policy: learned
  final_error_m: 0.05875
  mean_lateral_error_m: 0.02285
  pushes: 27.4
- timesteps: 120000
  wall_s: 406.9
  task: box
  policy: learned
  final_error_m: 0.06824
  mean_lateral_error_m: 0.01757
  pushes: 26.8
- timesteps: 140000
  wall_s: 462.6
  task: box
  policy: learned
  final_error_m: 0.0503
  mean_lateral_error_m: 0.01152
  pushes: 23.7
- timesteps: 160000
  wall_s: 511.8
  task: box
  policy: learned
  final_error_m: 0.04909
  mean_lateral_error_m: 0.0206
  pushes: 26.3
- timesteps: 180000
  wall_s: 555.5
  task: box
  policy: learned
  final_error_m: 0.0384
  mean_lateral_error_m: 0.00748
  pushes: 22.8
- timesteps: 200000
  wall_s: 598.3
  task: box
  policy: learned
  final_error_m: 0.04079
  mean_lateral_error_m: 0.00763
  pushes: 22.7
shipped_timesteps: 180000
