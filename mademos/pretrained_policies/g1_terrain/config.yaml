algo: demos
env_name: g1_terrain
env:
  robot: g1
  branches:
    left_leg:
    - left_hip_pitch_joint
    - left_hip_roll_joint
    - left_hip_yaw_joint
    - left_knee_joint
    - left_ankle_pitch_joint
    - left_ankle_roll_joint
    right_leg:
    - right_hip_pitch_joint
    - right_hip_roll_joint
    - right_hip_yaw_joint
    - right_knee_joint
    - right_ankle_pitch_joint
    - right_ankle_roll_joint
    left_arm:
    - waist_yaw_joint
    - waist_roll_joint
    - waist_pitch_joint
    - left_shoulder_pitch_joint
    - left_shoulder_roll_joint
    - left_shoulder_yaw_joint
    - left_elbow_joint
    - left_wrist_roll_joint
    - left_wrist_pitch_joint
    - left_wrist_yaw_joint
    right_arm:
    - waist_yaw_joint
    - waist_roll_joint
    - waist_pitch_joint
    - right_shoulder_pitch_joint
    - right_shoulder_roll_joint
    - right_shoulder_yaw_joint
    - right_elbow_joint
    - right_wrist_roll_joint
    - right_wrist_pitch_joint
    - right_wrist_yaw_joint
  feet:
  - left_ankle_roll_link
  - right_ankle_roll_link
  default_angles:
    left_hip_pitch_joint: -0.255
    left_hip_roll_joint: 0.0002
    left_hip_yaw_joint: -0.0001
    left_knee_joint: 0.5353
    left_ankle_pitch_joint: -0.2807
    left_ankle_roll_joint: -0.0002
    right_hip_pitch_joint: -0.255
    right_hip_roll_joint: 0.0001
    right_hip_yaw_joint: -0.0001
    right_knee_joint: 0.5353
    right_ankle_pitch_joint: -0.2807
    right_ankle_roll_joint: -0.0001
    waist_yaw_joint: 0.0
    waist_roll_joint: 0.0
    waist_pitch_joint: 0.0
    left_shoulder_pitch_joint: 0.0
    left_shoulder_roll_joint: 0.0
    left_shoulder_yaw_joint: 0.0
    left_elbow_joint: 0.0
    left_wrist_roll_joint: 0.0
    left_wrist_pitch_joint: 0.0
    left_wrist_yaw_joint: 0.0
    right_shoulder_pitch_joint: 0.0
    right_shoulder_roll_joint: 0.0
    right_shoulder_yaw_joint: 0.0
    right_elbow_joint: 0.0
    right_wrist_roll_joint: 0.0
    right_wrist_pitch_joint: 0.0
    right_wrist_yaw_joint: 0.0
  base_height: 0.7713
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
      left_hip_pitch_joint:
        kp: 89.0
        kd: 1.58
        armature: 0.0
      left_hip_roll_joint:
        kp: 106.0
        kd: 2.31
        armature: 0.0
      left_hip_yaw_joint:
        kp: 90.3
        kd: 1.01
        armature: 0.0
      left_knee_joint:
        kp: 266.0
        kd: 2.82
        armature: 0.0
      left_ankle_pitch_joint:
        kp: 467.0
        kd: 4.67
        armature: 0.0445
      left_ankle_roll_joint:
        kp: 487.0
        kd: 4.87
        armature: 0.0484
      right_hip_pitch_joint:
        kp: 89.0
        kd: 1.58
        armature: 0.0
      right_hip_roll_joint:
        kp: 106.0
        kd: 2.31
        armature: 0.0
      right_hip_yaw_joint:
        kp: 90.5
        kd: 1.01
        armature: 0.0
      right_knee_joint:
        kp: 266.0
        kd: 2.82
        armature: 0.0
      right_ankle_pitch_joint:
        kp: 467.0
        kd: 4.67
        armature: 0.0445
      right_ankle_roll_joint:
        kp: 487.0
        kd: 4.87
        armature: 0.0484
      waist_yaw_joint:
        kp: 48.7
        kd: 1.28
        armature: 0.0
      waist_roll_joint:
        kp: 101.0
        kd: 3.02
        armature: 0.0
      waist_pitch_joint:
        kp: 144.0
        kd: 1.76
        armature: 0.0
      left_shoulder_pitch_joint:
        kp: 62.8
        kd: 1.49
        armature: 0.0
      left_shoulder_roll_joint:
        kp: 48.7
        kd: 1.18
        armature: 0.0
      left_shoulder_yaw_joint:
        kp: 48.7
        kd: 0.681
        armature: 0.0
      left_elbow_joint:
        kp: 56.4
        kd: 0.651
        armature: 0.0
      left_wrist_roll_joint:
        kp: 48.7
        kd: 0.487
        armature: 0.00451
      left_wrist_pitch_joint:
        kp: 48.7
        kd: 0.487
        armature: 0.00328
      left_wrist_yaw_joint:
        kp: 48.7
        kd: 0.487
        armature: 0.00389
      right_shoulder_pitch_joint:
        kp: 62.8
        kd: 1.49
        armature: 0.0
      right_shoulder_roll_joint:
        kp: 48.7
        kd: 1.18
        armature: 0.0
      right_shoulder_yaw_joint:
        kp: 48.7
        kd: 0.681
        armature: 0.0
      right_elbow_joint:
        kp: 56.4
        kd: 0.65
        armature: 0.0
      right_wrist_roll_joint:
        kp: 48.7
        kd: 0.487
        armature: 0.00451
      right_wrist_pitch_joint:
        kp: 48.7
        kd: 0.487
        armature: 0.00328
      right_wrist_yaw_joint:
        kp: 48.7
        kd: 0.487
        armature: 0.00389
    mesh_collisions: capsule
    integrator: euler
    visual_meshes: false
    substeps: 4
    nthread: 1
  control:
    action_scale: 0.1
  commands:
    forward_velocity: 0.465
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
    period: 0.93
    joints:
      left_knee_joint:
        amplitude: -0.6
        phase: 0.5
      left_hip_pitch_joint:
        amplitude: 0.36
        phase: 0.25
      right_knee_joint:
        amplitude: -0.6
        phase: 0.0
      right_hip_pitch_joint:
        amplitude: 0.36
        phase: 0.75
      left_shoulder_pitch_joint:
        amplitude: 0.54
        phase: 0.75
      right_shoulder_pitch_joint:
        amplitude: 0.54
        phase: 0.25
    feet:
      right_ankle_roll_link: 0.0
      left_ankle_roll_link: 0.5
    duty: 0.5
  rewards:
    scales:
      tracking_lin_vel: 1.0
      tracking_ang_vel: 0.5
      lin_vel_z: -2.0
      ang_vel_xy: -0.05
      orientation: -1.0
      torques: -1.69e-06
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
    min_height: 0.386
    contact_links:
    - pelvis_contour_link
    - torso_link
    - logo_link
    - head_link
    penalized_links:
    - left_hip_pitch_link
    - left_hip_roll_link
    - left_hip_yaw_link
    - left_knee_link
    - left_ankle_pitch_link
    - right_hip_pitch_link
    - right_hip_roll_link
    - right_hip_yaw_link
    - right_knee_link
    - right_ankle_pitch_link
    - left_shoulder_pitch_link
    - left_shoulder_roll_link
    - left_shoulder_yaw_link
    - left_elbow_link
    - left_wrist_roll_link
    - left_wrist_pitch_link
    - left_wrist_yaw_link
    - right_shoulder_pitch_link
    - right_shoulder_roll_link
    - right_shoulder_yaw_link
    - right_elbow_link
    - right_wrist_roll_link
    - right_wrist_pitch_link
    - right_wrist_yaw_link
  domain_rand:
    variants: 8
    friction_range:
    - 0.5
    - 1.25
    added_mass_range:
    - -1.71
    - 1.71
    push_interval_s: 15.0
    push_velocity: 0.349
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
    max_slope: 0.25
    min_rough: 0.0135
    max_rough: 0.0541
    rough_cell: 0.2
    min_step: 0.027
    max_step: 0.108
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
  total_steps: 40000000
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
  git_commit: 0daa662b19ff14f28e86bc85ef602e3302df91ed
