"""Loading recipes: safe YAML, every error found at once, each as ``file:line:column: message``.

YAML is composed into nodes (never constructed into objects: a tag such as
``!!python/object`` is an error, not code), turned into plain data while
remembering where each key and item stood, then checked step by step and
as a whole: unknown step kinds, bad fields and durations, recognizers that
are missing, unreadable or calibrated with another encoder, and a burner or
arm used by two parallel branches at once.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydantic import ValidationError

from cookbot.errors import CookbotError
from cookbot.recipe.schema import (
    STEP_KINDS, ParallelStep, Recipe, RobotStep, SequenceStep, Step, StoveStep, WaitUntilStep,
)

Location = tuple  # a path of keys and indices into the document


class _Loader(yaml.SafeLoader):
    """Safe YAML with YAML 1.2 booleans: only true/false, so ``power: off`` stays the word "off"."""


_Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag != "tag:yaml.org,2002:bool"]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_Loader.add_implicit_resolver("tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                              list("tTfF"))


@dataclass(frozen=True)
class Problem:
    file: Path
    line: int
    column: int
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}: {self.message}"


class RecipeErrors(CookbotError):
    """All the problems found in one recipe, one per line."""

    def __init__(self, problems: list[Problem]):
        self.problems = sorted(problems, key=lambda p: (p.line, p.column))
        super().__init__("\n".join(map(str, self.problems)))


@dataclass
class LoadedRecipe:
    """A valid recipe, with its recognizer files resolved and where each step was written."""

    path: Path
    recipe: Recipe
    recognizer_files: dict[str, Path]
    positions: dict[Location, tuple[int, int]] = field(repr=False)

    def line_of(self, location: Location) -> int:
        return _nearest(self.positions, location)[0]


_PLAIN_TAGS = ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq")


class _Document:
    """Plain data from YAML nodes, with the 1-based line and column of every key and item."""

    def __init__(self, file: Path, text: str):
        self.file = file
        self.positions: dict[Location, tuple[int, int]] = {}
        self.problems: list[Problem] = []
        loader = _Loader(text)
        try:
            node = loader.get_single_node()
            self.data = None if node is None else self._convert(loader, node, ())
        except yaml.MarkedYAMLError as err:
            mark = err.problem_mark or err.context_mark
            self.data = None
            self.problems.append(Problem(file, mark.line + 1 if mark else 1, mark.column + 1 if mark else 1,
                                         f"not valid YAML: {err.problem or err.context}"))
        finally:
            loader.dispose()

    def _mark(self, location: Location, node: yaml.Node) -> None:
        self.positions[location] = (node.start_mark.line + 1, node.start_mark.column + 1)

    def _convert(self, loader: _Loader, node: yaml.Node, location: Location):
        self._mark(location, node)
        if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)) and node.tag not in _PLAIN_TAGS:
            raise yaml.constructor.ConstructorError(None, None, f"tag '{node.tag}' is not allowed in a recipe",
                                                    node.start_mark)
        if isinstance(node, yaml.MappingNode):
            result = {}
            for key_node, value_node in node.value:
                key = loader.construct_object(key_node, deep=True)
                if not isinstance(key, (str, int, float, bool)):
                    raise yaml.constructor.ConstructorError(None, None, "a key must be a plain value",
                                                            key_node.start_mark)
                result[key] = self._convert(loader, value_node, location + (key,))
                self._mark(location + (key,), key_node)
            return result
        if isinstance(node, yaml.SequenceNode):
            return [self._convert(loader, item, location + (i,)) for i, item in enumerate(node.value)]
        return loader.construct_object(node, deep=True)

    def problem(self, location: Location, message: str) -> None:
        line, column = _nearest(self.positions, location)
        self.problems.append(Problem(self.file, line, column, message))


def _nearest(positions: dict[Location, tuple[int, int]], location: Location) -> tuple[int, int]:
    while location not in positions and location:
        location = location[:-1]
    return positions.get(location, (1, 1))


def _pydantic_problems(document: _Document, location: Location, err: ValidationError) -> None:
    for error in err.errors():
        message = error["msg"].removeprefix("Value error, ")
        where = location + tuple(error["loc"])
        field_name = ".".join(str(part) for part in error["loc"])
        if error["type"] == "extra_forbidden":
            message = f"unknown field '{error['loc'][-1]}'"
        elif field_name:
            got = error.get("input")
            shown = f" (got {got!r})" if isinstance(got, (str, int, float, bool)) and error["type"] != "missing" \
                and f"'{got}'" not in message else ""
            message = f"{field_name}: {message}{shown}"
        document.problem(where, message)


def _steps(document: _Document, items: object, location: Location) -> list[Step]:
    if not isinstance(items, list) or not items:
        document.problem(location, "expected a non-empty list of steps")
        return []
    steps = []
    for index, item in enumerate(items):
        step = _step(document, item, location + (index,))
        if step is not None:
            steps.append(step)
    return steps


def _step(document: _Document, item: object, location: Location) -> Step | None:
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
        _pydantic_problems(document, location, err)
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
    """The burners and arms a step holds while it runs (``burner:all`` stands for every burner)."""
    if isinstance(step, StoveStep):
        return {f"burner:{step.stove.burner}"}
    if isinstance(step, RobotStep):
        return {f"arm:{step.robot.arm}"}
    if isinstance(step, SequenceStep):
        return set().union(*(resources(s) for s in step.sequence))
    if isinstance(step, ParallelStep):
        return set().union(*(resources(s) for branch in step.parallel for s in branch))
    return set()


def _conflict(a: str, b: str) -> bool:
    return a == b or (a.startswith("burner:") and b.startswith("burner:") and "burner:all" in (a, b))


def _check_parallel(document: _Document, step: ParallelStep, location: Location) -> None:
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


def _check_recognizers(document: _Document, recipe: Recipe, base: Path) -> dict[str, Path]:
    from cookbot.perception.encoders import encoder_id
    from cookbot.perception.recognizer import load_recognizer

    expected = None
    if recipe.encoder:
        try:
            expected = encoder_id(recipe.encoder, base)
        except CookbotError as err:
            document.problem(("encoder",), str(err))
    files: dict[str, Path] = {}
    for name, relative in recipe.recognizers.items():
        file = (base / relative).resolve()
        try:
            spec = load_recognizer(file)
        except CookbotError as err:
            document.problem(("recognizers", name), f"recognizer '{name}': {err}")
            continue
        if expected and spec.encoder and spec.encoder != expected:
            document.problem(("recognizers", name), f"recognizer '{name}' was calibrated with encoder "
                                                    f"'{spec.encoder}', but this recipe uses '{expected}'")
        files[name] = file
    return files


def load_recipe(path: str | Path) -> LoadedRecipe:
    """Read and check a recipe; raise `RecipeErrors` listing every problem found."""
    path = Path(path)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise CookbotError(f"{path}: cannot read the recipe ({getattr(err, 'strerror', None) or err})") from None
    document = _Document(path, text)
    data = document.data
    if document.problems:
        raise RecipeErrors(document.problems)
    if not isinstance(data, dict):
        document.problem((), "a recipe is a mapping with 'name', 'recognizers' and 'steps'")
        raise RecipeErrors(document.problems)
    header = {key: value for key, value in data.items() if key != "steps"}
    steps = _steps(document, data.get("steps"), ("steps",))
    try:
        recipe = Recipe.model_validate({**header, "steps": [{"wait": 0}]})
        recipe = recipe.model_copy(update={"steps": steps})
    except ValidationError as err:
        _pydantic_problems(document, (), err)
        raise RecipeErrors(document.problems) from None
    files = _check_recognizers(document, recipe, path.parent)
    for step, location in walk_steps(steps, ("steps",)):
        if isinstance(step, WaitUntilStep) and step.wait_until.recognizer not in recipe.recognizers:
            document.problem(location + ("wait_until", "recognizer"),
                             f"unknown recognizer '{step.wait_until.recognizer}' (declare it under 'recognizers')")
        if isinstance(step, ParallelStep):
            _check_parallel(document, step, location)
    if document.problems:
        raise RecipeErrors(document.problems)
    return LoadedRecipe(path, recipe, files, document.positions)
