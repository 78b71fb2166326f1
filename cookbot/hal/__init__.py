"""The hardware abstraction: what the executive may ask of a robot, a stove, a camera and a clock.

Backends (`replay`, and the PyBullet `sim` and ROS 2 ones) implement these
protocols; the executive depends on nothing else. A backend is a context
manager so that leaving it, however the run ends, reaches `Backend.close`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

#: Burner settings a recipe may ask for, weakest first.
POWERS = ("off", "low", "medium", "high")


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


class Stove(Protocol):
    burners: tuple[str, ...]

    def set_power(self, burner: str, power: str) -> None: ...

    def all_off(self) -> None: ...


class Robot(Protocol):
    def pick(self, obj: str, arm: str) -> None: ...

    def place(self, obj: str, into: str, arm: str) -> None: ...

    def pour(self, obj: str, into: str, arm: str) -> None: ...

    def stir(self, target: str, times: int, arm: str) -> None: ...

    def move_to(self, pose: str, arm: str) -> None: ...

    def safe_pose(self) -> None:
        """Both arms to a pose clear of the stove, releasing nothing hot on the way."""
        ...


class Camera(Protocol):
    def watch(self, target: str) -> None:
        """Aim at (or, for recorded frames, switch to) what recognizer ``target`` watches."""
        ...

    def read(self) -> Frame | None:
        """The newest frame not yet returned, or None if none has arrived yet.

        Raises `HardwareFault` when the source has ended for good (a recording played out).
        """
        ...

    def next_frame_time(self) -> float | None:
        """When the next frame will be available, where the backend knows (virtual clocks)."""
        ...


class Backend(Protocol):
    name: str
    robot: Robot
    stove: Stove
    camera: Camera
    clock: Clock

    def __enter__(self) -> Backend: ...

    def __exit__(self, *exc: object) -> None: ...
