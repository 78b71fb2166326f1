"""Running a state machine on a backend: the tick loop, cancellation by signal, and the safe stop.

The loop never blocks for long: each `Clock.sleep_until` returns within a
fraction of a second of wall time (having reached its target or not), so a
signal or a journal that can no longer be written is seen at the next pass
however long the wait, and every running state is cancelled. The safe stop
then commands the devices before it writes a word, so neither a full disk
nor a blocked terminal can keep a burner on.
"""

from __future__ import annotations

import math
import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import NamedTuple

from cookbot import __version__
from cookbot.executive.journal import Journal
from cookbot.executive.state import Context, Outcome, State
from cookbot.hal import Backend, HardwareFault, Motion, MotionStatus

#: How long the loop sleeps when no state asked for a wake-up time.
POLL_SECONDS = 0.05
#: The most clock (and wall) seconds the arms get to reach the safe pose before the stop gives up on them.
SAFE_POSE_SECONDS = 30.0
#: The most wall time the safe stop waits for every burner to be off (a ROS 2 robot's own
#: ``server_timeout``, at most 60 s, ends the command sooner).
SAFE_STOVE_SECONDS = 60.0

#: The signals that stop a run (Ctrl-C, `kill`, a closed terminal or ssh session, Ctrl-\\): each one
#: cancels every running state and runs the safe stop, and the process exits with `signal_exit_status`.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT)

SignalHandler = Callable[[int, object], None]


def signal_exit_status(signum: int) -> int:
    """The shell's convention for a process ended by a signal: 128 + its number (130 for SIGINT)."""
    return 128 + signum


@contextmanager
def handling_stop_signals(handler: SignalHandler) -> Iterator[None]:
    """Route every one of `STOP_SIGNALS` to ``handler`` inside the block; the previous handlers after it.

    Only the main thread receives signals: a run in another thread is stopped by its ``stop`` callable.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, handler) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, old in previous.items():
            signal.signal(s, old)


class Ending(NamedTuple):
    """How a run ended: its outcome, why (for any end but success), and the signal that stopped it, if one did."""

    outcome: Outcome
    reason: str | None
    signum: int | None = None


def execute(root: State, ctx: Context, cancelled: Callable[[], bool]) -> Outcome:
    """Tick ``root`` until it finishes or ``cancelled()`` turns true (then every running state is cancelled).

    A wake-up time that is not finite (a ``wait`` of NaN or infinity) would
    spin or jump the clock to infinity: it fails the run instead.
    """
    while True:
        if cancelled():
            root.run_cancel(ctx)
            return Outcome.PREEMPTED
        ctx.wake_times.clear()
        outcome = root.run_tick(ctx)
        if outcome is not None:
            return outcome
        endless = [t for t in ctx.wake_times if not math.isfinite(t)]
        if endless:
            raise ValueError(f"a step asked to wait until t = {endless[0]}: every wait must be finite")
        ctx.backend.clock.sleep_until(min(ctx.wake_times, default=ctx.now() + POLL_SECONDS))


def settle(backend: Backend, motion: Motion, seconds: float = SAFE_POSE_SECONDS, *, on_clock: bool = True,
           what: str = "the robot's motion") -> None:
    """Poll ``motion`` until it ends, for at most ``seconds`` of clock time and as much wall time (a
    clock that has stopped cannot hold the stop either); past that cancel it. A motion that did not
    succeed is a `HardwareFault`.

    It sleeps on the clock, so that the sim's motions move; ``on_clock=False`` sleeps in wall time
    instead, for a command that must end whatever the clock does (the stove's off, when a simulator's
    clock has stopped).
    """
    clock = backend.clock
    deadline, wall_deadline = clock.now() + seconds, time.monotonic() + seconds
    while motion.status is MotionStatus.RUNNING:
        if time.monotonic() >= wall_deadline or (on_clock and clock.now() >= deadline):
            motion.cancel()
            raise HardwareFault(f"{what} did not end within {seconds:g} s")
        if on_clock:
            clock.sleep_until(min(clock.now() + POLL_SECONDS, deadline))
        else:
            time.sleep(POLL_SECONDS / 5)
    if motion.status is not MotionStatus.SUCCEEDED:
        raise HardwareFault(motion.reason or f"{what} ended {motion.status.value}")


def safe_stop(backend: Backend, journal: Journal) -> None:
    """Every burner off, then the arms to a safe pose (in at most `SAFE_POSE_SECONDS`), each tried even
    if the other fails; only then the journal.

    Nothing is written before the devices are commanded: the journal's
    lines carry the clock times at which each was done.
    """
    started = backend.clock.now()
    results = []
    for device, action in (("stove", lambda: settle(backend, backend.stove.all_off(), SAFE_STOVE_SECONDS,
                                                    on_clock=False, what="the stove's all off")),
                           ("robot", lambda: settle(backend, backend.robot.safe_pose()))):
        try:
            action()
            results.append((device, backend.clock.now(), None))
        except Exception as err:  # the stop must go on whatever one device does
            results.append((device, backend.clock.now(), str(err) or type(err).__name__))
    journal.emit("safe_stop_started", t=started)
    for device, t, error in results:
        journal.emit("safe_stop", t=t, device=device, done=error is None, **({"reason": error} if error else {}))


def run(root: State, ctx: Context, recipe: str, record_state: Callable[[], None] | None = None,
        stop: Callable[[], bool] = lambda: False, params: dict | None = None) -> Ending:
    """Run a compiled recipe to its end. Whatever ends it other than success --
    a fault, an abort, a signal, ``stop()`` turning true, a journal that
    cannot be written, a bug -- the safe stop runs before this returns.

    ``record_state``, if given, journals the backend's final state (the
    sim's ground truth) after any safe stop, before ``run_finished``;
    ``params``, the recipe's parameter values, go into ``run_started``. The
    stop signals are caught until ``run_finished`` is written, so a second
    Ctrl-C cannot cut the safe stop short.
    """
    journal = ctx.journal
    received: list[int] = []
    outcome, reason = Outcome.FAILED, None
    with handling_stop_signals(lambda signum, frame: received.append(signum)):
        journal.emit("run_started", recipe=recipe, backend=ctx.backend.name, cookbot=__version__,
                     **({"params": params} if params else {}))
        try:
            outcome = execute(root, ctx, lambda: bool(received) or stop() or not journal.writable())
            if outcome is Outcome.PREEMPTED and received:
                reason = f"stopped by {signal.Signals(received[0]).name}"
            elif outcome is Outcome.PREEMPTED and journal.failure:
                outcome, reason = Outcome.FAILED, f"cannot write the journal ({journal.failure})"
            elif outcome is Outcome.PREEMPTED:
                reason = "cancelled"
        except HardwareFault as err:  # a device that failed between the steps' ticks (a clock that stands still)
            outcome, reason = Outcome.FAILED, str(err)
        except Exception as err:  # a bug or an unexpected backend error still ends in a safe stop
            outcome, reason = Outcome.FAILED, f"{type(err).__name__}: {err}"
        finally:
            if outcome is not Outcome.SUCCEEDED:
                safe_stop(ctx.backend, journal)
        if record_state is not None:
            record_state()
        if reason is None and outcome is not Outcome.SUCCEEDED:
            reason = next((e["reason"] for e in reversed(journal.events)  # the step's, not the safe stop's
                           if e.get("reason") and e["event"] != "safe_stop"), None)
        journal.emit("run_finished", outcome=outcome.value, **({"reason": reason} if reason else {}))
    signum = received[0] if outcome is Outcome.PREEMPTED and received else None
    return Ending(outcome, reason, signum)
