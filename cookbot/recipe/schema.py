"""The recipe language as typed models; `recipe_json_schema` exports it for editors.

A recipe is a name, the recognizer files its ``wait_until`` steps use, and
a list of steps. Each step is a one-key mapping whose key is its kind::

    - stove: {burner: front_left, power: high}
    - wait_until: {recognizer: water_boiling, timeout: 20min, on_timeout: abort}
    - robot: {do: place, object: broccoli_sieve, into: pot}
    - wait: 3min
    - parallel: [[...steps...], [...steps...]]
    - repeat: {steps: [...], until: onion_cooked, max: 40, timeout: 15min}
    - retry: {attempts: 3, steps: [...]}
    - confirm: "Put the egg in the pan"

Any step may also hold ``on_failure: {steps: [...], then: continue}``
beside its kind. A value written ``$name`` is the recipe's parameter
``name`` (declared under ``params:``, set with ``--set name=value``).
"""

from __future__ import annotations

import math
import re
import sys
from typing import Annotated, Literal, Union

from pydantic import BeforeValidator, Field, WithJsonSchema, field_validator, model_validator

from cookbot.hal import POWERS
from cookbot.hal.verbs import VERB_FIELDS, VERBS
from cookbot.limits import (
    MAX_SECONDS, Attempts, Passes, Probability, Seconds, Strict, Strokes, a_number_to_python_only,
)

_UNITS = {"ms": 0.001, "s": 1.0, "sec": 1.0, "min": 60.0, "h": 3600.0}
_DURATION_PART = re.compile(r"\s*(\d+(?:\.\d+)?)\s*(ms|sec|s|min|h)\s*", re.ASCII)  # digits 0-9, as the schema's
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


def _policy_has_a_limit(command: Strict, limited: bool, limits: str = "'timeout'") -> None:
    """Refuse an ``on_timeout`` written where nothing can time out: the policy it names would never apply."""
    if "on_timeout" in command.model_fields_set and not limited:
        raise ValueError(f"'on_timeout' goes with {limits}")


class WaitUntilCommand(Strict):
    """Wait until a recognizer says the state has been reached."""

    recognizer: str = Field(min_length=1, description="a name from the recipe's recognizers")
    threshold: Probability | None = Field(default=None, description="default: the recognizer's (0.8)")
    look_at: str | None = Field(default=None, min_length=1, description="what the camera aims at; "
                                                                        "default: the recognizer's look_at")
    timeout: Timeout | None = None
    on_timeout: Literal["abort", "continue"] = "abort"

    @model_validator(mode="after")
    def _limited(self) -> WaitUntilCommand:
        _policy_has_a_limit(self, self.timeout is not None)
        return self


class RepeatCommand(Strict):
    """Run steps pass after pass until a recognizer fires (read after each pass, or while the steps run),
    at most ``max`` passes; without ``until``, exactly ``max`` passes."""

    steps: list[Step] = Field(min_length=1)
    until: str | None = Field(default=None, min_length=1, description="a name from the recipe's recognizers")
    max: Passes | None = Field(default=None, description="the most passes; reaching it without 'until' firing "
                                                         "is a timeout")
    read: Literal["during", "after_each"] = Field(
        default="during", description="during: every frame while the steps run; after_each: one frame after "
                                      "each pass (the onion protocol)")
    threshold: Probability | None = Field(default=None, description="default: the recognizer's (0.8)")
    look_at: str | None = Field(default=None, min_length=1, description="default: the recognizer's look_at")
    timeout: Timeout | None = None
    on_timeout: Literal["abort", "continue"] = "abort"

    @model_validator(mode="after")
    def _bounded(self) -> RepeatCommand:
        if self.until is None and self.max is None:
            raise ValueError("a repeat needs 'until' (a recognizer), 'max' (passes), or both")
        if self.until is None:
            extra = [name for name in ("threshold", "look_at") if getattr(self, name) is not None]
            extra += ["read"] if "read" in self.model_fields_set else []
            if extra:
                raise ValueError(f"'{extra[0]}' goes with 'until'")
        _policy_has_a_limit(self, self.timeout is not None or self.until is not None and self.max is not None,
                            "'timeout', or with 'max' and 'until'")
        return self


class RetryCommand(Strict):
    """Run steps; if they fail or abort, start them again, up to ``attempts`` times in all."""

    attempts: Attempts = Field(description="tries in all, the first included")
    steps: list[Step] = Field(min_length=1)


class ConfirmCommand(Strict):
    """Ask the operator to do something and wait until they say it is done (or decline)."""

    message: str = Field(min_length=1, description="what the operator is asked to do")
    timeout: Timeout | None = None
    on_timeout: Literal["abort", "continue"] = "abort"

    @model_validator(mode="after")
    def _limited(self) -> ConfirmCommand:
        _policy_has_a_limit(self, self.timeout is not None)
        return self


class OnFailure(Strict):
    """What to do when the step beside it fails or aborts (never when the run is stopped by a signal)."""

    steps: list[Step] = Field(min_length=1)
    then: Literal["continue", "fail"] = Field(
        default="continue", description="continue: the run goes on after these steps; fail: it ends as the "
                                        "step did, after them (and the safe stop)")


class StepBase(Strict):
    """What every step may hold beside its kind."""

    on_failure: OnFailure | None = Field(default=None, description="steps to run if this one fails or aborts: "
                                                                   "a list, or a mapping with steps and then")

    @field_validator("on_failure", mode="before")
    @classmethod
    def _list_is_steps(cls, value: object) -> object:
        return {"steps": value} if isinstance(value, list) else value


class StoveStep(StepBase):
    stove: StoveCommand


class RobotStep(StepBase):
    robot: RobotCommand


class WaitStep(StepBase):
    wait: Duration


class WaitUntilStep(StepBase):
    wait_until: WaitUntilCommand


class SequenceStep(StepBase):
    sequence: list[Step] = Field(min_length=1)


class ParallelStep(StepBase):
    parallel: list[list[Step]] = Field(min_length=2, description="branches run together; each a list of steps")


class RepeatStep(StepBase):
    repeat: RepeatCommand


class RetryStep(StepBase):
    retry: RetryCommand


class ConfirmStep(StepBase):
    confirm: ConfirmCommand = Field(description="the message, or a mapping with message, timeout and on_timeout")

    @field_validator("confirm", mode="before")
    @classmethod
    def _text_is_message(cls, value: object) -> object:
        return {"message": value} if isinstance(value, str) else value


Step = Union[StoveStep, RobotStep, WaitStep, WaitUntilStep, SequenceStep, ParallelStep, RepeatStep, RetryStep,
             ConfirmStep]
STEP_KINDS = {"stove": StoveStep, "robot": RobotStep, "wait": WaitStep, "wait_until": WaitUntilStep,
              "sequence": SequenceStep, "parallel": ParallelStep, "repeat": RepeatStep, "retry": RetryStep,
              "confirm": ConfirmStep}

#: The types a parameter may have.
PARAM_TYPES = ("string", "integer", "number", "duration")
#: A parameter's name, as steps write it after ``$``.
PARAM_NAME = r"^[A-Za-z_][A-Za-z0-9_]*$"
#: A step's value that is a parameter: ``$name``, the whole value.
PARAM_REFERENCE = r"^\$" + PARAM_NAME[1:]


def param_value(kind: str, value: object) -> str | int | float:
    """A parameter's ``value`` (from the recipe, or the text of ``--set``) as its ``kind``; ValueError if it
    is not one. A duration becomes seconds, checked as a wait is."""
    if isinstance(value, bool):
        raise ValueError(f"a parameter of type {kind} cannot be {str(value).lower()}")
    if kind == "string":
        if not isinstance(value, str):
            raise ValueError(f"a string parameter takes text (got {value!r})")
        return value
    if kind == "duration":
        seconds = parse_duration(value)
        if not 0 <= seconds <= MAX_SECONDS:
            raise ValueError(f"a duration is 0 to 24 h (got {value!r})")
        return seconds
    try:
        if a_number_to_python_only(value):
            raise ValueError
        number = int(value) if kind == "integer" and isinstance(value, (int, str)) else float(value)
    except (TypeError, ValueError):
        digits = value.strip().removeprefix("-").removeprefix("+") if isinstance(value, str) else ""
        if digits.isascii() and digits.isdigit() and len(digits) > sys.get_int_max_str_digits():
            raise ValueError(f"a number with thousands of digits is beyond every limit (got {len(digits)} "
                             f"digits)") from None
        raise ValueError(f"{'an' if kind == 'integer' else 'a'} {kind} parameter takes "
                         f"{'a whole number' if kind == 'integer' else 'a number'} (got {value!r})") from None
    if kind == "integer" and not isinstance(number, int):
        raise ValueError(f"an integer parameter takes a whole number (got {value!r})")
    if isinstance(number, float) and not math.isfinite(number):  # an int of 400 digits overflows the test
        raise ValueError(f"a parameter of type {kind} must be finite (got {value!r})")
    return number


class Param(Strict):
    """A value the recipe's steps refer to as ``$name``, overridden with ``--set name=value``."""

    type: Literal[PARAM_TYPES]  # type: ignore[valid-type]
    default: str | int | float = Field(description="the value when no --set gives one")
    description: str | None = None

    @model_validator(mode="after")
    def _default_has_the_type(self) -> Param:
        param_value(self.type, self.default)
        return self

    @property
    def value(self) -> str | int | float:
        return param_value(self.type, self.default)


class Recipe(Strict):
    """A whole recipe file."""

    name: str = Field(min_length=1)
    description: str | None = None
    encoder: str | None = Field(default=None, description="the encoder spec the recognizers were calibrated with")
    recognizers: dict[str, str] = Field(default_factory=dict, description="name -> recognizer file, relative to the recipe")
    params: dict[Annotated[str, Field(pattern=PARAM_NAME)], Param] = Field(
        default_factory=dict, description="name -> parameter; steps write $name for its value")
    needs: list[Annotated[str, Field(min_length=1)]] = Field(
        default_factory=list, description="what the kitchen must hold (vessels, tools, food): the sim sets out "
                                          "these; default: its broccoli kitchen")
    steps: list[Step] = Field(min_length=1)


def recipe_json_schema() -> dict:
    """The recipe language as JSON Schema, for editors to complete and check recipes."""
    schema = Recipe.model_json_schema()
    defs = schema["$defs"]
    # The short forms the models turn into mappings before they validate: a confirm's message alone, and
    # an on_failure's steps alone.
    confirm = defs["ConfirmStep"]["properties"]["confirm"]
    confirm["anyOf"] = [{"type": "string", "minLength": 1}, {"$ref": confirm.pop("$ref")}]
    for step in STEP_KINDS.values():
        defs[step.__name__]["properties"]["on_failure"]["anyOf"].insert(0, defs["OnFailure"]["properties"]["steps"])
    # Any value of a step may be a parameter, which the loader puts in before it checks the step.
    for name, definition in defs.items():
        for key, value in definition.get("properties", {}).items():
            if name != "Param" and _scalar(value):
                definition["properties"][key] = _or_parameter(value)
    defs["ParamReference"] = {"type": "string", "pattern": PARAM_REFERENCE,
                              "description": "$name: the value of a parameter declared under params"}
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "cookbot recipe"
    return schema


def _scalar(form: dict) -> bool:
    """Whether a property's JSON Schema admits only scalars (a parameter's value is one)."""
    if "anyOf" in form:
        return all(_scalar(choice) for choice in form["anyOf"])
    return "enum" in form or "const" in form or form.get("type") in ("string", "number", "integer", "boolean", "null")


def _or_parameter(form: dict) -> dict:
    """A property's JSON Schema that also admits a ``$name`` parameter."""
    notes = {key: value for key, value in form.items() if key in ("title", "description", "default")}
    value = {key: value for key, value in form.items() if key not in notes}
    choices = value["anyOf"] if list(value) == ["anyOf"] else [value]
    return {**notes, "anyOf": [*choices, {"$ref": "#/$defs/ParamReference"}]}
