"""States made of states: in order, together, and under a time limit."""

from __future__ import annotations

from cookbot.executive.state import Context, Outcome, State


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
            ctx.journal.emit("timeout", step=self.child.label, after=self.seconds, policy=self.on_timeout)
            return Outcome.SUCCEEDED if self.on_timeout == "continue" else Outcome.ABORTED
        ctx.wake_at(self.deadline)
        return None

    def cancel(self, ctx: Context) -> None:
        self.child.run_cancel(ctx)
