import re

import pytest
from pydantic import ValidationError

from cookbot.perception.prompts import PromptSpec, generate_prompts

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
