# Reference standing pose of the bundled quadruped with an arm (angles in rad). The base
# height is derived from the model: the lowest collision point of this pose rests on the ground.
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
feet: [FL_foot, FR_foot, RL_foot, RR_foot]
