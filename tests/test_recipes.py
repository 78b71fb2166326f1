"""The recipe language: loading, the malformed-recipe corpus, durations, the compiler's graph and the schema."""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import expectations
from cookbot.executive.graph import format_duration, graph
from cookbot.perception.calibration import calibrate
from cookbot.perception.optimize import GASettings
from cookbot.perception.synthetic import synthetic_similarities
from cookbot.recipe.compiler import compile_recipe
from cookbot.recipe.loader import load_recipe
from cookbot.yamlsource import SourceErrors, read_document
from cookbot.recipe.schema import Recipe, parse_duration, recipe_json_schema

CORPUS = Path(__file__).parent / "bad_recipes"
BAD = sorted(CORPUS.glob("*.yaml"))


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    """The malformed recipes beside a valid recognizer file `ok.yaml` (encoder openclip:ViT-B-32/openai)."""
    folder = tmp_path_factory.mktemp("recipes")
    for path in BAD:
        shutil.copy(path, folder)
    data = synthetic_similarities("late", n_frames=400, n_prompts=6, seed=0)
    data = type(data)(**{**data.__dict__, "encoder": "openclip:ViT-B-32/openai"})
    calibrate(data, "ga", name="water_boiling", settings=GASettings(population=10, generations=2)).save(
        folder / "ok.yaml")
    return folder


@pytest.mark.parametrize("name", [p.name for p in BAD])
def test_each_malformed_recipe_reports_its_error_where_it_is(corpus, name):
    path = corpus / name
    with pytest.raises(SourceErrors) as raised:
        load_recipe(path)
    problems = raised.value.problems
    for line, column, text in expectations(CORPUS / name):
        assert any(p.line == line and p.column == column and text in p.message for p in problems), (
            f"expected {line}:{column}: {text}\ngot:\n{raised.value}")
    assert len(problems) == len({(line, column) for line, column, _ in expectations(CORPUS / name)})


def test_validate_prints_every_error_as_file_line_column_and_exits_2(corpus):
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "validate", *sorted(map(str, corpus.glob("[!o]*.yaml")))],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert all(re.match(r"^/.+\.yaml:\d+:\d+: \S", line) for line in lines), lines
    assert len(lines) == sum(len({(line, column) for line, column, _ in expectations(p)}) for p in BAD)


def test_a_valid_recipe_gets_a_one_line_summary(corpus, tmp_path):
    recipe = tmp_path / "fine.yaml"
    recipe.write_text(f"name: fine\nencoder: openclip:ViT-B-32/openai\n"
                      f"recognizers: {{water_boiling: {corpus / 'ok.yaml'}}}\nsteps:\n"
                      "  - stove: {burner: front_left, power: off}\n"
                      "  - wait_until: {recognizer: water_boiling, timeout: 1h 5min}\n")
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "validate", str(recipe)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and result.stdout.strip() == f"{recipe}: valid (2 steps, 1 recognizer)"
    loaded = load_recipe(recipe)
    assert loaded.recipe.steps[0].stove.power == "off"  # YAML 1.2 booleans: 'off' stays a word
    assert loaded.recipe.steps[1].wait_until.timeout == 3900.0


@pytest.mark.parametrize("text, seconds", [("90s", 90), ("3min", 180), ("1h 5min", 3900), ("2.5 min", 150),
                                           ("250ms", 0.25), (45, 45), ("1h30min", 5400)])
def test_durations(text, seconds):
    assert parse_duration(text) == pytest.approx(seconds)


@pytest.mark.parametrize("text", ["3 minutes", "", "min", "5 s -", True, "5", None])
def test_bad_durations(text):
    with pytest.raises(ValueError):
        parse_duration(text)


def test_graph_draws_states_transitions_and_the_safe_stop(tmp_path):
    recipe = tmp_path / "g.yaml"
    recipe.write_text("name: g\nsteps:\n  - stove: {burner: front_left, power: high}\n"
                      "  - parallel:\n      - [{wait: 1min}]\n      - [{robot: {do: stir, target: pan}}]\n"
                      "  - stove: {burner: all, power: off}\n")
    root = compile_recipe(load_recipe(recipe))
    mermaid = graph(root, "mermaid")
    assert mermaid.startswith("stateDiagram-v2")
    assert '"1. stove front_left high"' in mermaid and '"2.1.1. wait 1min"' in mermaid
    assert mermaid.count("--> safe_stop") == 4 and mermaid.rstrip().endswith("--> [*]: succeeded")
    dot = graph(root, "dot")
    assert dot.startswith("digraph recipe {") and dot.count("-> safe_stop") == 4 and "(fork)" in dot
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "graph", str(recipe), "--format", "dot"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and result.stdout.strip() == dot


def test_graph_draws_each_loop_its_bounds_and_each_recovery(tmp_path):
    """A look can fail (the camera) where counting passes cannot; `max` with `until` is a bound that
    ends as `on_timeout` says, `max` alone is the loop's end; an on_failure goes on (`recovered`)
    or to the safe stop (`then: fail`); in dot, only the edges to the safe stop are dashed."""
    recipe, water = tmp_path / "loops.yaml", Path(__file__).parents[1] / "weights" / "water_boiling.yaml"
    recipe.write_text(f"name: loops\nencoder: openclip:cookbot-sim\nrecognizers: {{water_boiling: {water}}}\nsteps:\n"
                      "  - repeat: {steps: [{robot: {do: stir, target: pan}}], until: water_boiling, max: 5,\n"
                      "             on_timeout: continue}\n"
                      "  - repeat: {steps: [{wait: 1s}], max: 3}\n"
                      "  - repeat: {steps: [{wait: 2s}], until: water_boiling, timeout: 1h}\n"
                      "    on_failure: {steps: [{stove: {burner: front_left, power: 'off'}}], then: continue}\n"
                      "  - wait: 90min\n"
                      "    on_failure: {steps: [{robot: {do: move, pose: ready}}], then: fail}\n")
    machine = compile_recipe(load_recipe(recipe))
    mermaid = graph(machine, "mermaid").splitlines()
    states = dict(reversed(re.fullmatch(r'  state "(.*)" as (\w+)', line).groups()) for line in mermaid[2:]
                  if line.startswith("  state "))
    edges = {(states.get(a, a), states.get(b, b), text) for a, b, text in
             (re.fullmatch(r"  (\S+) --> (\S+)(?:: (.*))?", line).groups() for line in mermaid if "-->" in line)}
    assert ("[*]", "1. repeat until water_boiling (max 5)", None) in edges
    assert {("water_boiling fired?", "safe_stop", "failed / aborted / preempted"),
            ("water_boiling fired?", "2. repeat 3 times", "fired / max passes: continue"),
            ("3 passes?", "3. repeat until water_boiling", "yes"),
            ("water_boiling fired? [timeout 1h: abort]", "3. repeat until water_boiling (timeout 1h): on failure",
             "timeout: abort"),
            ("water_boiling fired? [timeout 1h: abort]", "4. wait 90min", "fired"),
            ("3.on_failure.1. stove front_left off", "4. wait 90min", "recovered"),
            ("4.on_failure.1. robot move to ready", "safe_stop", "recovered, then: fail"),
            ("4. wait 90min", "[*]", "succeeded")} <= edges
    assert {(b, text) for a, b, text in edges if a == "3 passes?"} == {  # counting passes cannot fail
        ("2. repeat 3 times", "not yet"), ("3. repeat until water_boiling", "yes")}
    arrows = [line for line in graph(machine, "dot").splitlines() if " -> " in line]
    assert arrows[0] == "  start -> s0;" and all(("style=dashed" in line) == (" -> safe_stop " in line)
                                                 for line in arrows)
    assert '  s1 -> safe_stop [label="failed / aborted / preempted", style=dashed];' in arrows


def test_a_steps_duration_is_written_in_its_largest_whole_unit():
    cases = {0: "0s", 59: "59s", 60: "1min", 90: "90s", 3540: "59min", 3600: "1h", 5400: "90min", 7200: "2h",
             3660: "61min", 1.5: "1.5s"}
    assert {seconds: format_duration(float(seconds)) for seconds in cases} == cases


def test_schema_is_json_schema_of_every_step_kind():
    schema = recipe_json_schema()
    text = json.dumps(schema)
    for kind in ("stove", "robot", "wait", "wait_until", "sequence", "parallel"):
        assert f'"{kind}"' in text
    assert schema["required"] == ["name", "steps"]
    wait = schema["$defs"]["WaitStep"]["properties"]["wait"]["anyOf"]  # seconds, or a duration with units
    assert {"type": "number", "minimum": 0, "maximum": 86400} in wait
    text = next(form["pattern"] for form in wait if form["type"] == "string")
    assert re.match(text, "1h 5min") and not re.match(text, "-5s")
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "schema"], capture_output=True, text=True,
                            timeout=120)
    assert json.loads(result.stdout) == schema


def test_the_schema_accepts_the_recipe_book_and_refuses_what_validate_refuses_by_shape():
    """An editor that checks recipes against `cookbot schema` agrees with `validate`: the book's recipes
    pass, with their ``$name`` parameters in a duration, a count and a power; a bad power, duration or
    step kind, a step of two kinds, and a parameter where a list of steps belongs, fail."""
    from jsonschema import Draft202012Validator

    schema = recipe_json_schema()
    Draft202012Validator.check_schema(schema)
    validator = Draft202012Validator(schema)
    book = sorted((Path(__file__).parents[1] / "recipes").glob("*.yaml"))
    assert len(book) >= 4 and "$" in "".join(path.read_text() for path in book)
    for path in book:
        assert [error.message for error in validator.iter_errors(read_document(path, "recipe").data)] == [], path
    for name in ("bad_power.yaml", "bad_duration.yaml", "unknown_kind.yaml", "two_kinds_one_step.yaml"):
        assert not validator.is_valid(read_document(CORPUS / name, "recipe").data), name
    assert not validator.is_valid({"name": "n", "steps": [{"sequence": "$steps"}]})
    assert not validator.is_valid({"name": "n", "steps": [{"wait": "$1st"}]})


#: The units a duration may be written in, in seconds.
UNITS = {"ms": 0.001, "s": 1.0, "sec": 1.0, "min": 60.0, "h": 3600.0}
spaces = st.text(" \t", max_size=2)
amounts = st.one_of(st.integers(0, 10 ** 6).map(str),
                    st.tuples(st.integers(0, 9999), st.text("0123456789", min_size=1, max_size=4)).map(
                        lambda whole_and_fraction: "%d.%s" % whole_and_fraction))
parts = st.lists(st.tuples(amounts, spaces, st.sampled_from(sorted(UNITS)), spaces), min_size=1, max_size=4)


@settings(max_examples=300, deadline=None)
@given(parts=parts, lead=spaces, negative=st.booleans())
def test_a_duration_is_the_sum_of_its_parts(parts, lead, negative):
    text = lead + ("-" if negative else "") + "".join(f"{amount}{gap}{unit}{after}" for amount, gap, unit, after in parts)
    expected = sum(float(amount) * UNITS[unit] for amount, _, unit, _ in parts)
    assert parse_duration(text) == pytest.approx(-expected if negative else expected, rel=1e-12, abs=1e-15)


@settings(max_examples=200, deadline=None)
@given(value=st.one_of(st.integers(-10 ** 400, 10 ** 400), st.floats(allow_nan=False)))
def test_a_number_is_a_number_of_seconds(value):
    try:
        as_float = float(value)
    except OverflowError:  # an integer beyond any float: infinite, so the range check refuses it
        as_float = float("inf") if value > 0 else float("-inf")
    assert parse_duration(value) == as_float


DURATION_PATTERN = next(form["pattern"] for form in recipe_json_schema()["$defs"]["WaitStep"]["properties"]["wait"]
                        ["anyOf"] if form["type"] == "string")


@settings(max_examples=400, deadline=None)
@given(text=st.text("0123456789. \tmsechinx", max_size=14))
def test_the_schema_pattern_accepts_exactly_the_durations_the_loader_reads(text):
    """What an editor's JSON Schema says of a duration with units is what cookbot will say."""
    try:
        parse_duration(text)
        parsed = True
    except ValueError:
        parsed = False
    assert parsed == bool(re.fullmatch(DURATION_PATTERN, text)), text


@settings(max_examples=200, deadline=None)
@given(seconds=st.one_of(st.integers(0, 86400), st.integers(0, 24).map(lambda h: 3600 * h),
                         st.integers(0, 1440).map(lambda m: 60 * m)))
def test_a_steps_label_reads_back_as_its_duration(seconds):
    label = format_duration(float(seconds))
    assert parse_duration(label) == seconds, label


def test_every_verb_in_the_table_is_a_step_with_its_fields_and_its_label():
    from pydantic import ValidationError

    from cookbot.hal.verbs import VERBS
    from cookbot.recipe.compiler import describe
    from cookbot.recipe.schema import RobotCommand, RobotStep

    for name, verb in VERBS.items():
        fields = {field: "pan" for field in verb.needs}
        command = RobotCommand(do=name, **fields)
        assert describe(RobotStep(robot=command)) == f"robot {verb.describe(fields)}"
        with pytest.raises(ValidationError, match=f"'{name}' needs field '{verb.needs[0]}'"):
            RobotCommand(do=name)
    with pytest.raises(ValidationError, match="'pick' takes no field 'times'"):
        RobotCommand(do="pick", object="sieve", times=3)
    assert set(recipe_json_schema()["$defs"]["RobotCommand"]["properties"]["do"]["anyOf"][0]["enum"]) == set(VERBS)


class Bound:
    """A stand-in watcher that only says which threshold it fires at."""

    look_at = "pot"

    def __init__(self, threshold=0.8):
        self.threshold = threshold

    def with_threshold(self, threshold):
        return Bound(self.threshold if threshold is None else threshold)


def test_the_compiler_fixes_each_wait_until_s_threshold_and_what_it_looks_at(corpus):
    recipe = corpus / "watching.yaml"
    recipe.write_text(f"name: watching\nencoder: openclip:ViT-B-32/openai\n"
                      f"recognizers: {{water_boiling: {corpus / 'ok.yaml'}}}\nsteps:\n"
                      f"  - wait_until: {{recognizer: water_boiling, threshold: 0.6, look_at: pan}}\n"
                      f"  - wait_until: {{recognizer: water_boiling}}\n")
    shared = Bound()
    first, second = compile_recipe(load_recipe(recipe), {"water_boiling": shared}).steps
    first, second = first.looking, second.looking
    assert (first.watcher.threshold, first.look_at) == (0.6, "pan")
    assert (second.watcher.threshold, second.look_at) == (0.8, "pot")
    assert first.watcher is not second.watcher and shared.threshold == 0.8


NAMES_RECIPE = """name: names
steps:
  - stove: {burner: back_middle, power: high}
  - robot: {do: place, object: broccoli_sieve, into: wok}
  - robot: {do: move, pose: dance}
  - stove: {burner: all, power: off}
  - stove: {burner: aft, power: low}
needs: [pot, wok, pan, butter, broccoli]
"""


def test_names_the_sim_does_not_have_are_refused_when_validated_for_it(tmp_path):
    from cookbot.hal.sim.backend import VOCABULARY

    path = tmp_path / "names.yaml"
    path.write_text(NAMES_RECIPE)
    load_recipe(path)  # without a backend, any name may be right for some robot
    with pytest.raises(SourceErrors) as err:
        load_recipe(path, VOCABULARY, "sim")
    assert str(err.value).splitlines() == [
        f"{path}:3:13: the sim backend has no burner 'back_middle' (known: front_left, front_right, back_left, "
        f"back_right)",
        f"{path}:4:48: the sim backend has no object 'wok' (known: broccoli_sieve, spatula, pot, pan)",
        f"{path}:5:23: the sim backend has no pose 'dance' (known: tuck, safe, home, ready)",
        f"{path}:7:13: the sim backend has no burner 'aft' (known: front_left, front_right, back_left, "
        f"back_right)",  # a name sorting before "all", which every burner stands for
        f"{path}:8:14: the sim kitchen has no 'wok' to set out (it has: pot, pan, butter, egg, onion, broccoli, "
        f"spatula)"]
    load_recipe(Path(__file__).parents[1] / "recipes" / "broccoli.yaml", VOCABULARY, "sim")


def test_what_a_recipe_s_kitchen_lacks_is_refused_when_validated_for_the_sim(tmp_path):
    """The sim sets out only what ``needs:`` lists: an object a later step picks, a misspelt ``look_at`` (a
    step's or its recognizer file's), or an egg with no pan to be in, failed only when reached, after the
    wait (or in a traceback, for the egg). Each is refused at its line, all at once."""
    from cookbot.hal.sim.backend import VOCABULARY

    water = Path(__file__).parents[1] / "weights" / "water_boiling.yaml"
    path = tmp_path / "kitchen.yaml"
    path.write_text(f"name: kitchen\nneeds: [pan, egg, onion]\nencoder: openclip:cookbot-sim\n"
                    f"recognizers: {{water_boiling: {water}}}\nsteps:\n"
                    "  - wait_until: {recognizer: water_boiling, look_at: stoev}\n"
                    "  - wait_until: {recognizer: water_boiling}\n"
                    "  - robot: {do: pick, object: spatula}\n"
                    "  - wait_until: {recognizer: water_boiling, look_at: stove}\n")
    with pytest.raises(SourceErrors) as err:
        load_recipe(path, VOCABULARY, "sim")
    assert str(err.value).splitlines() == [
        f"{path}:6:45: the sim backend has no look_at object 'stoev' (known: broccoli_sieve, spatula, pot, pan, "
        f"stove, counter, burner_front_left, burner_front_right, burner_back_left, burner_back_right, water, "
        f"pan_handle, egg_white, egg_yolk)",
        f"{path}:7:18: 'pot' is not in this recipe's kitchen: add 'pot' to its needs",  # the file's look_at
        f"{path}:8:23: 'spatula' is not in this recipe's kitchen: add 'spatula' to its needs"]
    path.write_text("name: egg\nneeds: [egg, onion]\nsteps:\n  - wait: 1s\n")
    with pytest.raises(SourceErrors) as err:
        load_recipe(path, VOCABULARY, "sim")
    assert str(err.value).splitlines() == [f"{path}:2:9: 'egg' is set out in the pan: add 'pan' to the needs",
                                           f"{path}:2:14: 'onion' is set out in the pan: add 'pan' to the needs"]
    path.write_text("name: default\nsteps:\n  - robot: {do: pick, object: spatula}\n"
                    "  - wait_until: {recognizer: water_boiling, look_at: egg_white}\n"
                    f"encoder: openclip:cookbot-sim\nrecognizers: {{water_boiling: {water}}}\n")
    with pytest.raises(SourceErrors) as err:  # without needs:, the broccoli kitchen: a spatula, no egg
        load_recipe(path, VOCABULARY, "sim")
    assert str(err.value).splitlines() == [
        f"{path}:4:45: 'egg_white' is not in this recipe's kitchen: add 'egg' to its needs"]
    aimless = tmp_path / "aimless.yaml"  # a recognizer file that aims at nothing: nothing to check
    aimless.write_text(water.read_text().replace("look_at: pot", "look_at: null"))
    path.write_text(f"name: aimless\nneeds: [pan]\nencoder: openclip:cookbot-sim\n"
                    f"recognizers: {{water_boiling: {aimless}}}\n"
                    "steps:\n  - wait_until: {recognizer: water_boiling}\n")
    load_recipe(path, VOCABULARY, "sim")


def test_the_sim_s_vocabulary_names_what_its_kitchen_sets_out():
    """What `validate --backend sim` allows is what the kitchen has: every body of a kitchen set out from
    some items is in the vocabulary, and belongs to one of those items or to every kitchen."""
    pytest.importorskip("pybullet")
    from cookbot.hal.sim.backend import ITEMS, VOCABULARY
    from cookbot.hal.sim.world import Kitchen

    named = (*VOCABULARY.objects, *VOCABULARY.sights)
    for items in [set(ITEMS), {"pot"}, {"pan"}, {"pan", "egg"}, {"pan", "onion"}, {"broccoli", "spatula"}]:
        kitchen = Kitchen(items)
        try:
            assert set(kitchen.bodies) == {name for name in named if VOCABULARY.set_out_by.get(name, "") in
                                           {"", *items}}, items
        finally:
            kitchen.close()


def test_run_on_the_sim_refuses_unknown_names_before_anything_moves(tmp_path):
    (tmp_path / "names.yaml").write_text(NAMES_RECIPE)
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "run", "names.yaml", "--backend", "sim",
                             "--log", "run.jsonl"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and "no burner 'back_middle'" in result.stderr and "Traceback" not in result.stderr
    assert not (tmp_path / "run.jsonl").exists()
    checked = subprocess.run([sys.executable, "-m", "cookbot.cli", "validate", "names.yaml", "--backend", "sim"],
                             cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert checked.returncode == 2 and len(checked.stderr.strip().splitlines()) == 5


def test_two_wait_untils_may_not_share_the_camera_in_parallel(tmp_path):
    # F-5: one head camera; two recognizers cannot both read its frames.
    path = tmp_path / "two.yaml"
    path.write_text("name: two\nsteps:\n  - parallel:\n    - - wait_until: {recognizer: a}\n"
                    "    - - wait: 1s\n      - wait_until: {recognizer: b}\n")
    with pytest.raises(SourceErrors, match=r"two.yaml:6:9: camera 'head' is also used by branch 1 of this parallel "
                                           r"block; parallel branches may not share a camera"):
        load_recipe(path)


def test_parallel_branches_may_hold_different_resources_of_every_kind(tmp_path):
    """A burner, either arm, the camera and the operator, each in a branch of its own, are no conflict: in
    particular an arm beside 'stove: all' (an arm's resource sorts before every burner's)."""
    path = tmp_path / "apart.yaml"
    path.write_text("name: apart\nsteps:\n  - parallel:\n    - - stove: {burner: all, power: high}\n"
                    "    - - robot: {do: move, pose: tuck, arm: left}\n    - - robot: {do: move, pose: tuck}\n"
                    "    - - wait_until: {recognizer: w}\n    - - confirm: ready?\n")
    path.write_text(path.read_text().replace("steps:", "recognizers: {w: ok.yaml}\nencoder: openclip:ViT-B-32/openai\n"
                                                       "steps:"))
    data = synthetic_similarities("late", n_frames=400, n_prompts=6, seed=0)
    data = type(data)(**{**data.__dict__, "encoder": "openclip:ViT-B-32/openai"})
    calibrate(data, "ga", name="w", settings=GASettings(population=10, generations=2)).save(tmp_path / "ok.yaml")
    assert len(load_recipe(path).recipe.steps[0].parallel) == 5


def test_graph_labels_are_escaped_so_a_name_cannot_inject_into_dot_or_mermaid(tmp_path):
    # F-26: an object named with a quote, a line break and dot syntax.
    path = tmp_path / "quotes.yaml"
    path.write_text('name: quotes\nsteps:\n  - robot: {do: pick, object: "sie\\"ve\\n]; injected [shape=star"}\n'
                    '  - stove: {burner: "a#b", power: off}\n')
    machine = compile_recipe(load_recipe(path))
    dot = graph(machine, "dot").splitlines()
    boxes = [line for line in dot if "shape=box" in line]
    assert len(boxes) == 2 and all(re.fullmatch(r'  s\d+ \[shape=box, label="(?:[^"\\]|\\.)*"\];', b) for b in boxes)
    assert not any("shape=star" in line and "label=" not in line for line in dot)
    mermaid = graph(machine, "mermaid").splitlines()
    states = [line for line in mermaid if re.match(r"  state .* as s\d+$", line)]
    assert len(states) == 2 and all(re.fullmatch(r'  state "[^"]*" as s\d+', s) for s in states)
    assert "sie#quot;ve ]; injected" in states[0] and "a#35;b" in states[1]


def test_a_parameter_is_read_as_its_type_at_the_edges_of_its_range():
    from cookbot.recipe.schema import param_value

    assert param_value("duration", "0s") == 0 and param_value("duration", "24h") == 86400
    for value in ("-1s", "24h 1s"):
        with pytest.raises(ValueError, match="a duration is 0 to 24 h"):
            param_value("duration", value)
    assert param_value("number", 2.5) == 2.5 and param_value("number", "2.5") == 2.5
    assert param_value("integer", "8") == 8 and isinstance(param_value("number", 8), float)
    with pytest.raises(ValueError, match="an integer parameter takes a whole number"):
        param_value("integer", 2.5)
    with pytest.raises(ValueError, match=r"^an integer parameter takes a whole number \(got 'many'\)$"):
        param_value("integer", "many")
    with pytest.raises(ValueError, match=r"^a number parameter takes a number \(got 'many'\)$"):
        param_value("number", "many")
    # The text of a --set is read as YAML reads a number: no underscores, no digits beyond ASCII's.
    for kind, text in (("integer", "1_000"), ("integer", "\u0663"), ("number", "\u0663.\u0665"), ("number", "1_0.5")):
        with pytest.raises(ValueError, match=f"takes a (whole )?number \\(got '{text}'\\)$"):
            param_value(kind, text)
    with pytest.raises(ValueError, match="bad duration"):
        param_value("duration", "\u0661\u0660s")


def test_a_long_duration_is_read_to_its_end():
    assert parse_duration("1s " * 300) == 300.0  # positions past 256, where `is` and `==` part for ints


@pytest.mark.parametrize("steps, message", [
    ([{"sequence": []}], "sequence"),
    ([{"parallel": [[{"wait": 1}]]}], "parallel"),
    ([{"wait_until": {"recognizer": ""}}], "recognizer"),
    ([{"robot": {"do": "pick", "object": "a", "into": "b", "pose": "p"}}], "'pick' takes no field 'into'"),
    ([{"stove": {"burner": "", "power": "off"}}], "burner"),
    ([{"wait_until": {"recognizer": "w", "look_at": ""}}], "look_at"),
    ([{"wait_until": {"recognizer": "w", "timeout": 0}}], "timeout"),
    ([{"repeat": {"steps": [], "max": 2}}], "steps"),
    ([{"repeat": {"steps": [{"wait": 1}], "until": ""}}], "until"),
    ([{"repeat": {"steps": [{"wait": 1}], "max": 2, "look_at": "a", "read": "during"}}], "'look_at' goes with 'until'"),
    ([{"retry": {"attempts": 2, "steps": []}}], "steps"),
    ([{"repeat": {"steps": [{"wait": 1}], "until": "w", "look_at": ""}}], "look_at"),
    ([{"wait": 1, "on_failure": {"steps": []}}], "steps"),
    ([], "steps"),
])
def test_each_step_is_checked_for_its_smallest_form(steps, message):
    with pytest.raises(ValueError, match=message):
        Recipe.model_validate({"name": "r", "steps": steps})
    with pytest.raises(ValueError, match="name"):
        Recipe.model_validate({"name": "", "steps": [{"wait": 1}]})


def test_the_smallest_forms_are_accepted():
    recipe = Recipe.model_validate({"name": "r", "steps": [
        {"sequence": [{"wait": 1}]}, {"parallel": [[{"wait": 1}], [{"wait": 2}]]},
        {"wait_until": {"recognizer": "w"}}, {"stove": {"burner": "a", "power": "off"}},
        {"wait_until": {"recognizer": "w", "look_at": "a", "timeout": 0.5}},
        {"repeat": {"steps": [{"wait": 1}], "until": "w", "look_at": "a"}, "on_failure": {"steps": [{"wait": 1}]}}]})
    assert len(recipe.steps) == 6 and recipe.steps[4].wait_until.timeout == 0.5
    assert recipe.steps[5].repeat.look_at == "a" and len(recipe.steps[5].on_failure.steps) == 1
    assert Recipe.model_validate({"name": "r", "needs": ["a"], "steps": [{"wait": 1}]}).needs == ["a"]
    with pytest.raises(ValueError, match="needs"):
        Recipe.model_validate({"name": "r", "needs": ["pot", ""], "steps": [{"wait": 1}]})
    timeout = recipe_json_schema()["$defs"]["WaitUntilCommand"]["properties"]["timeout"]["anyOf"]
    assert {"type": "number", "exclusiveMinimum": 0, "maximum": 86400} in timeout  # what editors see


PARAMS_RECIPE = """name: blanched, with parameters
params:
  burner: {type: string, default: front_left}
  blanch: {type: duration, default: 3min, description: how long the broccoli stays in}
  strokes: {type: integer, default: 8}
steps:
  - stove: {burner: $burner, power: high}
  - wait: $blanch
  - robot: {do: stir, target: pan, times: $strokes}
  - stove: {burner: all, power: off}
"""


def test_steps_take_their_parameters_defaults_or_what_set_gives(tmp_path):
    path = tmp_path / "params.yaml"
    path.write_text(PARAMS_RECIPE)
    loaded = load_recipe(path)
    assert loaded.params == {"burner": "front_left", "blanch": 180.0, "strokes": 8}
    assert [s.label for s in compile_recipe(loaded).steps][:3] == [
        "1. stove front_left high", "2. wait 3min", "3. robot stir pan x8"]
    loaded = load_recipe(path, params={"burner": "back_left", "blanch": "2min", "strokes": "3"})
    assert loaded.params == {"burner": "back_left", "blanch": 120.0, "strokes": 3}
    assert [s.label for s in compile_recipe(loaded).steps][:3] == [
        "1. stove back_left high", "2. wait 2min", "3. robot stir pan x3"]


def test_a_set_that_names_no_parameter_or_gives_the_wrong_type_is_one_line_at_the_declaration(tmp_path):
    path = tmp_path / "params.yaml"
    path.write_text(PARAMS_RECIPE)
    with pytest.raises(SourceErrors) as err:
        load_recipe(path, params={"burnr": "back_left", "blanch": "soon", "strokes": "2.5"})
    assert str(err.value).splitlines() == [
        f"{path}:2:1: --set burnr=back_left: this recipe has no parameter 'burnr' (burner, blanch, strokes)",
        f"{path}:4:3: --set blanch=soon: bad duration 'soon': use a number and a unit (ms, s, min, h), e.g. 90s, "
        f"3min, 1h 5min",
        f"{path}:5:3: --set strokes=2.5: an integer parameter takes a whole number (got '2.5')"]
    with pytest.raises(SourceErrors) as err:  # beyond int()'s 4300 digits: no number at all to Python
        load_recipe(path, params={"strokes": "9" * 5000})
    assert str(err.value) == (f"{path}:5:3: --set strokes={'9' * 37}...: a number with thousands of digits is "
                              f"beyond every limit (got 5000 digits)")  # the value cut short, as in every message
    for text in ("+-5", "--5", "9" * 4300):  # no number, and the longest Python converts (then out of range)
        with pytest.raises(SourceErrors) as err:
            load_recipe(path, params={"strokes": text})
        assert "thousands of digits" not in str(err.value), err.value
    with pytest.raises(SourceErrors) as err:
        load_recipe(path, params={"strokes": "0"})  # a value of the right type is still checked where it goes
    assert str(err.value) == (f"{path}:9:36: robot.times: Input should be greater than or equal to 1 "
                              f"(got $strokes from --set strokes=0)")
    path.write_text(PARAMS_RECIPE.replace("default: 8", "default: 0"))  # a --set refused leaves the default
    with pytest.raises(SourceErrors) as err:
        load_recipe(path, params={"strokes": "2.5"})
    assert str(err.value).splitlines()[1] == (f"{path}:9:36: robot.times: Input should be greater than or equal to 1 "
                                              f"(got $strokes, whose default is 0)")


def test_one_wrong_parameter_declaration_leaves_the_others_and_their_steps_checked(tmp_path):
    path = tmp_path / "params.yaml"
    path.write_text(PARAMS_RECIPE.replace("default: 3min", "default: 25h").replace("default: 8", "default: 0"))
    with pytest.raises(SourceErrors) as err:
        load_recipe(path, params={"burner": "back_left"})
    assert str(err.value).splitlines() == [
        f"{path}:4:3: params.blanch: a duration is 0 to 24 h (got '25h')",
        f"{path}:9:36: robot.times: Input should be greater than or equal to 1 (got $strokes, whose default is 0)"]


def test_a_name_the_backend_lacks_says_where_its_value_came_from(tmp_path):
    """A burner that --set or a default misspelt was reported at the step with no word of either."""
    from cookbot.hal.sim.backend import VOCABULARY

    path = tmp_path / "params.yaml"
    path.write_text(PARAMS_RECIPE)
    known = "(known: front_left, front_right, back_left, back_right)"
    with pytest.raises(SourceErrors) as err:
        load_recipe(path, VOCABULARY, "sim", {"burner": "front_leftt"})
    assert str(err.value) == (f"{path}:7:13: the sim backend has no burner 'front_leftt' {known} "
                              f"(got $burner from --set burner=front_leftt)")
    path.write_text(PARAMS_RECIPE.replace("default: front_left", "default: back_leftt"))
    with pytest.raises(SourceErrors) as err:
        load_recipe(path, VOCABULARY, "sim")
    assert str(err.value).endswith(f"no burner 'back_leftt' {known} (got $burner, whose default is 'back_leftt')")


def test_validate_run_and_graph_take_set_from_the_command_line(tmp_path, cookbot):
    (tmp_path / "params.yaml").write_text(PARAMS_RECIPE)
    checked = cookbot("validate", "params.yaml", "--set", "blanch=forever")
    assert checked.returncode == 2 and checked.stderr.strip() == (
        "params.yaml:4:3: --set blanch=forever: bad duration 'forever': use a number and a unit (ms, s, min, h), "
        "e.g. 90s, 3min, 1h 5min")
    malformed = cookbot("validate", "params.yaml", "--set", "blanch")
    assert malformed.returncode == 2 and "'blanch' is not NAME=VALUE" in malformed.stderr
    drawn = cookbot("graph", "params.yaml", "--set", "burner=back_right", "--set", "blanch=90s")
    assert drawn.returncode == 0 and '"1. stove back_right high"' in drawn.stdout and '"2. wait 90s"' in drawn.stdout
    twice = cookbot("validate", "params.yaml", "--set", "blanch=2min", "--set", "blanch=5min")  # the last won
    assert (twice.returncode, twice.stderr) == (2, "cookbot: error: --set blanch is given twice ('2min', then "
                                                   "'5min'): give it once\n")


LOOPS_RECIPE = """name: loops
encoder: openclip:ViT-B-32/openai
recognizers: {{onion_cooked: {ok}}}
steps:
  - retry:
      attempts: 3
      steps: [{{robot: {{do: pick, object: spatula, arm: left}}}}]
  - repeat: {{steps: [{{robot: {{do: stir, target: pan, arm: left}}}}], until: onion_cooked, max: 40,
             timeout: 15min, read: after_each}}
  - robot: {{do: pick, object: pan}}
    on_failure: {{steps: [{{robot: {{do: move, pose: safe}}}}], then: fail}}
  - confirm: {{message: Serve it, timeout: 5min, on_timeout: continue}}
"""


def test_the_compiler_and_graph_draw_repeat_retry_on_failure_and_confirm(corpus, tmp_path):
    path = tmp_path / "loops.yaml"
    path.write_text(LOOPS_RECIPE.format(ok=corpus / "ok.yaml"))
    root = compile_recipe(load_recipe(path))
    retry, limit, fallback, confirm = root.steps
    assert (retry.label, retry.attempts) == ("1. retry (3 attempts)", 3)
    repeat = limit.child
    assert (repeat.label, repeat.most, repeat.during, limit.seconds) == (
        "2. repeat until onion_cooked (max 40)", 40, False, 900.0)
    assert (fallback.body.label, fallback.then, fallback.recovery.steps[0].label) == (
        "3. robot pick pan", "fail", "3.on_failure.1. robot move to safe")
    assert confirm.child.message == "Serve it" and confirm.on_timeout == "continue"
    mermaid = graph(root, "mermaid").splitlines()
    names = {label: name for name, label in
             (re.fullmatch(r'  state "(.*)" as (s\d+)', line).groups()[::-1] for line in mermaid[2:]
              if line.startswith("  state "))}
    retry_node, stir = names["1. retry (3 attempts)"], names["1.1. robot pick spatula (left arm)"]
    assert f"  {stir} --> {retry_node}: failed / aborted: try again" in mermaid
    assert f"  {retry_node} --> safe_stop: failed 3 times" in mermaid
    loop, check = names["2. repeat until onion_cooked (max 40)"], names["onion_cooked fired? [timeout 15min: abort]"]
    assert f"  {check} --> {loop}: not yet" in mermaid and f"  {check} --> safe_stop: max passes / timeout: abort" in mermaid
    pick, recovering = names["3. robot pick pan"], names["3. robot pick pan: on failure"]
    assert f"  {pick} --> {recovering}: failed / aborted" in mermaid
    assert f"  {names['3.on_failure.1. robot move to safe']} --> safe_stop: recovered, then: fail" in mermaid
    assert mermaid[-1] == f"  {names['4. confirm: Serve it [timeout 5min: continue]']} --> [*]: succeeded"
    assert "hexagon" in graph(root, "dot") and "diamond" in graph(root, "dot")


def test_the_schema_covers_the_new_steps_and_their_short_forms():
    schema = recipe_json_schema()
    defs = schema["$defs"]
    assert set(schema["properties"]) >= {"params", "needs"}
    assert {"repeat", "retry", "confirm"} <= {kind for d in defs.values() for kind in d.get("properties", {})}
    assert {"enum": ["during", "after_each"], "type": "string"} in defs["RepeatCommand"]["properties"]["read"]["anyOf"]
    assert {"type": "string", "minLength": 1} in defs["ConfirmStep"]["properties"]["confirm"]["anyOf"]
    on_failure = defs["RobotStep"]["properties"]["on_failure"]["anyOf"]
    assert on_failure[0]["type"] == "array" and {"$ref": "#/$defs/OnFailure"} in on_failure
    assert {"enum": ["continue", "fail"], "type": "string"} in defs["OnFailure"]["properties"]["then"]["anyOf"]
    assert defs["Param"]["properties"]["type"]["enum"] == ["string", "integer", "number", "duration"]
    recipe = Recipe.model_validate({"name": "r", "steps": [{"confirm": "Put the egg in", "on_failure": [{"wait": 1}]}]})
    assert recipe.steps[0].confirm.message == "Put the egg in" and recipe.steps[0].on_failure.then == "continue"


NESTED_RECIPE = """name: nested
encoder: openclip:ViT-B-32/openai
recognizers: {{water_boiling: {ok}}}
steps:
  - stove: {{burner: front_left, power: high}}
  - sequence:
      - wait: 10s
      - robot: {{do: stir, target: pot}}
  - parallel:
      - [{{wait: 1min}}]
      - [{{wait: 2min}}, {{robot: {{do: stir, target: pan}}}}]
  - repeat: {{steps: [{{robot: {{do: stir, target: pot}}}}], until: water_boiling, threshold: 0.6, look_at: pan,
             read: during, max: 5}}
"""


def test_the_compiler_numbers_nested_steps_and_watches_a_repeat_at_its_threshold(corpus, tmp_path):
    from cookbot.recipe.compiler import describe

    path = tmp_path / "nested.yaml"
    path.write_text(NESTED_RECIPE.format(ok=corpus / "ok.yaml"))
    loaded = load_recipe(path)
    root = compile_recipe(loaded, {"water_boiling": Bound()})
    _, sequence, parallel, repeat = root.steps
    assert [describe(step) for step in loaded.recipe.steps[1:3]] == ["sequence", "parallel"]
    assert (sequence.label, [step.label for step in sequence.steps]) == (
        "2. sequence", ["2.1. wait 10s", "2.2. robot stir pot x1"])
    assert [branch.label for branch in parallel.branches] == ["3.1 branch", "3.2 branch"]
    assert [[step.label for step in branch.steps] for branch in parallel.branches] == [
        ["3.1.1. wait 1min"], ["3.2.1. wait 2min", "3.2.2. robot stir pan x1"]]
    assert [step.line for step in sequence.steps] == [7, 8]
    assert (repeat.during, repeat.looking.watcher.threshold, repeat.looking.look_at) == (True, 0.6, "pan")
