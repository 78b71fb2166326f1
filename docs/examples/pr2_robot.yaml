# cookbot robot config for a PR2 on ROS 2 Jazzy (see docs/ros2.md).
# The arm and gripper controllers default to the PR2's names; they are
# written out here so a lab with another arm sees what to change.
cookbot_robot: 1
camera:
  topic: /wide_stereo/left/image_color/compressed
  compressed: true
arms:
  right:
    trajectory_action: /r_arm_controller/follow_joint_trajectory
    joints: [r_shoulder_pan_joint, r_shoulder_lift_joint, r_upper_arm_roll_joint, r_elbow_flex_joint,
             r_forearm_roll_joint, r_wrist_flex_joint, r_wrist_roll_joint]
    gripper_action: /r_gripper_controller/gripper_action
  left:
    trajectory_action: /l_arm_controller/follow_joint_trajectory
    joints: [l_shoulder_pan_joint, l_shoulder_lift_joint, l_upper_arm_roll_joint, l_elbow_flex_joint,
             l_forearm_roll_joint, l_wrist_flex_joint, l_wrist_roll_joint]
    gripper_action: /l_gripper_controller/gripper_action
poses:
  tuck:
    right: [-0.023593, 1.10728, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436]
    left: [0.023593, 1.10728, 1.5566882, -2.124408, 1.4175, -1.8417, -0.21436]
  safe:
    right: [-0.023593, 1.10728, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436]
    left: [0.023593, 1.10728, 1.5566882, -2.124408, 1.4175, -1.8417, -0.21436]
ik_service: /compute_ik
objects:           # where things are, in base_footprint, metres
  broccoli_sieve: [0.47, -0.42, 0.92]
  spatula: [0.47, 0.42, 0.88]
  pot: [0.62, 0.17, 0.87]
  pan: [0.62, -0.17, 0.87]
stove:
  front_left: {interface: topic, name: /stove/front_left/power}
  front_right: {interface: topic, name: /stove/front_right/power}
heartbeat:
  topic: /cookbot/heartbeat
  period: 0.5
  dead_man: 2.0
use_sim_time: false
