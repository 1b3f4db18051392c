# Shipped agent 'learned-calibrated': the median of 3 training seeds (best_model.zip of train.py runs); see 'command'.
algo: dqn
env_id: SensorlessPushPlanner-v0
env_kwargs:
  action_type: discrete
  n_actions: 64
  path: s_curve
  observation: belief
  max_episode_steps: 60
  information: belief
  planner:
    name: robust
    settings:
      n_particles: 64
      n_contacts: 200
      lookahead_steps: 0.5
      orientation_weight: 30.0
      lateral_weight: 1.0
      n_end_contacts: 24
      n_end_lengths: 18
      accept_error: 0.01
      end_margin: 0.01
      process_noise:
      - 0.0
      - 0.0
      seed: 0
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
    calibration: '5'
    digest: 57ab5be8f8ad7f7b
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
  physics: pymunk
  solver_iterations: 5
tasks:
  shapes:
  - box
  start_xy: 0.0
  start_theta: 0.0
hyperparams:
  n_timesteps: 200000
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
planner_probe: 3757a574e59f1ca2
seed: 2
timesteps: 200000
n_envs: 2
vec_env: dummy
versions:
  python: 3.11.7
  torch: 2.13.0+cpu
  stable_baselines3: 2.9.2
  gymnasium: 1.4.0
  sensorless_push: 0.1.0
training:
  num_timesteps: 200000
  wall_s: 1757.2
  sessions:
  - steps: 200000
    wall_s: 1757.2
    steps_per_s: 113.8
    interrupted: false
command: python train.py --algo dqn --observation calibrated --timesteps 200000 --eval-freq
  10000 --eval-episodes 20 --checkpoint-freq 10000 --vec-env dummy --torch-threads
  1 --no-progress --resume --seed 2 --out runs/dqn_calibrated/seed2
shipped_model: best_model.zip
evaluations:
- timesteps: 0
  wall_s: 22.6
  task: box
  policy: robust
  final_error_m: 0.0286
  mean_lateral_error_m: 0.03031
  pushes: 42.0
- timesteps: 10000
  wall_s: 78.8
  task: box
  policy: learned
  final_error_m: 0.25508
  mean_lateral_error_m: 0.28508
  pushes: 300.0
- timesteps: 20000
  wall_s: 152.2
  task: box
  policy: learned
  final_error_m: 0.1291
  mean_lateral_error_m: 0.09292
  pushes: 28.0
- timesteps: 30000
  wall_s: 269.4
  task: box
  policy: learned
  final_error_m: 0.32464
  mean_lateral_error_m: 0.09915
  pushes: 300.0
- timesteps: 40000
  wall_s: 377.9
  task: box
  policy: learned
  final_error_m: 0.29037
  mean_lateral_error_m: 0.06956
  pushes: 300.0
- timesteps: 50000
  wall_s: 488.6
  task: box
  policy: learned
  final_error_m: 0.94632
  mean_lateral_error_m: 0.30115
  pushes: 300.0
- timesteps: 60000
  wall_s: 563.8
  task: box
  policy: learned
  final_error_m: 0.13367
  mean_lateral_error_m: 0.07009
  pushes: 34.0
- timesteps: 70000
  wall_s: 653.8
  task: box
  policy: learned
  final_error_m: 0.05674
  mean_lateral_error_m: 0.04211
  pushes: 30.0
- timesteps: 80000
  wall_s: 726.3
  task: box
  policy: learned
  final_error_m: 0.11578
  mean_lateral_error_m: 0.06516
  pushes: 32.0
- timesteps: 90000
  wall_s: 810.8
  task: box
  policy: learned
  final_error_m: 0.08964
  mean_lateral_error_m: 0.07353
  pushes: 33.0
- timesteps: 100000
  wall_s: 889.8
  task: box
  policy: learned
  final_error_m: 0.07822
  mean_lateral_error_m: 0.03774
  pushes: 28.0
- timesteps: 110000
  wall_s: 967.9
  task: box
  policy: learned
  final_error_m: 0.05344
  mean_lateral_error_m: 0.05594
  pushes: 27.0
- timesteps: 120000
  wall_s: 1060.8
  task: box
  policy: learned
  final_error_m: 0.21031
  mean_lateral_error_m: 0.06973
  pushes: 26.0
- timesteps: 130000
  wall_s: 1150.2
  task: box
  policy: learned
  final_error_m: 0.24203
  mean_lateral_error_m: 0.0781
  pushes: 27.0
- timesteps: 140000
  wall_s: 1251.3
  task: box
  policy: learned
  final_error_m: 0.21203
  mean_lateral_error_m: 0.07376
  pushes: 28.0
- timesteps: 150000
  wall_s: 1329.6
  task: box
  policy: learned
  final_error_m: 0.0876
  mean_lateral_error_m: 0.05694
  pushes: 32.0
- timesteps: 160000
  wall_s: 1413.5
  task: box
  policy: learned
  final_error_m: 0.16912
  mean_lateral_error_m: 0.05874
  pushes: 32.0
- timesteps: 170000
  wall_s: 1494.7
  task: box
  policy: learned
  final_error_m: 0.08452
  mean_lateral_error_m: 0.04491
  pushes: 29.0
- timesteps: 180000
  wall_s: 1572.9
  task: box
  policy: learned
  final_error_m: 0.21115
  mean_lateral_error_m: 0.08415
  pushes: 26.0
- timesteps: 190000
  wall_s: 1665.9
  task: box
  policy: learned
  final_error_m: 0.08774
  mean_lateral_error_m: 0.03981
  pushes: 26.0
- timesteps: 200000
  wall_s: 1757.1
  task: box
  policy: learned
  final_error_m: 0.18399
  mean_lateral_error_m: 0.04916
  pushes: 25.0
shipped_timesteps: 110000
median_seed: 2
seeds:
- seed: 0
  model: learned_calibrated_seed0.zip
  score_final_error_m: 0.0674
  score_timesteps: 160000
  training_pushes: 200000
  wall_s: 1784.9
  sessions: 1
- seed: 1
  model: learned_calibrated_seed1.zip
  score_final_error_m: 0.03434
  score_timesteps: 130000
  training_pushes: 200000
  wall_s: 1792.3
  sessions: 1
- seed: 2
  model: learned_calibrated_seed2.zip
  score_final_error_m: 0.05344
  score_timesteps: 110000
  training_pushes: 200000
  wall_s: 1757.2
  sessions: 1
compute:
  training_pushes: 600000
  wall_s: 5334.4
