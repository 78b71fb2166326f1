#!/usr/bin/env bash
# Mutation testing of cookbot with cosmic-ray (docs/testing.md). Not part of CI, and
# cosmic-ray is not in pyproject's extras: install it by hand first,
#
#     .venv/bin/pip install cosmic-ray
#
# Usage:
#     tools/mutation.sh                    the quick set (QUICK below)
#     tools/mutation.sh perception/curves.py executive/behaviours.py
#     tools/mutation.sh all                every module of perception, executive and recipe
#
# Each module is mutated in a throw-away copy of the last commit (REV=... for
# another; never the working tree, where others run tests), one mutant at a
# time (one worker), against the test file(s) for that module in TESTS below;
# PYTHONPATH points at the copy, so the CLI's subprocesses run the mutant too.
# Of those tests, each mutant runs only the ones that execute the statement it
# changes (tools/covering_tests.py maps them under coverage before each pass).
# A mutant is killed when the tests fail or time out (TIMEOUT, default 120 s).
# Operators that only make type errors on this code's floats and arrays (%, //, **,
# shifts, ^ as replacements) are filtered out, to spend the time on the rest, and so
# are the mutants of annotations that are never evaluated (tools/skip_annotations.py).
#
# Results go to $OUT (default /tmp/cookbot-mutation): per module the session
# (MODULE.sqlite), its survivors with their diffs (MODULE.survivors.txt), and
# one line per module in summary.txt: killed, survived, score.
#
# RECHECK=1 tools/mutation.sh MODULE... runs only the survivors of the last run
# again, against the tests of REV (after adding tests that should kill them);
# the module's source must be the one that run mutated (after it has changed,
# tools/recheck_survivors.py SESSION -- TESTS does the same on the working tree).
#
# A module in FAST (below) is run in two passes: every mutant against FAST's
# quicker selection of its tests, then the survivors of that pass against all
# of TESTS. A mutant counts as killed only when a test failed, so the result is
# that of a run against TESTS alone; the first pass only spares the slow tests
# for the mutants that a quick one already kills. RECHECK=1 sends the survivors
# through both passes too.
#
# SINCE=REV2 runs only the mutants on lines that changed from REV2 to REV (a new
# session; cosmic-ray's line filter skips the rest): after a change to a module
# that a whole run has scored, its changed lines are scored again at a fraction
# of the cost.
#
# BUDGET=SECONDS stops a run after that many seconds (whatever mutant is under
# test then stays pending); RESUME=1 goes on with the pending mutants of the
# last run of that source instead of starting again. The summary line says how
# many mutants are still pending, and its score is over those that were run.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
venv=${VENV:-$root/.venv}
rev=${REV:-HEAD}
out=${OUT:-/tmp/cookbot-mutation}
timeout=${TIMEOUT:-120}

# Module (under cookbot/) -> the test files that cover it.
declare -A TESTS=(
  [perception/curves.py]="tests/test_curves.py tests/test_transfer.py"
  [perception/recognizer.py]="tests/test_recognizer.py tests/test_transfer.py tests/test_hostile.py"
  [perception/calibration.py]="tests/test_recognizer.py tests/test_transfer.py"
  [perception/optimize.py]="tests/test_optimize.py"
  [perception/sigmoid.py]="tests/test_sigmoid.py"
  [perception/similarity.py]="tests/test_similarity.py"
  [perception/synthetic.py]="tests/test_synthetic.py tests/test_sigmoid.py tests/test_recognizer.py"
  [perception/prompts.py]="tests/test_prompts.py"
  [perception/watcher.py]="tests/test_watcher.py tests/test_behaviours.py"
  [perception/encoding.py]="tests/test_encoding.py"
  [perception/plot.py]="tests/test_plot.py tests/test_cli.py"
  [perception/encoders/__init__.py]="tests/test_encoders.py"
  [perception/encoders/openclip.py]="tests/test_encoders.py"
  [perception/encoders/imagebind.py]="tests/test_encoders.py"
  [executive/behaviours.py]="tests/test_behaviours.py"
  [executive/composites.py]="tests/test_executive.py"
  [executive/state.py]="tests/test_executive.py tests/test_behaviours.py"
  [executive/run.py]="tests/test_executive.py tests/test_run.py tests/test_run_safety.py tests/test_ros2.py"
  [executive/journal.py]="tests/test_executive.py tests/test_run.py tests/test_run_safety.py tests/test_cli.py"
  [executive/graph.py]="tests/test_recipes.py"
  [executive/view.py]="tests/test_view.py tests/test_run.py"
  [executive/report.py]="tests/test_report.py"
  [recipe/schema.py]="tests/test_recipes.py"
  [recipe/loader.py]="tests/test_recipes.py tests/test_hostile.py tests/test_ros2.py"
  [recipe/compiler.py]="tests/test_recipes.py"
)
# Module -> a quicker selection of TESTS for the first pass (see above): test_sigmoid.py
# without its slowest property test (300 hypothesis examples, 7 of its 11 s);
# test_recipes.py without the tests that start the CLI in a subprocess (7 of its 9 s);
# synthetic.py's own tests (1 s) before the recognition tests that use its data.
recipes=tests/test_recipes.py
recipes_in_process="$recipes --deselect $recipes::test_validate_prints_every_error_as_file_line_column_and_exits_2 \
--deselect $recipes::test_a_valid_recipe_gets_a_one_line_summary \
--deselect $recipes::test_graph_draws_states_transitions_and_the_safe_stop \
--deselect $recipes::test_run_on_the_sim_refuses_unknown_names_before_anything_moves \
--deselect $recipes::test_validate_run_and_graph_take_set_from_the_command_line"
declare -A FAST=(
  [perception/sigmoid.py]="tests/test_sigmoid.py --deselect tests/test_sigmoid.py::test_fit_is_never_worse_than_the_reference"
  [perception/synthetic.py]="tests/test_synthetic.py"
  [executive/graph.py]="$recipes_in_process"
  [recipe/compiler.py]="$recipes_in_process"
)
QUICK=(perception/curves.py perception/recognizer.py executive/behaviours.py recipe/schema.py)

if [ $# -eq 0 ]; then
  modules=("${QUICK[@]}")
elif [ "$1" = all ]; then
  mapfile -t modules < <(printf '%s\n' "${!TESTS[@]}" | sort)
else
  modules=("$@")
fi

[ -x "$venv/bin/cosmic-ray" ] || { echo "no $venv/bin/cosmic-ray: run $venv/bin/pip install cosmic-ray" >&2; exit 2; }
mkdir -p "$out"
copy=$(mktemp -d -t cookbot-mutation-XXXXXX)
trap 'rm -rf "$copy"' EXIT
git -C "$root" archive "$rev" | tar -x -C "$copy"
cd "$copy"
export PYTHONPATH=$copy PYTHONDONTWRITEBYTECODE=1 PATH=$venv/bin:$PATH
python - <<'EOF'
import cookbot, os, sys
if not cookbot.__file__.startswith(os.environ["PYTHONPATH"]):
    sys.exit(f"the copy's tests would import cookbot from {cookbot.__file__}")
EOF

# write_config FILE MODULE TESTS: cosmic-ray's configuration for MODULE against TESTS,
# which runs only the tests that execute a mutant's change (tools/covering_tests.py), as
# mapped in FILE.map.json; it maps them first.
write_config() {
  python "$root/tools/covering_tests.py" map "${1%.toml}.map.json" "cookbot/$2" -- $3 > "${1%.toml}.map.log" ||
    { tail -20 "${1%.toml}.map.log" >&2; echo "$2: the tests could not be mapped" >&2; exit 1; }
  cat > "$1" <<EOF
[cosmic-ray]
module-path = "cookbot/$2"
timeout = $timeout
excluded-modules = []
test-command = "python $root/tools/covering_tests.py run ${1%.toml}.map.json cookbot/$2 -- $3"

[cosmic-ray.distributor]
name = "local"

[cosmic-ray.filters.operators-filter]
exclude-operators = ["core/ReplaceBinaryOperator_.*_(Mod|FloorDiv|Pow|LShift|RShift|BitXor)$"]
EOF
}

# forget_survivors SESSION: the survivors become pending again.
forget_survivors() {
  python -c "import sqlite3, sys; db = sqlite3.connect(sys.argv[1]); \
db.execute(\"DELETE FROM work_results WHERE test_outcome = 'SURVIVED'\"); db.commit()" "$1"
}

# pending SESSION: how many of its mutants have no result yet.
pending() {
  python -c "import sqlite3, sys; db = sqlite3.connect(sys.argv[1]); print(db.execute( \
'SELECT COUNT(*) FROM work_items WHERE job_id NOT IN (SELECT job_id FROM work_results)').fetchone()[0])" "$1"
}

# run_exec CONFIG SESSION: cosmic-ray exec, stopped when BUDGET (if set) is spent.
run_exec() {
  if [ -n "${BUDGET:-}" ]; then
    left=$(( BUDGET - ($(date +%s) - started) ))
    [ "$left" -gt 0 ] || return 0
    timeout "$left" cosmic-ray exec "$1" "$2" || [ $? -eq 124 ]
  else
    cosmic-ray exec "$1" "$2"
  fi
}

for module in "${modules[@]}"; do
  tests=${TESTS[$module]:-}
  [ -n "$tests" ] || { echo "no tests named for $module in TESTS" >&2; exit 2; }
  name=${module//\//.}
  name=${name%.py}
  config=$copy/$name.toml
  echo "== cookbot/$module against $tests"
  write_config "$config" "$module" "$tests"
  fast=${FAST[$module]:-}
  [ -z "$fast" ] || write_config "$copy/$name.fast.toml" "$module" "$fast"

  cosmic-ray baseline "$config" || { echo "$module: the tests fail on the unmutated code" >&2; exit 1; }
  session=$out/$name.sqlite
  source_hash=$(sha256sum "cookbot/$module" | cut -d' ' -f1)
  if [ "${RECHECK:-}" = 1 ] || [ "${RESUME:-}" = 1 ]; then
    [ -f "$session" ] && [ "$(cat "$out/$name.source-sha256" 2>/dev/null)" = "$source_hash" ] || {
      echo "$module: no earlier run of this source to go on with" >&2; exit 2; }
    if [ "${RECHECK:-}" = 1 ]; then
      forget_survivors "$session"
      [ -z "$fast" ] || echo fast > "$out/$name.pass"  # the survivors go through the quick pass first
    fi
  else
    rm -f "$session"
    cosmic-ray init "$config" "$session"
    cr-filter-operators "$session" "$config"
    if [ -n "${SINCE:-}" ]; then
      # The new side of each hunk of the diff, as cosmic-ray's line ranges ("first-last").
      ranges=$(git -C "$root" diff -U0 "$SINCE" "$rev" -- "cookbot/$module" |
        sed -nE 's/^@@ -[0-9,]+ \+([0-9]+)(,([0-9]+))? @@.*/\1 \3/p' |
        awk '{ n = ($2 == "") ? 1 : $2; if (n > 0) printf "\"%d-%d\", ", $1, $1 + n - 1 }')
      printf '\n[cosmic-ray.filters.line-filter]\nlines = { "cookbot/%s" = [%s] }\n' "$module" "$ranges" >> "$config"
      cr-filter-lines --config "$config" "$session"
    fi
    echo "$source_hash" > "$out/$name.source-sha256"
    if [ -n "$fast" ]; then echo fast; else echo full; fi > "$out/$name.pass"
  fi
  python "$root/tools/skip_annotations.py" "$session"  # also the pending mutants of a resumed session
  started=$(date +%s)
  # $name.pass says which pass a session is in, so that RESUME=1 goes on with it.
  if [ -n "$fast" ] && [ "$(cat "$out/$name.pass" 2>/dev/null)" != full ]; then
    run_exec "$copy/$name.fast.toml" "$session"
    if [ "$(pending "$session")" -eq 0 ]; then
      forget_survivors "$session"
      echo full > "$out/$name.pass"
    fi
  fi
  [ "$(cat "$out/$name.pass" 2>/dev/null)" = fast ] || run_exec "$config" "$session"
  cr-report --show-diff --surviving-only "$session" > "$out/$name.survivors.txt"
  python - "$session" "$module" "$(( $(date +%s) - started ))" >> "$out/summary.txt" <<'EOF'
import sys
from cosmic_ray.work_db import WorkDB, use_db
from cosmic_ray.work_item import TestOutcome, WorkerOutcome

session, module, seconds = sys.argv[1:]
with use_db(session, WorkDB.Mode.open) as db:
    done = list(db.completed_work_items)
    pending = db.num_work_items - db.num_results
run = [result for _, result in done if result.worker_outcome != WorkerOutcome.SKIPPED]
survived = sum(result.test_outcome == TestOutcome.SURVIVED for result in run)
score = 100 * (len(run) - survived) / len(run) if run else float("nan")
print(f"cookbot/{module}: {len(run) - survived} killed, {survived} survived of {len(run)} ({score:.1f} %); "
      f"{len(done) - len(run)} filtered out, {seconds} s" + (f"; {pending} still pending" if pending else ""))
EOF
  tail -1 "$out/summary.txt"
done
