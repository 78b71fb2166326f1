"""Run only the tests that execute a mutated line (tools/mutation.sh's test command).

A mutant can change what a test sees only where the test executes the changed
code, so a test that never runs the changed statement passes on the mutant as
on the original. Running just the tests that do run it gives the result of a
run against the whole selection, at a fraction of the cost (most of all for a
survivor, which otherwise pays for every test).

    covering_tests.py map MAP MODULE -- PYTEST_ARGS...
        Run PYTEST_ARGS once under coverage, each test in its own coverage
        context (the CLI's subprocesses too: each test hands its context on
        through COVERAGE_PROCESS_CONFIG), and write MAP: MODULE's source, the
        tests in the order they ran, and for each line of MODULE the tests
        that executed it. Tests that fail under coverage are named and mapped
        as far as they ran; whether the tests pass is for cosmic-ray's
        baseline, run without coverage, to say.
    covering_tests.py run MAP MODULE -- PYTEST_ARGS...
        Compare MODULE on disk (as cosmic-ray has mutated it) with MAP's
        source, and run pytest on the tests that executed the changed
        statements. It runs all of PYTEST_ARGS instead where a selection
        could miss a kill: a change outside any function body (module and
        class level, a def's defaults and decorators run at import, in
        whichever test imported the module first), a statement no test was
        seen to execute, or no change at all (cosmic-ray's baseline).

The selection assumes that tests do not pass state to one another (a value
one test caches and a later one reads); the project's tests are written to
run alone.
"""

from __future__ import annotations

import ast
import copy
import difflib
import json
import os
import sys
import tempfile
from pathlib import Path

PYTEST = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider"]
BODIES = (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)


class _TestContexts:
    """A pytest plugin that measures each test in a coverage context named by its node id."""

    def __init__(self, cov) -> None:
        self.cov = cov
        self.order: list[str] = []
        self.failed: list[str] = []

    def pytest_runtest_protocol(self, item, nextitem):
        self.order.append(item.nodeid)
        self.cov.switch_context(item.nodeid)
        child = copy.copy(self.cov.config)
        child.context, child.parallel = item.nodeid, True
        os.environ["COVERAGE_PROCESS_CONFIG"] = child.serialize()  # read by coverage's .pth in children

    def pytest_runtest_logreport(self, report) -> None:
        if report.failed:
            self.failed.append(report.nodeid)


def build_map(module: Path, pytest_args: list[str]) -> dict:
    """Run the tests under coverage and say, line by line, which tests executed ``module``."""
    import coverage
    import pytest

    with tempfile.TemporaryDirectory() as data:
        cov = coverage.Coverage(data_file=f"{data}/coverage", data_suffix=True, config_file=False,
                                include=[str(module.resolve())])
        plugin = _TestContexts(cov)
        cov.start()
        try:
            status = pytest.main(["-q", "-p", "no:cacheprovider", *pytest_args], plugins=[plugin])
        finally:
            cov.stop()
            os.environ.pop("COVERAGE_PROCESS_CONFIG", None)
        if plugin.failed:  # a time limit, say, that coverage's slower run missed: cosmic-ray's baseline decides
            print(f"failed under coverage (mapped as far as they ran): {' '.join(plugin.failed)}", file=sys.stderr)
        elif status != 0:
            sys.exit(f"pytest exit {status}")
        cov.save()
        cov.combine(data_paths=[data])
        measured = cov.get_data()
        by_line = measured.contexts_by_lineno(str(module.resolve()))
    index = {nodeid: i for i, nodeid in enumerate(plugin.order)}
    return {"source": module.read_text(), "tests": plugin.order,
            "lines": {line: sorted(index[c] for c in set(contexts) if c in index)
                      for line, contexts in by_line.items()}}


def changed_lines(old: str, new: str) -> set[int]:
    """The lines of ``old`` (from 1) that ``new`` changes or deletes; an insertion counts its neighbour."""
    lines: set[int] = set()
    matcher = difflib.SequenceMatcher(None, old.splitlines(), new.splitlines(), autojunk=False)
    for tag, i1, i2, _, _ in matcher.get_opcodes():
        if tag != "equal":
            lines.update(range(i1 + 1, i2 + 1) if i2 > i1 else [max(i1, 1)])
    return lines


def _statement_spans(tree: ast.Module) -> list[tuple[int, int, bool]]:
    """Each statement's (first line, last line, inside a function body): a compound statement's
    header only (its body's statements have spans of their own), a def's from its first decorator."""
    spans = []

    def visit(node: ast.AST, in_body: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.stmt, ast.excepthandler)):
                first = min([child.lineno, *(d.lineno for d in getattr(child, "decorator_list", []))])
                bodies = [s.lineno for field in ("body", "orelse", "finalbody", "handlers")
                          for s in getattr(child, field, []) or [] if isinstance(s, ast.AST)]
                last = min(bodies) - 1 if bodies else child.end_lineno
                defines = isinstance(child, BODIES)
                spans.append((first, max(first, last), in_body and not defines))
            visit(child, in_body or isinstance(child, BODIES))

    visit(tree, False)
    return spans


def select(coverage_map: dict, mutated: str) -> list[str] | None:
    """The tests that executed the statements ``mutated`` changes, or None where all must run."""
    old = coverage_map["source"]
    lines = changed_lines(old, mutated)
    if not lines:
        return None
    by_line = {int(line): tests for line, tests in coverage_map["lines"].items()}
    statements = _statement_spans(ast.parse(old))
    chosen: set[int] = set()
    for line in lines:
        spans = [span for span in statements if span[0] <= line <= span[1]]
        if not spans:
            return None
        first, last, in_body = min(spans, key=lambda span: span[1] - span[0])
        covering = {test for at in range(first, last + 1) for test in by_line.get(at, [])}
        if not in_body or not covering:
            return None
        chosen |= covering
    return [coverage_map["tests"][i] for i in sorted(chosen)]


def main(argv: list[str]) -> int:
    if len(argv) < 4 or argv[0] not in ("map", "run") or argv[3] != "--":
        sys.exit(__doc__)
    command, map_file, module, pytest_args = argv[0], Path(argv[1]), Path(argv[2]), argv[4:]
    if command == "map":
        map_file.write_text(json.dumps(build_map(module, pytest_args)))
        return 0
    tests = select(json.loads(map_file.read_text()), module.read_text())
    print(f"running {'all the tests' if tests is None else f'the {len(tests)} tests that execute the change'}",
          flush=True)
    os.execv(sys.executable, PYTEST + (pytest_args if tests is None else tests))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
