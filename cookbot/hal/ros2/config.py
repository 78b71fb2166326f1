"""The robot config for ``--backend ros2``: topics, controllers, poses and the stove, checked on load.

Defaults are the PR2's (pr2_controller_configuration names); a lab with
another arm names its own controllers and joints. Errors are reported as
``file:line:column: message``, every one of them, like recipes.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Annotated, Literal

from pydantic import AfterValidator, Field, ValidationError, ValidationInfo, field_validator, model_validator
from pydantic_core import InitErrorDetails, PydanticCustomError

from cookbot.hal import ARM_JOINTS, Vocabulary
from cookbot.limits import Strict
from cookbot.yamlsource import SourceErrors, read_document, validated

#: A ROS 2 name: absolute, private (``~/``) or relative, of tokens that do not start with a digit.
_ROS_NAME = re.compile(r"(/|~/)?[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*")


def _ros_name(name: str) -> str:
    if not _ROS_NAME.fullmatch(name):
        raise ValueError("not a ROS 2 name: words of letters, digits and _ (not starting with a digit) between "
                         "single slashes, e.g. /stove/front_left")
    return name


#: A topic, service or action name, checked on load: rclpy would refuse a bad one only as the backend
#: starts, with a traceback.
RosName = Annotated[str, AfterValidator(_ros_name)]
#: The longest wait for a ROS 2 server or driver, in s: no longer than the safe stop waits for the
#: burners' off (`cookbot.executive.run.SAFE_STOVE_SECONDS`), so the stove's own timeout ends it first.
MAX_SERVER_TIMEOUT = 60.0


class Camera(Strict):
    """The image topic the recognizers watch (sensor-data QoS)."""

    topic: RosName = "/wide_stereo/left/image_color"
    compressed: bool = False


class Head(Strict):
    """The head's FollowJointTrajectory controller (pan, tilt), to aim the camera at what a step looks at."""

    trajectory_action: RosName = "/head_traj_controller/follow_joint_trajectory"
    joints: list[str] = Field(default_factory=lambda: ["head_pan_joint", "head_tilt_joint"], min_length=2,
                              max_length=2)
    pivot: list[float] = Field(min_length=3, max_length=3,
                               description="[x, y, z] the head pans and tilts about, in the base frame")


class Arm(Strict):
    """One arm's controllers: control_msgs FollowJointTrajectory and GripperCommand actions."""

    trajectory_action: RosName
    joints: list[str] = Field(min_length=1)
    gripper_action: RosName
    gripper_open: float = 0.08  # m
    gripper_closed: float = 0.0
    gripper_effort: float = 50.0  # N


def _pr2_arm(side: str) -> Arm:
    return Arm(trajectory_action=f"/{side}_arm_controller/follow_joint_trajectory",
               joints=[f"{side}_{j}_joint" for j in ARM_JOINTS],
               gripper_action=f"/{side}_gripper_controller/gripper_action")


class Burner(Strict):
    """How one burner is driven: stoves have no standard message, so each lab says.

    ``topic``: a std_msgs/String with the power word (off, low, medium, high);
    ``service``: a std_srvs/SetBool, on for any power but off.
    """

    interface: Literal["topic", "service"]
    name: RosName


class Heartbeat(Strict):
    """Published while a run is alive; a stove driver switches off when it stops (the dead-man contract)."""

    topic: RosName = "/cookbot/heartbeat"
    period: float = Field(default=0.5, gt=0)
    dead_man: float = Field(default=2.0, gt=0, description="s of silence after which the driver must cut the heat")

    @model_validator(mode="after")
    def _dead_man_outlasts_beats(self) -> Heartbeat:
        if self.dead_man <= 2 * self.period:
            raise ValueError(f"dead_man ({self.dead_man} s) must be longer than two heartbeat periods "
                             f"({2 * self.period} s)")
        return self


def _mismatch(arm: str, arms: dict[str, Arm], given: int) -> str:
    if arm not in arms:
        return f"this robot has no {arm} arm"
    return f"{given} angle{'' if given == 1 else 's'} for the {arm} arm's {len(arms[arm].joints)} joints"


def _position(xyz: list[float]) -> list[float]:
    if len(xyz) != 3:
        raise ValueError(f"needs [x, y, z], got {len(xyz)} numbers")
    return xyz


class RobotConfig(Strict):
    """The whole file."""

    cookbot_robot: Literal[1] = 1
    camera: Camera = Camera()
    head: Head | None = Field(default=None, description="aims the camera at a recognizer's look_at object")
    arms: dict[Literal["left", "right"], Arm] = Field(default_factory=lambda: {"left": _pr2_arm("l"),
                                                                                "right": _pr2_arm("r")})
    poses: dict[str, dict[Literal["left", "right"], list[float]]] = Field(default_factory=dict)
    ik_service: RosName | None = Field(default=None,
                                       description="moveit_msgs GetPositionIK service for Cartesian targets")
    objects: dict[str, Annotated[list[float], AfterValidator(_position)]] = Field(
        default_factory=dict, description="name -> [x, y, z] in the base frame, for pick and place")
    objects_topics: RosName | None = Field(
        default=None, description="prefix of geometry_msgs/PointStamped topics (PREFIX/NAME) where perception "
                                  "says where each object is now; 'objects' holds until one arrives")
    stove: dict[str, Burner] = Field(min_length=1)
    heartbeat: Heartbeat = Heartbeat()
    use_sim_time: bool = False
    ground_truth_topic: RosName | None = Field(
        default=None, description="std_msgs/String JSON of a simulator's truth, journalled as sim_truth")
    server_timeout: float = Field(default=5.0, gt=0, le=MAX_SERVER_TIMEOUT,
                                  description="s to wait for each action server, service or stove driver")
    goal_timeout: float = Field(default=60.0, gt=0, description="s for a goal to finish")

    @field_validator("poses")
    @classmethod
    def _poses_fit_the_arms(cls, poses: dict[str, dict[str, list[float]]], info: ValidationInfo):
        """Each pose's angles against its arm's joints, every mismatch at its own pose and arm."""
        if "arms" not in info.data:  # their problems are reported
            return poses
        arms = info.data["arms"]
        mismatches = [
            InitErrorDetails(type=PydanticCustomError("pose", _mismatch(arm, arms, len(angles))), loc=(name, arm),
                             input=angles)
            for name, pose in poses.items() for arm, angles in pose.items()
            if arm not in arms or len(angles) != len(arms[arm].joints)]
        if mismatches:
            raise ValidationError.from_exception_data(cls.__name__, mismatches)
        return poses

    def vocabulary(self) -> Vocabulary:
        """The names a recipe may use on this robot, checked before a run moves anything: its burners, the
        objects it knows positions of (to handle and to look at) and its poses."""
        return Vocabulary(burners=tuple(self.stove), objects=tuple(self.objects), poses=tuple(self.poses))


def load_robot_config(path: str | Path) -> RobotConfig:
    """Read and check a robot config; raise `SourceErrors` naming each bad field's line."""
    document = read_document(path, "robot config")
    if not isinstance(document.data, dict):
        document.problem((), "a robot config is a mapping with 'cookbot_robot: 1', 'camera', 'arms', 'stove'")
        raise SourceErrors(document.problems)
    return validated(document, RobotConfig)
