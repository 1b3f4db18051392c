# Shipped agent 'learned-spread': the median of 3 training seeds (best_model.zip of train.py runs); see 'command'.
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
  information: spread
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
      risk_weight: 0.0
      end_risk_weight: 0.0
      risk_level: 0.9
      end_worlds: 0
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
      slide_rotation_exponent: 1.0
    calibration: '5'
    digest: 482a6079d7c0d87a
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
seed: 512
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
  wall_s: 2335.2
  sessions:
  - steps: 20000768
    wall_s: 2335.2
    steps_per_s: 8565.1
    interrupted: false
command: python train.py --algo ppo --hyperparams agents/hyperparams/ppo_model.yml
  --physics model --n-envs 256 --observation belief+spread --randomize all --timesteps
  20000000 --seed 512 --out runs/ppo_model_spread_all/seed512 --resume --eval-freq
  500000 --checkpoint-freq 1000000 --no-progress
shipped_model: best_model.zip
evaluations:
- timesteps: 0
  wall_s: 4.0
  task: box
  policy: robust
  final_error_m: 0.0261
  mean_lateral_error_m: 0.03499
  pushes: 45.0
- timesteps: 500224
  wall_s: 55.1
  task: box
  policy: learned
  final_error_m: 1.18173
  mean_lateral_error_m: 0.24614
  pushes: 29.0
- timesteps: 1000192
  wall_s: 128.9
  task: box
  policy: learned
  final_error_m: 0.57533
  mean_lateral_error_m: 0.15593
  pushes: 29.0
- timesteps: 1500160
  wall_s: 211.2
  task: box
  policy: learned
  final_error_m: 0.11859
  mean_lateral_error_m: 0.16487
  pushes: 35.0
- timesteps: 2000128
  wall_s: 267.0
  task: box
  policy: learned
  final_error_m: 0.06899
  mean_lateral_error_m: 0.10907
  pushes: 38.0
- timesteps: 2500096
  wall_s: 325.2
  task: box
  policy: learned
  final_error_m: 0.5465
  mean_lateral_error_m: 0.27418
  pushes: 34.0
- timesteps: 3000064
  wall_s: 385.3
  task: box
  policy: learned
  final_error_m: 0.03864
  mean_lateral_error_m: 0.10544
  pushes: 37.0
- timesteps: 3500032
  wall_s: 444.1
  task: box
  policy: learned
  final_error_m: 0.08662
  mean_lateral_error_m: 0.10802
  pushes: 36.0
- timesteps: 4000000
  wall_s: 507.3
  task: box
  policy: learned
  final_error_m: 0.06293
  mean_lateral_error_m: 0.1261
  pushes: 37.0
- timesteps: 4500224
  wall_s: 568.0
  task: box
  policy: learned
  final_error_m: 0.06935
  mean_lateral_error_m: 0.11767
  pushes: 35.0
- timesteps: 5000192
  wall_s: 625.5
  task: box
  policy: learned
  final_error_m: 0.18552
  mean_lateral_error_m: 0.12048
  pushes: 32.0
- timesteps: 5500160
  wall_s: 697.2
  task: box
  policy: learned
  final_error_m: 0.06191
  mean_lateral_error_m: 0.12409
  pushes: 35.0
- timesteps: 6000128
  wall_s: 764.5
  task: box
  policy: learned
  final_error_m: 0.07364
  mean_lateral_error_m: 0.13192
  pushes: 34.0
- timesteps: 6500096
  wall_s: 834.4
  task: box
  policy: learned
  final_error_m: 0.08814
  mean_lateral_error_m: 0.14126
  pushes: 35.0
- timesteps: 7000064
  wall_s: 891.8
  task: box
  policy: learned
  final_error_m: 0.05917
  mean_lateral_error_m: 0.12284
  pushes: 32.0
- timesteps: 7500032
  wall_s: 953.8
  task: box
  policy: learned
  final_error_m: 0.05936
  mean_lateral_error_m: 0.13257
  pushes: 34.0
- timesteps: 8000000
  wall_s: 1015.5
  task: box
  policy: learned
  final_error_m: 0.07534
  mean_lateral_error_m: 0.1269
  pushes: 34.0
- timesteps: 8500224
  wall_s: 1076.9
  task: box
  policy: learned
  final_error_m: 0.21657
  mean_lateral_error_m: 0.15305
  pushes: 52.0
- timesteps: 9000192
  wall_s: 1134.8
  task: box
  policy: learned
  final_error_m: 0.10546
  mean_lateral_error_m: 0.10038
  pushes: 37.0
- timesteps: 9500160
  wall_s: 1189.5
  task: box
  policy: learned
  final_error_m: 0.05185
  mean_lateral_error_m: 0.09425
  pushes: 37.0
- timesteps: 10000128
  wall_s: 1243.3
  task: box
  policy: learned
  final_error_m: 0.06975
  mean_lateral_error_m: 0.09573
  pushes: 39.0
- timesteps: 10500096
  wall_s: 1292.3
  task: box
  policy: learned
  final_error_m: 0.07607
  mean_lateral_error_m: 0.10139
  pushes: 38.0
- timesteps: 11000064
  wall_s: 1343.2
  task: box
  policy: learned
  final_error_m: 0.06829
  mean_lateral_error_m: 0.09753
  pushes: 39.0
- timesteps: 11500032
  wall_s: 1399.7
  task: box
  policy: learned
  final_error_m: 0.06724
  mean_lateral_error_m: 0.09403
  pushes: 41.0
- timesteps: 12000000
  wall_s: 1457.8
  task: box
  policy: learned
  final_error_m: 0.04671
  mean_lateral_error_m: 0.08423
  pushes: 41.0
- timesteps: 12500224
  wall_s: 1512.0
  task: box
  policy: learned
  final_error_m: 0.07908
  mean_lateral_error_m: 0.08842
  pushes: 40.0
- timesteps: 13000192
  wall_s: 1566.6
  task: box
  policy: learned
  final_error_m: 0.05433
  mean_lateral_error_m: 0.08421
  pushes: 43.0
- timesteps: 13500160
  wall_s: 1619.3
  task: box
  policy: learned
  final_error_m: 0.05667
  mean_lateral_error_m: 0.0842
  pushes: 42.0
- timesteps: 14000128
  wall_s: 1679.9
  task: box
  policy: learned
  final_error_m: 0.04612
  mean_lateral_error_m: 0.08119
  pushes: 42.0
- timesteps: 14500096
  wall_s: 1736.7
  task: box
  policy: learned
  final_error_m: 0.05368
  mean_lateral_error_m: 0.08403
  pushes: 42.0
- timesteps: 15000064
  wall_s: 1788.5
  task: box
  policy: learned
  final_error_m: 0.05645
  mean_lateral_error_m: 0.08315
  pushes: 43.0
- timesteps: 15500032
  wall_s: 1842.7
  task: box
  policy: learned
  final_error_m: 0.07628
  mean_lateral_error_m: 0.08616
  pushes: 45.0
- timesteps: 16000000
  wall_s: 1897.1
  task: box
  policy: learned
  final_error_m: 0.04719
  mean_lateral_error_m: 0.08333
  pushes: 41.0
- timesteps: 16500224
  wall_s: 1953.5
  task: box
  policy: learned
  final_error_m: 0.05254
  mean_lateral_error_m: 0.08173
  pushes: 41.0
- timesteps: 17000192
  wall_s: 2007.1
  task: box
  policy: learned
  final_error_m: 0.07297
  mean_lateral_error_m: 0.08386
  pushes: 42.0
- timesteps: 17500160
  wall_s: 2062.8
  task: box
  policy: learned
  final_error_m: 0.10384
  mean_lateral_error_m: 0.09564
  pushes: 41.0
- timesteps: 18000128
  wall_s: 2117.8
  task: box
  policy: learned
  final_error_m: 0.05062
  mean_lateral_error_m: 0.08088
  pushes: 42.0
- timesteps: 18500096
  wall_s: 2171.7
  task: box
  policy: learned
  final_error_m: 0.04558
  mean_lateral_error_m: 0.07495
  pushes: 43.0
- timesteps: 19000064
  wall_s: 2222.9
  task: box
  policy: learned
  final_error_m: 0.07468
  mean_lateral_error_m: 0.08357
  pushes: 43.0
- timesteps: 19500032
  wall_s: 2276.5
  task: box
  policy: learned
  final_error_m: 0.05278
  mean_lateral_error_m: 0.07746
  pushes: 42.0
- timesteps: 20000000
  wall_s: 2334.8
  task: box
  policy: learned
  final_error_m: 0.06947
  mean_lateral_error_m: 0.07768
  pushes: 44.0
shipped_timesteps: 3000064
median_seed: 512
seeds:
- seed: 0
  model: learned_spread_seed0.zip
  score_final_error_m: 0.03146
  score_timesteps: 14500096
  training_pushes: 20002048
  wall_s: 2015.3
  sessions: 1
- seed: 256
  model: learned_spread_seed256.zip
  score_final_error_m: 0.04999
  score_timesteps: 13000192
  training_pushes: 20000768
  wall_s: 3070.0
  sessions: 1
- seed: 512
  model: learned_spread_seed512.zip
  score_final_error_m: 0.03864
  score_timesteps: 3000064
  training_pushes: 20000768
  wall_s: 2335.2
  sessions: 1
compute:
  training_pushes: 60003584
  wall_s: 7420.5
