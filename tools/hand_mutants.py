"""The hand mutants of issue #18, each run against the test that must kill it.

Every mutant is applied to a throw-away copy of the repository (never to the
working tree, where others may be running tests), and the named tests are
run there with ``PYTHONPATH`` pointing at the copy, so that subprocesses
(the ``cookbot`` CLI) import the mutated code too. A mutant is killed when
the tests fail; the script exits 1 if any survives, or if the tests do not
pass on the unmutated copy.

    .venv/bin/python tools/hand_mutants.py            # all of them
    .venv/bin/python tools/hand_mutants.py alpha-below-zero threshold-executive
    .venv/bin/python tools/hand_mutants.py --list

The copy is of the working tree's tracked and untracked, not ignored files
(``git ls-files -co --exclude-standard``), as the tests here would see them;
``--rev REV`` copies a commit instead (``--rev HEAD``: the last one). A test
file that a commit lacks counts as not killing (pytest exits 4, not 1).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Mutant:
    name: str
    file: str
    old: str
    new: str
    tests: tuple[str, ...]
    also: tuple[tuple[str, str], ...] = ()  # more (old, new) replacements in the same file

    @property
    def changes(self) -> tuple[tuple[str, str], ...]:
        return ((self.old, self.new),) + self.also


MUTANTS = [
    Mutant("unsafe-loader", "cookbot/yamlsource.py",
           "class _Loader(yaml.SafeLoader):", "class _Loader(yaml.UnsafeLoader):",
           ("tests/test_yamlsource.py",)),
    Mutant("no-tag-check", "cookbot/yamlsource.py",
           "        if event.tag is not None:\n", "        if False:\n",
           ("tests/test_hostile.py", "tests/test_yamlsource.py")),
    Mutant("unsafe-loader-and-no-tag-check", "cookbot/yamlsource.py",
           "class _Loader(yaml.SafeLoader):", "class _Loader(yaml.UnsafeLoader):",
           ("tests/test_hostile.py::test_every_yaml_reader_refuses_every_tag_and_runs_nothing",),
           also=(("        if event.tag is not None:\n", "        if False:\n"),)),
    Mutant("duration-overflow", "cookbot/recipe/schema.py",  # the bug the property test found
           "return math.inf if value > 0 else -math.inf", "return math.copysign(math.inf, value)",
           ("tests/test_recipes.py::test_a_number_is_a_number_of_seconds",
            "tests/test_hostile.py::test_hostile_recipe_is_refused_at_once_where_it_is[number_400_digits.yaml]",
            "tests/test_hostile.py::test_validate_cli_refuses_hostile_recipe_in_one_line_per_problem"
            "[number_400_digits.yaml]")),
    Mutant("alpha-below-zero", "cookbot/perception/sigmoid.py",
           "shorten = np.where(a + step_a < 0, 0.5 * a / np.abs(step_a), 1.0)", "shorten = np.ones_like(a)",
           ("tests/test_sigmoid.py::test_a_falling_curve_is_fitted_on_the_bounds",)),
    Mutant("papers-start", "cookbot/perception/sigmoid.py",
           "    alpha, beta = initial_guess(curves, t)\n",
           "    alpha, beta = np.full(len(curves), ALPHA_START), np.full(len(curves), t[-1] / 2)\n",
           ("tests/test_sigmoid.py::test_a_clean_sigmoid_needs_few_full_evaluations",
            "tests/test_sigmoid.py::test_three_iterations_fit_a_clean_sigmoid")),
    # The executive's wait_until fires on Reading.done, which the online recognizer sets.
    Mutant("threshold-executive", "cookbot/perception/recognizer.py",
           "average >= self.threshold", "average > self.threshold",
           ("tests/test_behaviours.py",)),
    Mutant("threshold-recognizer", "cookbot/perception/recognizer.py",
           "average >= self.threshold", "average > self.threshold",
           ("tests/test_recognizer.py",)),
    Mutant("threshold-evaluate", "cookbot/perception/calibration.py",
           "averages >= recognizer.threshold", "averages > recognizer.threshold",
           ("tests/test_recognizer.py",)),
    Mutant("no-crossover", "cookbot/perception/optimize.py",
           "varAnd(offspring, toolbox, settings.crossover_probability, settings.mutation_probability)",
           "varAnd(offspring, toolbox, 0.0, settings.mutation_probability)",
           ("tests/test_optimize.py",)),
    Mutant("no-mutation", "cookbot/perception/optimize.py",
           "varAnd(offspring, toolbox, settings.crossover_probability, settings.mutation_probability)",
           "varAnd(offspring, toolbox, settings.crossover_probability, 0.0)",
           ("tests/test_optimize.py",)),
    Mutant("probabilities-swapped", "cookbot/perception/optimize.py",
           "varAnd(offspring, toolbox, settings.crossover_probability, settings.mutation_probability)",
           "varAnd(offspring, toolbox, settings.mutation_probability, settings.crossover_probability)",
           ("tests/test_optimize.py",)),
    Mutant("blend-alpha-fixed", "cookbot/perception/optimize.py",
           "tools.cxBlend, alpha=settings.blend_alpha", "tools.cxBlend, alpha=0.5",
           ("tests/test_optimize.py",)),
    Mutant("two-point-crossover", "cookbot/perception/optimize.py",
           'toolbox.register("mate", tools.cxBlend, alpha=settings.blend_alpha)',
           'toolbox.register("mate", tools.cxTwoPoint)',
           ("tests/test_optimize.py",)),
    Mutant("mutation-sigma-fixed", "cookbot/perception/optimize.py",
           "sigma=settings.mutation_sigma", "sigma=0.1",
           ("tests/test_optimize.py",)),
    Mutant("gene-probability-fixed", "cookbot/perception/optimize.py",
           "indpb=settings.gene_mutation_probability", "indpb=0.2",
           ("tests/test_optimize.py",)),
    Mutant("tournament-fixed", "cookbot/perception/optimize.py",
           "tournsize=settings.tournament_size", "tournsize=5",
           ("tests/test_optimize.py",)),
    Mutant("random-selection", "cookbot/perception/optimize.py",
           'toolbox.register("select", tools.selTournament, tournsize=settings.tournament_size)',
           'toolbox.register("select", tools.selRandom)',
           ("tests/test_optimize.py",)),
    Mutant("population-fixed", "cookbot/perception/optimize.py",
           "toolbox.population(n=settings.population)", "toolbox.population(n=300)",
           ("tests/test_optimize.py",)),
    Mutant("one-generation-less", "cookbot/perception/optimize.py",
           "for _ in range(settings.generations):", "for _ in range(settings.generations - 1):",
           ("tests/test_optimize.py",)),
    Mutant("no-hall-of-fame", "cookbot/perception/optimize.py",
           "    return np.asarray(best[0], dtype=np.float64)",
           "    return np.asarray(tools.selBest(population, 1)[0], dtype=np.float64)",
           ("tests/test_optimize.py",)),
]


def copy_tree(destination: Path, rev: str | None) -> None:
    if rev:
        archive = subprocess.run(["git", "archive", rev], cwd=ROOT, check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(destination)], input=archive, check=True)
        return
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT, check=True,
                            capture_output=True).stdout.decode().split("\0")
    for name in filter(None, listed):
        source = ROOT / name
        if source.is_file():
            target = destination / name
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target)


def run_tests(copy: Path, tests: tuple[str, ...]) -> subprocess.CompletedProcess:
    environment = {**os.environ, "PYTHONPATH": str(copy), "PYTHONDONTWRITEBYTECODE": "1"}
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *tests],
                          cwd=copy, env=environment, capture_output=True, text=True, timeout=900)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help="mutants to run (default: all)")
    parser.add_argument("--rev", help="mutate a copy of this commit (e.g. HEAD), not of the working tree")
    parser.add_argument("--files", action="store_true",
                        help="run each mutant's whole test files, not only the tests named (e.g. with --rev of a "
                             "commit before those tests, to see the mutant survive there)")
    parser.add_argument("--list", action="store_true", help="list the mutants and exit")
    args = parser.parse_args()
    chosen = [m for m in MUTANTS if not args.names or m.name in args.names]
    if args.files:
        chosen = [Mutant(m.name, m.file, m.old, m.new, tuple(dict.fromkeys(t.split("::")[0] for t in m.tests)), m.also)
                  for m in chosen]
    unknown = set(args.names) - {m.name for m in MUTANTS}
    if args.list or unknown:
        for mutant in MUTANTS:
            print(f"{mutant.name:32} {mutant.file}: " + "; ".join(f"{old.strip()!r} -> {new.strip()!r}"
                                                                   for old, new in mutant.changes))
        return 2 if unknown else 0
    failures = 0
    with tempfile.TemporaryDirectory(prefix="cookbot-mutants-") as folder:
        copy = Path(folder)
        copy_tree(copy, args.rev)
        where = subprocess.run([sys.executable, "-c", "import cookbot; print(cookbot.__file__)"], cwd=copy,
                               env={**os.environ, "PYTHONPATH": str(copy)}, capture_output=True, text=True).stdout
        if not where.startswith(str(copy)):
            print(f"the copy's tests would import cookbot from {where.strip()}, not from the copy")
            return 1
        for tests in dict.fromkeys(m.tests for m in chosen):
            baseline = run_tests(copy, tests)
            if baseline.returncode not in (0, 4 if args.rev else 0):
                print(f"BASELINE FAILS {' '.join(tests)}\n{baseline.stdout[-3000:]}{baseline.stderr[-2000:]}")
                return 1
        for mutant in chosen:
            path = copy / mutant.file
            original = path.read_text()
            counts = [original.count(old) for old, _ in mutant.changes]
            if counts != [1] * len(counts):
                print(f"{mutant.name}: the texts to mutate occur {counts} times in {mutant.file}, not once each")
                failures += 1
                continue
            mutated = original
            for old, new in mutant.changes:
                mutated = mutated.replace(old, new)
            path.write_text(mutated)
            try:
                result = run_tests(copy, mutant.tests)
            finally:
                path.write_text(original)
            killed = result.returncode == 1
            failed = [line.removeprefix("FAILED ").split(" - ")[0].split("::", 1)[-1]
                      for line in result.stdout.splitlines() if line.startswith("FAILED")]
            verdict = "killed by" if killed else f"SURVIVED (pytest exit {result.returncode})"
            print(f"{mutant.name:32} {verdict}", flush=True)
            for name in failed[:6]:
                print(f"    {name}")
            if len(failed) > 6:
                print(f"    and {len(failed) - 6} more")
            failures += not killed
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
