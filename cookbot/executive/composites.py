"""States made of states: in order, together, under a time limit, again and again, tried again, and with
a fallback (BehaviorTree.CPP's RetryUntilSuccessful and Fallback, SMACH's outcome transitions)."""

from __future__ import annotations

from cookbot.executive.behaviours import MOTION_POLL, Looking, Watcher
from cookbot.executive.state import Context, Outcome, State


def _time_out(ctx: Context, step: str, on_timeout: str, what: str, **limit: float) -> Outcome:
    """Journal a time limit's or a repeat's ``timeout`` of ``step`` and end as ``on_timeout`` says: ``continue``
    carries on; ``abort`` aborts, and the journal's ``reason`` (``step`` and ``what``) is then the run's."""
    aborting = on_timeout != "continue"
    ctx.journal.emit("timeout", step=step, **limit, policy=on_timeout,
                     **({"reason": f"{step} {what}"} if aborting else {}))
    return Outcome.ABORTED if aborting else Outcome.SUCCEEDED


class Sequence(State):
    """Run children one after another; the first outcome other than success ends it."""

    kind = "sequence"

    def __init__(self, label: str, steps: list[State], line: int | None = None):
        super().__init__(label, line)
        self.steps = steps
        self.current = 0

    def children(self) -> list[State]:
        return self.steps

    def start(self, ctx: Context) -> None:
        self.current = 0

    def tick(self, ctx: Context) -> Outcome | None:
        while self.current < len(self.steps):
            outcome = self.steps[self.current].run_tick(ctx)
            if outcome is None:
                return None
            if outcome is not Outcome.SUCCEEDED:
                return outcome
            self.current += 1
        return Outcome.SUCCEEDED

    def cancel(self, ctx: Context) -> None:
        if self.current < len(self.steps):
            self.steps[self.current].run_cancel(ctx)

    def progress(self, ctx: Context) -> dict:
        return {"step": self.current + 1, "of": len(self.steps)}


class Parallel(State):
    """Run branches together. Succeeds when all succeed; the first other outcome
    cancels every branch still running and ends the block with that outcome."""

    kind = "parallel"

    def __init__(self, label: str, branches: list[State], line: int | None = None):
        super().__init__(label, line)
        self.branches = branches
        self.finished: set[int] = set()

    def children(self) -> list[State]:
        return self.branches

    def start(self, ctx: Context) -> None:
        self.finished = set()

    def tick(self, ctx: Context) -> Outcome | None:
        for index, branch in enumerate(self.branches):
            if index in self.finished:
                continue
            outcome = branch.run_tick(ctx)
            if outcome is None:
                continue
            if outcome is not Outcome.SUCCEEDED:
                self.cancel(ctx)
                return outcome
            self.finished.add(index)
        return Outcome.SUCCEEDED if len(self.finished) == len(self.branches) else None

    def cancel(self, ctx: Context) -> None:
        for branch in self.branches:
            branch.run_cancel(ctx)


class TimeLimit(State):
    """Give a child ``seconds`` of clock time to finish; past that, cancel it (a motion stops where it
    is), journal a ``timeout`` and end as ``on_timeout`` says: `Outcome.ABORTED` for ``abort``,
    `Outcome.SUCCEEDED` (carry on) for ``continue``."""

    kind = "time_limit"

    def __init__(self, label: str, child: State, seconds: float, on_timeout: str = "abort",
                 line: int | None = None):
        super().__init__(label, line)
        self.child, self.seconds, self.on_timeout = child, seconds, on_timeout
        self.deadline = 0.0

    def children(self) -> list[State]:
        return [self.child]

    def start(self, ctx: Context) -> None:
        self.deadline = ctx.now() + self.seconds

    def tick(self, ctx: Context) -> Outcome | None:
        outcome = self.child.run_tick(ctx)
        if outcome is not None:
            return outcome
        if ctx.now() >= self.deadline:
            self.child.run_cancel(ctx)
            return _time_out(ctx, self.child.label, self.on_timeout, f"timed out after {self.seconds:g} s",
                             after=self.seconds)
        ctx.wake_at(self.deadline)
        return None

    def cancel(self, ctx: Context) -> None:
        self.child.run_cancel(ctx)


class Repeat(State):
    """Run ``body`` pass after pass until a recognizer fires, or for ``most`` passes.

    The recognizer is read either while each pass runs (``during``: every
    frame the camera gives meanwhile) or once after each pass (one frame,
    as the onion protocol takes one after each stir); either way the loop
    ends at the end of the pass in which it fired, never cutting a motion
    short. ``most`` passes without it firing end as ``on_timeout`` says;
    without a recognizer, ``most`` passes are success. One pass starts per
    tick, and a pass that took no clock time waits `MOTION_POLL` before the
    next, so a loop of instant steps still lets time (and its time limit) run.
    """

    kind = "repeat"

    def __init__(self, label: str, body: State, name: str | None = None, watcher: Watcher | None = None,
                 look_at: str | None = None, most: int | None = None, during: bool = True,
                 on_timeout: str = "abort", line: int | None = None):
        super().__init__(label, line)
        self.body, self.most, self.during, self.on_timeout = body, most, during, on_timeout
        self.looking = Looking(name, watcher, look_at) if name is not None else None
        self.passes, self.reading_after, self.pass_started, self.resume_at = 0, False, 0.0, 0.0

    def children(self) -> list[State]:
        return [self.body]

    def start(self, ctx: Context) -> None:
        self.passes, self.reading_after, self.resume_at = 0, False, ctx.now()
        if self.looking is not None:
            self.looking.begin(ctx)

    def tick(self, ctx: Context) -> Outcome | None:
        looking = self.looking
        if ctx.now() < self.resume_at:
            ctx.wake_at(self.resume_at)
            return None
        if not self.reading_after:
            if not self.body.running:
                self.pass_started = ctx.now()
            outcome = self.body.run_tick(ctx)
            if looking is not None and self.during:
                looking.feed(ctx)
            if outcome is None:
                if looking is not None and self.during and not looking.done:
                    looking.wait_for_frame(ctx)
                return None
            if outcome is not Outcome.SUCCEEDED:
                return outcome
            self.passes += 1
            if looking is not None and not self.during:
                self.reading_after = True
                looking.expect_frame(ctx)
        if self.reading_after:
            if not looking.feed(ctx, most=1):
                looking.wait_for_frame(ctx)
                return None
            self.reading_after = False
        if looking is not None and looking.done:
            return Outcome.SUCCEEDED
        if self.most is not None and self.passes >= self.most:
            if looking is None:
                return Outcome.SUCCEEDED
            return _time_out(ctx, self.label, self.on_timeout,
                             f"ran {self.passes} passes without {looking.name} firing", passes=self.passes)
        self.resume_at = ctx.now() + (MOTION_POLL if ctx.now() == self.pass_started else 0.0)
        ctx.wake_at(self.resume_at)
        return None

    def cancel(self, ctx: Context) -> None:
        self.body.run_cancel(ctx)

    def progress(self, ctx: Context) -> dict:
        shown = {"step": self.passes + 1, **({"of": self.most} if self.most is not None else {})}
        return {**shown, **(self.looking.progress(ctx) if self.looking is not None else {})}


class Retry(State):
    """Run ``body``; if it fails or aborts, journal a ``retry`` and start it again, ``attempts`` times in
    all; the last attempt's outcome is the block's. A stop signal is never retried."""

    kind = "retry"

    def __init__(self, label: str, body: State, attempts: int, line: int | None = None):
        super().__init__(label, line)
        self.body, self.attempts = body, attempts
        self.attempt = 1

    def children(self) -> list[State]:
        return [self.body]

    def start(self, ctx: Context) -> None:
        self.attempt = 1

    def tick(self, ctx: Context) -> Outcome | None:
        while True:
            outcome = self.body.run_tick(ctx)
            if outcome is None or not outcome.recoverable or self.attempt >= self.attempts:
                return outcome
            self.attempt += 1
            ctx.journal.emit("retry", step=self.label, attempt=self.attempt, of=self.attempts, after=outcome.value)

    def cancel(self, ctx: Context) -> None:
        self.body.run_cancel(ctx)

    def progress(self, ctx: Context) -> dict:
        return {"step": self.attempt, "of": self.attempts}


class Fallback(State):
    """Run ``body``; if it fails or aborts, journal ``on_failure`` and run ``recovery``. After the recovery
    succeeds the block carries on (``then: continue``) or ends as the body did (``fail``: the run ends,
    after the safe stop, unless a block around it handles that). A recovery that fails ends the block."""

    kind = "on_failure"

    def __init__(self, label: str, body: State, recovery: State, then: str = "continue", line: int | None = None):
        super().__init__(label, line)
        self.body, self.recovery, self.then = body, recovery, then
        self.failed: Outcome | None = None

    def children(self) -> list[State]:
        return [self.body, self.recovery]

    def start(self, ctx: Context) -> None:
        self.failed = None

    def tick(self, ctx: Context) -> Outcome | None:
        if self.failed is None:
            outcome = self.body.run_tick(ctx)
            if outcome is None or not outcome.recoverable:
                return outcome
            self.failed = outcome
            ctx.journal.emit("on_failure", step=self.body.label, outcome=outcome.value, then=self.then)
        outcome = self.recovery.run_tick(ctx)
        if outcome is Outcome.SUCCEEDED and self.then == "fail":
            return self.failed
        return outcome

    def cancel(self, ctx: Context) -> None:
        (self.body if self.failed is None else self.recovery).run_cancel(ctx)
