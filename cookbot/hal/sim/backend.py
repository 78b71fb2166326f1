"""The ``sim`` backend: the PR2 in the PyBullet kitchen, on simulated time.

The clock is the kitchen's: sleeping steps the robot's motions and the
food models together, so a recipe runs as fast as the CPU allows, in
slices the run loop can interrupt. The camera renders the head camera
only when a frame is due (10 per simulated second) while a ``wait_until``
reads it, aimed where the step says it looks. A robot verb returns a
motion at once, which moves the arm smoothly in joint space as the clock
steps (both arms at once, the food cooking meanwhile) until it ends or is
cancelled. Ground truth goes to whoever asked (`SimBackend.report_truth_to`)
every 5 simulated seconds.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from cookbot.hal import ARM_JOINTS, POWERS, SLEEP_SLICE, Frame, HardwareFault, MotionStatus, Vocabulary
from cookbot.hal.motions import Finished, Plan, PlannedMotion, together
from cookbot.hal.sim.hands import GRASPABLE, OPEN, VESSELS, Hands, grasp_point
from cookbot.hal.sim.world import BURNERS, TUCKED, Kitchen, Variation, mirrored

#: Named arm poses (right arm; the left mirrors).
POSES = {"tuck": TUCKED, "safe": TUCKED, "home": TUCKED, "ready": (-0.3, 0.5, 0.0, -1.6, 0.0, -0.6, 0.0)}
#: What the kitchen can set out (`Kitchen`'s items; a recipe's ``needs:`` picks some).
ITEMS = ("pot", "pan", "butter", "egg", "onion", "broccoli", "spatula")
#: What the kitchen sets out for a recipe without ``needs:``: the broccoli recipe's.
BROCCOLI_KITCHEN = ("pot", "pan", "butter", "broccoli", "spatula")
#: What a recipe may name in this kitchen (`cookbot validate --backend sim` checks it): what the robot handles,
#: what else the head can look at, and the item of ``needs:`` that sets out each (the rest is always there).
VOCABULARY = Vocabulary(
    burners=tuple(BURNERS), objects=(*GRASPABLE, *VESSELS), poses=tuple(POSES), items=ITEMS,
    default_items=BROCCOLI_KITCHEN,
    set_out_by={"pot": "pot", "water": "pot", "pan": "pan", "pan_handle": "pan", "egg_white": "egg",
                "egg_yolk": "egg", "broccoli_sieve": "broccoli", "spatula": "spatula"},
    set_out_in={"butter": "pan", "egg": "pan", "onion": "pan"},
    sights=("stove", "counter", *(f"burner_{name}" for name in BURNERS), "water", "pan_handle", "egg_white",
            "egg_yolk"))
IK_TOLERANCE = 0.03  # m: a target the arm gets no closer to than this is unreachable
TRUTH_EVERY = 5.0  # s of simulated time between sim_truth events
STEP = 0.1  # s: the longest step of simulated time
RECORDING_SIZE = 224  # px: the side of `cookbot sim record`'s frames, which recognizers are calibrated on
OVERSAMPLE = 1.5  # the head camera renders this many times the encoder's input side (`camera_size`)


def camera_size(frame_size: int | None) -> int:
    """The side the head camera renders at for an encoder that takes ``frame_size`` px (None: no encoder).

    TinyRenderer does not antialias, so the camera renders 1.5 times the
    encoder's side and the encoder's own resize smooths the edges, as it
    does on the 224 px frames its recognizers were calibrated on; never
    more than those (docs/sim.md, "What the camera sees").
    """
    return RECORDING_SIZE if frame_size is None else min(math.ceil(OVERSAMPLE * frame_size), RECORDING_SIZE)


class SimClock:
    """Simulated time: `sleep_until` steps the kitchen 0.1 s at a time, for at most `SLEEP_SLICE` of wall time.

    Each step moves the robot's motions on first, then the food: both arms,
    the stove and the camera's view all move on together. A long wait is
    many calls, each returning to the run loop, which sees a signal between
    them; the steps are the same however they are split.
    """

    def __init__(self, kitchen: Kitchen, robot: SimRobot):
        self.kitchen, self.robot = kitchen, robot

    def now(self) -> float:
        return self.kitchen.now

    def sleep_until(self, t: float) -> None:
        until = time.monotonic() + SLEEP_SLICE
        while self.kitchen.now < t and time.monotonic() < until:
            dt = min(STEP, t - self.kitchen.now)
            self.robot.step(dt)
            self.kitchen.advance(dt)
            if t - self.kitchen.now < 1e-9:  # land exactly on t, whatever the rounding of the steps
                self.kitchen.now = t


class SimStove:
    """The kitchen's burners, set at once: every command has ended when it returns."""

    def __init__(self, kitchen: Kitchen):
        self.kitchen = kitchen
        self.burners = tuple(BURNERS)

    def set_power(self, burner: str, power: str) -> Finished:
        if power not in POWERS:
            raise HardwareFault(f"unknown power '{power}'")
        self.kitchen.power[burner] = power
        return Finished()

    def all_off(self) -> Finished:
        for burner in self.burners:
            self.kitchen.power[burner] = "off"
        return Finished()


class SimCamera:
    """The head camera at 10 frames per simulated second, rendered only when read."""

    def __init__(self, kitchen: Kitchen, fps: float = 10.0, size: int = RECORDING_SIZE):
        self.kitchen, self.period, self.size = kitchen, 1.0 / fps, size
        self._next = 0.0

    def watch(self, recognizer: str, look_at: str | None) -> None:
        """Aim the head at ``look_at`` (an object in the kitchen; None: stay as aimed); a frame is due now."""
        if look_at is not None:
            if look_at not in self.kitchen.bodies:
                raise HardwareFault(f"'{recognizer}' looks at '{look_at}', but there is no '{look_at}' in this "
                                    f"kitchen")
            self.kitchen.aim_head(self.kitchen.position(look_at))
        self._next = self.kitchen.now

    def read(self) -> Frame | None:
        if self.kitchen.now + 1e-9 < self._next:
            return None
        self._next = self.kitchen.now + self.period
        return Frame(self.kitchen.render(self.size), self.kitchen.now)

    def next_frame_time(self) -> float | None:
        return self._next


class SimRobot:
    """Arm actions by inverse kinematics and smooth joint-space motion; the grippers' effects are `Hands`'.

    Each verb returns a `PlannedMotion` at once; `step` (called by the sim
    clock) moves every running motion on, so two arms move at the same time.
    """

    def __init__(self, kitchen: Kitchen):
        self.kitchen = kitchen
        self._motions: list[PlannedMotion] = []
        self.hands = Hands(kitchen)
        p, k = kitchen.p, kitchen
        self._movable = [i for i in range(p.getNumJoints(k.robot, physicsClientId=k.client))
                         if p.getJointInfo(k.robot, i, physicsClientId=k.client)[2] != p.JOINT_FIXED]
        info = [p.getJointInfo(k.robot, i, physicsClientId=k.client) for i in self._movable]
        self._lower = [j[8] if j[8] < j[9] else -math.pi for j in info]
        self._upper = [j[9] if j[8] < j[9] else math.pi for j in info]
        self._names = [j[1].decode() for j in info]

    def limits(self, joints) -> tuple[np.ndarray, np.ndarray]:
        """The named joints' lower and upper limits (a continuous joint has none: -inf, inf)."""
        kitchen = self.kitchen
        info = [kitchen.p.getJointInfo(kitchen.robot, kitchen.joints[j], physicsClientId=kitchen.client)
                for j in joints]
        continuous = np.array([i[8] >= i[9] for i in info])
        return (np.where(continuous, -np.inf, [i[8] for i in info]),
                np.where(continuous, np.inf, [i[9] for i in info]))

    def solve(self, arm: str, target, down: bool = True) -> tuple[float, ...]:
        """Joint angles putting the tool frame at ``target``, the gripper pointing down where it can; or a fault.

        Damped least squares on this arm's seven joints (PyBullet's Jacobian),
        within the joint limits; the result is checked by forward kinematics.
        """
        k, p, side = self.kitchen, self.kitchen.p, Hands.side(arm)
        link = k.links[f"{side}_gripper_tool_frame"]
        mine = [self._names.index(f"{side}_{n}_joint") for n in ARM_JOINTS]
        lower, upper = np.array(self._lower)[mine], np.array(self._upper)[mine]
        goal = np.array(p.getMatrixFromQuaternion(p.getQuaternionFromEuler((0, math.pi / 2, 0)))).reshape(3, 3)
        target = np.asarray(target, float)
        before = k.arm(side)
        ready = POSES["ready"] if side == "r" else mirrored(POSES["ready"])
        best, reached = None, np.inf
        # From where the arm is, then from a neutral pose; the gripper pointing down
        # if it can, else anyhow (position first: a stir or a pour tolerates a tilt).
        for start, upright in ((before, down), (ready, down), (before, False), (ready, False)):
            q = np.clip(np.array(start), lower, upper)
            for _ in range(150):
                k.set_arm(side, q)
                position, orientation = k.link_pose(f"{side}_gripper_tool_frame")
                error = target - position
                rotation = np.array(p.getMatrixFromQuaternion(orientation)).reshape(3, 3)
                turn = 0.5 * sum(np.cross(rotation[:, i], goal[:, i]) for i in range(3)) if upright else np.zeros(3)
                if np.linalg.norm(error) < 1e-3 and np.linalg.norm(turn) < 1e-2:
                    break
                angles = [k.joint(name) for name in self._names]
                linear, angular = p.calculateJacobian(k.robot, link, [0, 0, 0], angles, [0.0] * len(angles),
                                                      [0.0] * len(angles), physicsClientId=k.client)
                jacobian = np.vstack([np.array(linear)[:, mine], 0.2 * np.array(angular)[:, mine]])
                residual = np.concatenate([error, 0.2 * turn])
                step = jacobian.T @ np.linalg.solve(jacobian @ jacobian.T + 1e-3 * np.eye(6), residual)
                q = np.clip(q + np.clip(step, -0.3, 0.3), lower, upper)
            k.set_arm(side, q)
            distance = float(np.linalg.norm(k.link_pose(f"{side}_gripper_tool_frame")[0] - target))
            if distance < reached:
                best, reached = q, distance
            if reached <= IK_TOLERANCE:
                break
        q = best
        k.set_arm(side, before)
        if reached > IK_TOLERANCE:
            raise HardwareFault(f"{arm} arm cannot reach ({target[0]:.2f}, {target[1]:.2f}, {target[2]:.2f}): "
                                f"closest {reached * 100:.0f} cm away")
        return tuple(float(v) for v in q)

    def _start(self, plan: Plan) -> PlannedMotion:
        motion = PlannedMotion(plan)
        if motion.status is MotionStatus.RUNNING:
            self._motions.append(motion)
        return motion

    def step(self, dt: float) -> None:
        """Move every running motion on by ``dt`` simulated seconds."""
        for motion in list(self._motions):
            motion.advance(dt)
        self._motions = [m for m in self._motions if m.status is MotionStatus.RUNNING]

    def _move(self, arm: str, q, speed: float = 0.8) -> Plan:
        """Interpolate the arm to ``q`` in joint space as time is sent in; what it holds moves with it."""
        k, side = self.kitchen, Hands.side(arm)
        start = np.array(k.arm(side))
        goal = np.array(q)
        duration = max(float(np.max(np.abs(goal - start))) / speed, 0.3)
        elapsed = 0.0
        while elapsed < duration - 1e-9:
            dt = yield
            elapsed += dt
            s = 0.5 - 0.5 * math.cos(math.pi * min(elapsed / duration, 1.0))  # smooth start and stop
            k.set_arm(side, start + s * (goal - start))
            self.hands.follow(arm)

    def pick(self, obj: str, arm: str) -> PlannedMotion:
        return self._start(self._pick(obj, arm))

    def _pick(self, obj: str, arm: str) -> Plan:
        if self.hands.held[arm] is not None:
            raise HardwareFault(f"the {arm} gripper already holds '{self.hands.held[arm]}'")
        if obj not in self.kitchen.bodies:
            raise HardwareFault(f"there is no '{obj}' in this kitchen")
        grasp = grasp_point(self.kitchen, obj)
        self.hands.fingers(arm, OPEN)
        yield from self._move(arm, self.solve(arm, grasp + [0, 0, 0.12]))
        yield from self._move(arm, self.solve(arm, grasp))
        if self.hands.close(arm) != obj:
            self.hands.open(arm)  # what it closed on instead, if anything, is let go again
            self.hands.fingers(arm, 0.0)
            raise HardwareFault(f"nothing grasped: the {arm} gripper closed on nothing at '{obj}'")
        yield from self._move(arm, self.solve(arm, grasp + [0, 0, 0.15]))
        yield from self._move(arm, self.solve(arm, self._carry_point(arm)))

    @staticmethod
    def _carry_point(arm: str) -> np.ndarray:
        """Where a held object waits: beside the body, out of the head camera's view of the stove."""
        return np.array([0.3, 0.5 if arm == "left" else -0.5, 1.1])

    def _over(self, container: str) -> np.ndarray:
        if container not in self.kitchen.bodies:
            raise HardwareFault(f"there is no '{container}' in this kitchen")
        return self.kitchen.position(container) + np.array([0.0, 0.0, 0.25])

    def place(self, obj: str, into: str, arm: str) -> PlannedMotion:
        return self._start(self._place(obj, into, arm))

    def _place(self, obj: str, into: str, arm: str) -> Plan:
        if self.hands.held[arm] != obj:
            raise HardwareFault(f"the {arm} gripper does not hold '{obj}'")
        yield from self._move(arm, self.solve(arm, self._over(into)))
        self.hands.open(arm)
        yield from self._pose("tuck", arm)

    def pour(self, obj: str, into: str, arm: str) -> PlannedMotion:
        return self._start(self._pour(obj, into, arm))

    def _pour(self, obj: str, into: str, arm: str) -> Plan:
        if self.hands.held[arm] != obj:
            raise HardwareFault(f"the {arm} gripper does not hold '{obj}'")
        q = self.solve(arm, self._over(into))
        yield from self._move(arm, q)
        yield from self._move(arm, (*q[:6], q[6] + 1.8))  # the wrist roll tips the florets out
        yield from self._move(arm, q)

    def stir(self, target: str, times: int, arm: str) -> PlannedMotion:
        return self._start(self._stir(target, times, arm))

    def _stir(self, target: str, times: int, arm: str) -> Plan:
        centre = self._over(target) - [0, 0, 0.1]  # the spatula reaches the rest of the way down
        ring = [centre + 0.05 * np.array([math.cos(a), math.sin(a), 0.0]) for a in np.linspace(0, 2 * math.pi, 5)]
        yield from self._move(arm, self.solve(arm, ring[0]), speed=2.0)
        for _ in range(times):  # each full turn around the pan is a stir (`Hands`)
            for point in ring[1:]:
                yield from self._move(arm, self.solve(arm, point), speed=2.0)

    def move_to(self, pose: str, arm: str) -> PlannedMotion:
        return self._start(self._pose(pose, arm))

    def _pose(self, pose: str, arm: str) -> Plan:
        if pose not in POSES:
            raise HardwareFault(f"unknown pose '{pose}' (known: {', '.join(POSES)})")
        yield from self._move(arm, POSES[pose] if arm == "right" else mirrored(POSES[pose]))

    def safe_pose(self) -> PlannedMotion:
        """Stop every motion where it is, then both arms to the safe pose together."""
        for motion in self._motions:
            motion.cancel()
        self._motions = []
        return self._start(together(self._pose("safe", "right"), self._pose("safe", "left")))


def _moment(t: float | None) -> float | None:
    """A ground truth's moment to the microsecond, as the journal's clock times (the simulated time is a sum of
    steps, 457.4000000000355 s unrounded); None before it happens."""
    return None if t is None else round(t, 6)


class SimBackend:
    """The kitchen for a recipe: pot of water, pan with butter, a sieve of broccoli and a spatula.

    ``frame_size`` is the side of the images the recognizers' encoder takes;
    the head camera renders at `camera_size` of it.
    """

    name = "sim"

    def __init__(self, seed: int = 0, gui: bool = False,
                 items: frozenset[str] = frozenset(BROCCOLI_KITCHEN),
                 frame_size: int | None = None):
        self.kitchen = Kitchen(set(items), Variation.from_seed(seed), seed, gui)
        self.robot = SimRobot(self.kitchen)
        self.clock = SimClock(self.kitchen, self.robot)
        self.kitchen.observer = self._observe
        self._next_truth = 0.0
        self.stove = SimStove(self.kitchen)
        self.camera = SimCamera(self.kitchen, size=camera_size(frame_size))
        self._report: Callable[[dict], None] | None = None

    def truth(self) -> dict:
        """The simulator's ground truth, for scoring recognizers against it."""
        c = self.kitchen.contents
        truth: dict = {"burners": dict(self.kitchen.power)}
        if c.water is not None:
            truth.update(water_temperature=round(c.water.temperature, 2), water_mass=round(c.water.mass, 4),
                         boiling_since=_moment(c.water.boil_started_at), bubbles=round(c.water.bubbles, 3))
        if c.pan is not None:
            truth["pan_temperature"] = round(c.pan.temperature, 2)
        if c.butter is not None:
            truth.update(butter_melted=round(c.butter.melted, 4), butter_melted_at=_moment(c.butter.melted_at))
        if c.egg is not None:
            truth.update(egg_white_opacity=round(c.egg.opacity, 4), egg_set_at=_moment(c.egg.set_at))
        if c.onion is not None:
            truth.update(onion_browning=round(c.onion.browning, 4), onion_cooked_at=_moment(c.onion.cooked_at))
        if c.broccoli is not None:
            truth["broccoli_brightness"] = round(c.broccoli.brightness, 3)
        return truth

    def report_truth_to(self, report: Callable[[dict], None]) -> None:
        """`cookbot.hal.GroundTruth`: ``report`` gets the truth every ``TRUTH_EVERY`` simulated seconds."""
        self._report = report

    def _observe(self) -> None:
        """Every ``TRUTH_EVERY`` simulated seconds, whatever is running (a wait or an arm motion)."""
        if self.kitchen.now >= self._next_truth:
            self._next_truth += TRUTH_EVERY
            if self._report is not None:
                self._report(self.truth())

    def __enter__(self) -> SimBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.kitchen.close()
