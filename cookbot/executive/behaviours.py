"""The leaf states a recipe's steps become: stove and robot actions, waits, waiting on a recognizer, and
asking the operator."""

from __future__ import annotations

from typing import Protocol

from cookbot.executive.state import Context, Outcome, State
from cookbot.hal import Frame, HardwareFault, Motion, MotionStatus, OperatorRequest
from cookbot.hal.verbs import VERBS

#: How often (clock seconds) a running motion is polled: a signal or a time limit cuts it within this.
MOTION_POLL = 0.1


class DeviceAction(State):
    """A step that commands a device and follows what it started, as py_trees' action demo has it: the
    commands (`Motion` handles) are sent in `start`, polled in `tick` (every `MOTION_POLL` seconds)
    until all have succeeded, cancelled in `cancel`. A command that fails is a `HardwareFault`."""

    #: What a failure names when a command ended without a reason of its own ("the robot's 'pick'").
    what: str

    def __init__(self, label: str, line: int | None = None):
        super().__init__(label, line)
        self.commands: list[Motion] = []

    def tick(self, ctx: Context) -> Outcome | None:
        statuses = [command.status for command in self.commands]
        for command, status in zip(self.commands, statuses):
            if status not in (MotionStatus.RUNNING, MotionStatus.SUCCEEDED):
                self.cancel(ctx)  # the others (every burner's) end with the step
                raise HardwareFault(command.reason or f"{self.what} ended {status.value}")
        if all(status is MotionStatus.SUCCEEDED for status in statuses):
            return Outcome.SUCCEEDED
        ctx.wake_at(ctx.now() + MOTION_POLL)
        return None

    def cancel(self, ctx: Context) -> None:
        for command in self.commands:
            command.cancel()


class StoveAction(DeviceAction):
    """Set a burner (or every burner) to a power level; a driver slow to answer (ROS 2) is polled, so a
    stop signal meanwhile cancels the command before it reaches the burner."""

    kind = "stove"

    def __init__(self, label: str, burner: str, power: str, line: int | None = None):
        super().__init__(label, line)
        self.burner, self.power = burner, power

    def start(self, ctx: Context) -> None:
        ctx.journal.emit("action", device="stove", burner=self.burner, power=self.power)
        stove = ctx.backend.stove
        if self.burner == "all":
            if self.power == "off":
                self.commands = [stove.all_off()]
            else:
                self.commands = [stove.set_power(burner, self.power) for burner in stove.burners]
        else:
            if self.burner not in stove.burners:
                raise HardwareFault(f"this stove has no burner '{self.burner}' (it has {', '.join(stove.burners)})")
            self.commands = [stove.set_power(self.burner, self.power)]

    @property
    def what(self) -> str:
        return f"the stove's '{self.burner} {self.power}'"


class RobotAction(DeviceAction):
    """One arm action: its motion, started in `start`, is the step's one command. A motion that fails
    (unreachable, nothing grasped) is a `HardwareFault`."""

    kind = "robot"

    def __init__(self, label: str, do: str, arm: str, line: int | None = None, **fields: object):
        super().__init__(label, line)
        if do not in VERBS:
            raise ValueError(f"unknown robot verb '{do}' (known: {', '.join(VERBS)})")
        self.do, self.arm, self.fields = do, arm, {k: v for k, v in fields.items() if v is not None}

    def start(self, ctx: Context) -> None:
        ctx.journal.emit("action", device="robot", do=self.do, arm=self.arm, **self.fields)
        self.commands = [VERBS[self.do].start(ctx.backend.robot, self.arm, self.fields)]

    @property
    def what(self) -> str:
        return f"the robot's '{self.do}'"


class Wait(State):
    """Wait a fixed time on the backend's clock."""

    kind = "wait"

    def __init__(self, label: str, seconds: float, line: int | None = None):
        super().__init__(label, line)
        self.seconds = seconds
        self.until = 0.0

    def start(self, ctx: Context) -> None:
        self.until = ctx.now() + self.seconds

    def tick(self, ctx: Context) -> Outcome | None:
        if ctx.now() >= self.until:
            return Outcome.SUCCEEDED
        ctx.wake_at(self.until)
        return None

    def progress(self, ctx: Context) -> dict:
        done = 1.0 if self.seconds == 0 else 1 - max(self.until - ctx.now(), 0) / self.seconds
        return {"fraction": done, "eta": max(self.until - ctx.now(), 0.0)}


class Watcher(Protocol):
    """What a ``wait_until`` feeds frames to: `cookbot.perception.watcher.Watcher`, or a stand-in.

    Its ``threshold`` was fixed when the recipe was compiled: `Reading.done`,
    the ETA and the journal all use that one.
    """

    threshold: float
    look_at: str | None

    def with_threshold(self, threshold: float | None) -> Watcher: ...

    def reset(self) -> None: ...

    def update(self, frame: Frame) -> Reading: ...

    def eta(self, average: float) -> float | None: ...


class Reading(Protocol):
    value: float
    average: float
    done: bool


#: The most frames one tick feeds a recognizer: a camera that delivers faster than frames are encoded
#: (a live topic, a busy machine) must not keep the loop from seeing stop signals and time limits.
FRAMES_PER_TICK = 30
#: How far outside the 0 to 1 of its calibration a wait's first reading may lie before the view is said to
#: be unlike the calibration's (other objects set out, the camera aimed elsewhere): such a recognizer fires
#: at once or never.
UNLIKE_CALIBRATION = 1.0


class Looking:
    """A watcher fed from the camera, for the states that wait on a recognizer (`WaitUntil`, and a
    ``repeat`` until one): aimed once, every frame journalled as a ``reading``, ``recognized`` once it is
    done, ``unlike_calibration`` if the first reading lies far outside the calibrated range, and no frame
    for ``ctx.camera_timeout`` seconds a camera fault."""

    def __init__(self, name: str, watcher: Watcher | None, look_at: str | None = None):
        self.name, self.watcher, self.look_at = name, watcher, look_at
        self.last_frame_at = 0.0
        self.reading: Reading | None = None

    def begin(self, ctx: Context) -> None:
        """Start afresh: the watcher reset, the camera aimed at what it watches, a frame due from now."""
        self.watcher.reset()
        ctx.journal.emit("watching", recognizer=self.name, threshold=self.watcher.threshold, look_at=self.look_at)
        ctx.backend.camera.watch(self.name, self.look_at)
        self.last_frame_at = ctx.now()
        self.reading = None

    @property
    def done(self) -> bool:
        return self.reading is not None and self.reading.done

    def feed(self, ctx: Context, most: int = FRAMES_PER_TICK) -> int:
        """Feed the frames the camera has (at most ``most``) until the watcher is done; return how many."""
        camera, fed = ctx.backend.camera, 0
        while not self.done and fed < most:
            frame = camera.read()
            if frame is None:
                break
            fed += 1
            self.last_frame_at = ctx.now()
            first = self.reading is None
            self.reading = self.watcher.update(frame)
            if first and not -UNLIKE_CALIBRATION <= self.reading.value <= 1 + UNLIKE_CALIBRATION:
                ctx.journal.emit("unlike_calibration", recognizer=self.name, value=round(self.reading.value, 6))
            eta = self.watcher.eta(self.reading.average)
            ctx.journal.emit("reading", recognizer=self.name, frame_time=round(frame.timestamp, 6),
                             value=round(self.reading.value, 6), average=round(self.reading.average, 6),
                             eta=None if eta is None else round(eta, 3))
            if self.reading.done:
                ctx.journal.emit("recognized", recognizer=self.name, average=round(self.reading.average, 6),
                                 threshold=self.watcher.threshold)
        return fed

    def expect_frame(self, ctx: Context) -> None:
        """A frame is due from now (after a pass in which the camera was not read)."""
        self.last_frame_at = ctx.now()

    def wait_for_frame(self, ctx: Context) -> None:
        """Ask to be woken for the next frame; raise `HardwareFault` if none came for ``ctx.camera_timeout``."""
        deadline = self.last_frame_at + ctx.camera_timeout
        if ctx.now() >= deadline:
            raise HardwareFault(f"no camera frame for {ctx.camera_timeout:g} s while waiting for '{self.name}'")
        next_time = ctx.backend.camera.next_frame_time()
        ctx.wake_at(min(next_time if next_time is not None else ctx.now() + 0.05, deadline))

    def progress(self, ctx: Context) -> dict:
        if self.reading is None:
            return {"fraction": 0.0}
        return {"fraction": min(max(self.reading.average / self.watcher.threshold, 0.0), 1.0),
                "value": self.reading.average, "eta": self.watcher.eta(self.reading.average)}


class WaitUntil(State):
    """Feed camera frames to a watcher until its reading is done (its average reached its threshold).

    The camera is first aimed at what the step watches (``look_at``). Every
    reading is journalled. No frame for ``ctx.camera_timeout`` seconds is a
    camera fault.
    """

    kind = "wait_until"

    def __init__(self, label: str, name: str, watcher: Watcher | None, look_at: str | None = None,
                 line: int | None = None):
        super().__init__(label, line)
        self.looking = Looking(name, watcher, look_at)

    def start(self, ctx: Context) -> None:
        self.looking.begin(ctx)

    def tick(self, ctx: Context) -> Outcome | None:
        self.looking.feed(ctx)
        if self.looking.done:
            return Outcome.SUCCEEDED
        self.looking.wait_for_frame(ctx)
        return None

    def progress(self, ctx: Context) -> dict:
        return self.looking.progress(ctx)


#: How often (clock seconds) an unanswered question to the operator is polled.
OPERATOR_POLL = 0.1


class Confirm(State):
    """Ask the operator to do something and wait for their answer (FlexBE's operator autonomy): yes
    carries on, no fails the step. The question and the answer, with who gave it, are journalled."""

    kind = "confirm"

    def __init__(self, label: str, message: str, line: int | None = None):
        super().__init__(label, line)
        self.message = message
        self.request: OperatorRequest | None = None
        self.asked_at = 0.0

    def start(self, ctx: Context) -> None:
        if ctx.operator is None:
            raise HardwareFault(f"no operator to ask '{self.message}'")
        ctx.journal.emit("operator_asked", step=self.label, message=self.message)
        self.asked_at = ctx.now()
        self.request = ctx.operator.ask(self.message)

    def tick(self, ctx: Context) -> Outcome | None:
        answer = self.request.answer
        if answer is None:
            ctx.wake_at(ctx.now() + OPERATOR_POLL)
            return None
        ctx.journal.emit("operator_answered", step=self.label, answer="yes" if answer else "no",
                         by=ctx.operator.name, after=round(ctx.now() - self.asked_at, 3))
        if not answer:
            raise HardwareFault(f"the operator answered no to '{self.message}'")
        return Outcome.SUCCEEDED

    def cancel(self, ctx: Context) -> None:
        self.request.withdraw()
