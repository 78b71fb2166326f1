"""Drawing a state machine, beside the states it draws (as py_trees keeps its display apart from its
composites): Mermaid or Graphviz dot, for ``cookbot graph``."""

from __future__ import annotations

from cookbot.executive.composites import Fallback, Parallel, Repeat, Retry, Sequence, TimeLimit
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


#: A way into a node: the node it comes from, and the edge's label.
Entry = tuple[str, str]
#: Where a failure inside the part being drawn goes, and the edge's label.
_TO_SAFE_STOP: Entry = ("safe_stop", "failed / aborted / preempted")


def _limit(state: State) -> tuple[State, str]:
    """The state inside a time limit, and the note that says the limit; the state itself otherwise."""
    if isinstance(state, TimeLimit):
        return state.child, f" [timeout {format_duration(state.seconds)}: {state.on_timeout}]"
    return state, ""


def graph(root: Sequence, style: str = "mermaid") -> str:
    """The compiled state machine as Mermaid or Graphviz dot: each state, its success transition, a
    repeat's and a retry's way back, an on_failure's recovery, and every other outcome leading to the
    safe stop."""
    nodes: list[tuple[str, str, str]] = []  # id, label, dot shape
    edges: list[tuple[str, str, str]] = []
    counter = iter(range(1_000_000))

    def node(label: str, shape: str, entries: list[Entry]) -> str:
        name = f"s{next(counter)}"
        nodes.append((name, label, shape))
        edges.extend((source, name, text) for source, text in entries)
        return name

    def visit(state: State, entries: list[Entry], fail: Entry) -> list[Entry]:
        """Add ``state`` after ``entries``, its failures going to ``fail``; return the ways out on success."""
        if isinstance(state, Sequence):
            for child in state.steps:
                entries = visit(child, entries, fail)
            return entries
        if isinstance(state, Parallel):
            fork = node(f"{state.label} (fork)", "box", entries)
            exits = [exit for branch in state.branches for exit in visit(branch, [(fork, "succeeded")], fail)]
            return [(node("join", "circle", exits), "succeeded")]
        if isinstance(state, Fallback):
            recovering = node(f"{state.body.label}: on failure", "hexagon", [])
            exits = visit(state.body, entries, (recovering, "failed / aborted"))
            recovered = visit(state.recovery, [(recovering, "")], fail)
            if state.then == "continue":
                return exits + [(source, "recovered") for source, _ in recovered]
            edges.extend((source, fail[0], "recovered, then: fail") for source, _ in recovered)
            return exits
        if isinstance(state, Retry):
            again = node(state.label, "hexagon", entries)
            edges.append((again, fail[0], f"failed {state.attempts} times"))
            return visit(state.body, [(again, "")], (again, "failed / aborted: try again"))
        inner, note = _limit(state)
        if isinstance(inner, Repeat):
            loop = node(inner.label, "hexagon", entries)
            passed = visit(inner.body, [(loop, "")], fail)
            looking = inner.looking
            question = (f"{looking.name} fired?" if looking is not None else f"{inner.most} passes?") + note
            check = node(question, "diamond", passed)
            edges.append((check, loop, "not yet"))
            ending = "fired" if looking is not None else "yes"
            if looking is not None:
                edges.append((check, *fail))  # the camera can fail it
            bounds = " / ".join(bound for bound, present in (("max passes", looking is not None and inner.most),
                                                              ("timeout", note)) if present)
            if bounds and inner.on_timeout == "continue":
                ending += f" / {bounds}: continue"
            elif bounds:
                edges.append((check, fail[0], f"{bounds}: abort"))
            return [(check, ending)]
        leaf = node(inner.label + note, "box", entries)
        edges.append((leaf, *fail))
        return [(leaf, "succeeded")]

    exits = visit(root, [("start", "")], _TO_SAFE_STOP)
    edges.extend((source, "done", text) for source, text in exits)
    if style == "dot":
        lines = ["digraph recipe {", "  rankdir=TB;", '  start [shape=circle, label="start"];',
                 '  done [shape=doublecircle, label="succeeded"];',
                 '  safe_stop [shape=octagon, label="safe stop: burners off, arms safe"];']
        lines += [f'  {n} [shape={shape}, label="{_dot_text(label)}"];' for n, label, shape in nodes]
        lines += [f'  {a} -> {b}' + (f' [label="{_dot_text(t)}"' + (", style=dashed" if b == "safe_stop" else "")
                                     + "]" if t else "") + ";" for a, b, t in edges]
        return "\n".join(lines + ["}"])
    lines = ["stateDiagram-v2", "  state \"safe stop: burners off, arms safe\" as safe_stop"]
    lines += [f'  state "{_mermaid_text(label)}" as {n}' for n, label, _ in nodes]
    for a, b, t in edges:
        a = "[*]" if a == "start" else a
        b = "[*]" if b == "done" else b
        lines.append(f"  {a} --> {b}" + (f": {_mermaid_text(t)}" if t else ""))
    return "\n".join(lines)
