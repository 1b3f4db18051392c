algo: dqn
env_id: SensorlessPushPlanner-v0
env_kwargs:
  action_type: discrete
  n_actions: 64
  n_push_lengths: 4
  path: s_curve
  observation: belief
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
  reward:
    env: 1.0
    final: 30.0
    time_limit: 60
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
  n_push_lengths: 4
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
    n_push_lengths: 4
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
planner_probe: 4d43bd3b973ce069
seed: 0
timesteps: 200000
n_envs: 2
vec_env: dummy
versions:
  python: 3.11.7
  torch: 2.13.0+cpu
  stable_baselines3: 2.9.2
  gymnasium: 1.4.0
  sensorless_push: 0.1.0
