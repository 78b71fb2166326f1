"""Drawing a state machine, beside the states it draws (as py_trees keeps its display apart from its
composites): Mermaid or Graphviz dot, for ``cookbot graph``."""

from __future__ import annotations

from cookbot.executive.composites import Parallel, Sequence, TimeLimit
from cookbot.executive.state import State


def format_duration(seconds: float) -> str:
    """Seconds as a recipe writes them: ``3min``, ``1h``, ``90s``."""
    if seconds >= 60 and seconds % 60 == 0:
        return f"{seconds / 3600:g}h" if seconds % 3600 == 0 else f"{seconds / 60:g}min"
    return f"{seconds:g}s"


def _dot_text(label: str) -> str:
    """A label inside dot's double quotes: a quote, backslash or line break in a name stays text."""
    return label.replace("\\", "\\\\").replace('"', '\\"').replace("\r", "").replace("\n", "\\n")


def _mermaid_text(label: str) -> str:
    """A label inside Mermaid's double quotes, with its entity codes for ``#`` and ``"``; one line."""
    return " ".join(label.replace("#", "#35;").replace('"', "#quot;").split())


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
        lines += [f'  {n} [shape=box, label="{_dot_text(label)}"];' for n, label in nodes]
        lines += [f'  {a} -> {b}' + (f' [label="{t}", style=dashed]' if t.startswith("failed") else "") + ";"
                  for a, b, t in edges]
        return "\n".join(lines + ["}"])
    lines = ["stateDiagram-v2", "  state \"safe stop: burners off, arms safe\" as safe_stop"]
    lines += [f'  state "{_mermaid_text(label)}" as {n}' for n, label in nodes]
    for a, b, t in edges:
        a = "[*]" if a == "start" else a
        b = "[*]" if b == "done" else b
        lines.append(f"  {a} --> {b}" + (f": {t}" if t else ""))
    return "\n".join(lines)
