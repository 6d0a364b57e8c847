# Reference standing pose of the bundled humanoid (angles in rad): knees slightly bent, arms
# a little away from the body. The base height is derived from the model.
default_angles:
  left_shoulder_pitch: 0.0
  left_shoulder_roll: 0.15
  left_elbow: -0.3
  right_shoulder_pitch: 0.0
  right_shoulder_roll: -0.15
  right_elbow: -0.3
  left_hip_yaw: 0.0
  left_hip_roll: 0.0
  left_hip_pitch: -0.25
  left_knee: 0.5
  left_ankle_pitch: -0.25
  right_hip_yaw: 0.0
  right_hip_roll: 0.0
  right_hip_pitch: -0.25
  right_knee: 0.5
  right_ankle_pitch: -0.25
feet: [left_foot, right_foot]
