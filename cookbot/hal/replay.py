"""The ``replay`` backend: a dry run on recorded frames, with no robot.

Actions are journalled by the executive and not performed; the clock is
virtual, so waits take recording time at CPU speed; each ``wait_until``
plays its recording from the start, each frame at its own timestamp.
"""

from __future__ import annotations

from collections.abc import Iterator

from cookbot.errors import CookbotError
from cookbot.hal.clocks import VirtualClock
from cookbot.hal import POWERS, Frame, HardwareFault
from cookbot.hal.motions import Finished
from cookbot.media import RecordedFrame
from cookbot.media import Recording, checked_frames, report_corrupt

BURNERS = ("front_left", "front_right", "back_left", "back_right")


class ReplayStove:
    """Remembers each burner's setting, so tests and the journal can see what a run left on."""

    def __init__(self, burners: tuple[str, ...] = BURNERS):
        self.burners = burners
        self.power = {burner: "off" for burner in burners}

    def set_power(self, burner: str, power: str) -> Finished:
        if power not in POWERS:
            raise HardwareFault(f"unknown power '{power}'")
        self.power[burner] = power
        return Finished()

    def all_off(self) -> Finished:
        self.power = {burner: "off" for burner in self.burners}
        return Finished()


class ReplayRobot:
    """Performs nothing: a dry run shows what the robot would have been asked to do. Every motion has
    ended as soon as it is asked for."""

    def pick(self, obj: str, arm: str) -> Finished:
        return Finished()

    def place(self, obj: str, into: str, arm: str) -> Finished:
        return Finished()

    def pour(self, obj: str, into: str, arm: str) -> Finished:
        return Finished()

    def stir(self, target: str, times: int, arm: str) -> Finished:
        return Finished()

    def move_to(self, pose: str, arm: str) -> Finished:
        return Finished()

    def safe_pose(self) -> Finished:
        return Finished()


class ReplayCamera:
    """Serves a recording per recognizer, each frame at ``start + (timestamp - first timestamp)``."""

    def __init__(self, clock: VirtualClock, recordings: dict[str, Recording], default: Recording | None = None):
        self.clock, self.recordings, self.default = clock, recordings, default
        self._frames: Iterator[RecordedFrame] | None = None
        self._next: RecordedFrame | None = None
        self._recording: Recording | None = None
        self._offset = 0.0

    def watch(self, recognizer: str, look_at: str | None) -> None:
        """Play ``recognizer``'s recording from its start (it was filmed wherever it looked)."""
        recording = self.recordings.get(recognizer, self.default)
        if recording is None:
            raise HardwareFault(f"no recording to replay for '{recognizer}': pass --frames {recognizer}=PATH")
        self._recording = recording
        self._frames = checked_frames(recording)
        self._next = next(self._frames, None)
        self._offset = self.clock.now() - (self._next.timestamp if self._next else 0.0)

    def read(self) -> Frame | None:
        while self._next is not None and self._next.timestamp + self._offset <= self.clock.now():
            recorded, self._next = self._next, next(self._frames, None)
            image = recorded.image()
            if image is None:
                report_corrupt(self._recording, recorded, "skip")
                continue
            return Frame(image, recorded.timestamp + self._offset)
        if self._next is None:
            where = self._recording.path if self._recording else "the recording"
            raise HardwareFault(f"{where}: the recording ended before the state was recognized")
        return None

    def next_frame_time(self) -> float | None:
        return None if self._next is None else self._next.timestamp + self._offset


class ReplayBackend:
    """Recorded frames, a virtual clock, a stove that remembers, a robot that does nothing."""

    name = "replay"

    def __init__(self, recordings: dict[str, Recording], default: Recording | None = None,
                 speed: float | None = None):
        if not recordings and default is None:
            raise CookbotError("the replay backend needs --frames PATH (or NAME=PATH per recognizer)")
        self.clock = VirtualClock(speed=speed)
        self.stove = ReplayStove()
        self.robot = ReplayRobot()
        self.camera = ReplayCamera(self.clock, recordings, default)

    def __enter__(self) -> ReplayBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        pass
