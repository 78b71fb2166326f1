"""Compiling a checked recipe into the executive's states (drawn by `cookbot.executive.graph`)."""

from __future__ import annotations

from cookbot.executive.behaviours import RobotAction, StoveAction, Wait, WaitUntil
from cookbot.executive.composites import Parallel, Sequence, TimeLimit
from cookbot.executive.graph import format_duration
from cookbot.executive.state import State
from cookbot.hal.verbs import VERBS
from cookbot.recipe.loader import LoadedRecipe
from cookbot.recipe.schema import (
    RobotStep, SequenceStep, Step, StoveStep, WaitStep, WaitUntilStep,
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
    if isinstance(step, SequenceStep):
        return "sequence"
    return "parallel"


def compile_recipe(loaded: LoadedRecipe, watchers: dict | None = None) -> Sequence:
    """The recipe as a `Sequence` of states; ``watchers`` (name -> `Watcher`) drive its wait_until steps.

    Without watchers (``cookbot graph``) the wait_until states are built
    but cannot run.
    """
    watchers = watchers or {}

    def build(steps: list[Step], location: tuple, prefix: str) -> list[State]:
        states = []
        for index, step in enumerate(steps):
            number = f"{prefix}{index + 1}"
            here = location + (index,)
            label, line = f"{number}. {describe(step)}", loaded.line_of(here)
            if isinstance(step, StoveStep):
                state: State = StoveAction(label, step.stove.burner, step.stove.power, line)
            elif isinstance(step, RobotStep):
                state = RobotAction(label, step.robot.do, step.robot.arm, line, **step.robot.verb_fields())
            elif isinstance(step, WaitStep):
                state = Wait(label, step.wait, line)
            elif isinstance(step, WaitUntilStep):
                w = step.wait_until
                watcher = watchers.get(w.recognizer)
                if watcher is not None:
                    watcher = watcher.with_threshold(w.threshold)
                look_at = w.look_at or (watcher.look_at if watcher is not None else None)
                state = WaitUntil(label, w.recognizer, watcher, look_at, line)
                if w.timeout is not None:
                    state = TimeLimit(f"{label} (timeout {format_duration(w.timeout)})", state, w.timeout,
                                      w.on_timeout, line)
            elif isinstance(step, SequenceStep):
                state = Sequence(label, build(step.sequence, here + ("sequence",), f"{number}."), line)
            else:
                branches = [Sequence(f"{number}.{b + 1} branch", build(branch, here + ("parallel", b),
                                                                        f"{number}.{b + 1}."), line)
                            for b, branch in enumerate(step.parallel)]
                state = Parallel(label, branches, line)
            states.append(state)
        return states

    return Sequence(loaded.recipe.name, build(loaded.recipe.steps, ("steps",), ""))
