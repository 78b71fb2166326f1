"""The one YAML reader: plain data only, whatever the text; hostile files are in test_hostile.py."""

import math
import re
import string
import sys

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cookbot import yamlsource
from cookbot.yamlsource import SourceErrors, read_document

PLAIN = (dict, list, str, int, float, bool, type(None))


def _plain(value) -> bool:
    """Whether ``value`` is built of plain mappings (with scalar keys), lists and scalars only."""
    if isinstance(value, dict):
        return type(value) is dict and all(type(k) in PLAIN[2:] and _plain(v) for k, v in value.items())
    if isinstance(value, list):
        return type(value) is list and all(map(_plain, value))
    return type(value) in PLAIN[2:]


def _same(a, b) -> bool:
    """Equal, with NaN equal to NaN and a bool never equal to a number."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(map(_same, a, b))
    return a == b


def test_the_constructor_behind_the_composer_is_the_safe_one(tmp_path, monkeypatch):
    """Tags are refused while composing; should a tagged node ever get past that, the loader's
    constructor still builds no Python object (it is SafeLoader's, not UnsafeLoader's)."""
    marker = tmp_path / "imported"
    (tmp_path / "cookbot_payload_module.py").write_text(f"open({str(marker)!r}, 'w').close()\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        for text in ("!!python/module:cookbot_payload_module ''", "!!python/name:cookbot_payload_module.x ''"):
            node = yaml.compose(text, Loader=yaml.SafeLoader)  # composing constructs nothing
            loader = yamlsource._Loader("")
            with pytest.raises(yaml.constructor.ConstructorError, match="could not determine a constructor"):
                loader.construct_object(node)
            assert not marker.exists()
    finally:
        sys.modules.pop("cookbot_payload_module", None)


def test_yaml_1_1_words_stay_words_and_numbers_are_numbers(tmp_path):
    path = tmp_path / "a.yaml"
    path.write_text("power: off\nanswer: yes\nday: 2001-12-14\n'<<': 1\nn: 12\nx: 1.5e+3\nz: ~\nt: true\nf: False\n")
    assert read_document(path, "test").data == {"power": "off", "answer": "yes", "day": "2001-12-14", "<<": 1,
                                                "n": 12, "x": 1500.0, "z": None, "t": True, "f": False}


def test_every_key_and_item_has_its_line_and_column(tmp_path):
    path = tmp_path / "a.yaml"
    path.write_text("name: x\nsteps:\n  - wait: 1s\n  - {stove: {burner: all, power: off}}\n")
    positions = read_document(path, "test").positions
    assert positions[("name",)] == (1, 1) and positions[("steps",)] == (2, 1)
    assert positions[("steps", 0)] == (3, 5) and positions[("steps", 0, "wait")] == (3, 5)
    assert positions[("steps", 1, "stove", "power")] == (4, 27)


#: Text without U+0085, U+2028 and U+2029, which YAML 1.1 reads as line breaks but PyYAML's dumper
#: writes raw inside quotes, so they read back as spaces (docs/testing.md: a dumper's limit, not the reader's).
characters = st.characters(blacklist_characters="\x85\u2028\u2029")
scalars = st.one_of(st.none(), st.booleans(), st.integers(-10 ** 30, 10 ** 30),
                    st.floats(allow_nan=True, allow_infinity=True), st.text(characters, max_size=20))
keys = st.text(characters, max_size=10)  # a key that is no text is refused (test_hostile.py: UNREADABLE)
documents = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                          st.dictionaries(keys, inner, max_size=4)), max_leaves=20)


@settings(max_examples=100, deadline=None)
@given(data=documents, flow=st.booleans())
def test_plain_data_written_by_a_safe_dumper_reads_back_the_same(tmp_path_factory, data, flow):
    path = tmp_path_factory.mktemp("doc") / "doc.yaml"
    path.write_text(yaml.safe_dump(data, default_flow_style=flow, allow_unicode=True), encoding="utf-8")
    try:
        read = read_document(path, "test").data
    except SourceErrors as err:
        # Text PyYAML dumps but YAML forbids in a stream (it escapes most, not all, control characters).
        assert "is not allowed" in str(err) and "\n" not in str(err)
        return
    assert _same(read, data), (read, data)


#: Characters that make YAML syntax, and a few words that YAML 1.1 would construct into other types.
YAML_ALPHABET = string.ascii_letters[:6] + string.digits[:3] + " \n\t-:?,[]{}&*!|>'\"#%@`.~=<+_\\"
YAML_WORDS = ["!!python/object/apply:os.system", "!!python/name:os.system", "!!binary", "!!set", "!!timestamp",
              "2001-12-14", "12:30:00", "0x1F", "0o17", "1_000", ".inf", ".nan", "yes", "off", "<<", "&a", "*a",
              "---", "...", "%YAML 1.1", "%TAG ! tag:yaml.org,2002:", "? ", ": ", "- ", "\n  ", "\n"]
yaml_texts = st.lists(st.one_of(st.sampled_from(YAML_WORDS), st.text(YAML_ALPHABET, max_size=6)),
                      max_size=30).map("".join)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=yaml_texts)
def test_any_text_reads_as_plain_data_or_as_one_line_per_problem(tmp_path, text):
    path = tmp_path / "doc.yaml"
    path.write_text(text, encoding="utf-8")
    try:
        document = read_document(path, "test")
    except SourceErrors as err:
        assert err.problems and all(p.line >= 1 and p.column >= 1 for p in err.problems)
        assert all("\n" not in p.message for p in err.problems) and str(err).count("\n") == len(err.problems) - 1
        return
    assert _plain(document.data), repr(document.data)


#: Plain numbers YAML 1.1 (PyYAML's reading) and YAML 1.2 read as different values: each is refused at its
#: column, saying both readings and what to write.
READ_APART = {
    "010": "YAML 1.1 reads it as 8 (octal), YAML 1.2 as 10; write 10 or 8, without the leading zero",
    "-010": "YAML 1.1 reads it as -8 (octal), YAML 1.2 as -10; write -10 or -8, without the leading zero",
    "007": "YAML 1.1 reads it as 7 (octal), YAML 1.2 as 7; write 7, without the leading zero",
    "1:30": "YAML 1.1 reads it as 90 (base 60), YAML 1.2 as text; write 90, or quote it for text",
    "190:20:30.15": "YAML 1.1 reads it as 685230.15 (base 60), YAML 1.2 as text; write 685230.15, or quote it for "
                    "text",
    "1_000": "YAML 1.1 reads it as 1000, YAML 1.2 as text; write 1000, without the _",
    "1_000.5": "YAML 1.1 reads it as 1000.5, YAML 1.2 as text; write 1000.5, without the _",
    "0b1010": "YAML 1.1 reads it as 10 (binary), YAML 1.2 as text; write 10",
    "-0x1F": "YAML 1.1 reads it as -31, YAML 1.2 as text; write -31",
}


@pytest.mark.parametrize("text", READ_APART)
def test_a_number_yaml_1_1_and_1_2_read_apart_is_refused_saying_what_to_write(tmp_path, text):
    """``wait: 010`` was 8 s (octal) and ``wait: 1:30`` 90 s (base 60), where YAML 1.2 reads 10 and text."""
    path = tmp_path / "a.yaml"
    path.write_text(f"name: x\nwait: {text}\n")
    with pytest.raises(SourceErrors) as raised:
        read_document(path, "test")
    assert str(raised.value) == f"{path}:2:7: '{text}' is not allowed: {READ_APART[text]}"
    path.write_text(f"{text}: x\n")  # on a key too
    with pytest.raises(SourceErrors, match=f"^{re.escape(str(path))}:1:1: '{re.escape(text)}' is not allowed: "):
        read_document(path, "test")


def test_numbers_both_yaml_versions_read_alike_are_read_and_quoted_ones_are_text(tmp_path):
    path = tmp_path / "a.yaml"
    path.write_text("[0, -0, +12, 10, 0x1F, 0.5, .5, 01.5, 1., 1.5e+3, -.inf, '010', \"1:30\", '1_000', 1e3, 0o17, "
                    "-.5]\n")
    assert read_document(path, "test").data == [0, 0, 12, 10, 31, 0.5, 0.5, 1.5, 1.0, 1500.0, -math.inf, "010",
                                                "1:30", "1_000", "1e3", "0o17", "-.5"]


def test_what_cookbot_writes_reads_back_even_text_that_yaml_1_2_reads_as_a_number(tmp_path):
    """PyYAML's safe dumper leaves ``08`` plain (YAML 1.1 reads it as text) and quotes what YAML 1.1 reads as
    a number: every file cookbot wrote, before the refusals as since, reads back (a recognizer named ``08``,
    as `calibrate --out 08.yaml` names it; prompts of digits)."""
    from conftest import exact_spec
    from cookbot.perception.prompts import Prompt, load_prompt_set, save_prompt_set
    from cookbot.perception.recognizer import load_recognizer

    data = {"08": ["-09", "010", "1:30", "1_000", "0b1", "1e3", "0o17", "x08", "0099"]}
    path = tmp_path / "a.yaml"
    path.write_text(yaml.safe_dump(data))
    assert "08:" in path.read_text() and read_document(path, "test").data == data
    prompts = [Prompt(text="08", polarity=1), Prompt(text="0099", polarity=-1)]
    save_prompt_set(tmp_path / "p.yaml", prompts)
    assert load_prompt_set(tmp_path / "p.yaml") == prompts
    exact_spec().model_copy(update={"name": "08"}).save(tmp_path / "08.yaml")
    assert "name: 08\n" in (tmp_path / "08.yaml").read_text() and load_recognizer(tmp_path / "08.yaml").name == "08"


def test_the_format_characters_writing_needs_are_kept(tmp_path):
    """Emoji's zero-width joiner, Persian's zero-width non-joiner, the direction marks, a soft hyphen and a flag's
    tags read as written; the zero-width space and the direction overrides, which hide what a text says, do not
    (test_hostile.py: UNREADABLE)."""
    texts = ["Blanched broccoli \U0001F468\u200d\U0001F373", "\u0645\u06cc\u200c\u062e\u0648\u0627\u0647\u0645",
             "a\u200eb\u200fc", "broc\u00adcoli", "\U0001F3F4\U000E0067\U000E0062\U000E0073\U000E0063\U000E0074\U000E007F"]
    path = tmp_path / "kept.yaml"
    path.write_text("".join(f"k{i}: \"{text}\"\n" for i, text in enumerate(texts)), encoding="utf-8")
    assert list(read_document(path, "test").data.values()) == texts
