"""Conversions between ROS messages and cookbot's frames and trajectories.

They take the message classes as arguments, so the same code fills rclpy's
classes on a robot and rosbags' (tests, recorded bags) anywhere else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cookbot.hal import Frame, HardwareFault
from cookbot.media import image_from_message


def stamp_seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def frame_from_message(message) -> Frame:
    """A sensor_msgs Image or CompressedImage as a `Frame` stamped with the message's own time."""
    image = image_from_message(message)
    if image is None:
        encoding = getattr(message, "encoding", getattr(message, "format", "?"))
        raise HardwareFault(f"camera image in encoding '{encoding}' cannot be decoded")
    return Frame(image, stamp_seconds(message.header.stamp))


@dataclass(frozen=True)
class TrajectoryTypes:
    """The message classes a trajectory is built from (rclpy's or rosbags')."""

    JointTrajectory: type
    JointTrajectoryPoint: type
    Header: type
    Time: type
    Duration: type


def waypoints(start, goal, max_velocity: float = 0.5, rate: float = 10.0) -> list[tuple[float, np.ndarray]]:
    """A smooth (cosine-eased) joint-space path from ``start`` to ``goal`` no joint of which
    exceeds ``max_velocity`` rad/s, sampled at ``rate`` points per second; (time, angles) pairs."""
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    # The cosine ease peaks at pi/2 times the mean speed.
    duration = max(float(np.max(np.abs(goal - start))) * math.pi / 2 / max_velocity, 0.1)
    count = max(int(math.ceil(duration * rate)), 1)
    times = np.linspace(duration / count, duration, count)
    return [(float(t), start + (0.5 - 0.5 * math.cos(math.pi * t / duration)) * (goal - start)) for t in times]


def joint_trajectory(types: TrajectoryTypes, joints: list[str], path: list[tuple[float, np.ndarray]]):
    """A trajectory_msgs/JointTrajectory through ``path``, starting when the controller receives it."""
    points = []
    for t, angles in path:
        seconds, nanoseconds = divmod(int(round(t * 1e9)), 1_000_000_000)
        points.append(types.JointTrajectoryPoint(
            positions=np.asarray(angles, np.float64), velocities=np.zeros(0), accelerations=np.zeros(0),
            effort=np.zeros(0), time_from_start=types.Duration(sec=seconds, nanosec=nanoseconds)))
    header = types.Header(stamp=types.Time(sec=0, nanosec=0), frame_id="")
    return types.JointTrajectory(header=header, joint_names=list(joints), points=points)


def trajectory_end(trajectory) -> tuple[float, np.ndarray]:
    """When a JointTrajectory ends and where, for checking what a controller was sent."""
    last = trajectory.points[-1]
    return stamp_seconds(last.time_from_start), np.asarray(last.positions)
