# The bundled humanoid walking forward on a plane, arms swinging against the legs.
robot: humanoid
commands:
  forward_velocity: 0.4
gait:
  period: 0.8
  joints:
    left_hip_pitch: {amplitude: 0.2, phase: -0.25}
    right_hip_pitch: {amplitude: 0.2, phase: 0.25}
    left_knee: {amplitude: 0.3, phase: 0.5}
    right_knee: {amplitude: 0.3, phase: 0.0}
    # each arm swings forward with the opposite leg
    left_shoulder_pitch: {amplitude: 0.3, phase: 0.25}
    right_shoulder_pitch: {amplitude: 0.3, phase: -0.25}
  feet: {left_foot: 0.0, right_foot: 0.5}
termination:
  min_height: 0.3
  contact_links: [pelvis, torso]
  penalized_links: [thigh, shank, upper_arm, forearm, hand]
