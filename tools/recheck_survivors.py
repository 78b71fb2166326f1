"""Run a mutation session's survivors again, against the working tree's tests.

``RECHECK=1 tools/mutation.sh`` does this inside cosmic-ray, but only while
the module's source is the one the session mutated. After the module has
changed too (a fault fixed, dead code removed), this applies each
survivor's recorded diff to the working tree (finding its lines where
they have moved to), runs the tests, and restores the file. A diff
that no longer applies is *stale*: its code has changed, and a
``SINCE=REV`` run scores the new lines.

    python tools/recheck_survivors.py SESSION -- PYTEST_ARGS...   (from the repository root)

Prints one line per survivor (killed, SURVIVED or stale, its line and
change) and the counts. Tests that run past ``TIMEOUT`` seconds (120 unless
set) kill the mutant, as in ``tools/mutation.sh``. Nothing else may change
the working tree meanwhile: the tests import the mutated file.
"""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
from collections import Counter
from collections.abc import Callable
from pathlib import Path

USAGE = "usage: python tools/recheck_survivors.py SESSION -- PYTEST_ARGS...  (from the repository root)"
_SURVIVORS = """SELECT m.start_pos_row, r.diff FROM work_results r JOIN mutation_specs m ON m.job_id = r.job_id
                WHERE r.test_outcome = 'SURVIVED' ORDER BY m.start_pos_row, m.job_id"""


def survivors(session: str | Path) -> list[tuple[int, str]]:
    """Each survivor's line and its unified diff, in the order of the module's lines."""
    with sqlite3.connect(session) as db:
        return [(row, diff.split("--- mutation diff ---\n", 1)[-1]) for row, diff in db.execute(_SURVIVORS)]


def _hunks(diff: str) -> tuple[Path, list[list[tuple[str, str]]]]:
    """The file a unified diff changes, and for each hunk its text before and after: first with its
    context lines, then its changed lines alone."""
    path, hunks = None, []
    for line in diff.splitlines(keepends=True):
        if line.startswith("+++ "):
            path = Path(line[4:].strip().removeprefix("b/"))
        elif line.startswith("@@"):
            hunks.append([])
        elif hunks and line[:1] in (" ", "-", "+"):
            hunks[-1].append((line[0], line[1:]))

    def text(hunk: list[tuple[str, str]], kinds: str) -> str:
        return "".join(line for kind, line in hunk if kind in kinds)

    return path, [[(text(h, " -"), text(h, " +")), (text(h, "-"), text(h, "+"))] for h in hunks]


def recheck(diff: str, tests_fail: Callable[[], bool]) -> str:
    """``killed``, ``SURVIVED`` or ``stale``: the outcome of ``tests_fail()`` with ``diff`` applied.

    Each hunk is found by its text with its context, or else by its changed
    lines alone, wherever they have moved to; a hunk found neither way exactly
    once makes the diff stale (its code has changed).
    """
    path, hunks = _hunks(diff)
    original = path.read_text()
    mutated = original
    for forms in hunks:
        found = next(((before, after) for before, after in forms if before and mutated.count(before) == 1), None)
        if found is None:
            return "stale"
        mutated = mutated.replace(*found)
    path.write_text(mutated)
    try:
        return "killed" if tests_fail() else "SURVIVED"
    finally:
        path.write_text(original)


def change(diff: str) -> str:
    """The diff's removed and added lines, on one line."""
    return " || ".join(f"{line[0]} {line[1:].strip()}" for line in diff.splitlines()
                       if line.startswith(("+", "-")) and not line.startswith(("+++", "---")))


def main(argv: list[str]) -> int:
    if "--" not in argv or argv.index("--") != 1:
        print(USAGE, file=sys.stderr)
        return 2
    session, tests = argv[0], argv[2:]
    if not Path(session).is_file():
        print(f"recheck_survivors: {session}: no such mutation session", file=sys.stderr)
        return 2
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))  # restore the file on a kill too

    def tests_fail() -> bool:  # a hang is a kill, as in cosmic-ray
        run = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests]
        timeout = float(os.environ.get("TIMEOUT", 120))
        try:
            return subprocess.run(run, capture_output=True, timeout=timeout).returncode != 0
        except subprocess.TimeoutExpired:
            return True

    counts: Counter[str] = Counter()
    for row, diff in survivors(session):
        outcome = recheck(diff, tests_fail)
        counts[outcome] += 1
        print(f"{outcome:8s} {row:4d}  {change(diff)[:160]}", flush=True)
    print(", ".join(f"{counts[k]} {k}" for k in ("killed", "SURVIVED", "stale")))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
