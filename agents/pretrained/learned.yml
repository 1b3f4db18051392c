# Shipped agent 'learned': best_model.zip of a train.py run; see 'command'.
algo: dqn
env_id: SensorlessPushTasks-v0
env_kwargs:
  action_type: discrete
  n_actions: 64
  path: s_curve
  observation: belief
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
  observation: belief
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
  wall_s: 814.5
  sessions:
  - steps: 200000
    wall_s: 814.5
    steps_per_s: 245.5
    interrupted: false
command: python train.py --algo dqn --timesteps 200000 --start-xy 0.1 --start-theta
  10 --out runs/dqn_box_rs --no-progress
shipped_model: best_model.zip
evaluations:
- timesteps: 0
  wall_s: 0.5
  task: box
  policy: analytic
  final_error_m: 0.79351
  mean_lateral_error_m: 0.1933
  pushes: 23.4
- timesteps: 20000
  wall_s: 100.2
  task: box
  policy: learned
  final_error_m: 0.65408
  mean_lateral_error_m: 0.27012
  pushes: 35.0
- timesteps: 40000
  wall_s: 219.1
  task: box
  policy: learned
  final_error_m: 0.72038
  mean_lateral_error_m: 0.59667
  pushes: 300.0
- timesteps: 60000
  wall_s: 323.4
  task: box
  policy: learned
  final_error_m: 0.91915
  mean_lateral_error_m: 0.16959
  pushes: 300.0
- timesteps: 80000
  wall_s: 411.5
  task: box
  policy: learned
  final_error_m: 1.25496
  mean_lateral_error_m: 0.17331
  pushes: 297.3
- timesteps: 100000
  wall_s: 461.4
  task: box
  policy: learned
  final_error_m: 0.39137
  mean_lateral_error_m: 0.14849
  pushes: 55.7
- timesteps: 120000
  wall_s: 522.2
  task: box
  policy: learned
  final_error_m: 2.54658
  mean_lateral_error_m: 0.16898
  pushes: 88.2
- timesteps: 140000
  wall_s: 606.3
  task: box
  policy: learned
  final_error_m: 0.28669
  mean_lateral_error_m: 0.11025
  pushes: 29.5
- timesteps: 160000
  wall_s: 678.1
  task: box
  policy: learned
  final_error_m: 0.29863
  mean_lateral_error_m: 0.10599
  pushes: 33.7
- timesteps: 180000
  wall_s: 751.8
  task: box
  policy: learned
  final_error_m: 0.48082
  mean_lateral_error_m: 0.13328
  pushes: 32.2
- timesteps: 200000
  wall_s: 814.4
  task: box
  policy: learned
  final_error_m: 0.26957
  mean_lateral_error_m: 0.07672
  pushes: 32.6
shipped_timesteps: 200000
