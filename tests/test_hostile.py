"""Hostile files: every YAML cookbot reads is refused quickly, in one line per problem, at file:line:column.

The committed corpus is ``tests/hostile/recipes`` (each file says what it
must report in ``# expect:`` comments); the files too large to commit are
made here. Before these limits, the billion-laughs file took 76 s and 5.8
GB, a 5000-deep block a RecursionError, a 1 MB recipe about 7 s.
"""

import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from conftest import expectations
from cookbot.errors import CookbotError
from cookbot.hal.ros2.config import load_robot_config
from cookbot.perception.prompts import load_prompt_set
from cookbot.perception.recognizer import load_recognizer
from cookbot.media import open_recording
from cookbot.recipe.loader import load_recipe
from cookbot import yamlsource
from cookbot.yamlsource import MAX_BYTES, SourceErrors

CORPUS = Path(__file__).parent / "hostile"
RECIPES = sorted((CORPUS / "recipes").glob("*.yaml"))
COOKBOT = Path(sys.executable).with_name("cookbot")  # the installed console script, as a user runs it


def _laughs(levels: int = 9, fan: int = 10) -> str:
    lines = ["# expect: 3:5: anchors and aliases", "name: billion laughs", "a0: &a0 [{wait: 1s}]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"{{sequence: *a{i - 1}}}"] * fan) + "]" for i in range(1, levels)]
    return "\n".join(lines + [f"steps: *a{levels - 1}"]) + "\n"


#: Hostile recipes made at test time: name -> text, with its ``# expect:`` line.
GENERATED = {
    "laughs_1e9.yaml": _laughs(),
    "block_5000_deep.yaml": "# expect: 4:127: nested more than 64 levels deep\nname: deep\nsteps:\n" + "- " * 5000 + "x\n",
    "flow_5000_deep.yaml": "# expect: 3:381: nested more than 64 levels deep\nname: deep\nsteps: "
                           + "[{sequence: " * 5000 + "[{wait: 1s}]" + "}]" * 5000 + "\n",
    "number_5000_digits.yaml": "# expect: 4:11: a number with thousands of digits\nname: n\nsteps:\n  - wait: "
                               + "9" * 5000 + "\n",
    # More digits than a float holds, fewer than the reader refuses: was an OverflowError traceback.
    "number_400_digits.yaml": "# expect: 4:5: wait: Input should be a finite number\nname: n\nsteps:\n  - wait: "
                              + "9" * 400 + "\n",
    "over_1_MiB.yaml": "# expect: 1:1: larger than 1024 KiB\nname: big\nsteps:\n" + "  - wait: 1s\n" * (MAX_BYTES // 12),
}
CASES = [p.name for p in RECIPES] + sorted(GENERATED)


@pytest.fixture
def hostile(tmp_path):
    """The path of a hostile recipe by name: from the corpus, or written now into tmp_path."""
    def path(name: str) -> Path:
        if name not in GENERATED:
            return CORPUS / "recipes" / name
        (tmp_path / name).write_text(GENERATED[name])
        return tmp_path / name
    return path


@pytest.mark.parametrize("name", CASES)
def test_hostile_recipe_is_refused_at_once_where_it_is(hostile, name):
    path = hostile(name)
    started = time.perf_counter()
    with pytest.raises(SourceErrors) as raised:
        load_recipe(path)
    elapsed = time.perf_counter() - started
    expected = expectations(path)
    problems = raised.value.problems
    assert [(p.line, p.column) for p in problems] == [(line, column) for line, column, _ in expected], str(raised.value)
    assert all(text in p.message for p, (_, _, text) in zip(problems, expected)), str(raised.value)
    assert elapsed < 0.5, f"{name} took {elapsed:.2f} s to refuse"


@pytest.mark.parametrize("name", CASES)
def test_validate_cli_refuses_hostile_recipe_in_one_line_per_problem(hostile, name, tmp_path):
    path = hostile(name)
    started = time.perf_counter()
    result = subprocess.run([str(COOKBOT), "validate", str(path)], cwd=tmp_path, capture_output=True, text=True,
                            timeout=60)
    elapsed = time.perf_counter() - started
    lines = result.stderr.splitlines()
    assert result.returncode == 2 and "Traceback" not in result.stderr and result.stdout == ""
    assert [line.split(": ", 1)[0] for line in lines] == [f"{path}:{line}:{column}" for line, column, _ in
                                                          expectations(path)], result.stderr
    # Python and pydantic start in about 0.3 s, but a CI machine busy with other work took 2.1 s: the
    # refusal's own speed is held in process (above, 0.5 s); this limit only catches an expansion in the
    # command's path (the billion laughs took 76 s).
    assert elapsed < 10.0, f"validate {name} took {elapsed:.2f} s"


def test_a_tag_on_a_key_runs_nothing(tmp_path, monkeypatch):
    """The corpus payload really runs under an unsafe loader; cookbot's loader refuses it, and is the safe one."""
    text = (CORPUS / "recipes" / "tag_on_key.yaml").read_text()
    marker = tmp_path / "cookbot-hostile-marker"
    monkeypatch.chdir(tmp_path)
    result = subprocess.run([str(COOKBOT), "validate", str(CORPUS / "recipes" / "tag_on_key.yaml")],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and "tag '!!python/object/apply:os.system' is not allowed" in result.stderr
    assert not marker.exists()
    with pytest.raises(SourceErrors, match="is not allowed"):
        yamlsource.read_document(CORPUS / "recipes" / "tag_on_key.yaml", "recipe")
    assert not marker.exists()
    assert issubclass(yamlsource._Loader, yaml.SafeLoader)  # the tag refusal has a safe constructor behind it
    yaml.load(text, Loader=yaml.UnsafeLoader)  # what the file would do to a reader that constructs objects
    assert marker.exists()


#: Every reader of a YAML file (recipe, recognizer, prompt set, robot config, a recording's meta.yaml):
#: the file it reads and how.
READERS = {"recipe": ("r.yaml", load_recipe), "recognizer": ("r.yaml", load_recognizer),
           "prompt set": ("p.yaml", load_prompt_set), "robot config": ("robot.yaml", load_robot_config),
           "meta.yaml": ("recording/meta.yaml", lambda path: open_recording(path.parent))}
#: YAML that none of them reads, whatever the file is: (content, "line:column: message").
UNREADABLE = {
    "alias": (b"a: &x 1\nb: *x\n", "1:4: anchors and aliases (&name, *name) are not allowed"),
    "duplicate key": (b"a: 1\nb: 2\na: 3\n", "3:1: duplicate key 'a' (first at line 1)"),
    "not UTF-8": (b"a: 1\nb: caf\xe9\n", "2:7: byte 0xe9 is not UTF-8"),
    "NUL": (b"a: 1\nb: x\x00y\n", "2:5: character U+0000 is not allowed"),
    "tag": (b"a: !!binary aGk=\n", "1:4: tag '!!binary' is not allowed"),
    "deep": (b"a: " + b"[" * 100 + b"]" * 100 + b"\n", "1:67: nested more than 64 levels deep"),
    "large": (b"a: 1\n" + b"#" * MAX_BYTES + b"\n", "1:1: larger than 1024 KiB"),
    "octal": (b"a: 010\n", "1:4: '010' is not allowed: YAML 1.1 reads it as 8 (octal), YAML 1.2 as 10"),
    "base 60": (b"a: 1:30\n", "1:4: '1:30' is not allowed: YAML 1.1 reads it as 90 (base 60), YAML 1.2 as text"),
    "null key": (b"a: 1\n~: 2\n", "2:1: a key must be text, not null; write it in quotes if it is a name ('~')"),
    "true key": (b"a: {true: 2}\n", "1:5: a key must be text, not true; write it in quotes if it is a name ('true')"),
    # Characters YAML allows as they are, which hide what a name or message says: two names that look the same,
    # a name shown backwards, an escape sequence that repaints the terminal showing a message.
    "zero-width space": ("a: 1\nfront\u200bleft: 2\n".encode(), "2:1: character U+200B is not allowed (an invisible "
                                                                "character, which hides what the text says)"),
    "right-to-left override": ('a: "pot \u202etfel"\n'.encode(), "1:4: character U+202E is not allowed (an "
                                                                  "invisible character"),
    "escape sequence": (b'a: "\\e[2J"\n', "1:4: character U+001B is not allowed (a control character, written as an "
                                        "escape)"),
    "line separator": (b'a: "x\\Ly"\n', "1:4: character U+2028 is not allowed (an invisible character"),
}


@pytest.mark.parametrize("kind", UNREADABLE)
@pytest.mark.parametrize("reader", READERS)
def test_every_yaml_reader_refuses_the_same_way(tmp_path, reader, kind):
    content, expected = UNREADABLE[kind]
    path, message = _refusal(tmp_path, reader, content)
    assert message.startswith(f"{path}:{expected}") and "\n" not in message


@pytest.mark.parametrize("reader", [*READERS, "similarity file"])
def test_every_reader_refuses_a_pipe_at_once(tmp_path, reader):
    """Reading a pipe waits for a writer: `validate` of one hung for ever."""
    import os

    from cookbot.perception.similarity import load_similarities

    name, read = READERS.get(reader, ("s.npz", load_similarities))
    path = tmp_path / name
    path.parent.mkdir(exist_ok=True)
    os.mkfifo(path)
    with pytest.raises(CookbotError, match=f"^{re.escape(str(path))}: not a file "):
        read(path)


@pytest.mark.parametrize("reader", [*(set(READERS) - {"meta.yaml"}), "similarity file", "recording",
                                    "a recipe's recognizer"])
def test_every_reader_names_a_symlink_loop_in_one_line(tmp_path, reader):
    """A recipe naming a recognizer behind a loop was a RuntimeError traceback; a similarity file or a recording
    behind one was said not to exist."""
    from cookbot.perception.similarity import load_similarities

    others = {"similarity file": ("s.npz", load_similarities), "recording": ("recording", open_recording),
              "a recipe's recognizer": ("w.yaml", None)}
    name, read = {**READERS, **others}[reader]
    path = tmp_path / name
    path.parent.mkdir(exist_ok=True)
    path.symlink_to(path.with_name("other"))
    path.with_name("other").symlink_to(path)
    if read is None:
        recipe = tmp_path / "r.yaml"
        recipe.write_text(f"name: r\nencoder: openclip:cookbot-sim\nrecognizers: {{w: {name}}}\n"
                          f"steps: [{{wait_until: {{recognizer: w}}}}]\n")
        with pytest.raises(SourceErrors, match=re.escape(f"{recipe}:3:15: recognizer 'w': {path}: cannot read the "
                                                         f"recognizer file (Too many levels of symbolic links)")):
            load_recipe(recipe)
        return
    with pytest.raises(CookbotError) as raised:
        read(path)
    assert re.fullmatch(f"{re.escape(str(path))}: cannot read the [a-z -]+ \\(Too many levels of symbolic links\\)",
                        str(raised.value)), str(raised.value)


def _refusal(tmp_path, reader: str, content: bytes):
    """Where ``reader`` of `READERS` read ``content`` from, and the `SourceErrors` it refused it with."""
    name, read = READERS[reader]
    path = tmp_path / name
    path.parent.mkdir(exist_ok=True)
    path.write_bytes(content)
    with pytest.raises(SourceErrors) as raised:
        read(path)
    return path, str(raised.value)


def _recognizer(tmp_path: Path, old: str, new: str) -> Path:
    text = (CORPUS / "recognizer.yaml").read_text()
    assert old in text
    path = tmp_path / "recognizer.yaml"
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize("old, new, expected", [
    ("threshold: 0.8", "threshold: -1", "12:1: threshold: Input should be greater than 0 (got -1)"),
    ("threshold: 0.8", "threshold: 5", "12:1: threshold: Input should be less than or equal to 1 (got 5)"),
    ("threshold: 0.8", "threshold: .nan", "12:1: threshold: Input should be a finite number (got nan)"),
    ("window_seconds: 3.0", "window_seconds: .inf", "8:1: window_seconds: Input should be a finite number (got inf)"),
    ("window_seconds: 3.0", "window_seconds: 1.0e6", "8:1: window_seconds: Input should be less than or equal to 86400"),
    ("fps: 10.0", "fps: 1.0e300", "9:1: fps: Input should be less than or equal to 1000 (got '1.0e300')"),
    ("fps: 10.0", "fps: 0", "9:1: fps: Input should be greater than or equal to 0.0001 (got 0)"),
    ("fps: 10.0", "fps: 1.0e-300", "9:1: fps: Input should be greater than or equal to 0.0001 (got 1e-300)"),
    ("a_min: -0.01", "a_min: -.inf", "10:1: a_min: Input should be a finite number (got -inf)"),
    ("a_max: 0.02", "a_max: -0.02", "11:1: a_max: must be greater than a_min (-0.01) (got -0.02)"),
    ("a_min: -0.01\na_max: 0.02", "a_min: 0\na_max: 5.0e-324",  # 12 lines of numpy warnings, and it never fired
     "11:1: a_max: must exceed a_min (0.0) by 2.23e-308 at least, as calibrate's scaling does (got 5e-324)"),
    ("roi: [0.2, 0.3, 0.8, 0.9]", "roi: [0.9, 0.9, 0.1, 0.1]",
     "4:1: roi: [0.9, 0.9, 0.1, 0.1] must satisfy 0 <= left < right <= 1 and 0 <= top < bottom <= 1"),
    ("roi: [0.2, 0.3, 0.8, 0.9]", "roi: [0.2, 0.3]", "4:1: roi: must be 4 numbers (left, top, right, bottom), got 2"),
    ("weight: 0.75", "weight: 2", "6:49: prompts.0.weight: Input should be less than or equal to 1 (got 2)"),
    ("E: 211.7", "E: .nan", "13:93: fit.E: Input should be a finite number (got nan)"),
])
def test_recognizer_numbers_are_checked_on_load(tmp_path, old, new, expected):
    path = _recognizer(tmp_path, old, new)
    with pytest.raises(SourceErrors) as raised:
        load_recognizer(path)
    assert str(raised.value).startswith(f"{path}:{expected}") and "\n" not in str(raised.value)


def test_validate_refuses_a_recipe_whose_recognizer_has_a_bad_threshold(tmp_path):
    """F-9: a threshold of -1 fired at t = 0 s; now the recipe does not validate."""
    path = _recognizer(tmp_path, "threshold: 0.8", "threshold: -1")
    recipe = tmp_path / "recipe.yaml"
    recipe.write_text("name: r\nencoder: openclip:ViT-B-32/openai\nrecognizers: {water_boiling: recognizer.yaml}\n"
                      "steps:\n  - wait_until: {recognizer: water_boiling}\n")
    result = subprocess.run([str(COOKBOT), "validate", str(recipe)], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and result.stderr == (
        f"{recipe}:3:15: recognizer 'water_boiling': {path}:12:1: threshold: Input should be greater than 0 "
        f"(got -1)\n")


@pytest.mark.parametrize("text, expected", [
    ("fps: -10\nt_data: 3.0\n", "1:1: fps: Input should be greater than or equal to 0.0001 (got -10)"),
    ("fps: 10\nt_data: .nan\n", "2:1: t_data: Input should be a finite number (got nan)"),
])
def test_recording_annotations_are_checked(tmp_path, text, expected):
    (tmp_path / "meta.yaml").write_text(text)
    with pytest.raises(SourceErrors) as raised:
        open_recording(tmp_path)
    assert str(raised.value) == f"{tmp_path / 'meta.yaml'}:{expected}"


def test_prompt_set_fields_and_bytes(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("cookbot_prompts: 1\nprompts:\n- {text: boiling water, polarity: 0}\n")
    with pytest.raises(SourceErrors, match=r"p.yaml:3:25: prompts.0.polarity: Input should be 1 or -1 \(got 0\)"):
        load_prompt_set(path)
    path.write_text("cookbot_prompts: 1\nprompts:\n- {text: boiling water, polarity: '+1'}\n- {text: still water, "
                    "polarity: \"-1\"}\n")  # a polarity in quotes, as a quoted whole number goes anywhere an int does
    assert [prompt.polarity for prompt in load_prompt_set(path)] == [1, -1]
    for written, shown in (("'2'", "'2'"), ("plus", "'plus'"), ("'1.0'", "'1.0'")):
        path.write_text(f"cookbot_prompts: 1\nprompts:\n- {{text: boiling water, polarity: {written}}}\n")
        with pytest.raises(SourceErrors) as raised:
            load_prompt_set(path)
        assert str(raised.value) == f"{path}:3:25: prompts.0.polarity: Input should be 1 or -1 (got {shown})"
    path.write_text("cookbot_prompts: '1'\nprompts:\n- {text: boiling water, polarity: 1}\n")
    with pytest.raises(SourceErrors) as raised:
        load_prompt_set(path)
    assert str(raised.value) == (f"{path}:1:1: field 'cookbot_prompts': the format version is the number 1, not the "
                                 f"text '1'; write it without quotes")
    path.write_bytes(b"cookbot_prompts: 1\nprompts:\n- {text: caf\xe9, polarity: 1}\n")
    result = subprocess.run([str(COOKBOT), "prompts", "show", str(path)], capture_output=True, text=True, timeout=60)
    assert (result.returncode, result.stderr) == (2, f"{path}:3:13: byte 0xe9 is not UTF-8; save the file as UTF-8\n")


#: Every way a tag can be written, on every kind of node, each refused at the tag:
#: (content, "line:column: tag 'TAG'"). The ``cookbot_payload`` module (see `payload`)
#: is imported -- its code run -- by any loader that constructs the python/ tags.
TAGGED = {
    "python/object/apply on a key": (b"? !!python/object/apply:cookbot_payload.touch []\n: 1\n",
                                     "1:3: tag '!!python/object/apply:cookbot_payload.touch'"),
    "python/object/apply on a value": (b"a: !!python/object/apply:cookbot_payload.touch []\n",
                                       "1:4: tag '!!python/object/apply:cookbot_payload.touch'"),
    "python/object/new in a list": (b"a:\n  - 1\n  - !!python/object/new:cookbot_payload.Touch []\n",
                                    "3:5: tag '!!python/object/new:cookbot_payload.Touch'"),
    "python/object on a mapping": (b"a: !!python/object:cookbot_payload.Touch {x: 1}\n",
                                   "1:4: tag '!!python/object:cookbot_payload.Touch'"),
    "python/name on a scalar": (b"a: !!python/name:cookbot_payload.touch\n",
                                "1:4: tag '!!python/name:cookbot_payload.touch'"),
    "python/module on a scalar": (b"a: !!python/module:cookbot_payload\n", "1:4: tag '!!python/module:cookbot_payload'"),
    "python/name on a flow key": (b"{!!python/name:cookbot_payload.touch '': 1}\n",
                                  "1:2: tag '!!python/name:cookbot_payload.touch'"),
    "verbatim": (b"a: !<tag:yaml.org,2002:python/name:cookbot_payload.touch> ''\n",
                 "1:4: tag '!!python/name:cookbot_payload.touch'"),
    "%TAG shorthand": (b"%TAG !p! tag:yaml.org,2002:python/\n---\na: !p!module:cookbot_payload\n",
                       "3:4: tag '!!python/module:cookbot_payload'"),
    "python/tuple on a key": (b"? !!python/tuple [1, 2]\n: 1\n", "1:3: tag '!!python/tuple'"),
    "on the document": (b"--- !!map\na: 1\n", "1:5: tag '!!map'"),
    "map": (b"a: !!map {b: 1}\n", "1:4: tag '!!map'"),
    "seq": (b"a: !!seq [1]\n", "1:4: tag '!!seq'"),
    "binary": (b"a: !!binary aGk=\n", "1:4: tag '!!binary'"),
    "timestamp": (b"a: !!timestamp 2001-12-14\n", "1:4: tag '!!timestamp'"),
    "set": (b"a: !!set {x, y}\n", "1:4: tag '!!set'"),
    "omap": (b"a: !!omap [x: 1]\n", "1:4: tag '!!omap'"),
    "str": (b"a: !!str 1\n", "1:4: tag '!!str'"),
    "local": (b"a: !thing 1\n", "1:4: tag '!thing'"),
    "non-specific": (b"a: ! 1\n", "1:4: tag '!'"),
}
#: The hazards above that run code in a loader that constructs tags (`test_the_payloads_are_live`).
RUNS_CODE = [name for name, (content, _) in TAGGED.items() if b"cookbot_payload" in content]


@pytest.fixture
def payload(tmp_path, monkeypatch):
    """A module ``cookbot_payload`` on the import path that leaves a marker file when it is imported;
    the marker's path."""
    marker = tmp_path / "cookbot-payload-ran"
    module = tmp_path / "payload"
    module.mkdir()
    (module / "cookbot_payload.py").write_text(
        f"open({str(marker)!r}, 'w').close()\n\ndef touch(*args):\n    return args\n\n"
        f"class Touch:\n    def __init__(self, *args):\n        self.args = args\n")
    monkeypatch.syspath_prepend(str(module))
    yield marker
    sys.modules.pop("cookbot_payload", None)


@pytest.mark.parametrize("hazard", RUNS_CODE)
def test_the_payloads_are_live(payload, hazard):
    """Each payload runs its module's code under a loader that constructs tags, so the refusals
    below are tested against working exploits."""
    yaml.load(TAGGED[hazard][0], Loader=yaml.UnsafeLoader)
    assert payload.exists()


@pytest.mark.parametrize("hazard", TAGGED)
@pytest.mark.parametrize("reader", READERS)
def test_every_yaml_reader_refuses_every_tag_and_runs_nothing(tmp_path, payload, reader, hazard):
    content, expected = TAGGED[hazard]
    path, message = _refusal(tmp_path, reader, content)
    assert message == f"{path}:{expected} is not allowed"
    assert not payload.exists() and "cookbot_payload" not in sys.modules


def test_a_rosbag2_metadata_file_with_a_tag_runs_nothing_and_is_one_line(tmp_path, payload):
    """A bag's metadata.yaml is read by rosbags (ruamel's safe loader), not by cookbot's reader."""
    bag = tmp_path / "bag"
    bag.mkdir()
    (bag / "metadata.yaml").write_bytes(b"rosbag2_bagfile_information:\n  version: "
                                        b"!!python/object/apply:cookbot_payload.touch []\n")
    with pytest.raises(CookbotError) as raised:
        open_recording(bag)
    message = str(raised.value)
    assert message.startswith(f"{bag}: not a readable rosbag2 (") and "python/object/apply" in message
    assert "\n" not in message
    assert not payload.exists() and "cookbot_payload" not in sys.modules
