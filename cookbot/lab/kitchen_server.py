"""``cookbot sim serve``: the simulated kitchen as the ROS 2 interfaces a PR2 under ROS 2 offers.

The PyBullet kitchen of the ``sim`` backend (`SimBackend`: the same scene,
food models, inverse kinematics and gripper rules) is stepped on its own
clock, ``rate`` simulated seconds per wall second, and offers:

- joint_trajectory_controller-style ``control_msgs/FollowJointTrajectory``
  servers for both arms and the head (feedback, goal tolerances, cancel,
  preemption; goals for unknown joints or outside the joint limits rejected);
- ``control_msgs/GripperCommand`` servers (closing on a handle grasps it);
- ``moveit_msgs/GetPositionIK`` on ``/compute_ik`` (the sim's solver);
- ``/joint_states``, ``/clock`` (for ``use_sim_time``), the head camera as
  ``sensor_msgs/Image`` + ``CameraInfo`` at 10 Hz of simulated time;
- a stove driver node keeping docs/ros2.md's contract (every burner off at
  its start and shutdown, and when no heartbeat came for ``dead_man`` wall
  seconds);
- the ground truth as JSON on ``/kitchen/truth`` every 5 simulated seconds,
  and where each object is (what a perception node would say) on
  ``/kitchen/objects/NAME``.

Faults can be switched on (`Faults`) to test what an executive does with
them over real DDS.
"""

from __future__ import annotations

import json
import math
import threading
import time
from dataclasses import dataclass

import numpy as np

from cookbot.hal import ARM_JOINTS, POWERS
from cookbot.hal.ros2.spinner import Spinner
from cookbot.hal.sim.backend import STEP, SimBackend
from cookbot.hal.sim.hands import CLOSED, GRASPABLE, HOLDING, OPEN, VESSELS, Hands, grasp_point
from cookbot.hal.sim.world import BURNERS

TRUTH_TOPIC = "/kitchen/truth"
OBJECTS_TOPICS = "/kitchen/objects"  # + /NAME: geometry_msgs/PointStamped, each object's grasp point (vessels: base)
HEAD_JOINTS = ("head_pan_joint", "head_tilt_joint")
GAP_PER_RADIAN = 0.18  # m of gripper gap per radian of finger joint (0.09 m open at 0.5 rad)
GOAL_TOLERANCE = 0.02  # rad, where a goal gives none
GOAL_TIME_TOLERANCE = 1.0  # s after the trajectory's end, where a goal gives none
CAMERA_FPS = 10.0


@dataclass(frozen=True)
class Faults:
    """Faults the kitchen can be told to show, for testing an executive against them."""

    reject_arm_goals: bool = False
    abort_arm_goals_after: float | None = None  # s of simulated time into every arm goal
    camera_silent_after: float | None = None  # simulated time from which no image is published


def _stamp(seconds: float):
    from builtin_interfaces.msg import Time

    sec, nanosec = divmod(int(round(seconds * 1e9)), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def _seconds(duration) -> float:
    return duration.sec + duration.nanosec * 1e-9


class _Goal:
    """A trajectory goal being tracked: where the joints must be when, and how it ended."""

    def __init__(self, handle, times: np.ndarray, points: np.ndarray, start: np.ndarray, goal_tolerance: np.ndarray,
                 time_tolerance: float):
        self.handle = handle
        self.times, self.points = np.concatenate([[0.0], times]), np.vstack([start, points])
        self.goal_tolerance, self.time_tolerance = goal_tolerance, time_tolerance
        self.elapsed, self.desired, self.actual = 0.0, start.copy(), start.copy()
        self.ended = threading.Event()
        self.outcome: tuple[str, int, str] | None = None  # (succeed|abort|canceled, error code, why)

    def end(self, how: str, code: int = 0, why: str = "") -> None:
        """The goal's outcome, once: the first to end it (the sim loop, a preemption, the shutdown) wins."""
        if self.outcome is None:
            self.outcome = (how, code, why)
            self.ended.set()


class TrajectoryController:
    """One joint_trajectory_controller: a FollowJointTrajectory server for a group of joints, tracked on
    simulated time at each joint's velocity limit."""

    def __init__(self, server: KitchenServer, action: str, joints: tuple[str, ...], is_arm: bool,
                 offsets: tuple[float, ...] | None = None):
        from control_msgs.action import FollowJointTrajectory
        from rclpy.action import ActionServer, CancelResponse, GoalResponse

        self.server, self.action, self.joints, self.is_arm = server, action, joints, is_arm
        self._type, self._goal = FollowJointTrajectory, None
        self._Accept, self._Cancel = GoalResponse, CancelResponse
        kitchen = server.sim.kitchen
        self.lower, self.upper = server.sim.robot.limits(joints)
        info = [kitchen.p.getJointInfo(kitchen.robot, kitchen.joints[j], physicsClientId=kitchen.client)
                for j in joints]
        self.speed = np.array([i[11] if i[11] > 0 else 1.0 for i in info])
        self.offsets = np.zeros(len(joints)) if offsets is None else np.array(offsets)
        ActionServer(server.node, FollowJointTrajectory, action, execute_callback=self._execute,
                     goal_callback=self._judge, cancel_callback=self._cancel, callback_group=server.group)

    def positions(self) -> np.ndarray:
        kitchen = self.server.sim.kitchen
        return np.array([kitchen.joint(j) for j in self.joints]) - self.offsets

    def _set(self, q: np.ndarray) -> None:
        for name, value in zip(self.joints, q + self.offsets):
            self.server.sim.kitchen.set_joint(name, float(value))

    def _problem(self, trajectory) -> str | None:
        if self.is_arm and self.server.faults.reject_arm_goals:
            return "the controller is told to reject arm goals (fault)"
        if sorted(trajectory.joint_names) != sorted(self.joints):
            return f"joints {list(trajectory.joint_names)} are not this controller's {list(self.joints)}"
        if not trajectory.points:
            return "the trajectory has no points"
        times = [_seconds(p.time_from_start) for p in trajectory.points]
        if any(b <= a for a, b in zip(times, times[1:])) or times[0] < 0:
            return "time_from_start must increase"
        order = [list(trajectory.joint_names).index(j) for j in self.joints]
        for point in trajectory.points:
            q = np.asarray(point.positions, float)
            if len(q) != len(self.joints) or not np.all(np.isfinite(q)):
                return "every point needs a finite position for every joint"
            q = q[order]
            if np.any(q < self.lower - 1e-6) or np.any(q > self.upper + 1e-6):
                return "a point lies outside the joint limits"
        return None

    def _judge(self, request):
        problem = self._problem(request.trajectory)
        if problem:
            self.server.node.get_logger().warning(f"{self.action}: goal rejected: {problem}")
            return self._Accept.REJECT
        return self._Accept.ACCEPT

    def _cancel(self, handle):
        self.server.node.get_logger().info(f"{self.action}: cancel requested")
        return self._Cancel.ACCEPT

    def _execute(self, handle):
        trajectory, request = handle.request.trajectory, handle.request
        order = [list(trajectory.joint_names).index(j) for j in self.joints]
        times = np.array([_seconds(p.time_from_start) for p in trajectory.points])
        points = np.array([np.asarray(p.positions, float)[order] for p in trajectory.points])
        tolerance = np.full(len(self.joints), GOAL_TOLERANCE)
        for t in request.goal_tolerance:
            if t.name in self.joints and t.position > 0:
                tolerance[self.joints.index(t.name)] = t.position
        time_tolerance = _seconds(request.goal_time_tolerance) or GOAL_TIME_TOLERANCE
        with self.server.lock:
            goal = _Goal(handle, times, points, self.positions(), tolerance, time_tolerance)
            if self._goal is not None and self._goal.handle.is_cancel_requested:
                self._goal.end("canceled", 0, "cancelled")
            elif self._goal is not None:
                self._goal.end("abort", self._type.Result.INVALID_GOAL, "preempted by a newer goal")
            self._goal = goal
        feedback = self._type.Feedback()
        feedback.joint_names = list(self.joints)
        while not goal.ended.wait(0.05):
            if self.server.stopped:
                goal.end("abort", self._type.Result.INVALID_GOAL, "the kitchen is shutting down")
                break
            with self.server.lock:
                feedback.header.stamp = _stamp(self.server.sim.kitchen.now)
                feedback.desired.positions, feedback.actual.positions = list(goal.desired), list(goal.actual)
                feedback.error.positions = list(goal.desired - goal.actual)
            handle.publish_feedback(feedback)
        how, code, why = goal.outcome
        if how != "succeed":
            self.server.node.get_logger().info(f"{self.action}: goal {how}{': ' + why if why else ''}")
        getattr(handle, how)()
        return self._type.Result(error_code=code, error_string=why)

    def step(self, dt: float) -> None:
        """Move the joints on by ``dt`` simulated seconds towards the trajectory (called with the lock held)."""
        goal = self._goal
        if goal is None:
            return
        if goal.ended.is_set():
            self._goal = None
            return
        if goal.handle.is_cancel_requested:
            goal.end("canceled", 0, "cancelled")  # the joints stop where they are
            return
        goal.elapsed += dt
        fault = self.server.faults.abort_arm_goals_after
        if self.is_arm and fault is not None and goal.elapsed >= fault:
            goal.end("abort", self._type.Result.PATH_TOLERANCE_VIOLATED,
                     f"aborted {goal.elapsed:.1f} s into the motion (fault)")
            return
        goal.desired = np.array([np.interp(goal.elapsed, goal.times, goal.points[:, j])
                                 for j in range(len(self.joints))])
        current = self.positions()
        goal.actual = current + np.clip(goal.desired - current, -self.speed * dt, self.speed * dt)
        self._set(goal.actual)
        if goal.elapsed >= goal.times[-1] - 1e-9:
            if np.all(np.abs(goal.actual - goal.points[-1]) <= goal.goal_tolerance):
                goal.end("succeed")
            elif goal.elapsed > goal.times[-1] + goal.time_tolerance:
                goal.end("abort", self._type.Result.GOAL_TOLERANCE_VIOLATED,
                         f"joints {np.max(np.abs(goal.actual - goal.points[-1])):.3f} rad from the goal "
                         f"{goal.time_tolerance:g} s after the trajectory's end")


class GripperController:
    """A GripperCommand server for one gripper: the fingers move on simulated time; closing on a handle
    stalls on it and grasps it (`Hands`)."""

    SPEED = 1.0  # rad/s of finger joint

    def __init__(self, server: KitchenServer, arm: str):
        from control_msgs.action import GripperCommand
        from rclpy.action import ActionServer, CancelResponse

        self.server, self.arm, self._type = server, arm, GripperCommand
        self._target: float | None = None
        self._done = threading.Event()
        self._result = None
        self._lock = threading.Lock()  # one goal at a time
        ActionServer(server.node, GripperCommand, f"/{arm[0]}_gripper_controller/gripper_action",
                     execute_callback=self._execute, cancel_callback=lambda handle: CancelResponse.ACCEPT,
                     callback_group=server.group)

    @property
    def hands(self) -> Hands:
        return self.server.sim.robot.hands

    def _execute(self, handle):
        with self._lock:
            with self.server.lock:
                self._done.clear()
                self._target = float(np.clip(handle.request.command.position / GAP_PER_RADIAN, CLOSED, OPEN))
                if self._target > self.hands.opening(self.arm):
                    self.hands.open(self.arm)  # opening lets go at once
            while not self._done.wait(0.05):
                if self.server.stopped:
                    handle.abort()
                    return self._type.Result(position=self.hands.opening(self.arm) * GAP_PER_RADIAN)
                if handle.is_cancel_requested:
                    with self.server.lock:
                        self._target = None
                    handle.canceled()
                    return self._type.Result(position=self.hands.opening(self.arm) * GAP_PER_RADIAN)
            handle.succeed()
            return self._result

    def step(self, dt: float) -> None:
        if self._target is None:
            return
        hands, arm = self.hands, self.arm
        goal = self._target
        if goal < HOLDING and (hands.held[arm] is not None or hands.within_reach(arm)):
            goal = HOLDING  # the fingers stop on the handle
        now = hands.opening(arm)
        after = now + float(np.clip(goal - now, -self.SPEED * dt, self.SPEED * dt))
        hands.fingers(arm, after)
        if abs(after - goal) > 1e-9:
            return
        stalled = goal > self._target
        if stalled and hands.held[arm] is None:
            hands.close(arm)
        self._result = self._type.Result(position=after * GAP_PER_RADIAN, effort=50.0 if stalled else 0.0,
                                         stalled=stalled, reached_goal=not stalled)
        self._target = None
        self._done.set()


class StoveDriver:
    """The stove as a lab's driver node would run it: a ``std_msgs/String`` power word per burner on
    ``/stove/<burner>/power``, and the dead man's switch on the heartbeat (wall time)."""

    def __init__(self, node, sim: SimBackend, lock: threading.Lock, heartbeat: str, dead_man: float):
        from rclpy.clock import Clock, ClockType
        from std_msgs.msg import Empty, String

        self.node, self.sim, self.lock, self.dead_man = node, sim, lock, dead_man
        self._alive_at: float | None = None  # the last heartbeat, or a command granted grace since
        self._graced = False  # whether the heartbeat's present silence has had its grace
        self.all_off("the driver started")
        for burner in BURNERS:
            node.create_subscription(String, f"/stove/{burner}/power",
                                     lambda message, b=burner: self._command(b, message.data), 10)
        node.create_subscription(Empty, heartbeat, lambda message: self._beat(), 10)
        node.create_timer(0.05, self._watch, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _beat(self) -> None:
        self._alive_at, self._graced = time.monotonic(), False

    def _silent(self) -> bool:
        return self._alive_at is None or time.monotonic() - self._alive_at > self.dead_man

    def _command(self, burner: str, power: str) -> None:
        if power not in POWERS:
            self.node.get_logger().warning(f"stove: '{power}' for {burner} is not one of {', '.join(POWERS)}")
            return
        if power != "off" and self._silent() and not self._graced:
            # A run's first beat travels on another topic and may come after its first on, even when the last
            # beat heard was a run before: dead_man s of grace, once per silence (a silent sender gets no more).
            self._alive_at, self._graced = time.monotonic(), True
        with self.lock:
            self.sim.stove.set_power(burner, power)
        self.node.get_logger().info(f"stove: {burner} {power}")

    def _watch(self) -> None:
        if self._silent() and any(p != "off" for p in self.sim.kitchen.power.values()):
            self.all_off(f"no heartbeat for {self.dead_man:g} s")

    def all_off(self, why: str) -> None:
        with self.lock:
            self.sim.stove.all_off()
        self.node.get_logger().info(f"stove: every burner off ({why})")


class KitchenServer:
    """The kitchen and its ROS 2 nodes, stepped by `run` in the calling thread."""

    def __init__(self, seed: int = 0, rate: float = 1.0, camera_size: int = 224, faults: Faults = Faults(),
                 heartbeat: str = "/cookbot/heartbeat", dead_man: float = 2.0):
        import rclpy
        from rclpy.callback_groups import ReentrantCallbackGroup
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import CameraInfo, Image, JointState
        from std_msgs.msg import String

        self.rate, self.camera_size, self.faults = rate, camera_size, faults
        self.sim = SimBackend(seed=seed)
        self.lock = threading.Lock()
        self._stopped = threading.Event()
        rclpy.init(args=[])
        self.node = rclpy.create_node("pr2_kitchen")
        self.stove_node = rclpy.create_node("stove_driver")
        self.group = ReentrantCallbackGroup()
        kitchen = self.sim.kitchen
        kitchen.aim_head(kitchen.position("pot"))
        self.controllers = [
            TrajectoryController(self, f"/{side}_arm_controller/follow_joint_trajectory",
                                 tuple(f"{side}_{j}_joint" for j in ARM_JOINTS), is_arm=True) for side in "rl"]
        self.controllers.append(TrajectoryController(self, "/head_traj_controller/follow_joint_trajectory",
                                                     HEAD_JOINTS, is_arm=False,
                                                     offsets=kitchen.variation.head_offset))
        self.grippers = [GripperController(self, arm) for arm in ("right", "left")]
        self._ik()
        self.stove = StoveDriver(self.stove_node, self.sim, self.lock, heartbeat, dead_man)
        self._clock = self.node.create_publisher(Clock, "/clock", 10)
        self._joints = self.node.create_publisher(JointState, "/joint_states", 10)
        self._image = self.node.create_publisher(Image, "/head_camera/image_raw", 10)
        self._info = self.node.create_publisher(CameraInfo, "/head_camera/camera_info", 10)
        self._truth = self.node.create_publisher(String, TRUTH_TOPIC, 10)
        from geometry_msgs.msg import PointStamped

        self._PointStamped = PointStamped
        self._objects = {name: self.node.create_publisher(PointStamped, f"{OBJECTS_TOPICS}/{name}", 10)
                         for name in (*GRASPABLE, *VESSELS) if name in kitchen.bodies}
        self._Clock, self._JointState, self._Image, self._CameraInfo = Clock, JointState, Image, CameraInfo
        self.sim.report_truth_to(lambda truth: self._truth.publish(
            String(data=json.dumps({"t": round(kitchen.now, 3), **truth}))))
        self._spinner = Spinner(self.node, self.stove_node, threads=8)

    def _ik(self) -> None:
        from moveit_msgs.msg import MoveItErrorCodes
        from moveit_msgs.srv import GetPositionIK

        def solve(request, response):
            ik = request.ik_request
            arm = ik.group_name.removesuffix("_arm")
            position = ik.pose_stamped.pose.position
            if arm not in ("left", "right"):
                response.error_code.val = MoveItErrorCodes.INVALID_GROUP_NAME
                return response
            try:
                with self.lock:
                    q = self.sim.robot.solve(arm, (position.x, position.y, position.z))
            except Exception as err:  # the solver's "cannot reach" fault
                self.node.get_logger().info(f"/compute_ik: {err}")
                response.error_code.val = MoveItErrorCodes.NO_IK_SOLUTION
                return response
            response.solution.joint_state.name = [f"{arm[0]}_{j}_joint" for j in ARM_JOINTS]
            response.solution.joint_state.position = [float(v) for v in q]
            response.error_code.val = MoveItErrorCodes.SUCCESS
            return response

        self.node.create_service(GetPositionIK, "/compute_ik", solve, callback_group=self.group)

    def _publish(self, now: float, frame: bool) -> None:
        stamp = _stamp(now)
        self._clock.publish(self._Clock(clock=stamp))
        kitchen = self.sim.kitchen
        names = [j for c in self.controllers for j in c.joints]
        state = self._JointState(name=names, position=[float(v) for c in self.controllers for v in c.positions()])
        state.header.stamp = stamp
        self._joints.publish(state)
        if not frame:
            return
        for name, publisher in self._objects.items():  # what a perception node would say
            where = grasp_point(kitchen, name) if name in GRASPABLE else kitchen.position(name)
            point = self._PointStamped()
            point.header.stamp, point.header.frame_id = stamp, "base_footprint"
            point.point.x, point.point.y, point.point.z = (float(v) for v in where)
            publisher.publish(point)
        size = self.camera_size
        image = self._Image(height=size, width=size, encoding="rgb8", is_bigendian=0, step=3 * size,
                            data=kitchen.render(size).tobytes())
        image.header.stamp, image.header.frame_id = stamp, "wide_stereo_optical_frame"
        focal = size / 2 / math.tan(math.radians(25))  # the camera's 50 degree field of view
        info = self._CameraInfo(height=size, width=size, distortion_model="plumb_bob", d=[0.0] * 5,
                                k=[focal, 0, size / 2, 0, focal, size / 2, 0, 0, 1],
                                r=[1.0, 0, 0, 0, 1, 0, 0, 0, 1], p=[focal, 0, size / 2, 0, 0, focal, size / 2, 0, 0, 0, 1, 0])
        info.header = image.header
        self._image.publish(image)
        self._info.publish(info)

    def run(self, until: float | None = None) -> None:
        """Step the kitchen, ``rate`` simulated seconds per wall second (as fast as it can when it falls
        behind), until `stop` or simulated time ``until``. Once only."""
        start, next_frame, silent = time.monotonic(), 0.0, self.faults.camera_silent_after
        while not self._stopped.is_set():
            with self.lock:
                for controller in (*self.controllers, *self.grippers):
                    controller.step(STEP)
                for arm in ("right", "left"):
                    self.sim.robot.hands.follow(arm)
                self.sim.kitchen.advance(STEP)
                now = self.sim.kitchen.now
                frame = now + 1e-9 >= next_frame and (silent is None or now < silent)
                if frame:
                    next_frame += 1.0 / CAMERA_FPS
                self._publish(now, frame)
            if until is not None and now >= until:
                break
            self._stopped.wait(max(start + now / self.rate - time.monotonic(), 0.0))

    def stop(self) -> None:
        self._stopped.set()

    @property
    def stopped(self) -> bool:
        return self._stopped.is_set()

    def close(self) -> None:
        """The stove driver's last act: every burner off; then the nodes go."""
        import rclpy

        self.stop()
        self.stove.all_off("the driver is shutting down")
        time.sleep(0.2)  # goals still running end (aborted) and their threads return
        self._spinner.stop()
        for node in (self.node, self.stove_node):
            node.destroy_node()
        rclpy.try_shutdown()
        self.sim.kitchen.close()
