"""The recipe language as typed models; `recipe_json_schema` exports it for editors.

A recipe is a name, the recognizer files its ``wait_until`` steps use, and
a list of steps. Each step is a one-key mapping whose key is its kind::

    - stove: {burner: front_left, power: high}
    - wait_until: {recognizer: water_boiling, timeout: 20min, on_timeout: abort}
    - robot: {do: place, object: broccoli_sieve, into: pot}
    - wait: 3min
    - parallel: [[...steps...], [...steps...]]
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Literal, Union

from pydantic import BeforeValidator, Field, WithJsonSchema, model_validator

from cookbot.hal import POWERS
from cookbot.hal.verbs import VERB_FIELDS, VERBS
from cookbot.limits import MAX_SECONDS, Probability, Seconds, Strict, Strokes

_UNITS = {"ms": 0.001, "s": 1.0, "sec": 1.0, "min": 60.0, "h": 3600.0}
_DURATION_PART = re.compile(r"\s*(\d+(?:\.\d+)?)\s*(ms|sec|s|min|h)\s*")
_DURATION_HINT = "a duration is a number with a unit, e.g. 90s, 3min, 1h 5min"


def parse_duration(value: object) -> float:
    """``90s``, ``3min``, ``1h 5min``, ``2.5 min``, ``250ms`` (or a number of seconds) -> seconds.

    Only the spelling is checked here; the range (`cookbot.limits.Seconds`)
    is the field's, so ``-5``, ``-5s`` and ``.nan`` get the same messages.
    """
    if isinstance(value, bool):
        raise ValueError(_DURATION_HINT)
    if isinstance(value, (int, float)):
        try:
            return float(value)
        except OverflowError:  # an integer beyond any float: refused as infinite
            return math.inf if value > 0 else -math.inf
    if not isinstance(value, str) or not value.strip():
        raise ValueError(_DURATION_HINT)
    text = value.strip()
    sign, text = (-1.0, text[1:]) if text.startswith("-") else (1.0, text)
    seconds, position = 0.0, 0
    while position < len(text):
        match = _DURATION_PART.match(text, position)
        if match is None:
            raise ValueError(f"bad duration '{value}': use a number and a unit (ms, s, min, h), e.g. 90s, 3min, 1h 5min")
        seconds += float(match.group(1)) * _UNITS[match.group(2)]
        position = match.end()
    return sign * seconds


#: How editors see a duration written with units (JSON Schema; the range is checked on load).
_DURATION_TEXT = {"type": "string", "pattern": r"^(\s*\d+(\.\d+)?\s*(ms|sec|s|min|h)\s*)+$"}
#: A wait: 0 to 24 h (`MAX_SECONDS`), as seconds or with units.
Duration = Annotated[Seconds, BeforeValidator(parse_duration), WithJsonSchema(
    {"anyOf": [{"type": "number", "minimum": 0, "maximum": MAX_SECONDS}, _DURATION_TEXT]})]
#: A timeout: longer than 0, at most 24 h.
Timeout = Annotated[Seconds, Field(gt=0.0), BeforeValidator(parse_duration), WithJsonSchema(
    {"anyOf": [{"type": "number", "exclusiveMinimum": 0, "maximum": MAX_SECONDS}, _DURATION_TEXT]})]


class StoveCommand(Strict):
    """Set one burner (or ``all``) to a power level."""

    burner: str = Field(min_length=1, description="a burner name, or 'all'")
    power: Literal[POWERS]  # type: ignore[valid-type]


class RobotCommand(Strict):
    """One arm action: a verb of `cookbot.hal.verbs.VERBS` with the fields it takes."""

    do: Literal[tuple(VERBS)]  # type: ignore[valid-type]
    arm: Literal["left", "right"] = "right"
    object: str | None = None
    into: str | None = None
    target: str | None = None
    times: Strokes | None = Field(default=None, description="strokes, for stir (default 1)")
    pose: str | None = None

    @model_validator(mode="after")
    def _fields_for_action(self) -> RobotCommand:
        verb = VERBS[self.do]
        missing = [name for name in verb.needs if getattr(self, name) is None]
        if missing:
            raise ValueError(f"'{self.do}' needs field '{missing[0]}'")
        extra = [name for name in VERB_FIELDS if name not in verb.fields and getattr(self, name) is not None]
        if extra:
            raise ValueError(f"'{self.do}' takes no field '{extra[0]}'")
        return self

    def verb_fields(self) -> dict[str, object]:
        """The fields this step gives its verb (those left out take the verb's defaults)."""
        return {name: getattr(self, name) for name in VERBS[self.do].fields if getattr(self, name) is not None}


class WaitUntilCommand(Strict):
    """Wait until a recognizer says the state has been reached."""

    recognizer: str = Field(min_length=1, description="a name from the recipe's recognizers")
    threshold: Probability | None = Field(default=None, description="default: the recognizer's (0.8)")
    look_at: str | None = Field(default=None, min_length=1, description="what the camera aims at; "
                                                                        "default: the recognizer's look_at")
    timeout: Timeout | None = None
    on_timeout: Literal["abort", "continue"] = "abort"


class StoveStep(Strict):
    stove: StoveCommand


class RobotStep(Strict):
    robot: RobotCommand


class WaitStep(Strict):
    wait: Duration


class WaitUntilStep(Strict):
    wait_until: WaitUntilCommand


class SequenceStep(Strict):
    sequence: list[Step] = Field(min_length=1)


class ParallelStep(Strict):
    parallel: list[list[Step]] = Field(min_length=2, description="branches run together; each a list of steps")


Step = Union[StoveStep, RobotStep, WaitStep, WaitUntilStep, SequenceStep, ParallelStep]
STEP_KINDS = {"stove": StoveStep, "robot": RobotStep, "wait": WaitStep, "wait_until": WaitUntilStep,
              "sequence": SequenceStep, "parallel": ParallelStep}


class Recipe(Strict):
    """A whole recipe file."""

    name: str = Field(min_length=1)
    description: str | None = None
    encoder: str | None = Field(default=None, description="the encoder spec the recognizers were calibrated with")
    recognizers: dict[str, str] = Field(default_factory=dict, description="name -> recognizer file, relative to the recipe")
    steps: list[Step] = Field(min_length=1)


def recipe_json_schema() -> dict:
    """The recipe language as JSON Schema, for editors to complete and check recipes."""
    schema = Recipe.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "cookbot recipe"
    return schema
