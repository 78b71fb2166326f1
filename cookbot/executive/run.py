"""Running a state machine on a backend: the tick loop, cancellation by signal, and the safe stop."""

from __future__ import annotations

import signal
from collections.abc import Callable
from contextlib import contextmanager

from cookbot.executive.state import Context, Outcome, State
from cookbot.hal import Backend

#: How long the loop sleeps when no state asked for a wake-up time.
POLL_SECONDS = 0.05


def execute(root: State, ctx: Context, cancelled: Callable[[], bool]) -> Outcome:
    """Tick ``root`` until it finishes or ``cancelled()`` turns true (then every running state is cancelled)."""
    while True:
        if cancelled():
            root.run_cancel(ctx)
            return Outcome.PREEMPTED
        ctx.wake_times.clear()
        outcome = root.run_tick(ctx)
        if outcome is not None:
            return outcome
        ctx.backend.clock.sleep_until(min(ctx.wake_times, default=ctx.now() + POLL_SECONDS))


def safe_stop(backend: Backend, journal) -> None:
    """Every burner off, then the arms to a safe pose; each is tried even if the other fails."""
    journal.emit("safe_stop_started")
    for device, action in (("stove", backend.stove.all_off), ("robot", backend.robot.safe_pose)):
        try:
            action()
            journal.emit("safe_stop", device=device, done=True)
        except Exception as err:  # the stop must go on whatever one device does
            journal.emit("safe_stop", device=device, done=False, reason=str(err))


class _Signals:
    """SIGINT and SIGTERM set a flag the loop sees at its next tick, instead of killing the process."""

    def __init__(self) -> None:
        self.received: int | None = None

    def __call__(self, signum, frame) -> None:
        self.received = signum


@contextmanager
def _catching_signals():
    catcher = _Signals()
    previous = {s: signal.signal(s, catcher) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield catcher
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def run(root: State, ctx: Context, recipe: str) -> tuple[Outcome, str | None]:
    """Run a compiled recipe to its end. Whatever ends it other than success --
    a fault, an abort, a signal, a bug -- the safe stop runs before this returns."""
    journal = ctx.journal
    journal.emit("run_started", recipe=recipe, backend=ctx.backend.name)
    outcome, reason = Outcome.FAILED, None
    with _catching_signals() as signals:
        try:
            outcome = execute(root, ctx, lambda: signals.received is not None)
            if outcome is Outcome.PREEMPTED:
                reason = f"stopped by {signal.Signals(signals.received).name}"
        except Exception as err:  # a bug or an unexpected backend error still ends in a safe stop
            outcome, reason = Outcome.FAILED, f"{type(err).__name__}: {err}"
        finally:
            if outcome is not Outcome.SUCCEEDED:
                safe_stop(ctx.backend, journal)
    if reason is None and outcome is not Outcome.SUCCEEDED:
        reason = next((e.get("reason") for e in reversed(journal.events) if e.get("reason")), None)
    journal.emit("run_finished", outcome=outcome.value, **({"reason": reason} if reason else {}))
    return outcome, reason
