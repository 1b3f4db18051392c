# Shipped agent 'learned-model': the median of 3 training seeds (best_model.zip of train.py runs); see 'command'.
algo: ppo
env_id: SensorlessPushPlanner-v0
env_kwargs:
  path: s_curve
  observation: belief
  randomize:
    floor_friction:
    - 0.25
    - 0.45
    contact_friction:
    - 0.25
    - 0.45
    com_offset: 0.03
    push_angle_noise: 0.03490658503988659
    contact_noise: 0.01
    floor_patches:
    - 0.5
    - 0.3
  max_episode_steps: 60
  physics: model
  information: belief
  planner:
    name: robust
    settings:
      n_particles: 64
      n_contacts: 200
      lookahead_steps: 0.5
      orientation_weight: 80.0
      lateral_weight: 2.0
      n_end_contacts: 24
      n_end_lengths: 18
      accept_error: 0.015
      end_margin: 0.01
      process_noise:
      - 0.0
      - 0.0
      seed: 0
      end_statistic: median
    prior:
      com_offset: 0.03
      contact_friction:
      - 0.25
      - 0.45
      floor_friction:
      - 0.25
      - 0.45
      n_variants: 16
      design: r2
      nominal_share: 0.0
    calibration: '5'
    digest: d35d7e1b34e59e60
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
  observation: belief
  belief_model: tabulated
  transit: teleport
  safety_margin: 0.1
  push_length_action: true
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
  randomize:
    floor_friction:
    - 0.25
    - 0.45
    contact_friction:
    - 0.25
    - 0.45
    com_offset: 0.03
    push_angle_noise: 0.03490658503988659
    contact_noise: 0.01
    floor_patches:
    - 0.5
    - 0.3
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
planner_probe: 1b375489d569935d
seed: 0
timesteps: 20000000
n_envs: 256
vec_env: subproc
versions:
  python: 3.11.7
  torch: 2.13.0+cpu
  stable_baselines3: 2.9.2
  gymnasium: 1.4.0
  sensorless_push: 0.1.0
training:
  num_timesteps: 20000768
  wall_s: 3916.9
  sessions:
  - steps: 20000768
    wall_s: 3916.9
    steps_per_s: 5106.3
    interrupted: false
command: python train.py --algo ppo --hyperparams agents/hyperparams/ppo_model.yml
  --physics model --n-envs 256 --observation calibrated --randomize all --timesteps
  20000000 --seed 0 --out runs/ppo_model_calibrated_all/seed0 --resume --eval-freq
  500000 --checkpoint-freq 1000000 --no-progress
shipped_model: best_model.zip
evaluations:
- timesteps: 0
  wall_s: 7.4
  task: box
  policy: robust
  final_error_m: 0.0261
  mean_lateral_error_m: 0.03499
  pushes: 45.0
- timesteps: 500224
  wall_s: 47.6
  task: box
  policy: learned
  final_error_m: 1.16212
  mean_lateral_error_m: 0.21177
  pushes: 24.0
- timesteps: 1000192
  wall_s: 95.2
  task: box
  policy: learned
  final_error_m: 0.20146
  mean_lateral_error_m: 0.14968
  pushes: 37.0
- timesteps: 1500160
  wall_s: 152.5
  task: box
  policy: learned
  final_error_m: 0.24285
  mean_lateral_error_m: 0.13163
  pushes: 38.0
- timesteps: 2000128
  wall_s: 302.2
  task: box
  policy: learned
  final_error_m: 0.17703
  mean_lateral_error_m: 0.12614
  pushes: 57.0
- timesteps: 2500096
  wall_s: 510.6
  task: box
  policy: learned
  final_error_m: 0.04594
  mean_lateral_error_m: 0.13562
  pushes: 47.0
- timesteps: 3000064
  wall_s: 641.9
  task: box
  policy: learned
  final_error_m: 0.08275
  mean_lateral_error_m: 0.12508
  pushes: 43.0
- timesteps: 3500032
  wall_s: 739.7
  task: box
  policy: learned
  final_error_m: 0.07749
  mean_lateral_error_m: 0.16821
  pushes: 44.0
- timesteps: 4000000
  wall_s: 815.6
  task: box
  policy: learned
  final_error_m: 0.09408
  mean_lateral_error_m: 0.13145
  pushes: 37.0
- timesteps: 4500224
  wall_s: 909.7
  task: box
  policy: learned
  final_error_m: 0.17032
  mean_lateral_error_m: 0.14601
  pushes: 39.0
- timesteps: 5000192
  wall_s: 967.3
  task: box
  policy: learned
  final_error_m: 0.06047
  mean_lateral_error_m: 0.15837
  pushes: 35.0
- timesteps: 5500160
  wall_s: 1057.4
  task: box
  policy: learned
  final_error_m: 0.09913
  mean_lateral_error_m: 0.147
  pushes: 32.0
- timesteps: 6000128
  wall_s: 1149.3
  task: box
  policy: learned
  final_error_m: 0.07436
  mean_lateral_error_m: 0.11977
  pushes: 39.0
- timesteps: 6500096
  wall_s: 1323.6
  task: box
  policy: learned
  final_error_m: 0.24222
  mean_lateral_error_m: 0.16336
  pushes: 34.0
- timesteps: 7000064
  wall_s: 1456.2
  task: box
  policy: learned
  final_error_m: 0.06143
  mean_lateral_error_m: 0.12504
  pushes: 35.0
- timesteps: 7500032
  wall_s: 1640.9
  task: box
  policy: learned
  final_error_m: 0.09004
  mean_lateral_error_m: 0.14887
  pushes: 35.0
- timesteps: 8000000
  wall_s: 1844.4
  task: box
  policy: learned
  final_error_m: 0.08797
  mean_lateral_error_m: 0.12326
  pushes: 36.0
- timesteps: 8500224
  wall_s: 2023.2
  task: box
  policy: learned
  final_error_m: 0.26402
  mean_lateral_error_m: 0.23245
  pushes: 31.0
- timesteps: 9000192
  wall_s: 2151.4
  task: box
  policy: learned
  final_error_m: 0.10673
  mean_lateral_error_m: 0.1406
  pushes: 35.0
- timesteps: 9500160
  wall_s: 2238.5
  task: box
  policy: learned
  final_error_m: 0.08392
  mean_lateral_error_m: 0.1123
  pushes: 37.0
- timesteps: 10000128
  wall_s: 2319.3
  task: box
  policy: learned
  final_error_m: 0.08083
  mean_lateral_error_m: 0.13641
  pushes: 36.0
- timesteps: 10500096
  wall_s: 2356.3
  task: box
  policy: learned
  final_error_m: 0.25488
  mean_lateral_error_m: 0.17182
  pushes: 37.0
- timesteps: 11000064
  wall_s: 2395.9
  task: box
  policy: learned
  final_error_m: 0.19249
  mean_lateral_error_m: 0.17457
  pushes: 35.0
- timesteps: 11500032
  wall_s: 2449.0
  task: box
  policy: learned
  final_error_m: 0.09172
  mean_lateral_error_m: 0.14085
  pushes: 32.0
- timesteps: 12000000
  wall_s: 2529.6
  task: box
  policy: learned
  final_error_m: 0.12906
  mean_lateral_error_m: 0.1524
  pushes: 36.0
- timesteps: 12500224
  wall_s: 2598.2
  task: box
  policy: learned
  final_error_m: 0.42732
  mean_lateral_error_m: 0.21834
  pushes: 35.0
- timesteps: 13000192
  wall_s: 2681.9
  task: box
  policy: learned
  final_error_m: 0.28689
  mean_lateral_error_m: 0.18483
  pushes: 34.0
- timesteps: 13500160
  wall_s: 2751.2
  task: box
  policy: learned
  final_error_m: 0.05418
  mean_lateral_error_m: 0.12585
  pushes: 35.0
- timesteps: 14000128
  wall_s: 2814.3
  task: box
  policy: learned
  final_error_m: 0.1329
  mean_lateral_error_m: 0.15877
  pushes: 34.0
- timesteps: 14500096
  wall_s: 2916.9
  task: box
  policy: learned
  final_error_m: 0.13615
  mean_lateral_error_m: 0.16289
  pushes: 36.0
- timesteps: 15000064
  wall_s: 3003.3
  task: box
  policy: learned
  final_error_m: 0.11875
  mean_lateral_error_m: 0.15533
  pushes: 35.0
- timesteps: 15500032
  wall_s: 3142.9
  task: box
  policy: learned
  final_error_m: 0.12245
  mean_lateral_error_m: 0.17006
  pushes: 38.0
- timesteps: 16000000
  wall_s: 3271.4
  task: box
  policy: learned
  final_error_m: 0.04282
  mean_lateral_error_m: 0.1268
  pushes: 37.0
- timesteps: 16500224
  wall_s: 3396.2
  task: box
  policy: learned
  final_error_m: 0.05597
  mean_lateral_error_m: 0.12105
  pushes: 37.0
- timesteps: 17000192
  wall_s: 3482.4
  task: box
  policy: learned
  final_error_m: 0.06534
  mean_lateral_error_m: 0.12072
  pushes: 38.0
- timesteps: 17500160
  wall_s: 3561.5
  task: box
  policy: learned
  final_error_m: 0.06128
  mean_lateral_error_m: 0.12545
  pushes: 37.0
- timesteps: 18000128
  wall_s: 3650.9
  task: box
  policy: learned
  final_error_m: 0.29291
  mean_lateral_error_m: 0.16602
  pushes: 37.0
- timesteps: 18500096
  wall_s: 3735.4
  task: box
  policy: learned
  final_error_m: 0.04074
  mean_lateral_error_m: 0.12875
  pushes: 36.0
- timesteps: 19000064
  wall_s: 3820.5
  task: box
  policy: learned
  final_error_m: 0.06933
  mean_lateral_error_m: 0.13215
  pushes: 35.0
- timesteps: 19500032
  wall_s: 3879.6
  task: box
  policy: learned
  final_error_m: 0.09337
  mean_lateral_error_m: 0.13535
  pushes: 37.0
- timesteps: 20000000
  wall_s: 3916.7
  task: box
  policy: learned
  final_error_m: 0.04208
  mean_lateral_error_m: 0.13256
  pushes: 36.0
shipped_timesteps: 18500096
median_seed: 0
seeds:
- seed: 0
  model: learned_model_seed0.zip
  score_final_error_m: 0.04074
  score_timesteps: 18500096
  training_pushes: 20000768
  wall_s: 3916.9
  sessions: 1
- seed: 256
  model: learned_model_seed256.zip
  score_final_error_m: 0.04411
  score_timesteps: 5000192
  training_pushes: 20000768
  wall_s: 3850.7
  sessions: 1
- seed: 512
  model: learned_model_seed512.zip
  score_final_error_m: 0.03508
  score_timesteps: 14000128
  training_pushes: 20000768
  wall_s: 3454.3
  sessions: 1
compute:
  training_pushes: 60002304
  wall_s: 11221.9
