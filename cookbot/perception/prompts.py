"""Prompt sets built the way the paper built them: articles x state words x forms.

A compact `PromptSpec` ("water", "pot", boiled/boiling vs unboiled/not
boiling) expands into up to 50 prompts with their polarity, e.g. "the boiled
water in the pot" (+1) and "a water that is not boiling in the pot" (-1).
"""

from __future__ import annotations

import re
from pathlib import Path
from string import Formatter
from typing import Literal

import numpy as np
import yaml
from pydantic import Field, field_validator

from cookbot.files import read_versioned_yaml, write_atomically
from cookbot.limits import Polarity, PromptText, Strict
from cookbot.yamlsource import validated

#: The paper's five articles, the last being none.
ARTICLES = ("a", "the", "this", "that", "")
#: Expression forms; ``{container}`` forms are used only when a container is given.
FORMS = (
    "{article} {state} {object}",
    "{article} {state} {object} in the {container}",
    "{article} {object} that is {state} in the {container}",
)
MAX_PROMPTS = 50
#: The placeholders a form may use.
PLACEHOLDERS = ("article", "state", "object", "container")


class Prompt(Strict):
    text: PromptText
    polarity: Polarity = Field(description="+1: the change has happened; -1: it has not")


class PromptSpec(Strict):
    """What to say about one state change; every combination becomes a prompt."""

    object: str = Field(min_length=1, description="what changes, e.g. 'water'")
    container: str | None = Field(default=None, description="where it is, e.g. 'pot'")
    changed: list[str] = Field(min_length=1, description="state words once changed, e.g. boiled, boiling")
    unchanged: list[str] = Field(min_length=1, description="state words before, e.g. unboiled, not boiling")
    articles: list[str] = Field(default=list(ARTICLES))
    forms: list[str] = Field(default=list(FORMS), min_length=1)
    max_prompts: int = Field(default=MAX_PROMPTS, ge=2)

    @field_validator("forms")
    @classmethod
    def _forms_format(cls, forms: list[str]) -> list[str]:
        """Only the bare `PLACEHOLDERS`: caught here, not as a traceback halfway through generating."""
        names = ", ".join(f"{{{name}}}" for name in PLACEHOLDERS)
        for form in forms:
            try:
                fields = [(name, spec, conversion) for _, name, spec, conversion in Formatter().parse(form)
                          if name is not None]
            except ValueError as err:
                raise ValueError(f"form '{form}' is not a template ({err}); use {names}, "
                                 f"and {{{{ or }}}} for a brace") from None
            for name, spec, conversion in fields:
                if name not in PLACEHOLDERS or spec or conversion:
                    written = f"{{{name}{'!' + conversion if conversion else ''}{':' + spec if spec else ''}}}"
                    raise ValueError(f"form '{form}' has an unknown placeholder {written} (use {names})")
        return forms


def _phrase(form: str, article: str, state: str, spec: PromptSpec) -> str:
    text = form.format(article=article, state=state, object=spec.object, container=spec.container or "")
    text = re.sub(r"\s+", " ", text).strip()
    return re.sub(r"^a (?=[aeiou])", "an ", text)


def _spread(items: list[Prompt], count: int) -> list[Prompt]:
    """``count`` items evenly spaced through ``items`` (all of them if fewer)."""
    if len(items) <= count:
        return items
    return [items[i] for i in np.linspace(0, len(items) - 1, count).round().astype(int)]


def generate_prompts(spec: PromptSpec) -> list[Prompt]:
    """Expand ``spec`` into prompts, balanced between polarities and capped at ``max_prompts``.

    Duplicates are dropped; when there are too many, each polarity keeps an
    even spread over its articles, words and forms, so the cap never drops
    a whole form or word.
    """
    forms = [form for form in spec.forms if spec.container or "{container}" not in form]
    by_polarity: dict[int, list[Prompt]] = {1: [], -1: []}
    seen: set[str] = set()
    for polarity, words in ((1, spec.changed), (-1, spec.unchanged)):
        for form in forms:
            for word in words:
                for article in spec.articles:
                    text = _phrase(form, article, word, spec)
                    if text not in seen:
                        seen.add(text)
                        by_polarity[polarity].append(Prompt(text=text, polarity=polarity))
    changed_quota = max(spec.max_prompts // 2, spec.max_prompts - len(by_polarity[-1]))
    changed = _spread(by_polarity[1], changed_quota)
    return changed + _spread(by_polarity[-1], spec.max_prompts - len(changed))


PROMPTS_FORMAT = 1


def save_prompt_set(path: str | Path, prompts: list[Prompt], spec: PromptSpec | None = None) -> None:
    """Write a prompt-set file: the prompts, and the spec they were generated from."""
    body: dict = {"cookbot_prompts": PROMPTS_FORMAT}
    if spec is not None:
        body["spec"] = spec.model_dump()
    body["prompts"] = [p.model_dump() for p in prompts]
    write_atomically(path, yaml.safe_dump(body, sort_keys=False, allow_unicode=True))


class PromptSet(Strict):
    """A prompt-set file's contents."""

    cookbot_prompts: Literal[1] = PROMPTS_FORMAT
    spec: dict | None = Field(default=None, description="the PromptSpec it was generated from, for the record")
    prompts: list[Prompt] = Field(min_length=1)


def load_prompt_set(path: str | Path) -> list[Prompt]:
    """Read a prompt-set file; raise `SourceErrors` naming each bad field as ``file:line:column``."""
    return validated(read_versioned_yaml(path, "prompt-set", "cookbot_prompts", PROMPTS_FORMAT), PromptSet).prompts
