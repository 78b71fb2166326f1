"""A cosmic-ray filter: skip the mutants inside annotations that are never evaluated.

Under ``from __future__ import annotations`` a parameter's or a return's
annotation, and a local variable's, stays a string that nothing in cookbot
reads (no ``get_type_hints``, no ``validate_call``), so ``X | None`` turned
into ``X + None`` is equivalent by construction. Those mutants are marked
skipped, as ``cr-filter-operators`` marks the operators it filters out.
Class-level annotations are mutated as any code: pydantic and dataclasses
read them.

    python tools/skip_annotations.py SESSION     (in the directory the session's paths are relative to)

cosmic-ray is imported only to mark the session, so the rules are tested without it.
"""

from __future__ import annotations

import ast
import sys
from functools import cache
from pathlib import Path

Position = tuple[int, int]  # line from 1, column in characters from 0: cosmic-ray's (parso's) positions


def _unevaluated(tree: ast.Module) -> list[ast.expr]:
    """The annotations of parameters, returns and function-local variables."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.arg) and node.annotation is not None:
            found.append(node.annotation)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            found.extend([node.returns] if node.returns is not None else [])
            found.extend(n.annotation for n in ast.walk(node) if isinstance(n, ast.AnnAssign))
    return found


@cache
def annotation_spans(path: Path) -> list[tuple[Position, Position]]:
    """Where the never-evaluated annotations of the module at ``path`` lie; none without the future import."""
    source = path.read_text()
    tree = ast.parse(source)
    postponed = any(isinstance(node, ast.ImportFrom) and node.module == "__future__"
                    and any(alias.name == "annotations" for alias in node.names) for node in tree.body)
    lines = source.splitlines()

    def position(line: int, byte_column: int) -> Position:  # ast counts UTF-8 bytes, parso characters
        return line, len(lines[line - 1].encode()[:byte_column].decode())

    return [(position(a.lineno, a.col_offset), position(a.end_lineno, a.end_col_offset))
            for a in _unevaluated(tree)] if postponed else []


def in_annotation(path: Path, start: Position, end: Position) -> bool:
    return any(first <= tuple(start) and tuple(end) <= last for first, last in annotation_spans(path))


def skip(session: str) -> int:
    """Mark the session's pending mutants that lie wholly in such annotations as skipped; how many."""
    from cosmic_ray.work_db import use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    skipped = 0
    with use_db(session) as db:
        for item in db.pending_work_items:
            if all(in_annotation(m.module_path, m.start_pos, m.end_pos) for m in item.mutations):
                db.set_result(item.job_id, WorkResult(worker_outcome=WorkerOutcome.SKIPPED))
                skipped += 1
    return skipped


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    print(f"{skip(sys.argv[1])} annotation mutants skipped")
