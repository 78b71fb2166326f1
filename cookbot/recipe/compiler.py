"""Compiling a checked recipe into the executive's states (drawn by `cookbot.executive.graph`)."""

from __future__ import annotations

from cookbot.executive.behaviours import Confirm, RobotAction, StoveAction, Wait, WaitUntil
from cookbot.executive.composites import Fallback, Parallel, Repeat, Retry, Sequence, TimeLimit
from cookbot.executive.graph import format_duration
from cookbot.executive.state import State
from cookbot.hal.verbs import VERBS
from cookbot.recipe.loader import LoadedRecipe
from cookbot.recipe.schema import (
    ConfirmStep, RepeatStep, RetryStep, RobotStep, SequenceStep, Step, StoveStep, WaitStep,
    WaitUntilStep,
)


def describe(step: Step) -> str:
    """A step as the journal and the view name it."""
    if isinstance(step, StoveStep):
        return f"stove {step.stove.burner} {step.stove.power}"
    if isinstance(step, RobotStep):
        r = step.robot
        return f"robot {VERBS[r.do].describe(r.verb_fields())}" + (" (left arm)" if r.arm == "left" else "")
    if isinstance(step, WaitStep):
        return f"wait {format_duration(step.wait)}"
    if isinstance(step, WaitUntilStep):
        return f"wait_until {step.wait_until.recognizer}"
    if isinstance(step, RepeatStep):
        r = step.repeat
        bound = f" (max {r.max})" if r.max is not None else ""
        return f"repeat until {r.until}{bound}" if r.until is not None else f"repeat {r.max} times"
    if isinstance(step, RetryStep):
        return f"retry ({step.retry.attempts} attempts)"
    if isinstance(step, ConfirmStep):
        return f"confirm: {step.confirm.message}"
    if isinstance(step, SequenceStep):
        return "sequence"
    return "parallel"


def compile_recipe(loaded: LoadedRecipe, watchers: dict | None = None) -> Sequence:
    """The recipe as a `Sequence` of states; ``watchers`` (name -> `Watcher`) drive its wait_until and
    repeat steps.

    Without watchers (``cookbot graph``) the states that watch are built
    but cannot run.
    """
    watchers = watchers or {}

    def watching(name: str, threshold: float | None, look_at: str | None):
        """The watcher for ``name`` at this step's threshold, and what the camera aims at."""
        watcher = watchers.get(name)
        if watcher is not None:
            watcher = watcher.with_threshold(threshold)
        return watcher, look_at or (watcher.look_at if watcher is not None else None)

    def limited(state: State, label: str, timeout: float | None, on_timeout: str, line: int) -> State:
        if timeout is None:
            return state
        return TimeLimit(f"{label} (timeout {format_duration(timeout)})", state, timeout, on_timeout, line)

    def one(step: Step, here: tuple, number: str) -> State:
        label, line = f"{number}. {describe(step)}", loaded.line_of(here)
        if isinstance(step, StoveStep):
            return StoveAction(label, step.stove.burner, step.stove.power, line)
        if isinstance(step, RobotStep):
            return RobotAction(label, step.robot.do, step.robot.arm, line, **step.robot.verb_fields())
        if isinstance(step, WaitStep):
            return Wait(label, step.wait, line)
        if isinstance(step, WaitUntilStep):
            w = step.wait_until
            state = WaitUntil(label, w.recognizer, *watching(w.recognizer, w.threshold, w.look_at), line)
            return limited(state, label, w.timeout, w.on_timeout, line)
        if isinstance(step, RepeatStep):
            r = step.repeat
            body = Sequence(f"{number}. pass", build(r.steps, here + ("repeat", "steps"), f"{number}."), line)
            watcher, look_at = watching(r.until, r.threshold, r.look_at) if r.until is not None else (None, None)
            state = Repeat(label, body, r.until, watcher, look_at, r.max, r.read == "during", r.on_timeout, line)
            return limited(state, label, r.timeout, r.on_timeout, line)
        if isinstance(step, RetryStep):
            body = Sequence(f"{number}. attempt", build(step.retry.steps, here + ("retry", "steps"), f"{number}."),
                            line)
            return Retry(label, body, step.retry.attempts, line)
        if isinstance(step, ConfirmStep):
            c = step.confirm
            return limited(Confirm(label, c.message, line), label, c.timeout, c.on_timeout, line)
        if isinstance(step, SequenceStep):
            return Sequence(label, build(step.sequence, here + ("sequence",), f"{number}."), line)
        branches = [Sequence(f"{number}.{b + 1} branch", build(branch, here + ("parallel", b), f"{number}.{b + 1}."),
                             line) for b, branch in enumerate(step.parallel)]
        return Parallel(label, branches, line)

    def build(steps: list[Step], location: tuple, prefix: str) -> list[State]:
        states = []
        for index, step in enumerate(steps):
            number, here = f"{prefix}{index + 1}", location + (index,)
            state = one(step, here, number)
            if step.on_failure is not None:
                recovery = Sequence(f"{number}. on failure", build(step.on_failure.steps, here + ("on_failure", "steps"),
                                                                   f"{number}.on_failure."), loaded.line_of(here))
                state = Fallback(f"{state.label} [on failure: {step.on_failure.then}]", state, recovery,
                                 step.on_failure.then, loaded.line_of(here))
            states.append(state)
        return states

    return Sequence(loaded.recipe.name, build(loaded.recipe.steps, ("steps",), ""))
