import re

import pytest
import yaml
from pydantic import ValidationError

from cookbot.perception.prompts import Prompt, PromptSpec, generate_prompts, load_prompt_set, save_prompt_set
from cookbot.yamlsource import SourceErrors

WATER = PromptSpec(object="water", container="pot", changed=["boiled", "boiling"],
                   unchanged=["unboiled", "not boiling"])


def test_paper_style_set_is_capped_balanced_and_unique():
    prompts = generate_prompts(WATER)
    texts = [p.text for p in prompts]
    assert len(prompts) == 50 and len(set(texts)) == 50
    assert sum(p.polarity == 1 for p in prompts) == 25
    assert "the boiled water in the pot" in texts
    assert "water that is not boiling in the pot" in texts
    assert all("  " not in t and t == t.strip() for t in texts)


def test_every_form_and_word_survives_the_cap():
    texts = [p.text for p in generate_prompts(WATER)]
    assert any("that is boiling" in t for t in texts) and any(t.startswith("boiled water") for t in texts)
    assert any("unboiled" in t for t in texts)


def test_article_a_becomes_an_before_a_vowel_and_no_container_drops_its_forms():
    spec = PromptSpec(object="egg", changed=["fried"], unchanged=["raw"], articles=["a"])
    assert [p.text for p in generate_prompts(spec)] == ["a fried egg", "a raw egg"]
    spec = PromptSpec(object="onion", changed=["cooked"], unchanged=["uncooked"], articles=["a"])
    assert [p.text for p in generate_prompts(spec)] == ["a cooked onion", "an uncooked onion"]


@pytest.mark.parametrize("form, message", [
    ("{nope} {object}", "form '{nope} {object}' has an unknown placeholder {nope}"),
    ("{", "form '{' is not a template (Single '{' encountered in format string)"),
    ("{0} {object}", "form '{0} {object}' has an unknown placeholder {0}"),
    ("{object.__class__}", "form '{object.__class__}' has an unknown placeholder {object.__class__}"),
    ("{object:{nope}}", "form '{object:{nope}}' has an unknown placeholder {object:{nope}}"),
    ("{object!r} in a pot", "form '{object!r} in a pot' has an unknown placeholder {object!r}"),
])
def test_a_bad_form_is_refused_with_the_spec(form, message):
    with pytest.raises(ValidationError, match=re.escape(message)):
        PromptSpec(object="egg", changed=["fried"], unchanged=["raw"], forms=[form])


def test_prompts_generate_refuses_a_bad_form_in_one_line(cookbot, tmp_path):
    """F-24: these were KeyError and ValueError tracebacks."""
    for form in ("{nope} {object}", "{"):
        result = cookbot("prompts", "generate", "--object", "egg", "--changed", "fried", "--unchanged", "raw",
                         "--form", form, "--out", "p.yaml")
        assert result.returncode == 2 and "Traceback" not in result.stderr and len(result.stderr.splitlines()) == 1
        assert result.stderr.startswith(f"cookbot: error: prompt spec: field 'forms': form '{form}'")
    assert not (tmp_path / "p.yaml").exists()


def test_when_one_polarity_has_few_prompts_the_other_fills_the_cap():
    spec = PromptSpec(object="egg", changed=[f"fried {n}" for n in range(12)], unchanged=["raw"], articles=["a"],
                      forms=["{article} {state} {object}"], max_prompts=10)
    prompts = generate_prompts(spec)
    assert [p.polarity for p in prompts] == [1] * 9 + [-1]
    assert prompts[-1].text == "a raw egg" and prompts[0].text == "a fried 0 egg" and prompts[8].text == "a fried 11 egg"


@pytest.mark.parametrize("fields", [
    dict(object=""), dict(changed=[]), dict(unchanged=[]), dict(forms=[]), dict(max_prompts=1),
], ids=["empty object", "no changed word", "no unchanged word", "no form", "one prompt"])
def test_a_spec_needs_an_object_both_kinds_of_word_a_form_and_two_prompts(fields):
    with pytest.raises(ValidationError):
        PromptSpec(**{"object": "egg", "changed": ["fried"], "unchanged": ["raw"], **fields})


def test_the_smallest_spec_and_prompt_are_accepted():
    spec = PromptSpec(object="e", changed=["f"], unchanged=["r"], articles=[""], forms=["{state} {object}"],
                      max_prompts=2)
    assert [(p.text, p.polarity) for p in generate_prompts(spec)] == [("f e", 1), ("r e", -1)]
    assert Prompt(text="x", polarity=-1).text == "x"
    with pytest.raises(ValidationError):
        Prompt(text="", polarity=1)
    for truth in (True, False):  # pydantic took true as +1 and false as 0, a polarity that is neither
        with pytest.raises(ValidationError, match="true and false are not numbers"):
            Prompt(text="x", polarity=truth)


CREME = [Prompt(text="a crème brûlée", polarity=1), Prompt(text="a raw crème", polarity=-1)]


def test_a_prompt_set_file_keeps_its_prompts_and_the_spec_in_a_readable_order(tmp_path):
    spec = PromptSpec(object="crème", changed=["brûlée"], unchanged=["raw"])
    save_prompt_set(tmp_path / "p.yaml", CREME, spec)
    text = (tmp_path / "p.yaml").read_text(encoding="utf-8")
    assert "a crème brûlée" in text  # written as is, not as \xE8 escapes
    data = yaml.safe_load(text)
    assert list(data) == ["cookbot_prompts", "spec", "prompts"] and list(data["prompts"][0]) == ["text", "polarity"]
    assert data["spec"] == spec.model_dump() and data["cookbot_prompts"] == 1
    assert load_prompt_set(tmp_path / "p.yaml") == CREME
    save_prompt_set(tmp_path / "q.yaml", CREME)
    assert "spec" not in yaml.safe_load((tmp_path / "q.yaml").read_text(encoding="utf-8"))
    assert load_prompt_set(tmp_path / "q.yaml") == CREME


def test_a_hand_written_prompt_set_of_format_1_is_read_and_one_of_no_prompts_is_refused(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("cookbot_prompts: 1\nprompts:\n- {text: boiling water, polarity: 1}\n")
    assert load_prompt_set(path) == [Prompt(text="boiling water", polarity=1)]
    path.write_text("cookbot_prompts: 1\nprompts: []\n")
    with pytest.raises(SourceErrors, match="prompts: List should have at least 1 item"):
        load_prompt_set(path)
    path.write_text("cookbot_prompts: 2\nprompts:\n- {text: boiling water, polarity: 1}\n")
    with pytest.raises(SourceErrors, match="format version 2 is not supported"):
        load_prompt_set(path)


def test_a_prompt_of_only_spaces_or_past_a_thousand_characters_or_of_two_lines_is_refused(tmp_path):
    """A blank prompt scores nothing the recognizer can tell apart; a megabyte one was written into recognizer
    files cookbot then refused as too large; one of two lines was encoded, and the similarity file then refused.
    A thousand characters are taken."""
    path = tmp_path / "p.yaml"
    path.write_text("cookbot_prompts: 1\nprompts:\n  - {text: '  ', polarity: 1}\n"
                    f"  - {{text: {'x' * 1001}, polarity: -1}}\n  - {{text: {'y' * 1000}, polarity: -1}}\n"
                    '  - {text: "boiling\\nwater", polarity: 1}\n')
    with pytest.raises(SourceErrors) as raised:
        load_prompt_set(path)
    assert str(raised.value).splitlines() == [
        f"{path}:3:6: prompts.0.text: must say something, not only spaces (got '  ')",
        f"{path}:4:6: prompts.1.text: String should have at most 1000 characters (got '{'x' * 36}...)",
        f"{path}:6:6: prompts.3.text: must be one line of visible characters (got 'boiling\\nwater')"]
