"""States: the behaviours a recipe compiles into, and the context they run in.

A state's life has separate steps, as in py_trees and BehaviorTree.CPP's
``StatefulActionNode``: `State.start` on entry, `State.tick` until it
returns an `Outcome` (None while running, never blocking), and
`State.cancel` when preempted. `State.run_tick` wraps them with the journal.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

from cookbot.executive.journal import Journal
from cookbot.hal import Backend, HardwareFault, Operator


class Outcome(str, enum.Enum):
    SUCCEEDED = "succeeded"
    ABORTED = "aborted"  # a policy stopped the run (a timeout with on_timeout: abort)
    PREEMPTED = "preempted"  # cancelled from outside (Ctrl-C, SIGTERM)
    FAILED = "failed"  # a fault: an action or sensor failed

    @property
    def recoverable(self) -> bool:
        """Whether a recipe's ``retry`` or ``on_failure`` may handle it: a failure or an abort, never a
        preemption (a stop signal goes straight to the safe stop)."""
        return self in (Outcome.FAILED, Outcome.ABORTED)


@dataclass
class Context:
    """What every state may use: the backend, the journal, the camera's timeout, the person a ``confirm``
    asks (None: no one to ask), and wake-up requests."""

    backend: Backend
    journal: Journal
    camera_timeout: float = 5.0
    operator: Operator | None = None
    wake_times: list[float] = field(default_factory=list)

    def now(self) -> float:
        return self.backend.clock.now()

    def wake_at(self, t: float) -> None:
        """Ask to be ticked again by clock time ``t`` (the runtime sleeps until the earliest)."""
        self.wake_times.append(t)


class State:
    """Base of all states. Subclasses override `start`, `tick` and, if they hold anything, `cancel`.

    Args:
        label: what the journal and the view call this step (e.g. "wait 3min").
        line: the recipe line it came from, for messages.
    """

    kind = "state"

    def __init__(self, label: str, line: int | None = None):
        self.label = label
        self.line = line
        self.running = False

    def start(self, ctx: Context) -> None:
        """Called once on entry."""

    def tick(self, ctx: Context) -> Outcome | None:
        """Advance; return an outcome when done, None while running. Never blocks."""
        return Outcome.SUCCEEDED

    def cancel(self, ctx: Context) -> None:
        """Stop cleanly when preempted (the parent, or the whole run, is cancelled)."""

    def progress(self, ctx: Context) -> dict:
        """What the view shows while running (fraction done, value, ETA)."""
        return {}

    def children(self) -> list[State]:
        return []

    def run_tick(self, ctx: Context) -> Outcome | None:
        """Start if needed, tick, journal the end; a `HardwareFault` becomes `Outcome.FAILED`."""
        try:
            if not self.running:
                self.running = True
                ctx.journal.emit("step_started", step=self.label, kind=self.kind, line=self.line)
                self.start(ctx)
            outcome = self.tick(ctx)
        except HardwareFault as fault:
            self.running = False
            ctx.journal.emit("step_finished", step=self.label, kind=self.kind, outcome=Outcome.FAILED.value,
                             reason=str(fault))
            return Outcome.FAILED
        if outcome is not None:
            self.running = False
            ctx.journal.emit("step_finished", step=self.label, kind=self.kind, outcome=outcome.value)
        return outcome

    def run_cancel(self, ctx: Context) -> None:
        """Cancel this state if it is running, and (through `cancel`) whatever runs inside it."""
        if self.running:
            self.running = False
            self.cancel(ctx)
            ctx.journal.emit("step_cancelled", step=self.label)
