"""Compiling a checked recipe into the executive's states, and drawing the result."""

from __future__ import annotations

from cookbot.executive.behaviours import RobotAction, StoveAction, Wait, WaitUntil
from cookbot.executive.composites import Parallel, Sequence, TimeLimit
from cookbot.executive.state import State
from cookbot.hal.verbs import VERBS
from cookbot.recipe.loader import LoadedRecipe
from cookbot.recipe.schema import (
    RobotStep, SequenceStep, Step, StoveStep, WaitStep, WaitUntilStep,
)


def format_duration(seconds: float) -> str:
    if seconds >= 60 and seconds % 60 == 0:
        return f"{seconds / 3600:g}h" if seconds % 3600 == 0 else f"{seconds / 60:g}min"
    return f"{seconds:g}s"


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


def graph(root: Sequence, style: str = "mermaid") -> str:
    """The compiled state machine as Mermaid or Graphviz dot: each state, its success
    transition, and every other outcome leading to the safe stop."""
    nodes: list[tuple[str, str]] = []
    edges: list[tuple[str, str, str]] = []
    counter = iter(range(1_000_000))

    def visit(state: State, after: str) -> str:
        """Add ``state``; return the node its success leads from."""
        if isinstance(state, Sequence):
            for child in state.steps:
                after = visit(child, after)
            return after
        if isinstance(state, Parallel):
            fork, join = f"s{next(counter)}", f"s{next(counter)}"
            nodes.extend([(fork, f"{state.label} (fork)"), (join, "join")])
            edges.append((after, fork, "succeeded"))
            for branch in state.branches:
                edges.append((visit(branch, fork), join, "succeeded"))
            return join
        node = f"s{next(counter)}"
        label = state.child.label if isinstance(state, TimeLimit) else state.label
        if isinstance(state, TimeLimit):
            label += f" [timeout {format_duration(state.seconds)}: {state.on_timeout}]"
        nodes.append((node, label))
        edges.append((after, node, "succeeded"))
        edges.append((node, "safe_stop", "failed / aborted / preempted"))
        return node

    last = visit(root, "start")
    edges[0] = ("start", edges[0][1], "")
    edges.append((last, "done", "succeeded"))
    if style == "dot":
        lines = ["digraph recipe {", "  rankdir=TB;", '  start [shape=circle, label="start"];',
                 '  done [shape=doublecircle, label="succeeded"];',
                 '  safe_stop [shape=octagon, label="safe stop: burners off, arms safe"];']
        lines += [f'  {n} [shape=box, label="{label}"];' for n, label in nodes]
        lines += [f'  {a} -> {b}' + (f' [label="{t}", style=dashed]' if t.startswith("failed") else "") + ";"
                  for a, b, t in edges]
        return "\n".join(lines + ["}"])
    lines = ["stateDiagram-v2", "  state \"safe stop: burners off, arms safe\" as safe_stop"]
    lines += [f'  state "{label}" as {n}' for n, label in nodes]
    for a, b, t in edges:
        a = "[*]" if a == "start" else a
        b = "[*]" if b == "done" else b
        lines.append(f"  {a} --> {b}" + (f": {t}" if t else ""))
    return "\n".join(lines)
