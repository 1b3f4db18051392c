# Shipped agent 'learned-multi-true': best_model.zip of a train.py run; see 'command'.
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
  - triangle
  - z_shape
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
  - triangle
  - z_shape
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
timesteps: 300000
n_envs: 2
vec_env: subproc
versions:
  python: 3.11.7
  torch: 2.13.0+cpu
  stable_baselines3: 2.9.2
  gymnasium: 1.4.0
  sensorless_push: 0.1.0
training:
  num_timesteps: 300000
  wall_s: 1083.8
  sessions:
  - steps: 300000
    wall_s: 1083.8
    steps_per_s: 276.8
    interrupted: false
command: python train.py --algo dqn --timesteps 300000 --shape box triangle z_shape
  --observation true --start-xy 0.1 --start-theta 10 --out runs/dqn_multi_true_rs
  --no-progress
shipped_model: best_model.zip
evaluations:
- timesteps: 0
  wall_s: 0.3
  task: box
  policy: analytic
  final_error_m: 0.04445
  mean_lateral_error_m: 0.01327
  pushes: 22.8
- timesteps: 0
  wall_s: 0.8
  task: triangle
  policy: analytic
  final_error_m: 0.04457
  mean_lateral_error_m: 0.02223
  pushes: 23.4
- timesteps: 0
  wall_s: 1.7
  task: z_shape
  policy: analytic
  final_error_m: 0.03423
  mean_lateral_error_m: 0.04644
  pushes: 24.9
- timesteps: 20000
  wall_s: 63.6
  task: box
  policy: learned
  final_error_m: 0.06134
  mean_lateral_error_m: 0.06533
  pushes: 26.8
- timesteps: 20000
  wall_s: 64.1
  task: triangle
  policy: learned
  final_error_m: 0.13962
  mean_lateral_error_m: 0.0767
  pushes: 24.5
- timesteps: 20000
  wall_s: 69.7
  task: z_shape
  policy: learned
  final_error_m: 2.0749
  mean_lateral_error_m: 0.04651
  pushes: 300.0
- timesteps: 40000
  wall_s: 137.7
  task: box
  policy: learned
  final_error_m: 0.05484
  mean_lateral_error_m: 0.0496
  pushes: 44.6
- timesteps: 40000
  wall_s: 138.6
  task: triangle
  policy: learned
  final_error_m: 0.06483
  mean_lateral_error_m: 0.05666
  pushes: 40.6
- timesteps: 40000
  wall_s: 139.8
  task: z_shape
  policy: learned
  final_error_m: 0.05592
  mean_lateral_error_m: 0.05372
  pushes: 55.5
- timesteps: 60000
  wall_s: 217.0
  task: box
  policy: learned
  final_error_m: 0.87017
  mean_lateral_error_m: 0.04794
  pushes: 300.0
- timesteps: 60000
  wall_s: 224.0
  task: triangle
  policy: learned
  final_error_m: 0.56082
  mean_lateral_error_m: 0.04581
  pushes: 300.0
- timesteps: 60000
  wall_s: 231.4
  task: z_shape
  policy: learned
  final_error_m: 0.37387
  mean_lateral_error_m: 0.05016
  pushes: 300.0
- timesteps: 80000
  wall_s: 337.4
  task: box
  policy: learned
  final_error_m: 1.14699
  mean_lateral_error_m: 0.04342
  pushes: 300.0
- timesteps: 80000
  wall_s: 342.8
  task: triangle
  policy: learned
  final_error_m: 1.55342
  mean_lateral_error_m: 0.0281
  pushes: 300.0
- timesteps: 80000
  wall_s: 348.8
  task: z_shape
  policy: learned
  final_error_m: 0.34907
  mean_lateral_error_m: 0.0335
  pushes: 300.0
- timesteps: 100000
  wall_s: 409.8
  task: box
  policy: learned
  final_error_m: 2.74349
  mean_lateral_error_m: 0.04241
  pushes: 300.0
- timesteps: 100000
  wall_s: 415.9
  task: triangle
  policy: learned
  final_error_m: 1.20997
  mean_lateral_error_m: 0.0282
  pushes: 294.8
- timesteps: 100000
  wall_s: 421.9
  task: z_shape
  policy: learned
  final_error_m: 0.12066
  mean_lateral_error_m: 0.02932
  pushes: 269.8
- timesteps: 120000
  wall_s: 477.8
  task: box
  policy: learned
  final_error_m: 0.38161
  mean_lateral_error_m: 0.03002
  pushes: 300.0
- timesteps: 120000
  wall_s: 481.6
  task: triangle
  policy: learned
  final_error_m: 0.07528
  mean_lateral_error_m: 0.03206
  pushes: 205.4
- timesteps: 120000
  wall_s: 485.4
  task: z_shape
  policy: learned
  final_error_m: 0.16801
  mean_lateral_error_m: 0.02651
  pushes: 170.6
- timesteps: 140000
  wall_s: 544.1
  task: box
  policy: learned
  final_error_m: 0.08565
  mean_lateral_error_m: 0.02307
  pushes: 28.4
- timesteps: 140000
  wall_s: 544.8
  task: triangle
  policy: learned
  final_error_m: 0.03555
  mean_lateral_error_m: 0.02183
  pushes: 28.4
- timesteps: 140000
  wall_s: 545.4
  task: z_shape
  policy: learned
  final_error_m: 0.04905
  mean_lateral_error_m: 0.02223
  pushes: 28.7
- timesteps: 160000
  wall_s: 599.4
  task: box
  policy: learned
  final_error_m: 0.0454
  mean_lateral_error_m: 0.0197
  pushes: 24.0
- timesteps: 160000
  wall_s: 599.9
  task: triangle
  policy: learned
  final_error_m: 0.0508
  mean_lateral_error_m: 0.01223
  pushes: 24.1
- timesteps: 160000
  wall_s: 600.7
  task: z_shape
  policy: learned
  final_error_m: 0.04361
  mean_lateral_error_m: 0.01885
  pushes: 30.9
- timesteps: 180000
  wall_s: 656.7
  task: box
  policy: learned
  final_error_m: 0.04403
  mean_lateral_error_m: 0.01384
  pushes: 23.8
- timesteps: 180000
  wall_s: 657.2
  task: triangle
  policy: learned
  final_error_m: 0.03415
  mean_lateral_error_m: 0.01015
  pushes: 23.4
- timesteps: 180000
  wall_s: 657.6
  task: z_shape
  policy: learned
  final_error_m: 0.0448
  mean_lateral_error_m: 0.01263
  pushes: 24.2
- timesteps: 200000
  wall_s: 719.8
  task: box
  policy: learned
  final_error_m: 0.04049
  mean_lateral_error_m: 0.01164
  pushes: 23.2
- timesteps: 200000
  wall_s: 720.3
  task: triangle
  policy: learned
  final_error_m: 0.04703
  mean_lateral_error_m: 0.00848
  pushes: 23.3
- timesteps: 200000
  wall_s: 720.9
  task: z_shape
  policy: learned
  final_error_m: 0.05375
  mean_lateral_error_m: 0.01885
  pushes: 32.2
- timesteps: 220000
  wall_s: 787.6
  task: box
  policy: learned
  final_error_m: 0.04123
  mean_lateral_error_m: 0.00901
  pushes: 22.8
- timesteps: 220000
  wall_s: 788.1
  task: triangle
  policy: learned
  final_error_m: 0.04051
  mean_lateral_error_m: 0.01067
  pushes: 23.7
- timesteps: 220000
  wall_s: 788.6
  task: z_shape
  policy: learned
  final_error_m: 0.04209
  mean_lateral_error_m: 0.00909
  pushes: 24.3
- timesteps: 240000
  wall_s: 860.9
  task: box
  policy: learned
  final_error_m: 0.03628
  mean_lateral_error_m: 0.00801
  pushes: 22.9
- timesteps: 240000
  wall_s: 861.4
  task: triangle
  policy: learned
  final_error_m: 0.05685
  mean_lateral_error_m: 0.01252
  pushes: 23.4
- timesteps: 240000
  wall_s: 862.0
  task: z_shape
  policy: learned
  final_error_m: 0.05209
  mean_lateral_error_m: 0.00931
  pushes: 23.9
- timesteps: 260000
  wall_s: 923.1
  task: box
  policy: learned
  final_error_m: 0.02902
  mean_lateral_error_m: 0.00713
  pushes: 23.0
- timesteps: 260000
  wall_s: 923.5
  task: triangle
  policy: learned
  final_error_m: 0.05207
  mean_lateral_error_m: 0.0112
  pushes: 23.7
- timesteps: 260000
  wall_s: 924.0
  task: z_shape
  policy: learned
  final_error_m: 0.04019
  mean_lateral_error_m: 0.01001
  pushes: 26.2
- timesteps: 280000
  wall_s: 984.8
  task: box
  policy: learned
  final_error_m: 0.02652
  mean_lateral_error_m: 0.00825
  pushes: 23.0
- timesteps: 280000
  wall_s: 985.5
  task: triangle
  policy: learned
  final_error_m: 0.04323
  mean_lateral_error_m: 0.01021
  pushes: 23.4
- timesteps: 280000
  wall_s: 986.2
  task: z_shape
  policy: learned
  final_error_m: 0.0402
  mean_lateral_error_m: 0.0087
  pushes: 24.7
- timesteps: 300000
  wall_s: 1082.6
  task: box
  policy: learned
  final_error_m: 0.04266
  mean_lateral_error_m: 0.00874
  pushes: 22.9
- timesteps: 300000
  wall_s: 1083.1
  task: triangle
  policy: learned
  final_error_m: 0.02865
  mean_lateral_error_m: 0.00967
  pushes: 23.8
- timesteps: 300000
  wall_s: 1083.7
  task: z_shape
  policy: learned
  final_error_m: 0.03174
  mean_lateral_error_m: 0.00794
  pushes: 29.4
shipped_timesteps: 300000
