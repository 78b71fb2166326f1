"""The robot config for ``--backend ros2``: topics, controllers, poses and the stove, checked on load.

Defaults are the PR2's (pr2_controller_configuration names); a lab with
another arm names its own controllers and joints. Errors are reported as
``file:line:column: message``, every one of them, like recipes.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Literal

from pydantic import AfterValidator, Field, ValidationError, ValidationInfo, field_validator, model_validator
from pydantic_core import InitErrorDetails, PydanticCustomError

from cookbot.hal import ARM_JOINTS, Vocabulary
from cookbot.limits import MAX_SECONDS, Strict
from cookbot.yamlsource import SourceErrors, read_document, validated

#: A ROS 2 name: absolute, private (``~/``) or relative, of tokens that do not start with a digit.
_ROS_NAME = re.compile(r"(/|~/)?[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*")


#: The node cookbot's ROS 2 backend runs as, in the root namespace: what relative and private names resolve under.
NODE_NAME = "cookbot"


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
#: The shortest heartbeat period, in s: a hundred beats a second is more than any dead man's switch needs, and
#: shorter keeps a core busy beating.
MIN_HEARTBEAT_PERIOD = 0.01
#: The longest a stove driver may leave the heat on after the last heartbeat, in s: as long as the safe stop
#: waits for the burners' off (`cookbot.executive.run.SAFE_STOVE_SECONDS`); longer is heat nobody controls.
MAX_DEAD_MAN = 60.0
#: The widest a gripper may open, in m: no kitchen gripper opens a metre; more is millimetres written as metres.
MAX_GRIPPER_OPENING = 1.0
#: The most force a gripper may close with, in N (the PR2's squeezes with 50): more would crush what it holds.
MAX_GRIPPER_EFFORT = 1000.0


def _resolved(name: str) -> str:
    """``name`` as rclpy resolves it for cookbot's node: ``stove/a`` is ``/stove/a``, ``~/beat`` is
    ``/cookbot/beat``."""
    if name.startswith("~/"):
        return f"/{NODE_NAME}/{name[2:]}"
    return name if name.startswith("/") else f"/{name}"


def _taken(named: list[tuple[tuple, str, str, bool]], key: Callable[[str], str],
           needs: str) -> list[tuple[tuple, str, object]]:
    """For each ``(loc, owner, name, given)`` whose ``key(name)`` an earlier one has, a problem at ``loc``
    (``needs`` says why each needs its own); defaults count as earlier than names the file gives."""
    problems, owners = [], {}
    for loc, owner, name, _ in sorted(named, key=lambda item: item[3]):
        if key(name) in owners:
            shown = f"'{name}'" if name == key(name) else f"'{name}' ('{key(name)}' as resolved)"
            problems.append((loc, f"{shown} is {owners[key(name)]} already: {needs}", name))
        owners.setdefault(key(name), owner)
    return problems


def _refuse(title: str, problems: list[tuple[tuple, str, object]]) -> None:
    """Raise each ``(loc, message, value)`` at its own place under the field being checked, all at once."""
    if problems:
        raise ValidationError.from_exception_data(title, [
            InitErrorDetails(type=PydanticCustomError("robot_config", message), loc=loc, input=value)
            for loc, message, value in problems])


def _each_once(joints: list[str]) -> list[str]:
    """A joint named twice would be refused by its controller only when the arm first moves."""
    _refuse("joints", [((index,), f"'{name}' is named twice", name) for index, name in enumerate(joints)
                       if name in joints[:index]])
    return joints


#: Joint names in controller order: none empty, each once.
Joints = Annotated[list[Annotated[str, Field(min_length=1)]], AfterValidator(_each_once)]


class Camera(Strict):
    """The image topic the recognizers watch (sensor-data QoS)."""

    topic: RosName = "/wide_stereo/left/image_color"
    compressed: bool = False


class Head(Strict):
    """The head's FollowJointTrajectory controller (pan, tilt), to aim the camera at what a step looks at."""

    trajectory_action: RosName = "/head_traj_controller/follow_joint_trajectory"
    joints: Joints = Field(default_factory=lambda: ["head_pan_joint", "head_tilt_joint"], min_length=2,
                           max_length=2)
    pivot: list[float] = Field(min_length=3, max_length=3,
                               description="[x, y, z] the head pans and tilts about, in the base frame")


class Arm(Strict):
    """One arm's controllers: control_msgs FollowJointTrajectory and GripperCommand actions."""

    trajectory_action: RosName
    joints: Joints = Field(min_length=1)
    gripper_action: RosName
    gripper_open: float = Field(default=0.08, gt=0, le=MAX_GRIPPER_OPENING)  # m
    gripper_closed: float = Field(default=0.0, ge=0, lt=MAX_GRIPPER_OPENING)
    gripper_effort: float = Field(default=50.0, gt=0, le=MAX_GRIPPER_EFFORT)  # N

    @model_validator(mode="after")
    def _closes_narrower_than_it_opens(self) -> Arm:
        """A pick closes to gripper_closed and takes a gripper that got there for one that grasped nothing."""
        if self.gripper_closed >= self.gripper_open:
            _refuse(type(self).__name__, [(("gripper_closed",), f"must be less than gripper_open, "
                                                                f"{self.gripper_open:g} m", self.gripper_closed)])
        return self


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
    period: float = Field(default=0.5, ge=MIN_HEARTBEAT_PERIOD, lt=MAX_DEAD_MAN / 2)
    dead_man: float = Field(default=2.0, gt=0, le=MAX_DEAD_MAN,
                            description="s of silence after which the driver must cut the heat")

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
    # ik_service before poses, objects_topics before objects: their checks read them.
    ik_service: RosName | None = Field(default=None,
                                       description="moveit_msgs GetPositionIK service for Cartesian targets")
    poses: dict[str, dict[Literal["left", "right"], list[float]]] = Field(default_factory=dict, validate_default=True)
    objects_topics: RosName | None = Field(
        default=None, description="prefix of geometry_msgs/PointStamped topics (PREFIX/NAME) where perception "
                                  "says where each object is now; 'objects' holds until one arrives")
    objects: dict[str, Annotated[list[float], AfterValidator(_position)]] = Field(
        default_factory=dict, description="name -> [x, y, z] in the base frame, for pick and place")
    stove: dict[str, Burner] = Field(min_length=1)
    heartbeat: Heartbeat = Heartbeat()
    use_sim_time: bool = False
    ground_truth_topic: RosName | None = Field(
        default=None, description="std_msgs/String JSON of a simulator's truth, journalled as sim_truth")
    server_timeout: float = Field(default=5.0, gt=0, le=MAX_SERVER_TIMEOUT,
                                  description="s to wait for each action server, service or stove driver")
    goal_timeout: float = Field(default=60.0, gt=0, le=MAX_SECONDS, description="s for a goal to finish")

    @field_validator("poses")
    @classmethod
    def _poses_fit_the_arms(cls, poses: dict[str, dict[str, list[float]]], info: ValidationInfo):
        """Each pose's angles against its arm's joints, every mismatch at its own pose and arm."""
        if "arms" not in info.data:  # their problems are reported
            return poses
        arms = info.data["arms"]
        _refuse(cls.__name__, [((name, arm), _mismatch(arm, arms, len(angles)), angles)
                               for name, pose in poses.items() for arm, angles in pose.items()
                               if arm not in arms or len(angles) != len(arms[arm].joints)])
        return poses

    @field_validator("poses")
    @classmethod
    def _safe_for_every_arm_that_moves(cls, poses: dict[str, dict[str, list[float]]],
                                       info: ValidationInfo) -> dict[str, dict[str, list[float]]]:
        """The safe stop moves every arm to 'safe': one a recipe can move (an arm with a pose, or any arm where
        an ik_service reaches Cartesian targets) and that has none would stay where the fault left it."""
        if "arms" not in info.data or "ik_service" not in info.data:  # their problems are reported
            return poses
        cartesian, safe = info.data["ik_service"] is not None, poses.get("safe", {})
        moving = [arm for arm in info.data["arms"] if cartesian or any(arm in pose for pose in poses.values())]
        _refuse(cls.__name__, [(("safe",) if "safe" in poses else (), f"the {arm} arm has no 'safe' pose, where the "
                                f"safe stop moves it (every arm with a pose needs one, and every arm with an "
                                f"ik_service)", safe) for arm in moving if arm not in safe])
        return poses

    @field_validator("objects")
    @classmethod
    def _objects_name_their_topics(cls, objects: dict[str, list[float]],
                                   info: ValidationInfo) -> dict[str, list[float]]:
        """Under objects_topics each object's position comes on PREFIX/NAME: rclpy would refuse a topic that
        is no ROS 2 name only as the backend starts, with a traceback."""
        prefix = info.data.get("objects_topics")
        problems = []
        for name in objects if prefix is not None else ():
            try:
                _ros_name(f"{prefix}/{name}")
            except ValueError as err:
                problems.append(((name,), f"'{prefix}/{name}', its topic under objects_topics, is {err}", name))
        _refuse(cls.__name__, problems)
        return objects

    @field_validator("stove")
    @classmethod
    def _no_burner_called_all(cls, stove: dict[str, Burner]) -> dict[str, Burner]:
        """'all' is what a recipe's stove step takes for every burner."""
        _refuse(cls.__name__, [((burner,), "'all' stands for every burner in a recipe's stove step: name this "
                                           "burner otherwise", burner) for burner in stove if burner == "all"])
        return stove

    @model_validator(mode="after")
    def _names_apart(self) -> RobotConfig:
        """Every topic, service and action on a name of its own, as rclpy resolves it: a burner's copied from the
        burner above, or from the heartbeat, would switch that one or take the heartbeats for commands; and every
        joint in one controller only, or two would drive it. A clash is reported at the name the file gives, not
        at a default's."""
        names = [(("camera", "topic"), "the camera's", self.camera.topic, "topic" in self.camera.model_fields_set),
                 (("heartbeat", "topic"), "the heartbeat's", self.heartbeat.topic,
                  "topic" in self.heartbeat.model_fields_set)]
        joints = []
        if self.head is not None:
            names.append((("head", "trajectory_action"), "the head's", self.head.trajectory_action,
                          "trajectory_action" in self.head.model_fields_set))
            joints += [(("head", "joints", index), "the head's", joint, "joints" in self.head.model_fields_set)
                       for index, joint in enumerate(self.head.joints)]
        arms_given = "arms" in self.model_fields_set
        for arm, drive in self.arms.items():
            names += [(("arms", arm, "trajectory_action"), f"the {arm} arm's", drive.trajectory_action, arms_given),
                      (("arms", arm, "gripper_action"), f"the {arm} gripper's", drive.gripper_action, arms_given)]
            joints += [(("arms", arm, "joints", index), f"the {arm} arm's", joint, arms_given)
                       for index, joint in enumerate(drive.joints)]
        if self.ik_service is not None:
            names.append((("ik_service",), "the ik_service's", self.ik_service, True))
        if self.ground_truth_topic is not None:
            names.append((("ground_truth_topic",), "the ground truth's", self.ground_truth_topic, True))
        names += [(("stove", burner, "name"), f"burner {burner}'s", drive.name, True)
                  for burner, drive in self.stove.items()]
        if self.objects_topics is not None:
            names += [(("objects", name), f"object {name}'s", f"{self.objects_topics}/{name}", True)
                      for name in self.objects]
        _refuse(type(self).__name__, _taken(names, _resolved, "each topic, service and action needs a name of its own")
                + _taken(joints, str, "a joint is driven by one controller only"))
        return self

    def vocabulary(self) -> Vocabulary:
        """The names a recipe may use on this robot, checked before a run moves anything: its burners, the
        objects it knows positions of (to handle and to look at), its poses, each arm's, and whether it
        reaches Cartesian targets."""
        return Vocabulary(burners=tuple(self.stove), objects=tuple(self.objects), poses=tuple(self.poses),
                          arm_poses={arm: tuple(name for name, pose in self.poses.items() if arm in pose)
                                     for arm in self.arms},
                          cartesian=self.ik_service is not None)


def load_robot_config(path: str | Path) -> RobotConfig:
    """Read and check a robot config; raise `SourceErrors` naming each bad field's line."""
    document = read_document(path, "robot config")
    if not isinstance(document.data, dict):
        document.problem((), "a robot config is a mapping with 'cookbot_robot: 1', 'camera', 'arms', 'stove'")
        raise SourceErrors(document.problems)
    return validated(document, RobotConfig)
