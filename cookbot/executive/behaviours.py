"""The leaf states a recipe's steps become: stove and robot actions, waits, and waiting on a recognizer."""

from __future__ import annotations

from cookbot.executive.state import Context, Outcome, State
from cookbot.hal import HardwareFault


class StoveAction(State):
    """Set a burner (or every burner) to a power level."""

    kind = "stove"

    def __init__(self, label: str, burner: str, power: str, line: int | None = None):
        super().__init__(label, line)
        self.burner, self.power = burner, power

    def start(self, ctx: Context) -> None:
        ctx.journal.emit("action", device="stove", burner=self.burner, power=self.power)
        stove = ctx.backend.stove
        if self.burner == "all":
            if self.power == "off":
                stove.all_off()
            else:
                for burner in stove.burners:
                    stove.set_power(burner, self.power)
        else:
            if self.burner not in stove.burners:
                raise HardwareFault(f"this stove has no burner '{self.burner}' (it has {', '.join(stove.burners)})")
            stove.set_power(self.burner, self.power)


class RobotAction(State):
    """One arm action; a failure (unreachable, nothing grasped) is a `HardwareFault`."""

    kind = "robot"

    def __init__(self, label: str, do: str, arm: str, line: int | None = None, **fields: object):
        super().__init__(label, line)
        self.do, self.arm, self.fields = do, arm, {k: v for k, v in fields.items() if v is not None}

    def start(self, ctx: Context) -> None:
        ctx.journal.emit("action", device="robot", do=self.do, arm=self.arm, **self.fields)
        robot, f = ctx.backend.robot, self.fields
        if self.do == "pick":
            robot.pick(f["object"], self.arm)
        elif self.do == "place":
            robot.place(f["object"], f["into"], self.arm)
        elif self.do == "pour":
            robot.pour(f["object"], f["into"], self.arm)
        elif self.do == "stir":
            robot.stir(f["target"], int(f.get("times", 1)), self.arm)
        elif self.do == "move":
            robot.move_to(f["pose"], self.arm)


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


class WaitUntil(State):
    """Feed camera frames to a recognizer until its averaged score reaches the threshold.

    Each frame is embedded (after the recognizer's crop) and fed with its
    timestamp to the online `Recognizer`; every reading is journalled. No
    frame for ``ctx.camera_timeout`` seconds is a camera fault.
    """

    kind = "wait_until"

    def __init__(self, label: str, name: str, watcher, threshold: float | None = None, line: int | None = None):
        super().__init__(label, line)
        self.name, self.watcher, self.threshold = name, watcher, threshold
        self.target = 0.0
        self.last_frame_at = 0.0
        self.reading = None

    def start(self, ctx: Context) -> None:
        self.watcher.recognizer.reset()
        self.target = self.threshold or self.watcher.recognizer.spec.threshold
        ctx.backend.camera.watch(self.name)
        self.last_frame_at = ctx.now()
        self.reading = None

    def tick(self, ctx: Context) -> Outcome | None:
        camera = ctx.backend.camera
        frame = camera.read()
        while frame is not None:
            self.last_frame_at = ctx.now()
            self.reading = self.watcher.update(frame)
            eta = self.watcher.eta(self.reading.average)
            ctx.journal.emit("reading", recognizer=self.name, frame_time=round(frame.timestamp, 6),
                             value=round(self.reading.value, 6), average=round(self.reading.average, 6),
                             eta=None if eta is None else round(eta, 3))
            if self.reading.average >= self.target:
                ctx.journal.emit("recognized", recognizer=self.name, average=round(self.reading.average, 6))
                return Outcome.SUCCEEDED
            frame = camera.read()
        deadline = self.last_frame_at + ctx.camera_timeout
        if ctx.now() >= deadline:
            raise HardwareFault(f"no camera frame for {ctx.camera_timeout:g} s while waiting for '{self.name}'")
        next_time = camera.next_frame_time()
        ctx.wake_at(min(next_time if next_time is not None else ctx.now() + 0.05, deadline))
        return None

    def progress(self, ctx: Context) -> dict:
        if self.reading is None:
            return {"fraction": 0.0}
        eta = self.watcher.eta(self.reading.average)
        return {"fraction": min(max(self.reading.average / self.target, 0.0), 1.0),
                "value": self.reading.average, "eta": eta}

