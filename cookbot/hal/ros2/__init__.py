"""The ROS 2 backend's pieces that run without ROS: the robot config and the message conversions.

`rclpy` (ROS 2 Jazzy) is imported only by the node itself, never here, so a
config can be checked and the conversions tested on any machine.
"""
