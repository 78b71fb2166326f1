"""The robot's verbs, in one table: what a recipe's ``robot: {do: ...}`` needs, how it is named, what it calls.

The recipe schema checks a step's fields against `Verb.needs` and
`Verb.options`, the compiler labels it with `Verb.label`, and the
executive's `RobotAction` starts it with `Verb.start`: adding a verb is one
entry here and the `cookbot.hal.Robot` method it calls.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from cookbot.hal import Motion, Robot


@dataclass(frozen=True)
class Verb:
    """One robot verb.

    Args:
        method: the `Robot` method it calls, with the fields in ``needs`` then ``options``, then the arm.
        needs: the fields a step must give.
        label: how the journal and the view name the step (a format string over its fields).
        options: the fields a step may give, with their defaults.
    """

    method: str
    needs: tuple[str, ...]
    label: str
    options: dict[str, object] = field(default_factory=dict)

    @property
    def fields(self) -> tuple[str, ...]:
        return (*self.needs, *self.options)

    def describe(self, fields: dict[str, object]) -> str:
        return self.label.format(**{**self.options, **fields})

    def start(self, robot: Robot, arm: str, fields: dict[str, object]) -> Motion:
        values = {**self.options, **fields}
        return getattr(robot, self.method)(*(values[name] for name in self.fields), arm)


VERBS = {
    "pick": Verb("pick", ("object",), "pick {object}"),
    "place": Verb("place", ("object", "into"), "place {object} into {into}"),
    "pour": Verb("pour", ("object", "into"), "pour {object} into {into}"),
    "stir": Verb("stir", ("target",), "stir {target} x{times}", {"times": 1}),
    "move": Verb("move_to", ("pose",), "move to {pose}"),
}

#: Every field any verb takes (besides ``do`` and ``arm``).
VERB_FIELDS = tuple(dict.fromkeys(name for verb in VERBS.values() for name in verb.fields))
