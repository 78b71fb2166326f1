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

import re
from typing import Annotated, Literal, Union

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, model_validator

from cookbot.hal import POWERS

_UNITS = {"ms": 0.001, "s": 1.0, "sec": 1.0, "min": 60.0, "h": 3600.0}
_DURATION_PART = re.compile(r"\s*(\d+(?:\.\d+)?)\s*(ms|sec|s|min|h)\s*")


def parse_duration(value: object) -> float:
    """``90s``, ``3min``, ``1h 5min``, ``2.5 min``, ``250ms`` (or a number of seconds) -> seconds."""
    if isinstance(value, bool):
        raise ValueError("a duration is a number with a unit, e.g. 90s, 3min, 1h 5min")
    if isinstance(value, (int, float)):
        seconds = float(value)
    elif isinstance(value, str) and value.strip():
        text, seconds, position = value.strip(), 0.0, 0
        while position < len(text):
            match = _DURATION_PART.match(text, position)
            if match is None:
                raise ValueError(f"bad duration '{value}': use a number and a unit (ms, s, min, h), e.g. 90s, 3min, 1h 5min")
            seconds += float(match.group(1)) * _UNITS[match.group(2)]
            position = match.end()
    else:
        raise ValueError("a duration is a number with a unit, e.g. 90s, 3min, 1h 5min")
    if seconds < 0:
        raise ValueError(f"a duration cannot be negative, got {value}")
    return seconds


Duration = Annotated[float, BeforeValidator(parse_duration)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class StoveCommand(_Strict):
    """Set one burner (or ``all``) to a power level."""

    burner: str = Field(min_length=1, description="a burner name, or 'all'")
    power: Literal[POWERS]  # type: ignore[valid-type]


#: The fields each robot action needs besides ``do`` and ``arm``.
ROBOT_FIELDS = {
    "pick": ("object",),
    "place": ("object", "into"),
    "pour": ("object", "into"),
    "stir": ("target",),
    "move": ("pose",),
}


class RobotCommand(_Strict):
    """One arm action: pick, place into, pour into, stir, or move to a named pose."""

    do: Literal[tuple(ROBOT_FIELDS)]  # type: ignore[valid-type]
    arm: Literal["left", "right"] = "right"
    object: str | None = None
    into: str | None = None
    target: str | None = None
    times: int = Field(default=1, ge=1, description="strokes, for stir")
    pose: str | None = None

    @model_validator(mode="after")
    def _fields_for_action(self) -> RobotCommand:
        needed = ROBOT_FIELDS[self.do]
        missing = [name for name in needed if getattr(self, name) is None]
        if missing:
            raise ValueError(f"'{self.do}' needs field '{missing[0]}'")
        extra = [name for name in ("object", "into", "target", "pose")
                 if name not in needed and getattr(self, name) is not None]
        if extra:
            raise ValueError(f"'{self.do}' takes no field '{extra[0]}'")
        return self


class WaitUntil(_Strict):
    """Wait until a recognizer says the state has been reached."""

    recognizer: str = Field(min_length=1, description="a name from the recipe's recognizers")
    threshold: float | None = Field(default=None, gt=0.0, le=1.0, description="default: the recognizer's (0.8)")
    timeout: Duration | None = None
    on_timeout: Literal["abort", "continue"] = "abort"


class StoveStep(_Strict):
    stove: StoveCommand


class RobotStep(_Strict):
    robot: RobotCommand


class WaitStep(_Strict):
    wait: Duration


class WaitUntilStep(_Strict):
    wait_until: WaitUntil


class SequenceStep(_Strict):
    sequence: list[Step] = Field(min_length=1)


class ParallelStep(_Strict):
    parallel: list[list[Step]] = Field(min_length=2, description="branches run together; each a list of steps")


Step = Union[StoveStep, RobotStep, WaitStep, WaitUntilStep, SequenceStep, ParallelStep]
STEP_KINDS = {"stove": StoveStep, "robot": RobotStep, "wait": WaitStep, "wait_until": WaitUntilStep,
              "sequence": SequenceStep, "parallel": ParallelStep}


class Recipe(_Strict):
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
