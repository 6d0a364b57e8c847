algo: demos
env_name: quadruped_arm_terrain
env:
  robot: quadruped_arm
  branches: null
  feet:
  - FL_foot
  - FR_foot
  - RL_foot
  - RR_foot
  default_angles:
    FL_hip_joint: 0.1
    FR_hip_joint: -0.1
    RL_hip_joint: 0.1
    RR_hip_joint: -0.1
    FL_thigh_joint: 0.8
    FR_thigh_joint: 0.8
    RL_thigh_joint: 1.0
    RR_thigh_joint: 1.0
    FL_calf_joint: -1.5
    FR_calf_joint: -1.5
    RL_calf_joint: -1.5
    RR_calf_joint: -1.5
    arm_yaw_joint: 0.0
    arm_shoulder_joint: 0.0
    arm_elbow_joint: -1.5
  base_height: null
  episode_length_s: 20.0
  dof_vel_scale: 0.05
  sim:
    kp: 40.0
    kd: 1.0
    timestep: 0.005
    armature: 0.01
    joint_damping: 0.0
    friction: 1.0
    self_collision: false
    cylinders_as_capsules: true
    drop_height: 0.002
    solver_iterations: 100
    line_search_iterations: 50
    ground_contact: all
    substeps: 4
    nthread: 1
  control:
    action_scale: 0.25
  commands:
    forward_velocity: 0.6
    random: false
    vx_range:
    - -0.5
    - 1.0
    vy_range:
    - -0.3
    - 0.3
    yaw_range:
    - -1.0
    - 1.0
    resample_s: 10.0
  gait:
    period: 0.5
    joints:
      FL_thigh_joint:
        amplitude: 0.15
        phase: -0.25
      RR_thigh_joint:
        amplitude: 0.15
        phase: -0.25
      FR_thigh_joint:
        amplitude: 0.15
        phase: 0.25
      RL_thigh_joint:
        amplitude: 0.15
        phase: 0.25
      FL_calf_joint:
        amplitude: 0.25
        phase: 0.0
      RR_calf_joint:
        amplitude: 0.25
        phase: 0.0
      FR_calf_joint:
        amplitude: 0.25
        phase: 0.5
      RL_calf_joint:
        amplitude: 0.25
        phase: 0.5
    feet:
      FL_foot: 0.0
      RR_foot: 0.0
      FR_foot: 0.5
      RL_foot: 0.5
    duty: 0.5
  rewards:
    scales:
      tracking_lin_vel: 1.0
      tracking_ang_vel: 0.5
      lin_vel_z: -2.0
      ang_vel_xy: -0.05
      orientation: -1.0
      torques: -0.0001
      action_rate: -0.01
      dof_pos_limits: -5.0
      collision: -1.0
      gait_pose: 0.5
      gait_contact: 0.3
    tracking_sigma: 0.25
    pose_sigma: 0.05
    soft_limit: 0.9
    only_positive: true
  termination:
    max_tilt: 1.0
    min_height: 0.15
    contact_links:
    - trunk
    - arm_base
    penalized_links:
    - thigh
    - calf
    - hip
    - arm_upper
    - arm_lower
    - arm_gripper
  domain_rand:
    variants: 8
    friction_range:
    - 0.5
    - 1.25
    added_mass_range:
    - -1.0
    - 1.0
    push_interval_s: 15.0
    push_velocity: 0.5
    init_joint_noise: 0.05
  terrain:
    types:
    - slope_up
    - slope_down
    - rough
    - stairs_up
    - stairs_down
    levels: 10
    tile_size: 8.0
    horizontal_scale: 0.05
    platform: 2.0
    max_slope: 0.4
    min_rough: 0.01
    max_rough: 0.06
    rough_cell: 0.2
    min_step: 0.05
    max_step: 0.15
    step_width: 0.35
    init_level_max: 3
    border: 8.0
    seed: 0
  curriculum: true
  malfunctions: []
  held_object: null
  last_action: applied
runner:
  num_envs: 512
  total_steps: 10000000
  seed: 0
  save_interval: 50
  keep_checkpoints: 3
  logger: none
  project: null
  device: auto
  torch_threads: 1
  rollout_threads: 1
  precision: auto
  compile: true
  progress: true
ppo:
  steps_per_env: 24
  epochs: 5
  minibatches: 4
  learning_rate: 0.0005
  weight_decay: 0.01
  gamma: 0.99
  lam: 0.95
  clip: 0.2
  entropy_coef: 0.005
  value_coef: 1.0
  desired_kl: 0.01
  max_grad_norm: 1.0
  init_std: 1.0
  ratio: auto
actor_hidden:
- 256
- 128
- 64
critic_hidden:
- 512
- 256
- 128
demos:
  weight: 0.01
  p: 2.0
  threshold: 0.04
  decouple_at: 0
init:
  from_run: null
  checkpoint: last
  freeze: []
  reinit: []
  reinit_std: null
record:
  mademos_version: 0.1.0
  git_commit: 5e0a9e451de1486fee06098dcbd0d84a43764531
