"""Loading recipes: safe YAML, every error found at once, each as ``file:line:column: message``.

The YAML is read by `cookbot.yamlsource` (safe, with positions), then
checked step by step and as a whole: unknown step kinds, bad fields and
numbers out of range (`cookbot.limits`), recognizers that are missing,
unreadable, without the recipe's ``encoder:`` or calibrated with another
encoder, and a burner or arm used by two parallel branches at once.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from pydantic import ValidationError

from cookbot.errors import CookbotError
from cookbot.recipe.schema import (
    STEP_KINDS, ParallelStep, Recipe, RobotStep, SequenceStep, Step, StoveStep, WaitUntilStep,
)
from cookbot.yamlsource import Document, Location, SourceErrors, nearest, pydantic_problems, read_document

if TYPE_CHECKING:
    from cookbot.hal import Vocabulary
    from cookbot.perception.recognizer import RecognizerSpec


@dataclass
class LoadedRecipe:
    """A valid recipe, with its recognizer files read (once: a run builds its watchers from these) and
    where each step was written."""

    path: Path
    recipe: Recipe
    recognizers: dict[str, RecognizerSpec]
    positions: dict[Location, tuple[int, int]] = field(repr=False)

    def line_of(self, location: Location) -> int:
        return nearest(self.positions, location)[0]


def _steps(document: Document, items: object, location: Location) -> list[Step]:
    if not isinstance(items, list) or not items:
        document.problem(location, "expected a non-empty list of steps")
        return []
    steps = []
    for index, item in enumerate(items):
        step = _step(document, item, location + (index,))
        if step is not None:
            steps.append(step)
    return steps


def _step(document: Document, item: object, location: Location) -> Step | None:
    if not isinstance(item, dict) or len(item) != 1:
        document.problem(location, "a step is a mapping with one key, its kind: "
                                   f"{', '.join(STEP_KINDS)} (e.g. 'wait: 3min')")
        return None
    (kind, body), = item.items()
    if kind not in STEP_KINDS:
        document.problem(location + (kind,), f"unknown step kind '{kind}' (expected one of: {', '.join(STEP_KINDS)})")
        return None
    if kind == "sequence":
        children = _steps(document, body, location + (kind,))
        return SequenceStep.model_construct(sequence=children) if children else None
    if kind == "parallel":
        if not isinstance(body, list) or len(body) < 2:
            document.problem(location + (kind,), "parallel takes a list of at least two branches, each a list of steps")
            return None
        branches = [_steps(document, branch, location + (kind, i)) for i, branch in enumerate(body)]
        return ParallelStep.model_construct(parallel=branches) if all(branches) else None
    try:
        return STEP_KINDS[kind].model_validate(item)
    except ValidationError as err:
        pydantic_problems(document, location, err)
        return None


def walk_steps(steps: list[Step], location: Location):
    """Every step with its location, depth first."""
    for index, step in enumerate(steps):
        here = location + (index,)
        yield step, here
        if isinstance(step, SequenceStep):
            yield from walk_steps(step.sequence, here + ("sequence",))
        elif isinstance(step, ParallelStep):
            for branch_index, branch in enumerate(step.parallel):
                yield from walk_steps(branch, here + ("parallel", branch_index))


def resources(step: Step) -> set[str]:
    """The burners, arms and camera a leaf step holds while it runs (``burner:all`` stands for every
    burner): a `wait_until` reads the one head camera, whose frames two of them cannot share."""
    if isinstance(step, StoveStep):
        return {f"burner:{step.stove.burner}"}
    if isinstance(step, RobotStep):
        return {f"arm:{step.robot.arm}"}
    if isinstance(step, WaitUntilStep):
        return {"camera:head"}
    return set()


#: The robot fields that name an object, and the one that names a pose, in a backend's `Vocabulary`.
_OBJECT_FIELDS = ("object", "into", "target")


def _check_names(document: Document, step: Step, location: Location, vocabulary: Vocabulary, backend: str) -> None:
    """Refuse a burner, object or pose the backend does not have, at validate time rather than when reached."""
    named: list[tuple[Location, str, str, tuple[str, ...]]] = []
    if isinstance(step, StoveStep) and step.stove.burner != "all":
        named.append((("stove", "burner"), "burner", step.stove.burner, vocabulary.burners))
    if isinstance(step, RobotStep):
        for field in _OBJECT_FIELDS:
            if getattr(step.robot, field) is not None:
                named.append((("robot", field), "object", getattr(step.robot, field), vocabulary.objects))
        if step.robot.pose is not None:
            named.append((("robot", "pose"), "pose", step.robot.pose, vocabulary.poses))
    for where, kind, name, known in named:
        if name not in known:
            document.problem(location + where, f"the {backend} backend has no {kind} '{name}' "
                                               f"(known: {', '.join(known)})")


def _conflict(a: str, b: str) -> bool:
    return a == b or (a.startswith("burner:") and b.startswith("burner:") and "burner:all" in (a, b))


def _check_parallel(document: Document, step: ParallelStep, location: Location) -> None:
    held: dict[str, int] = {}  # resource -> the first branch using it
    for branch_index, branch in enumerate(step.parallel):
        for child, child_location in walk_steps(branch, location + ("parallel", branch_index)):
            if isinstance(child, (SequenceStep, ParallelStep)):
                continue
            for resource in resources(child):
                other = next((b for r, b in held.items() if b != branch_index and _conflict(r, resource)), None)
                if other is not None:
                    kind, name = resource.split(":")
                    document.problem(child_location, f"{kind} '{name}' is also used by branch {other + 1} of this "
                                                     f"parallel block; parallel branches may not share "
                                                     f"{'an' if kind == 'arm' else 'a'} {kind}")
                held.setdefault(resource, branch_index)


def _check_recognizers(document: Document, recipe: Recipe, base: Path) -> dict[str, RecognizerSpec]:
    from cookbot.perception.encoders import encoder_id
    from cookbot.perception.recognizer import load_recognizer

    expected = None
    if recipe.recognizers and not recipe.encoder:
        document.problem(("recognizers",), "recognizers need the encoder they were calibrated with: name it with "
                                           "'encoder:' (e.g. encoder: openclip:cookbot-sim)")
    if recipe.encoder:
        try:
            expected = encoder_id(recipe.encoder, base)
        except CookbotError as err:
            document.problem(("encoder",), str(err))
    specs: dict[str, RecognizerSpec] = {}
    for name, relative in recipe.recognizers.items():
        file = (base / relative).resolve()
        try:
            spec = load_recognizer(file)
        except CookbotError as err:  # one line, or a `SourceErrors` line per problem in the recognizer file
            for line in str(err).splitlines():
                document.problem(("recognizers", name), f"recognizer '{name}': {line}")
            continue
        if expected and spec.encoder and spec.encoder != expected:
            document.problem(("recognizers", name), f"recognizer '{name}' was calibrated with encoder "
                                                    f"'{spec.encoder}', but this recipe uses '{expected}'")
        specs[name] = spec
    return specs


def load_recipe(path: str | Path, vocabulary: Vocabulary | None = None, backend: str = "") -> LoadedRecipe:
    """Read and check a recipe; raise `SourceErrors` listing every problem found. With the
    ``vocabulary`` of a ``backend``, its burner, object and pose names are checked too."""
    path = Path(path)
    document = read_document(path, "recipe")
    data = document.data
    if not isinstance(data, dict):
        document.problem((), "a recipe is a mapping with 'name', 'recognizers' and 'steps'")
        raise SourceErrors(document.problems)
    header = {key: value for key, value in data.items() if key != "steps"}
    steps = _steps(document, data.get("steps"), ("steps",))
    try:
        recipe = Recipe.model_validate({**header, "steps": [{"wait": 0}]})
        recipe = recipe.model_copy(update={"steps": steps})
    except ValidationError as err:
        pydantic_problems(document, (), err)
        raise SourceErrors(document.problems) from None
    specs = _check_recognizers(document, recipe, path.parent)
    for step, location in walk_steps(steps, ("steps",)):
        if isinstance(step, WaitUntilStep) and step.wait_until.recognizer not in recipe.recognizers:
            document.problem(location + ("wait_until", "recognizer"),
                             f"unknown recognizer '{step.wait_until.recognizer}' (declare it under 'recognizers')")
        if isinstance(step, ParallelStep):
            _check_parallel(document, step, location)
        if vocabulary is not None:
            _check_names(document, step, location, vocabulary, backend)
    if document.problems:
        raise SourceErrors(document.problems)
    return LoadedRecipe(path, recipe, specs, document.positions)
