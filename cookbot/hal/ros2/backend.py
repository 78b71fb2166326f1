"""The ``ros2`` backend: the hardware interfaces over rclpy (ROS 2 Jazzy).

Imported only by ``cookbot run --backend ros2``; everything it converts
goes through `cookbot.hal.ros2.messages`, which is tested without ROS. The
node spins in a background thread; a robot motion holds its goal handle and
moves on each time it is polled, as a stove command does while it waits for its
driver, so the executive's tick never blocks on ROS.
The goal and stove plans are tested with stand-in futures, publishers and
service clients; the rest needs ROS 2 (see docs/ros2.md).
"""

from __future__ import annotations

import math
import threading
import time
from collections import deque
from collections.abc import Callable

import numpy as np

from cookbot.errors import CookbotError
from cookbot.hal import Frame, HardwareFault, MotionStatus
from cookbot.hal.motions import Plan, PlannedMotion, together
from cookbot.hal.ros2.config import NODE_NAME, RobotConfig
from cookbot.hal.ros2.introspection import Introspection
from cookbot.hal.ros2.messages import TrajectoryTypes, frame_from_message, joint_trajectory, waypoints
from cookbot.hal.ros2.operator import RosOperator
from cookbot.hal.ros2.spinner import Spinner


#: s the node stays up after a run, so that what it published last reaches the drivers.
LINGER = 0.5
#: Camera images kept for the run between its reads (2 s at 10 Hz); older ones are dropped.
BACKLOG = 20


class RosClock:
    """ROS time in seconds since the run began; under ``use_sim_time``, the simulator's own time, so the
    journal's times and its ground truth's agree."""

    def __init__(self, node, use_sim_time: bool, stall_seconds: float):
        self.node, self.stall_seconds = node, stall_seconds
        self._origin = 0.0 if use_sim_time else self._ros_seconds()
        self._watching = use_sim_time
        self._last, self._moved_at = self._ros_seconds(), time.monotonic()

    def _ros_seconds(self) -> float:
        return self.node.get_clock().now().nanoseconds * 1e-9

    def now(self) -> float:
        return self._ros_seconds() - self._origin

    def to_clock(self, stamp_seconds: float) -> float:
        return stamp_seconds - self._origin

    def sleep_until(self, t: float) -> None:
        """Sleep a slice towards ``t``; under ``use_sim_time``, a fault once the simulated time has stood
        still for ``stall_seconds`` of wall time (the simulator stopped: nothing would ever end)."""
        remaining = t - self.now()
        if remaining > 0:
            time.sleep(min(remaining, 0.05))
        if self._watching:
            now = self._ros_seconds()
            if now != self._last:
                self._last, self._moved_at = now, time.monotonic()
            elif time.monotonic() - self._moved_at > self.stall_seconds:
                raise HardwareFault(f"simulated time (/clock) has not moved for {self.stall_seconds:g} s: "
                                    f"the simulator is not running")


class RosCamera:
    """The images on the configured topic (sensor-data QoS), each stamped by its message, in the order
    they came: the last `BACKLOG` kept while the run is busy elsewhere, so a recognizer sees every frame
    it can keep up with; the head aimed through its trajectory controller where the config has one."""

    def __init__(self, node, config: RobotConfig, clock: RosClock, robot: RosRobot):
        from rclpy.qos import qos_profile_sensor_data
        from sensor_msgs.msg import CompressedImage, Image

        self.clock, self._lock, self._waiting = clock, threading.Lock(), deque(maxlen=BACKLOG)
        self._aiming: RosMotion | None = None
        self._aim_target: str | None = None
        self.config, self.robot = config, robot
        kind = CompressedImage if config.camera.compressed else Image
        node.create_subscription(kind, config.camera.topic, self._receive, qos_profile_sensor_data)

    def _receive(self, message) -> None:
        with self._lock:
            self._waiting.append(message)

    def watch(self, recognizer: str, look_at: str | None) -> None:
        """Turn the head towards ``look_at`` (a motion of its own, not waited for: the frames taken while it
        turns count like any other); with no head in the config, the camera stays as it is aimed."""
        with self._lock:
            self._waiting.clear()  # frames from before belong to no recognizer
        self._aiming = None
        head = self.config.head
        if look_at is None or head is None:
            return
        if look_at not in self.config.objects:
            raise HardwareFault(f"'{recognizer}' looks at '{look_at}', which the robot config's objects lack")
        d = self.robot.where(look_at) - head.pivot
        self._aiming = self.robot.aim(head.joints, [math.atan2(d[1], d[0]), math.atan2(-d[2], math.hypot(d[0], d[1]))])
        self._aim_target = look_at

    def read(self) -> Frame | None:
        """The oldest frame not yet read; reading also moves the head's turn on (it is polled, like every
        motion), and a turn that failed is the camera's fault."""
        if self._aiming is not None and self._aiming.status is MotionStatus.FAILED:
            raise HardwareFault(f"the head could not turn to '{self._aim_target}': {self._aiming.reason}")
        with self._lock:
            if not self._waiting:
                return None
            message = self._waiting.popleft()
        frame = frame_from_message(message)
        return Frame(frame.image, self.clock.to_clock(frame.timestamp))

    def next_frame_time(self) -> float | None:
        return None


class RosStove:
    """Each burner on its configured topic (std_msgs/String) or service (std_srvs/SetBool), and the
    heartbeat its driver's dead man's switch listens to, every ``period`` s of wall time while the run is
    alive (the beat must not stop when simulated time does). No burner is switched on before the driver
    hears the heartbeat. Each command is a `RosMotion`, so one cancelled while it waits for its driver is
    never sent. A service call cannot be taken back: one to switch a burner on that is cut short
    (cancelled, or unanswered in time) is followed by a call to switch it off once the driver has
    answered it (`_off_after_cut_short`)."""

    def __init__(self, node, config: RobotConfig):
        from rclpy.clock import Clock, ClockType
        from std_msgs.msg import Empty, String
        from std_srvs.srv import SetBool

        self.config, self.burners = config, tuple(config.stove)
        self._String, self._SetBool, self._Empty = String, SetBool, Empty
        self._beat = node.create_publisher(Empty, config.heartbeat.topic, 10)
        node.create_timer(config.heartbeat.period, lambda: self._beat.publish(Empty()),
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._topics = {n: node.create_publisher(String, b.name, 10)
                        for n, b in config.stove.items() if b.interface == "topic"}
        self._services = {n: node.create_client(SetBool, b.name)
                          for n, b in config.stove.items() if b.interface == "service"}
        self._logger = node.get_logger()
        #: Service burners whose driver has confirmed them on, and no off sent since.
        self._confirmed_on: set[str] = set()
        #: Per service burner, the call to switch it on that was cut short, while its off is due; the offs sent.
        self._cut_short: dict[str, object] = {}
        self._offs_after: list = []
        self._calls = threading.Lock()  # the executor's thread answers calls while the run sends them

    def set_power(self, burner: str, power: str) -> RosMotion:
        """Command one burner; the command waits, at most ``server_timeout``, for its driver."""
        return RosMotion(self._command(burner, power, time.monotonic() + self.config.server_timeout))

    def all_off(self) -> RosMotion:
        return RosMotion(self._all_off())

    def _all_off(self) -> Plan:
        """Every burner off at once, each whatever the others do (a missing driver holds up no other
        burner), all within one ``server_timeout``; then the first failure, if any."""
        failures, deadline = [], time.monotonic() + self.config.server_timeout

        def off(burner: str) -> Plan:
            try:
                yield from self._command(burner, "off", deadline)
            except HardwareFault as err:
                failures.append(err)

        yield from together(*(off(burner) for burner in self.burners))
        if failures:
            raise failures[0]

    def _command(self, burner: str, power: str, deadline: float) -> Plan:
        """One burner's command, sent once its driver listens (until the wall-clock ``deadline``): a
        command published before discovery matched the driver would be lost, leaving the burner as it
        was. A burner goes on only once the driver hears the heartbeat (and has just had a beat): its
        dead man's switch must hold from that moment."""
        name = self.config.stove[burner].name
        if power != "off":
            yield from until(lambda: self._beat.get_subscription_count() > 0, deadline,
                             f"no stove driver listens to the heartbeat on {self.config.heartbeat.topic}: its "
                             f"dead man's switch would not hold, so no burner is switched on")
            self._beat.publish(self._Empty())
        if burner in self._topics:
            publisher = self._topics[burner]
            yield from until(lambda: publisher.get_subscription_count() > 0, deadline,
                             f"no stove driver listens on {name}")
            publisher.publish(self._String(data=power))  # reliable QoS
            return
        on, client = power != "off", self._services[burner]
        yield from until(client.service_is_ready, deadline, f"stove service {name} is not available")
        with self._calls:
            future = self._call(burner, on)
        answered = False
        try:
            yield from until(future.done, deadline,
                             f"stove service {name}: no answer within {self.config.server_timeout:g} s")
            answered = True
        finally:
            if on and not answered and burner not in self._confirmed_on:
                with self._calls:
                    self._cut_short[burner] = future
                future.add_done_callback(lambda _: self._off_after_cut_short(burner, future))
        reply = future.result()
        if not reply.success:
            raise HardwareFault(f"stove refused {burner} {power}: {reply.message}")
        if on:
            self._confirmed_on.add(burner)

    def _call(self, burner: str, on: bool):
        """Send one SetBool call (holding ``_calls``). An on decides the burner's state from now on, so no
        off is due any more; an off leaves one due, since a driver that serves calls side by side may
        carry it out before an on cut short."""
        if on:
            self._cut_short.pop(burner, None)
        else:
            self._confirmed_on.discard(burner)
        return self._services[burner].call_async(self._SetBool.Request(data=on))

    def _off_after_cut_short(self, burner: str, cut_short) -> None:
        """The driver has answered an on that was cut short, so it may have switched the burner on: off
        follows, sent only now so that it comes after the on whatever the driver's threads (and after the
        safe stop's own off, never delaying it), unless an on sent since decides. A refusal is logged,
        as nothing waits for this call."""
        with self._calls:
            if self._cut_short.get(burner) is not cut_short:
                return
            del self._cut_short[burner]
            off = self._call(burner, False)
            self._offs_after.append(off)

        def refused(done) -> None:
            reply = done.result()
            if reply is not None and not reply.success:
                self._logger.warning(f"stove refused {burner} off after an on cut short: {reply.message}")

        off.add_done_callback(refused)

    def close(self) -> None:
        """Before the node goes (the run has ended): wait, at most ``server_timeout``, for the driver to
        answer each on cut short, so that its off is sent, and to answer those offs; an on still unanswered
        then is followed by its off all the same."""
        deadline = time.monotonic() + self.config.server_timeout
        while (self._cut_short or not all(off.done() for off in self._offs_after)) and time.monotonic() < deadline:
            time.sleep(0.05)
        with self._calls:
            for burner in list(self._cut_short):
                del self._cut_short[burner]
                self._call(burner, False)
                self._logger.warning(f"stove: no answer to {burner}'s on cut short within "
                                     f"{self.config.server_timeout:g} s; sent off")


class RosMotion(PlannedMotion):
    """A motion (or stove command) on the robot: every poll of `status` moves its plan on as far as the
    controllers' (or driver's) answers allow, without waiting for any."""

    @property
    def status(self) -> MotionStatus:
        self.advance()
        return self._status


def until(ready: Callable[[], bool], deadline: float, fault: str) -> Plan:
    """Wait, one poll at a time, until ``ready()``; past the wall-clock ``deadline``, a `HardwareFault`."""
    while not ready():
        if time.monotonic() > deadline:
            raise HardwareFault(fault)
        yield


def answer(future, seconds: float, what: str) -> Plan:
    """Wait, one poll at a time, for an rclpy future (at most ``seconds`` of wall time); its result."""
    yield from until(future.done, time.monotonic() + seconds, f"{what}: no answer within {seconds:g} s")
    return future.result()


def available(is_ready: Callable[[], bool], seconds: float, what: str) -> Plan:
    """Wait, one poll at a time, until an action server or service is ready (at most ``seconds``)."""
    yield from until(is_ready, time.monotonic() + seconds, f"{what} is not available within {seconds:g} s")


def goal(client, name: str, request, server_timeout: float, goal_timeout: float) -> Plan:
    """Send an action goal and wait for its result through the goal handle (rclpy's ClientGoalHandle).

    A goal still running when the plan is closed (its motion cancelled) or
    out of time is cancelled on the server (``cancel_goal_async``).
    """
    yield from available(client.server_is_ready, server_timeout, f"action server {name}")
    handle = yield from answer(client.send_goal_async(request), server_timeout, f"{name} goal")
    if not handle.accepted:
        raise HardwareFault(f"{name} rejected the goal")
    finished = False
    try:
        result = yield from answer(handle.get_result_async(), goal_timeout, f"{name} result")
        finished = True
    finally:
        if not finished:
            handle.cancel_goal_async()
    return result


class RosRobot:
    """Arms through FollowJointTrajectory, grippers through GripperCommand, targets through an IK service.

    Each verb returns a `RosMotion` whose plan sends one goal after another;
    cancelling it cancels the goal under way.
    """

    def __init__(self, node, config: RobotConfig):
        from builtin_interfaces.msg import Duration, Time
        from control_msgs.action import FollowJointTrajectory, GripperCommand
        from rclpy.action import ActionClient
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Header
        from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

        self.node, self.config = node, config
        self._types = TrajectoryTypes(JointTrajectory, JointTrajectoryPoint, Header, Time, Duration)
        self._Follow, self._Grip = FollowJointTrajectory, GripperCommand
        self._arms = {arm: ActionClient(node, FollowJointTrajectory, c.trajectory_action)
                      for arm, c in config.arms.items()}
        self._head = None if config.head is None else ActionClient(node, FollowJointTrajectory,
                                                                   config.head.trajectory_action)
        self._grippers = {arm: ActionClient(node, GripperCommand, c.gripper_action) for arm, c in config.arms.items()}
        self._joints: dict[str, float] = {}
        self._motions: list[RosMotion] = []
        self._seen: dict[str, list[float]] = {}
        node.create_subscription(JointState, "/joint_states", self._receive_joints, 10)
        if config.objects_topics is not None:
            from geometry_msgs.msg import PointStamped

            for name in config.objects:
                node.create_subscription(PointStamped, f"{config.objects_topics}/{name}",
                                         lambda m, n=name: self._seen.__setitem__(n, [m.point.x, m.point.y,
                                                                                      m.point.z]), 10)

    def _receive_joints(self, message) -> None:
        self._joints.update(zip(message.name, message.position))

    def _start(self, plan: Plan) -> RosMotion:
        motion = RosMotion(plan)
        self._motions = [m for m in self._motions if m.status is MotionStatus.RUNNING] + [motion]
        return motion

    def _goal(self, client, name: str, request) -> Plan:
        return goal(client, name, request, self.config.server_timeout, self.config.goal_timeout)

    def _arm(self, arm: str):
        if arm not in self.config.arms:
            raise HardwareFault(f"this robot has no {arm} arm")
        return self.config.arms[arm]

    def _follow(self, client, action: str, joints: list[str], target) -> Plan:
        deadline = time.monotonic() + self.config.server_timeout
        while missing := [j for j in joints if j not in self._joints]:  # the first states may be on their way
            if time.monotonic() > deadline:
                raise HardwareFault(f"no joint state for {missing[0]} on /joint_states within "
                                    f"{self.config.server_timeout:g} s")
            yield
        start = [self._joints[j] for j in joints]
        request = self._Follow.Goal(trajectory=joint_trajectory(self._types, joints, waypoints(start, target)))
        result = (yield from self._goal(client, action, request)).result
        if result.error_code != 0:
            raise HardwareFault(f"{action} aborted the motion (error {result.error_code}: {result.error_string})")

    def _move_joints(self, arm: str, target) -> Plan:
        config = self._arm(arm)
        yield from self._follow(self._arms[arm], config.trajectory_action, config.joints, target)

    def aim(self, joints: list[str], angles: list[float]) -> RosMotion:
        """Turn the head to ``angles`` (pan, tilt), alongside whatever else moves."""
        return self._start(self._follow(self._head, self.config.head.trajectory_action, joints, angles))

    def _gripper(self, arm: str, position: float) -> Plan:
        config = self._arm(arm)
        request = self._Grip.Goal()
        request.command.position, request.command.max_effort = position, config.gripper_effort
        return (yield from self._goal(self._grippers[arm], config.gripper_action, request)).result.position

    def _solve(self, arm: str, xyz) -> Plan:
        """Joint angles for the tool at ``xyz`` (gripper down) from the configured IK service."""
        from geometry_msgs.msg import PoseStamped
        from moveit_msgs.srv import GetPositionIK

        if self.config.ik_service is None:
            raise HardwareFault("Cartesian targets need 'ik_service' in the robot config")
        client = self.node.create_client(GetPositionIK, self.config.ik_service)
        yield from available(client.service_is_ready, self.config.server_timeout, f"IK service {self.config.ik_service}")
        request = GetPositionIK.Request()
        request.ik_request.group_name = f"{arm}_arm"
        target = PoseStamped()
        target.header.frame_id = "base_footprint"
        target.pose.position.x, target.pose.position.y, target.pose.position.z = (float(v) for v in xyz)
        target.pose.orientation.y = target.pose.orientation.w = math.sqrt(0.5)  # x axis pointing down
        request.ik_request.pose_stamped = target
        reply = yield from answer(client.call_async(request), self.config.server_timeout, "IK service")
        if reply.error_code.val != 1:
            raise HardwareFault(f"{arm} arm cannot reach ({xyz[0]:.2f}, {xyz[1]:.2f}, {xyz[2]:.2f})")
        solution = dict(zip(reply.solution.joint_state.name, reply.solution.joint_state.position))
        return [solution[j] for j in self._arm(arm).joints]

    def where(self, obj: str) -> np.ndarray:
        if obj not in self.config.objects:
            raise HardwareFault(f"the robot config gives no position for '{obj}' (add it under 'objects')")
        return np.array(self._seen.get(obj, self.config.objects[obj]), float)

    def _reach(self, arm: str, xyz) -> Plan:
        yield from self._move_joints(arm, (yield from self._solve(arm, xyz)))

    def pick(self, obj: str, arm: str) -> RosMotion:
        return self._start(self._pick(obj, arm))

    def _pick(self, obj: str, arm: str) -> Plan:
        spot = self.where(obj)
        yield from self._gripper(arm, self._arm(arm).gripper_open)
        yield from self._reach(arm, spot + [0, 0, 0.12])
        yield from self._reach(arm, spot)
        if (yield from self._gripper(arm, self._arm(arm).gripper_closed)) <= self._arm(arm).gripper_closed + 0.003:
            raise HardwareFault(f"nothing grasped: the {arm} gripper closed on nothing at '{obj}'")
        yield from self._reach(arm, spot + [0, 0, 0.15])
        if arm in self.config.poses.get("carry", {}):  # out of the camera's way
            yield from self._pose("carry", arm)

    def place(self, obj: str, into: str, arm: str) -> RosMotion:
        return self._start(self._place(into, arm))

    def _place(self, into: str, arm: str) -> Plan:
        yield from self._reach(arm, self.where(into) + [0, 0, 0.25])
        yield from self._gripper(arm, self._arm(arm).gripper_open)
        if arm in self.config.poses.get("tuck", {}):
            yield from self._pose("tuck", arm)

    def pour(self, obj: str, into: str, arm: str) -> RosMotion:
        return self._start(self._pour(into, arm))

    def _pour(self, into: str, arm: str) -> Plan:
        above = yield from self._solve(arm, self.where(into) + [0, 0, 0.25])
        yield from self._move_joints(arm, above)
        yield from self._move_joints(arm, above[:-1] + [above[-1] + 1.8])
        yield from self._move_joints(arm, above)

    def stir(self, target: str, times: int, arm: str) -> RosMotion:
        return self._start(self._stir(target, times, arm))

    def _stir(self, target: str, times: int, arm: str) -> Plan:
        centre = self.where(target) + [0, 0, 0.15]
        ring = [centre + 0.05 * np.array([math.cos(a), math.sin(a), 0.0]) for a in np.linspace(0, 2 * math.pi, 5)]
        yield from self._reach(arm, ring[0])
        for _ in range(times):  # a stir is a full turn around the vessel
            for point in ring[1:]:
                yield from self._reach(arm, point)

    def move_to(self, pose: str, arm: str) -> RosMotion:
        return self._start(self._pose(pose, arm))

    def _pose(self, pose: str, arm: str) -> Plan:
        if pose not in self.config.poses or arm not in self.config.poses[pose]:
            raise HardwareFault(f"the robot config has no pose '{pose}' for the {arm} arm")
        yield from self._move_joints(arm, self.config.poses[pose][arm])

    def safe_pose(self) -> RosMotion:
        """Cancel every motion still running (and so its goal), then every arm to the 'safe' pose at once."""
        for motion in self._motions:
            motion.cancel()
        self._motions = []
        arms = [arm for arm in self.config.arms if arm in self.config.poses.get("safe", {})]
        return self._start(together(*(self._pose("safe", arm) for arm in arms)))


class Ros2Backend:
    """One rclpy node, spun in a background thread, with a heartbeat while the run is alive."""

    name = "ros2"

    def __init__(self, config: RobotConfig):
        import rclpy
        from rclpy.parameter import Parameter
        from std_msgs.msg import String

        rclpy.init()
        self.node = rclpy.create_node(NODE_NAME, parameter_overrides=[
            Parameter("use_sim_time", Parameter.Type.BOOL, config.use_sim_time)])
        self._spinner = Spinner(self.node)
        if config.use_sim_time:
            self._wait_for_clock(config.server_timeout)
        self.clock = RosClock(self.node, config.use_sim_time, config.server_timeout)
        self.stove = RosStove(self.node, config)
        self.robot = RosRobot(self.node, config)
        self.camera = RosCamera(self.node, config, self.clock, self.robot)
        self._report: Callable[[dict], None] | None = None
        self._latest: dict = {}
        self.observe = Introspection(self.node).observe  # `cookbot.hal.RunObserver`
        self.operator = RosOperator(self.node)  # whom a confirm step asks, unless --yes
        if config.ground_truth_topic is not None:
            self.node.create_subscription(String, config.ground_truth_topic, self._truth, 10)

    def _wait_for_clock(self, seconds: float) -> None:
        """Simulated time reads 0 until the first /clock message: a run started then would time its
        steps from 0 and end them early. Nothing has been commanded yet, so not getting one is bad input."""
        deadline = time.monotonic() + seconds
        while self.node.get_clock().now().nanoseconds == 0:
            if time.monotonic() > deadline:
                self._shut_down()
                raise CookbotError(f"use_sim_time is set, but no /clock came within {seconds:g} s: is the "
                                   f"simulator running (cookbot sim serve), in this ROS_DOMAIN_ID?")
            time.sleep(0.01)

    def _truth(self, message) -> None:
        """A truth message; one that is not a JSON object with a numeric ``t`` is dropped (an exception
        here would end the executor's thread, and with it every ROS callback of the run)."""
        import json

        try:
            truth = json.loads(message.data)
            t = float(truth["t"])
        except (ValueError, KeyError, TypeError):
            self.node.get_logger().warning(f"{message.data[:80]!r} on the ground-truth topic is not a truth")
            return
        self._latest = {**truth, "t": self.clock.to_clock(t)}
        if self._report is not None:
            self._report(self._latest)

    def truth(self) -> dict:
        """`cookbot.hal.GroundTruth`: the latest truth from ``ground_truth_topic`` (empty without one)."""
        return {key: value for key, value in self._latest.items() if key != "t"}

    def report_truth_to(self, report: Callable[[dict], None]) -> None:
        """`cookbot.hal.GroundTruth`: a simulator's truth as it arrives on ``ground_truth_topic``, if any."""
        self._report = report

    def __enter__(self) -> Ros2Backend:
        return self

    def __exit__(self, *exc: object) -> None:
        self._report = None  # the run has ended: what comes now belongs to no run
        self.stove.close()
        time.sleep(LINGER)  # the last commands (the safe stop's) leave before the node goes
        self._shut_down()

    def _shut_down(self) -> None:
        import rclpy

        self._spinner.stop()
        self.node.destroy_node()
        rclpy.shutdown()
