algo: demos
env_name: b1_z1_terrain
env:
  robot: b1_z1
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
    gripperMover:
    - joint1
    - joint2
    - joint3
    - joint4
    - joint5
    - joint6
    - jointGripper
  feet:
  - FR_foot
  - FL_foot
  - RR_foot
  - RL_foot
  default_angles:
    FR_hip_joint: 0.0007
    FR_thigh_joint: 0.7222
    FR_calf_joint: -1.4753
    FL_hip_joint: 0.0029
    FL_thigh_joint: 0.7211
    FL_calf_joint: -1.4734
    RR_hip_joint: 0.0007
    RR_thigh_joint: 0.7222
    RR_calf_joint: -1.4753
    RL_hip_joint: 0.0029
    RL_thigh_joint: 0.7211
    RL_calf_joint: -1.4734
    joint1: 0.0
    joint2: 0.0
    joint3: 0.0
    joint4: 0.0
    joint5: 0.0
    joint6: 0.0
    jointGripper: 0.0
  base_height: 0.5596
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
        kp: 271.0
        kd: 5.81
        armature: 0.0
      FR_thigh_joint:
        kp: 147.0
        kd: 4.75
        armature: 0.0
      FR_calf_joint:
        kp: 707.0
        kd: 7.07
        armature: 0.0336
      FL_hip_joint:
        kp: 277.0
        kd: 5.88
        armature: 0.0
      FL_thigh_joint:
        kp: 147.0
        kd: 4.75
        armature: 0.0
      FL_calf_joint:
        kp: 706.0
        kd: 7.06
        armature: 0.0336
      RR_hip_joint:
        kp: 271.0
        kd: 5.87
        armature: 0.0
      RR_thigh_joint:
        kp: 163.0
        kd: 4.73
        armature: 0.0
      RR_calf_joint:
        kp: 707.0
        kd: 7.07
        armature: 0.0339
      RL_hip_joint:
        kp: 277.0
        kd: 5.93
        armature: 0.0
      RL_thigh_joint:
        kp: 163.0
        kd: 4.73
        armature: 0.0
      RL_calf_joint:
        kp: 706.0
        kd: 7.06
        armature: 0.0339
      joint1:
        kp: 70.7
        kd: 2.5
        armature: 0.0
      joint2:
        kp: 70.7
        kd: 2.72
        armature: 0.0
      joint3:
        kp: 161.0
        kd: 2.71
        armature: 0.0
      joint4:
        kp: 70.7
        kd: 0.746
        armature: 0.0
      joint5:
        kp: 70.7
        kd: 1.08
        armature: 0.0
      joint6:
        kp: 70.7
        kd: 0.707
        armature: 0.00631
      jointGripper:
        kp: 70.7
        kd: 0.707
        armature: 0.00678
    mesh_collisions: capsule
    integrator: euler
    visual_meshes: false
    substeps: 4
    nthread: 1
  control:
    action_scale: 0.2
  commands:
    forward_velocity: 0.796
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
    period: 0.664
    joints:
      FR_calf_joint:
        amplitude: 0.301
        phase: 0.5
      FR_thigh_joint:
        amplitude: 0.181
        phase: 0.25
      FL_calf_joint:
        amplitude: 0.302
        phase: 0.0
      FL_thigh_joint:
        amplitude: 0.181
        phase: 0.75
      RR_calf_joint:
        amplitude: 0.301
        phase: 0.0
      RR_thigh_joint:
        amplitude: 0.181
        phase: 0.75
      RL_calf_joint:
        amplitude: 0.302
        phase: 0.5
      RL_thigh_joint:
        amplitude: 0.181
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
      torques: -1.66e-06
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
    min_height: 0.28
    contact_links:
    - trunk
    - imu_link
    - FR_hip_rotor
    - FL_hip_rotor
    - RR_hip_rotor
    - RL_hip_rotor
    - link00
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
    - link02
    - link03
    - link04
    - link06
    - gripperStator
    - gripperMover
  domain_rand:
    variants: 8
    friction_range:
    - 0.5
    - 1.25
    added_mass_range:
    - -4.4
    - 4.4
    push_interval_s: 15.0
    push_velocity: 0.664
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
    min_rough: 0.0176
    max_rough: 0.106
    rough_cell: 0.2
    min_step: 0.0881
    max_step: 0.264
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
  git_commit: 6d0a42af8f44bd1f48e8051ee8ba4bf08667f474
