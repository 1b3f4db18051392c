# Shipped agent 'learned-multi': best_model.zip of a train.py run; see 'command'.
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
  wall_s: 891.5
  sessions:
  - steps: 300000
    wall_s: 891.5
    steps_per_s: 336.5
    interrupted: false
command: python train.py --algo dqn --timesteps 300000 --shape box triangle z_shape
  --start-xy 0.1 --start-theta 10 --out runs/dqn_multi_rs --no-progress
shipped_model: best_model.zip
evaluations:
- timesteps: 0
  wall_s: 0.4
  task: box
  policy: analytic
  final_error_m: 0.79351
  mean_lateral_error_m: 0.1933
  pushes: 23.4
- timesteps: 0
  wall_s: 0.9
  task: triangle
  policy: analytic
  final_error_m: 1.86318
  mean_lateral_error_m: 0.30604
  pushes: 23.6
- timesteps: 0
  wall_s: 1.5
  task: z_shape
  policy: analytic
  final_error_m: 1.39692
  mean_lateral_error_m: 0.34975
  pushes: 27.3
- timesteps: 20000
  wall_s: 71.7
  task: box
  policy: learned
  final_error_m: 1.36484
  mean_lateral_error_m: 0.39879
  pushes: 38.8
- timesteps: 20000
  wall_s: 74.3
  task: triangle
  policy: learned
  final_error_m: 1.05997
  mean_lateral_error_m: 0.37187
  pushes: 259.1
- timesteps: 20000
  wall_s: 76.0
  task: z_shape
  policy: learned
  final_error_m: 1.82805
  mean_lateral_error_m: 0.36441
  pushes: 153.3
- timesteps: 40000
  wall_s: 126.1
  task: box
  policy: learned
  final_error_m: 0.59813
  mean_lateral_error_m: 0.18614
  pushes: 44.4
- timesteps: 40000
  wall_s: 127.0
  task: triangle
  policy: learned
  final_error_m: 1.50868
  mean_lateral_error_m: 0.42896
  pushes: 88.3
- timesteps: 40000
  wall_s: 128.1
  task: z_shape
  policy: learned
  final_error_m: 0.82116
  mean_lateral_error_m: 0.23325
  pushes: 61.5
- timesteps: 60000
  wall_s: 182.8
  task: box
  policy: learned
  final_error_m: 0.51818
  mean_lateral_error_m: 0.15831
  pushes: 80.5
- timesteps: 60000
  wall_s: 184.9
  task: triangle
  policy: learned
  final_error_m: 1.59259
  mean_lateral_error_m: 0.56272
  pushes: 272.2
- timesteps: 60000
  wall_s: 186.0
  task: z_shape
  policy: learned
  final_error_m: 1.75554
  mean_lateral_error_m: 0.57604
  pushes: 66.7
- timesteps: 80000
  wall_s: 239.1
  task: box
  policy: learned
  final_error_m: 0.28357
  mean_lateral_error_m: 0.11033
  pushes: 42.2
- timesteps: 80000
  wall_s: 240.6
  task: triangle
  policy: learned
  final_error_m: 0.58843
  mean_lateral_error_m: 0.18112
  pushes: 77.8
- timesteps: 80000
  wall_s: 242.7
  task: z_shape
  policy: learned
  final_error_m: 1.68962
  mean_lateral_error_m: 0.27824
  pushes: 196.0
- timesteps: 100000
  wall_s: 289.4
  task: box
  policy: learned
  final_error_m: 0.27613
  mean_lateral_error_m: 0.12094
  pushes: 31.6
- timesteps: 100000
  wall_s: 291.9
  task: triangle
  policy: learned
  final_error_m: 0.58348
  mean_lateral_error_m: 0.25471
  pushes: 139.6
- timesteps: 100000
  wall_s: 294.9
  task: z_shape
  policy: learned
  final_error_m: 2.02543
  mean_lateral_error_m: 0.47424
  pushes: 267.5
- timesteps: 120000
  wall_s: 342.7
  task: box
  policy: learned
  final_error_m: 0.20442
  mean_lateral_error_m: 0.07995
  pushes: 30.1
- timesteps: 120000
  wall_s: 345.0
  task: triangle
  policy: learned
  final_error_m: 0.99367
  mean_lateral_error_m: 0.45532
  pushes: 209.2
- timesteps: 120000
  wall_s: 347.9
  task: z_shape
  policy: learned
  final_error_m: 2.1696
  mean_lateral_error_m: 0.54233
  pushes: 287.8
- timesteps: 140000
  wall_s: 395.1
  task: box
  policy: learned
  final_error_m: 0.13105
  mean_lateral_error_m: 0.09159
  pushes: 31.6
- timesteps: 140000
  wall_s: 397.4
  task: triangle
  policy: learned
  final_error_m: 1.11759
  mean_lateral_error_m: 0.21044
  pushes: 173.1
- timesteps: 140000
  wall_s: 399.1
  task: z_shape
  policy: learned
  final_error_m: 1.34548
  mean_lateral_error_m: 0.28016
  pushes: 217.0
- timesteps: 160000
  wall_s: 444.1
  task: box
  policy: learned
  final_error_m: 0.40968
  mean_lateral_error_m: 0.14094
  pushes: 41.5
- timesteps: 160000
  wall_s: 445.3
  task: triangle
  policy: learned
  final_error_m: 0.14385
  mean_lateral_error_m: 0.11706
  pushes: 63.5
- timesteps: 160000
  wall_s: 447.0
  task: z_shape
  policy: learned
  final_error_m: 1.44976
  mean_lateral_error_m: 0.20244
  pushes: 234.1
- timesteps: 180000
  wall_s: 502.1
  task: box
  policy: learned
  final_error_m: 0.24178
  mean_lateral_error_m: 0.08474
  pushes: 39.7
- timesteps: 180000
  wall_s: 503.8
  task: triangle
  policy: learned
  final_error_m: 1.06638
  mean_lateral_error_m: 0.26705
  pushes: 135.7
- timesteps: 180000
  wall_s: 506.3
  task: z_shape
  policy: learned
  final_error_m: 1.94941
  mean_lateral_error_m: 0.25836
  pushes: 299.4
- timesteps: 200000
  wall_s: 560.2
  task: box
  policy: learned
  final_error_m: 0.14713
  mean_lateral_error_m: 0.07471
  pushes: 31.3
- timesteps: 200000
  wall_s: 560.9
  task: triangle
  policy: learned
  final_error_m: 0.71363
  mean_lateral_error_m: 0.13307
  pushes: 40.0
- timesteps: 200000
  wall_s: 563.4
  task: z_shape
  policy: learned
  final_error_m: 1.08719
  mean_lateral_error_m: 0.25595
  pushes: 300.0
- timesteps: 220000
  wall_s: 622.0
  task: box
  policy: learned
  final_error_m: 0.33144
  mean_lateral_error_m: 0.11356
  pushes: 33.6
- timesteps: 220000
  wall_s: 623.0
  task: triangle
  policy: learned
  final_error_m: 0.18676
  mean_lateral_error_m: 0.10478
  pushes: 40.3
- timesteps: 220000
  wall_s: 625.6
  task: z_shape
  policy: learned
  final_error_m: 0.65772
  mean_lateral_error_m: 0.18127
  pushes: 296.1
- timesteps: 240000
  wall_s: 681.5
  task: box
  policy: learned
  final_error_m: 0.20109
  mean_lateral_error_m: 0.09207
  pushes: 31.4
- timesteps: 240000
  wall_s: 682.3
  task: triangle
  policy: learned
  final_error_m: 0.21775
  mean_lateral_error_m: 0.10182
  pushes: 41.0
- timesteps: 240000
  wall_s: 683.0
  task: z_shape
  policy: learned
  final_error_m: 1.1782
  mean_lateral_error_m: 0.1476
  pushes: 45.6
- timesteps: 260000
  wall_s: 745.0
  task: box
  policy: learned
  final_error_m: 0.13271
  mean_lateral_error_m: 0.08775
  pushes: 30.9
- timesteps: 260000
  wall_s: 745.9
  task: triangle
  policy: learned
  final_error_m: 0.12895
  mean_lateral_error_m: 0.06463
  pushes: 36.5
- timesteps: 260000
  wall_s: 747.0
  task: z_shape
  policy: learned
  final_error_m: 1.1905
  mean_lateral_error_m: 0.32128
  pushes: 49.9
- timesteps: 280000
  wall_s: 819.5
  task: box
  policy: learned
  final_error_m: 1.07155
  mean_lateral_error_m: 0.53413
  pushes: 166.3
- timesteps: 280000
  wall_s: 820.4
  task: triangle
  policy: learned
  final_error_m: 0.38958
  mean_lateral_error_m: 0.10637
  pushes: 34.3
- timesteps: 280000
  wall_s: 821.6
  task: z_shape
  policy: learned
  final_error_m: 1.01343
  mean_lateral_error_m: 0.12825
  pushes: 58.7
- timesteps: 300000
  wall_s: 889.4
  task: box
  policy: learned
  final_error_m: 0.24129
  mean_lateral_error_m: 0.11278
  pushes: 35.8
- timesteps: 300000
  wall_s: 890.5
  task: triangle
  policy: learned
  final_error_m: 0.18499
  mean_lateral_error_m: 0.07453
  pushes: 41.3
- timesteps: 300000
  wall_s: 891.4
  task: z_shape
  policy: learned
  final_error_m: 0.95671
  mean_lateral_error_m: 0.23698
  pushes: 43.0
shipped_timesteps: 220000
