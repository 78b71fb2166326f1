"""The hardware abstraction: what the executive may ask of a robot, a stove, a camera and a clock.

Backends (`replay`, and the PyBullet `sim` and ROS 2 ones) implement these
protocols; the executive depends on nothing else. A backend is a context
manager so that leaving it, however the run ends, reaches `Backend.close`.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from collections.abc import Callable, Mapping
from typing import Protocol, runtime_checkable

import numpy as np

#: Burner settings a recipe may ask for, weakest first.
POWERS = ("off", "low", "medium", "high")
#: The PR2's seven arm joints, shoulder to wrist, without the side's prefix (``r_``, ``l_``) or ``_joint``.
ARM_JOINTS = ("shoulder_pan", "shoulder_lift", "upper_arm_roll", "elbow_flex", "forearm_roll", "wrist_flex",
              "wrist_roll")


class HardwareFault(Exception):
    """An action or sensor failed (unreachable target, nothing grasped, no camera frame).

    The executive ends the run as ``failed`` and performs the safe stop.
    """


@dataclass(frozen=True)
class Frame:
    """One camera image (HxWx3 uint8 RGB) and when it was taken, in clock seconds."""

    image: np.ndarray
    timestamp: float


#: The most wall time one `Clock.sleep_until` may take, so that a signal is seen within it.
SLEEP_SLICE = 0.1


class Clock(Protocol):
    """Time for the executive: wall time on a robot, simulated or recording time otherwise.

    No state reads ``time.time()``; everything asks the backend's clock.
    """

    def now(self) -> float: ...

    def sleep_until(self, t: float) -> None:
        """Block (real time), step (simulated time) or jump (virtual time) towards ``t``.

        Returns once ``now() >= t`` or after about `SLEEP_SLICE` seconds of
        wall time, whichever is first: the caller's loop checks for
        cancellation and calls again, so no wait, however long, holds it.
        """
        ...


class MotionStatus(str, enum.Enum):
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"  # `Motion.reason` says why
    CANCELLED = "cancelled"


class Motion(Protocol):
    """A robot action (or a stove command) under way, like a ROS 2 action's goal handle: started by a
    `Robot` verb (or a `Stove` command), polled through `status` (which never blocks), stopped where it
    is by `cancel`.

    In the sim it moves on as the sim clock advances; on a robot, as the controllers (and drivers) report.
    """

    @property
    def status(self) -> MotionStatus: ...

    @property
    def reason(self) -> str | None:
        """Why it failed (unreachable, nothing grasped); None otherwise."""
        ...

    def cancel(self) -> None:
        """Stop the motion where it is; nothing once it has ended."""
        ...


class Stove(Protocol):
    """The burners. Each command returns a `Motion` at once, as a robot verb does: a driver
    that is slow to listen or answer (ROS 2) never holds the executive, and a command cancelled before
    it reached the driver (a stop signal meanwhile) is never sent. A command refused outright (an
    unknown power) raises `HardwareFault`."""

    burners: tuple[str, ...]

    def set_power(self, burner: str, power: str) -> Motion: ...

    def all_off(self) -> Motion:
        """Every burner off, each tried whatever the others do; the handle fails with the first failure."""
        ...


class Robot(Protocol):
    """Every verb starts a `Motion` and returns at once; `cookbot.hal.verbs.VERBS` says which recipe
    step calls which verb."""

    def pick(self, obj: str, arm: str) -> Motion: ...

    def place(self, obj: str, into: str, arm: str) -> Motion: ...

    def pour(self, obj: str, into: str, arm: str) -> Motion: ...

    def stir(self, target: str, times: int, arm: str) -> Motion: ...

    def move_to(self, pose: str, arm: str) -> Motion: ...

    def safe_pose(self) -> Motion:
        """Cancel every motion still running, then both arms to a pose clear of the stove,
        releasing nothing hot on the way."""
        ...


class Camera(Protocol):
    def watch(self, recognizer: str, look_at: str | None) -> None:
        """Get ready for ``recognizer``'s frames: aim at ``look_at`` (an object, e.g. ``pot``; None: stay
        as aimed) where the backend can aim, or switch to that recognizer's recording."""
        ...

    def read(self) -> Frame | None:
        """The newest frame not yet returned, or None if none has arrived yet.

        Raises `HardwareFault` when the source has ended for good (a recording played out).
        """
        ...

    def next_frame_time(self) -> float | None:
        """When the next frame will be available, where the backend knows (virtual clocks)."""
        ...


class OperatorRequest(Protocol):
    """A question put to the operator, held like a `Motion`: polled through `answer`, which never blocks,
    and taken back by `withdraw`."""

    @property
    def answer(self) -> bool | None:
        """True once the operator has said it is done, False if they declined, None while unanswered.

        Raises `HardwareFault` when no answer can come any more (the terminal's input closed, the
        service went away).
        """
        ...

    def withdraw(self) -> None:
        """Take the question back (its step timed out or was cancelled); nothing once answered."""
        ...


class Operator(Protocol):
    """A person a run may ask to do something and say when it is done, as FlexBE's operator autonomy
    has it ("Put the egg in the pan", then Enter on the terminal, or an answer on a ROS 2 robot)."""

    #: How the journal names who answered: ``terminal``, ``auto``, ``ros2``.
    name: str

    def ask(self, message: str) -> OperatorRequest:
        """Put ``message`` to the operator and return at once."""
        ...


class Backend(Protocol):
    name: str
    robot: Robot
    stove: Stove
    camera: Camera
    clock: Clock

    def __enter__(self) -> Backend: ...

    def __exit__(self, *exc: object) -> None: ...


@dataclass(frozen=True)
class Vocabulary:
    """The names a backend knows, so `cookbot validate --backend NAME` can refuse a recipe that could
    only fail when the step is reached: burners, objects (to pick, place into, pour into, stir, look
    at), arm poses, the items it can set out in the kitchen (a recipe's ``needs:``) and those it sets
    out without one, the item that sets out each object (one not named is always there), the item
    another is set out in (the egg in the pan), what else the camera can look at, and what the arms can do."""

    burners: tuple[str, ...]
    objects: tuple[str, ...]
    poses: tuple[str, ...]
    items: tuple[str, ...] = ()
    default_items: tuple[str, ...] = ()
    set_out_by: Mapping[str, str] = field(default_factory=dict)
    set_out_in: Mapping[str, str] = field(default_factory=dict)
    sights: tuple[str, ...] = ()
    #: Each arm the robot has and the poses it has for that arm; None: both arms, every pose for each.
    arm_poses: Mapping[str, tuple[str, ...]] | None = None
    #: Whether it reaches objects (to pick, place into, pour into, stir), which needs inverse kinematics.
    cartesian: bool = True


@runtime_checkable
class RunObserver(Protocol):
    """A backend that shows a run where its users look (a robot's ROS topics): it sees every journal event."""

    def observe(self, record: dict) -> None:
        """One journal event, as it is written; must not block."""
        ...


@runtime_checkable
class GroundTruth(Protocol):
    """A backend that knows what really happened (the sim): a run journals it as ``sim_truth``, every so
    often while it runs (the backend says when) and once more at the end, after any safe stop."""

    def truth(self) -> dict:
        """The state of the world now (burner settings, temperatures, when a change happened)."""
        ...

    def report_truth_to(self, report: Callable[[dict], None]) -> None:
        """From now on, call ``report`` with `truth` as often as the backend sees fit."""
        ...
