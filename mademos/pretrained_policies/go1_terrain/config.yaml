algo: demos
env_name: go1_terrain
env:
  robot: go1
  branches:
    FR_leg:
    - FR_hip_joint
    - FR_thigh_joint
    - FR_calf_joint
    FL_leg:
    - FL_hip_joint
    - FL_thigh_joint
    - FL_calf_joint
    RR_leg:
    - RR_hip_joint
    - RR_thigh_joint
    - RR_calf_joint
    RL_leg:
    - RL_hip_joint
    - RL_thigh_joint
    - RL_calf_joint
  feet:
  - FR_foot
  - FL_foot
  - RR_foot
  - RL_foot
  default_angles:
    FR_hip_joint: 0.0018
    FR_thigh_joint: 0.7281
    FR_calf_joint: -1.4716
    FL_hip_joint: 0.0036
    FL_thigh_joint: 0.7265
    FL_calf_joint: -1.4685
    RR_hip_joint: 0.0018
    RR_thigh_joint: 0.7281
    RR_calf_joint: -1.4716
    RL_hip_joint: 0.0036
    RL_thigh_joint: 0.7265
    RL_calf_joint: -1.4685
  base_height: 0.3377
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
    motor_gains:
      FR_hip_joint:
        kp: 55.5
        kd: 0.787
        armature: 0.0
      FR_thigh_joint:
        kp: 27.0
        kd: 0.595
        armature: 0.0
      FR_calf_joint:
        kp: 130.0
        kd: 1.3
        armature: 0.00949
      FL_hip_joint:
        kp: 57.1
        kd: 0.8
        armature: 0.0
      FL_thigh_joint:
        kp: 27.0
        kd: 0.594
        armature: 0.0
      FL_calf_joint:
        kp: 130.0
        kd: 1.3
        armature: 0.00947
      RR_hip_joint:
        kp: 55.5
        kd: 0.78
        armature: 0.0
      RR_thigh_joint:
        kp: 27.6
        kd: 0.568
        armature: 0.0
      RR_calf_joint:
        kp: 130.0
        kd: 1.3
        armature: 0.00951
      RL_hip_joint:
        kp: 57.1
        kd: 0.792
        armature: 0.0
      RL_thigh_joint:
        kp: 27.6
        kd: 0.568
        armature: 0.0
      RL_calf_joint:
        kp: 130.0
        kd: 1.3
        armature: 0.0095
    mesh_collisions: capsule
    integrator: euler
    visual_meshes: false
    substeps: 4
    nthread: 1
  control:
    action_scale: 0.09
  commands:
    forward_velocity: 0.618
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
    period: 0.515
    joints:
      FR_calf_joint:
        amplitude: 0.316
        phase: 0.5
      FR_thigh_joint:
        amplitude: 0.189
        phase: 0.25
      FL_calf_joint:
        amplitude: 0.316
        phase: 0.0
      FL_thigh_joint:
        amplitude: 0.19
        phase: 0.75
      RR_calf_joint:
        amplitude: 0.316
        phase: 0.0
      RR_thigh_joint:
        amplitude: 0.189
        phase: 0.75
      RL_calf_joint:
        amplitude: 0.316
        phase: 0.5
      RL_thigh_joint:
        amplitude: 0.19
        phase: 0.25
    feet:
      RR_foot: 0.0
      FR_foot: 0.5
      FL_foot: 0.0
      RL_foot: 0.5
    duty: 0.5
  rewards:
    scales:
      tracking_lin_vel: 1.0
      tracking_ang_vel: 0.5
      lin_vel_z: -2.0
      ang_vel_xy: -0.05
      orientation: -1.0
      torques: -9.89e-05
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
    min_height: 0.169
    contact_links:
    - trunk
    - imu_link
    - FR_hip_rotor
    - FL_hip_rotor
    - RR_hip_rotor
    - RL_hip_rotor
    - camera_face
    - camera_chin
    - camera_left
    - camera_right
    - camera_rearDown
    - ultraSound_left
    - ultraSound_right
    - ultraSound_face
    penalized_links:
    - FR_hip
    - FR_thigh
    - FR_thigh_rotor
    - FR_calf
    - FR_calf_rotor
    - FL_hip
    - FL_thigh
    - FL_thigh_rotor
    - FL_calf
    - FL_calf_rotor
    - RR_hip
    - RR_thigh
    - RR_thigh_rotor
    - RR_calf
    - RR_calf_rotor
    - RL_hip
    - RL_thigh
    - RL_thigh_rotor
    - RL_calf
    - RL_calf_rotor
  domain_rand:
    variants: 8
    friction_range:
    - 0.5
    - 1.25
    added_mass_range:
    - -0.947
    - 0.947
    push_interval_s: 15.0
    push_velocity: 0.515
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
    min_rough: 0.0106
    max_rough: 0.0637
    rough_cell: 0.2
    min_step: 0.0531
    max_step: 0.159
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
  total_steps: 20000000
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
  progress: false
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
  git_commit: 0fb89dcda34aaa555e414ecd80c7422685ac7830
