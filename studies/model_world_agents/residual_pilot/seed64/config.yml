algo: ppo
env_id: SensorlessPushPlanner-v0
env_kwargs:
  final_weight: 30.0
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
  max_episode_steps: 100
  physics: model
  information: residual
  planner:
    name: robust-plan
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
      end_worlds: 8
    prior:
    - com_offset: 0.03
      contact_friction:
      - 0.25
      - 0.45
      floor_friction:
      - 0.25
      - 0.45
      n_variants: 8
      design: r2
      nominal_share: 0.0
      slide_rotation_exponent: 0.5
    - com_offset: 0.08
      contact_friction:
      - 0.1
      - 0.8
      floor_friction:
      - 0.1
      - 0.6
      n_variants: 24
      design: r2
      nominal_share: 0.0
      slide_rotation_exponent: 0.5
    calibration: '5'
    digest: 8fa1cce7f4260de0
  residual_contact: 0.05
  residual_stroke: 0.25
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
  final_weight: 30.0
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
  n_timesteps: 1000000
  policy: MlpPolicy
  n_envs: 16
  env_kwargs:
    max_episode_steps: 100
    final_weight: 30.0
  zero_init_action: true
  n_steps: 64
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 5.0e-05
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch:
    - 64
    - 64
    log_std_init: -2.0
planner_probe: ead3ececcc618155
seed: 64
timesteps: 1000000
n_envs: 16
vec_env: subproc
versions:
  python: 3.11.7
  torch: 2.13.0+cpu
  stable_baselines3: 2.9.2
  gymnasium: 1.4.0
  sensorless_push: 0.1.0
training:
  num_timesteps: 25008
  wall_s: 414.4
  sessions:
  - steps: 25008
    wall_s: 414.4
    steps_per_s: 60.3
    interrupted: true
    to_checkpoint: true
