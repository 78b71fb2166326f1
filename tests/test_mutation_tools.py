"""The mutation run's tools: which tests a mutant needs (tools/covering_tests.py), which
mutants are skipped as annotations never evaluated (tools/skip_annotations.py), and the
recheck of a session's survivors against a changed working tree (tools/recheck_survivors.py)."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def load_tool(name: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


covering_tests = load_tool("covering_tests")
skip_annotations = load_tool("skip_annotations")
recheck_survivors = load_tool("recheck_survivors")

SOURCE = textwrap.dedent('''\
    LIMIT = 3


    def clamp(x, low=0):
        if (x < low or
                x > LIMIT):
            return min(max(x, low), LIMIT)
        return x


    class Dial:
        step = 1

        def turn(self, x):
            try:
                return clamp(x + self.step)
            except TypeError:
                return None
    ''')
# Tests 0..3, and the lines each executed (as coverage records them: a statement at its first line).
MAP = {"source": SOURCE, "tests": ["t::low", "t::high", "t::inside", "t::dial"],
       "lines": {"4": [0, 1, 2, 3], "5": [0, 1, 2, 3], "7": [0, 1], "8": [2, 3],
                 "14": [3], "15": [3], "16": [3]}}


def mutate(old: str, new: str) -> str:
    assert SOURCE.count(old) == 1
    return SOURCE.replace(old, new)


def test_a_change_in_a_function_body_runs_only_the_tests_that_executed_it():
    assert covering_tests.select(MAP, mutate("return x\n", "return -x\n")) == ["t::inside", "t::dial"]
    assert covering_tests.select(MAP, mutate("min(max(x, low), LIMIT)", "min(max(x, low), LIMIT + 1)")) == [
        "t::low", "t::high"]
    assert covering_tests.select(MAP, mutate("x + self.step", "x - self.step")) == ["t::dial"]


def test_a_condition_s_continuation_line_counts_as_its_statement_s_first_line():
    assert covering_tests.select(MAP, mutate("x > LIMIT", "x >= LIMIT")) == [
        "t::low", "t::high", "t::inside", "t::dial"]


def test_two_changed_statements_run_the_tests_of_either():
    mutated = mutate("return x\n", "return -x\n").replace("x + self.step", "x - self.step")
    assert covering_tests.select(MAP, mutated) == ["t::inside", "t::dial"]


def test_changes_that_run_at_import_or_that_no_test_executed_run_every_test():
    at_import = [("LIMIT = 3", "LIMIT = 4"), ("low=0", "low=1"), ("step = 1", "step = 2"),
                 ("class Dial:", "class Dial(object):")]
    for old, new in at_import:
        assert covering_tests.select(MAP, mutate(old, new)) is None, old
    # No test raised into the handler, so coverage cannot say who would reach it.
    assert covering_tests.select(MAP, mutate("except TypeError", "except ValueError")) is None
    assert covering_tests.select(MAP, mutate("return None", "return 0")) is None
    assert covering_tests.select(MAP, SOURCE) is None  # cosmic-ray's baseline: no change


def test_a_deleted_line_counts_as_a_change_of_that_line():
    assert covering_tests.select(MAP, mutate("    return x\n", "")) == ["t::inside", "t::dial"]


def test_the_map_names_each_test_that_executed_a_line_in_process_or_in_a_subprocess(tmp_path):
    (tmp_path / "unit.py").write_text("def double(x):\n    return 2 * x\n\n\ndef halve(x):\n    return x / 2\n")
    (tmp_path / "test_unit.py").write_text(textwrap.dedent('''\
        import subprocess, sys
        import unit

        def test_double():
            assert unit.double(2) == 4

        def test_halve_in_a_subprocess():
            code = "import unit; assert unit.halve(4) == 2"
            subprocess.run([sys.executable, "-c", code], check=True, cwd=%r)
        ''' % str(tmp_path)))
    done = subprocess.run([sys.executable, str(ROOT / "tools" / "covering_tests.py"), "map", "map.json", "unit.py",
                           "--", "test_unit.py"], cwd=tmp_path, capture_output=True, text=True,
                          env={"PYTHONPATH": str(tmp_path), "PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stdout + done.stderr
    coverage_map = json.loads((tmp_path / "map.json").read_text())
    tests = coverage_map["tests"]
    assert tests == ["test_unit.py::test_double", "test_unit.py::test_halve_in_a_subprocess"]
    assert coverage_map["lines"]["2"] == [0]
    assert coverage_map["lines"]["6"] == [1]


ANNOTATED = textwrap.dedent('''\
    from __future__ import annotations
    from dataclasses import dataclass


    @dataclass
    class Reading:
        average: float | None = None


    def mean(values: list[float] | None, *, empty: float = 0.0) -> float | None:
        total: float | int = sum(values or [])
        return total / len(values) if values else empty
    ''')


def span(source: str, text: str, line: int) -> tuple[tuple[int, int], tuple[int, int]]:
    """Where ``text`` lies on ``line`` (from 1), as cosmic-ray gives a mutation's position."""
    column = source.splitlines()[line - 1].index(text)
    return (line, column), (line, column + len(text))


def test_only_annotations_that_are_never_evaluated_are_skipped(tmp_path):
    module = tmp_path / "annotated.py"
    module.write_text(ANNOTATED)
    skipped = {("list[float] | None", 10), ("float | None", 10), ("float", 10), ("float | int", 11)}
    evaluated = {("float | None", 7),  # a dataclass field: dataclasses and pydantic read these
                 ("0.0", 10), ("values or []", 11), ("total / len(values)", 12)}
    for text, line in skipped | evaluated:
        assert skip_annotations.in_annotation(module, *span(ANNOTATED, text, line)) == ((text, line) in skipped), text


def test_without_the_future_import_no_annotation_is_skipped(tmp_path):
    module = tmp_path / "evaluated.py"
    source = ANNOTATED.replace("from __future__ import annotations\n", "")
    module.write_text(source)
    assert not skip_annotations.in_annotation(module, *span(source, "list[float] | None", 9))


def test_an_annotation_after_non_ascii_text_is_found_by_its_characters(tmp_path):
    module = tmp_path / "accented.py"
    source = "from __future__ import annotations\n\n\ndef f(é: int | None, ü: str | None) -> None:\n    pass\n"
    module.write_text(source)
    assert skip_annotations.in_annotation(module, *span(source, "str | None", 4))
    assert not skip_annotations.in_annotation(module, *span(source, "pass", 5))


def _diff(old: str, new: str, path: str = "pkg/m.py") -> str:
    import difflib

    return "".join(difflib.unified_diff(old.splitlines(True), new.splitlines(True), f"a/{path}", f"b/{path}"))


def test_a_survivor_is_rechecked_on_the_changed_source_and_the_source_restored(tmp_path, monkeypatch):
    import sqlite3

    mutated_at = "def limit(x):\n    return min(x, 3)\n\n\ndef scale(x):\n    return 2 * x\n"
    today = "# moved down a line\n" + mutated_at  # lines moved: the diffs still apply
    limit = _diff(mutated_at, mutated_at.replace("min(x, 3)", "min(x, 4)"))
    scale = _diff(mutated_at, mutated_at.replace("2 * x", "2 + x"))
    gone = _diff(mutated_at.replace("2 * x", "x + x"), mutated_at.replace("2 * x", "x - x"))  # code since changed
    # The line above limit's changed since (its context), the changed line itself did not: found alone.
    today = today.replace("def limit(x):", "def limit(x: int):")
    (tmp_path / "pkg").mkdir()
    (tmp_path / "pkg" / "m.py").write_text(today)
    session = tmp_path / "session.sqlite"
    with sqlite3.connect(session) as db:
        db.execute("CREATE TABLE mutation_specs (job_id TEXT, start_pos_row INTEGER)")
        db.execute("CREATE TABLE work_results (job_id TEXT, test_outcome TEXT, diff TEXT)")
        for job, row, outcome, diff in (("a", 6, "SURVIVED", scale), ("b", 2, "SURVIVED", limit),
                                        ("c", 6, "SURVIVED", gone), ("d", 2, "KILLED", limit)):
            db.execute("INSERT INTO mutation_specs VALUES (?, ?)", (job, row))
            db.execute("INSERT INTO work_results VALUES (?, ?, ?)", (job, outcome, "--- mutation diff ---\n" + diff))
    found = recheck_survivors.survivors(session)
    assert [row for row, _ in found] == [2, 6, 6] and found[0][1] == limit  # survivors only, by line
    monkeypatch.chdir(tmp_path)
    seen = []

    def tests_fail() -> bool:  # a test of limit() only
        seen.append((tmp_path / "pkg" / "m.py").read_text())
        return "min(x, 3)" not in seen[-1]

    assert [recheck_survivors.recheck(diff, tests_fail) for _, diff in found] == ["killed", "SURVIVED", "stale"]
    assert seen == [today.replace("min(x, 3)", "min(x, 4)"), today.replace("2 * x", "2 + x")]
    assert (tmp_path / "pkg" / "m.py").read_text() == today
    assert recheck_survivors.change(limit) == "- return min(x, 3) || + return min(x, 4)"
