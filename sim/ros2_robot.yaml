# cookbot robot config for the simulated PR2 kitchen served over ROS 2 (`cookbot sim serve`, docs/ros2.md).
# The controllers are the PR2's; positions are in the robot's base frame (metres) as the kitchen lays them
# out before a seed's placement offset (at most 1.5 cm).
cookbot_robot: 1
camera:
  topic: /head_camera/image_raw
head:
  trajectory_action: /head_traj_controller/follow_joint_trajectory
  joints: [head_pan_joint, head_tilt_joint]
  pivot: [-0.06707, 0.0, 1.472125]   # where the head pans and tilts about, with the torso at 0.3 m
poses:
  tuck:
    right: [-0.023593, 1.10728, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436]
    left: [0.023593, 1.10728, 1.5566882, -2.124408, 1.4175, -1.8417, -0.21436]
  safe:
    right: [-0.023593, 1.10728, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436]
    left: [0.023593, 1.10728, 1.5566882, -2.124408, 1.4175, -1.8417, -0.21436]
  home:
    right: [-0.023593, 1.10728, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436]
    left: [0.023593, 1.10728, 1.5566882, -2.124408, 1.4175, -1.8417, -0.21436]
  ready:
    right: [-0.3, 0.5, 0.0, -1.6, 0.0, -0.6, 0.0]
    left: [0.3, 0.5, 0.0, -1.6, 0.0, -0.6, 0.0]
  carry:             # beside the body, out of the head camera's view of the stove
    right: [-1.2734, -0.0119, -0.9186, -1.8775, -1.3307, -2.18, -2.4572]
    left: [1.2734, -0.0119, 0.9186, -1.8775, 1.3307, -2.18, 2.4572]
ik_service: /compute_ik
objects:             # grasp points of what has a handle; the base of each vessel
  broccoli_sieve: [0.47, -0.42, 0.95]
  spatula: [0.47, 0.42, 0.925]
  pot: [0.62, 0.17, 0.875]
  pan: [0.62, -0.17, 0.885]
stove:
  front_left: {interface: topic, name: /stove/front_left/power}
  front_right: {interface: topic, name: /stove/front_right/power}
  back_left: {interface: topic, name: /stove/back_left/power}
  back_right: {interface: topic, name: /stove/back_right/power}
heartbeat:
  topic: /cookbot/heartbeat
  period: 0.5
  dead_man: 2.0
ground_truth_topic: /kitchen/truth
objects_topics: /kitchen/objects   # where each object is now (the kitchen says, as perception would)
use_sim_time: true
