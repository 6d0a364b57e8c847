# The bundled quadruped (Unitree A1 size; the default robot) walking forward on a plane,
# trotting with the default gait period and duty.
commands:
  forward_velocity: 0.6
gait:
  # trot: FL and RR together, FR and RL half a cycle later; the thigh swings forward and the
  # calf folds while the foot is in the air
  joints:
    FL_thigh_joint: {amplitude: 0.15, phase: -0.25}
    RR_thigh_joint: {amplitude: 0.15, phase: -0.25}
    FR_thigh_joint: {amplitude: 0.15, phase: 0.25}
    RL_thigh_joint: {amplitude: 0.15, phase: 0.25}
    FL_calf_joint: {amplitude: 0.25, phase: 0.0}
    RR_calf_joint: {amplitude: 0.25, phase: 0.0}
    FR_calf_joint: {amplitude: 0.25, phase: 0.5}
    RL_calf_joint: {amplitude: 0.25, phase: 0.5}
  feet: {FL_foot: 0.0, RR_foot: 0.0, FR_foot: 0.5, RL_foot: 0.5}
termination:
  min_height: 0.15
  contact_links: [trunk]
  penalized_links: [thigh, calf, hip]
