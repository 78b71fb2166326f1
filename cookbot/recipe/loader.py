"""Loading recipes: safe YAML, every error found at once, each as ``file:line:column: message``.

The YAML is read by `cookbot.yamlsource` (safe, with positions), its
``$name`` values replaced by the recipe's parameters (with ``--set``
overrides), then checked step by step and as a whole: unknown step kinds,
bad fields and numbers out of range (`cookbot.limits`), unknown parameters,
recognizers that are missing, unreadable, without the recipe's ``encoder:``
or calibrated with another encoder, and a burner, arm, the camera or the
operator used by two parallel branches at once.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from pydantic import ValidationError

from cookbot.errors import CookbotError
from cookbot.recipe.schema import (
    STEP_KINDS, ConfirmStep, ParallelStep, Param, Recipe, RepeatStep, RetryStep, RobotStep, SequenceStep, Step, StepBase,
    PARAM_NAME, PARAM_REFERENCE, StoveStep, WaitUntilStep, param_value,
)
from cookbot.yamlsource import Document, Location, SourceErrors, cut, nearest, pydantic_problems, read_document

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
    positions: dict[Location, tuple[int, int]]
    #: Each parameter's value for this run: its default, or what ``--set`` gave.
    params: dict[str, str | int | float] = field(default_factory=dict)

    def line_of(self, location: Location) -> int:
        return nearest(self.positions, location)[0]


#: What a reference to a parameter whose declaration is wrong reads as: the step holding it is not checked
#: further, its parameter's problem being reported already.
_BROKEN = object()


def _holds_broken(value: object) -> bool:
    if isinstance(value, dict):
        return any(_holds_broken(item) for item in value.values())
    if isinstance(value, list):
        return any(_holds_broken(item) for item in value)
    return value is _BROKEN


#: Steps standing in for a list read on its own, so that the model around it can be checked.
_PLACEHOLDER = [{"wait": 0}]
#: The keys a step may hold besides its kind.
_BESIDE_KIND = ("on_failure",)


def _steps(document: Document, items: object, location: Location) -> list[Step | None]:
    """The steps of a list, each checked; a step with problems stays in it as None, a hole that keeps every
    later step at its index, so that the checks that follow place their problems on its lines. Only a recipe
    without problems is returned, so no hole leaves the loader."""
    if not isinstance(items, list) or not items:
        document.problem(location, "expected a non-empty list of steps")
        return []
    return [_step(document, item, location + (index,)) for index, item in enumerate(items)]


def _with_steps(document: Document, model: type[StepBase], key: str, body: object, location: Location):
    """``{key: body}`` as ``model``, the ``steps`` list inside ``body`` read step by step so that each keeps its
    own position; None (with the problems noted) if anything is wrong."""
    steps = None
    if isinstance(body, dict) and "steps" in body:
        steps = _steps(document, body["steps"], location + (key, "steps"))
        body = {**body, "steps": _PLACEHOLDER}
    if _holds_broken(body):
        return None
    try:
        value = model.model_validate({key: body})
    except ValidationError as err:
        pydantic_problems(document, location, err)
        return None
    if not steps:  # their problems are noted
        return None
    inner = getattr(value, key)
    return value.model_copy(update={key: inner.model_copy(update={"steps": steps})})


def _alias(document: Document, written: Location, read: Location) -> None:
    """Know every position under ``written`` under ``read`` too: a short form, read as its long form, keeps
    the lines it was written on."""
    for where, position in list(document.positions.items()):
        if where[:len(written)] == written:
            document.positions[read + where[len(written):]] = position


def _step(document: Document, item: object, location: Location) -> Step | None:
    kinds = [key for key in item if key not in _BESIDE_KIND] if isinstance(item, dict) else []
    if len(kinds) != 1:
        document.problem(location, "a step is a mapping with one key, its kind: "
                                   f"{', '.join(STEP_KINDS)} (e.g. 'wait: 3min'), and optionally 'on_failure'")
        return None
    kind, = kinds
    body = item[kind]
    if kind not in STEP_KINDS:
        document.problem(location + (kind,), f"unknown step kind '{kind}' (expected one of: {', '.join(STEP_KINDS)})")
        return None
    failure = None
    if "on_failure" in item:
        recovery = item["on_failure"]
        if isinstance(recovery, list):  # the short form: its steps alone
            _alias(document, location + ("on_failure",), location + ("on_failure", "steps"))
            recovery = {"steps": recovery}
        failure = _with_steps(document, StepBase, "on_failure", recovery, location)
        if failure is None:
            return None
    step = _kind(document, kind, body, location)
    if step is None or failure is None:
        return step
    return step.model_copy(update={"on_failure": failure.on_failure})


def _kind(document: Document, kind: str, body: object, location: Location) -> Step | None:
    """The step of ``kind`` written ``body``, without what it holds beside its kind."""
    if kind == "sequence":
        children = _steps(document, body, location + (kind,))
        return SequenceStep.model_construct(sequence=children) if children else None
    if kind == "parallel":
        if not isinstance(body, list) or len(body) < 2:
            document.problem(location + (kind,), "parallel takes a list of at least two branches, each a list of steps")
            return None
        branches = [_steps(document, branch, location + (kind, i)) for i, branch in enumerate(body)]
        return ParallelStep.model_construct(parallel=branches) if all(branches) else None
    if kind in ("repeat", "retry"):
        return _with_steps(document, STEP_KINDS[kind], kind, body, location)
    if _holds_broken(body):
        return None
    try:
        return STEP_KINDS[kind].model_validate({kind: body})
    except ValidationError as err:
        pydantic_problems(document, location, err)
        return None


def nested(step: Step) -> list[tuple[Location, list[Step]]]:
    """The lists of steps ``step`` holds, each with where it stands inside the step."""
    lists: list[tuple[Location, list[Step]]] = []
    if isinstance(step, SequenceStep):
        lists.append((("sequence",), step.sequence))
    elif isinstance(step, ParallelStep):
        lists += [(("parallel", index), branch) for index, branch in enumerate(step.parallel)]
    elif isinstance(step, RepeatStep):
        lists.append((("repeat", "steps"), step.repeat.steps))
    elif isinstance(step, RetryStep):
        lists.append((("retry", "steps"), step.retry.steps))
    if step.on_failure is not None:
        lists.append((("on_failure", "steps"), step.on_failure.steps))
    return lists


def walk_steps(steps: list[Step | None], location: Location):
    """Every step with its location, depth first (past `_steps`' holes)."""
    for index, step in enumerate(steps):
        if step is None:
            continue
        here = location + (index,)
        yield step, here
        for where, children in nested(step):
            yield from walk_steps(children, here + where)


def resources(step: Step) -> set[str]:
    """The burners, arms, camera and operator a step holds while it runs itself, not through the steps it
    holds (``burner:all`` stands for every burner): a `wait_until`, or a `repeat` until a recognizer, reads the
    one head camera, whose frames two of them cannot share; one person answers one question at a time."""
    if isinstance(step, StoveStep):
        return {f"burner:{step.stove.burner}"}
    if isinstance(step, RobotStep):
        return {f"arm:{step.robot.arm}"}
    if isinstance(step, WaitUntilStep) or isinstance(step, RepeatStep) and step.repeat.until is not None:
        return {"camera:head"}
    if isinstance(step, ConfirmStep):
        return {"operator:person"}
    return set()


#: The robot fields that name an object, and the one that names a pose, in a backend's `Vocabulary`.
_OBJECT_FIELDS = ("object", "into", "target")


def _check_arm(document: Document, step: RobotStep, location: Location, vocabulary: Vocabulary,
               backend: str) -> None:
    """Refuse a step on an arm the robot lacks, in a pose it has for the other arm only, or at an object it
    cannot reach without inverse kinematics: each would fail only when the step is reached."""
    command, arms = step.robot, vocabulary.arm_poses
    if arms is not None and command.arm not in arms:
        document.problem(location + ("robot", "arm"), f"the {backend} backend has no {command.arm} arm "
                                                      f"(known: {', '.join(arms)})")
    elif any(getattr(command, name) is not None for name in _OBJECT_FIELDS) and not vocabulary.cartesian:
        document.problem(location + ("robot", "do"), f"the {backend} backend cannot {command.do} without inverse "
                                                     f"kinematics: its robot config names no ik_service")
    elif arms is not None and command.pose in vocabulary.poses and command.pose not in arms[command.arm]:
        known = f"known for it: {', '.join(arms[command.arm])}" if arms[command.arm] else "it has none"
        document.problem(location + ("robot", "pose"), f"the {backend} backend has no pose '{command.pose}' for "
                                                       f"the {command.arm} arm ({known})")


def _check_names(document: Document, step: Step, location: Location, vocabulary: Vocabulary, backend: str,
                 kitchen: Sequence[str], specs: dict[str, RecognizerSpec]) -> None:
    """Refuse a burner, object or pose the backend does not have, a step its arms cannot do (`_check_arm`), or
    an object the ``kitchen`` it sets out (the recipe's ``needs:``, or the backend's own) lacks, at validate
    time rather than when reached."""
    named: list[tuple[Location, str, str, tuple[str, ...]]] = []
    if isinstance(step, StoveStep) and step.stove.burner != "all":
        named.append((("stove", "burner"), "burner", step.stove.burner, vocabulary.burners))
    if isinstance(step, RobotStep):
        for name in _OBJECT_FIELDS:
            if getattr(step.robot, name) is not None:
                named.append((("robot", name), "object", getattr(step.robot, name), vocabulary.objects))
        if step.robot.pose is not None:
            named.append((("robot", "pose"), "pose", step.robot.pose, vocabulary.poses))
        _check_arm(document, step, location, vocabulary, backend)
    sights = (*vocabulary.objects, *vocabulary.sights)
    for where, recognizer in _watched(step):
        watch = step.wait_until if isinstance(step, WaitUntilStep) else step.repeat
        spec = specs.get(recognizer)
        if watch.look_at is not None:
            named.append(((where[0], "look_at"), "look_at object", watch.look_at, sights))
        elif spec is not None and spec.look_at is not None:  # the recognizer file's own
            named.append((where, "look_at object", spec.look_at, sights))
    for where, kind, name, known in named:
        item = vocabulary.set_out_by.get(name)
        if name not in known:
            document.problem(location + where, f"the {backend} backend has no {kind} '{name}' "
                                               f"(known: {', '.join(known)})")
        elif item is not None and item not in kitchen:
            document.problem(location + where, f"'{name}' is not in this recipe's kitchen: add '{item}' to "
                                               f"its needs")


def _check_parallel(document: Document, step: ParallelStep, location: Location) -> None:
    """Refuse a burner (or all of them), arm, camera or operator that two branches of a parallel block hold.
    Each resource is looked up where it was first held, so a block of thousands of branches checks in linear
    time (comparing it with every one held before took 121 s for 20,000)."""
    held: dict[str, int] = {}  # resource -> the first branch using it
    with_burners: dict[int, None] = {}  # the branches holding any burner, in order: what 'burner:all' meets
    for branch_index, branch in enumerate(step.parallel):
        for child, child_location in walk_steps(branch, location + ("parallel", branch_index)):
            for resource in resources(child):
                meets = [held.get(resource)]
                if resource == "burner:all":
                    meets.append(next((b for b in with_burners if b != branch_index), None))
                elif resource.startswith("burner:"):
                    meets.append(held.get("burner:all"))
                others = [b for b in meets if b is not None and b != branch_index]
                if others:
                    kind, name = resource.split(":")
                    document.problem(child_location, f"{kind} '{name}' is also used by branch {min(others) + 1} of "
                                                     f"this parallel block; parallel branches may not share "
                                                     f"{'an' if kind in ('arm', 'operator') else 'a'} {kind}")
                held.setdefault(resource, branch_index)
                if resource.startswith("burner:"):
                    with_burners.setdefault(branch_index)


def _check_repeat(document: Document, step: RepeatStep, location: Location) -> None:
    """A repeat until a recognizer holds the camera for all its passes: no step inside may read it too."""
    if step.repeat.until is None:
        return
    for child, child_location in walk_steps(step.repeat.steps, location + ("repeat", "steps")):
        if "camera:head" in resources(child):
            document.problem(child_location, f"this repeat watches '{step.repeat.until}' with the head camera for "
                                             f"all its passes; a step inside it may not read the camera too")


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
        file = base / relative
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


def _watched(step: Step) -> list[tuple[Location, str]]:
    """The recognizer a step watches, with where it is named."""
    if isinstance(step, WaitUntilStep):
        return [(("wait_until", "recognizer"), step.wait_until.recognizer)]
    if isinstance(step, RepeatStep) and step.repeat.until is not None:
        return [(("repeat", "until"), step.repeat.until)]
    return []


def _params(document: Document, declared: object,
            overrides: dict[str, str]) -> tuple[dict[str, Param], dict[str, object], dict[str, str]]:
    """The parameters declared, each one's value and where that value comes from (for messages): its
    default, or its ``--set`` override read as its type; `_BROKEN` for one whose declaration is wrong."""
    if declared is None:  # 'params:' with nothing under it
        declared = {}
    if not isinstance(declared, dict):
        document.problem(("params",), "params: a mapping of each parameter's name to its type and default (e.g. "
                                      "blanch: {type: duration, default: 3min})")
        declared = {}
    for name in [name for name in declared if not re.fullmatch(PARAM_NAME, str(name))]:
        document.problem(("params", name), f"params: '{name}' cannot be a parameter's name (a letter or _, then "
                                           f"letters, digits or _)")
        declared = {key: value for key, value in declared.items() if key != name}
    values: dict[str, object] = dict.fromkeys(declared, _BROKEN)
    params: dict[str, Param] = {}
    for name, declaration in declared.items():  # each alone, by the model that declares it: one wrong
        try:  # declaration leaves the others, and the steps that use them, checked
            params |= Recipe.model_validate({"name": "-", "steps": _PLACEHOLDER, "params": {name: declaration}}).params
        except ValidationError as err:
            pydantic_problems(document, (), err)
    values.update({name: param.value for name, param in params.items()})
    origins = {name: f", whose default is {param.default!r}" for name, param in params.items()}
    for name, text in overrides.items():
        where, given = ("params", name) if name in declared else ("params",), f"--set {name}={cut(text)}"
        if name not in declared:
            known = ", ".join(declared) or "it declares none"
            document.problem(where, f"{given}: this recipe has no parameter '{name}' ({known})")
        elif name in params:
            try:
                values[name] = param_value(params[name].type, text)
                origins[name] = f" from {given}"
            except ValueError as err:
                document.problem(where, f"{given}: {err}")
    return params, values, origins


def _looks_like_a_reference(value: object) -> bool:
    """Whether ``value`` is meant as a ``$name``: one word starting with ``$`` (``${burner}`` and ``" $pose"`` too,
    which would otherwise be taken as written; a confirm's ``$5 tip?``, of several words, is text)."""
    return isinstance(value, str) and value.strip().startswith("$") and len(value.split()) == 1


def _only_in_steps(document: Document, data: object, location: Location) -> None:
    """Refuse a ``$name`` outside the steps (a recipe's name, needs, recognizers): only steps are substituted,
    so it would be taken as written and ``--set`` would change nothing."""
    if isinstance(data, dict):
        for key, value in data.items():
            if _looks_like_a_reference(key):
                document.problem(location + (key,), f"'{key}': parameters are used in steps only")
            _only_in_steps(document, value, location + (key,))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            _only_in_steps(document, value, location + (index,))
    elif _looks_like_a_reference(data):
        document.problem(location, f"'{data}': parameters are used in steps only")


def _substituted(document: Document, data: object, values: dict[str, object], origins: dict[str, str],
                 location: Location) -> object:
    """``data`` with every ``$name`` value replaced by parameter ``name``'s; an unknown name is a problem. A
    message about a replaced value shows the reference, the value and where the value comes from."""
    if isinstance(data, dict):
        return {key: _substituted(document, value, values, origins, location + (key,)) for key, value in data.items()}
    if isinstance(data, list):
        return [_substituted(document, value, values, origins, location + (index,))
                for index, value in enumerate(data)]
    if not _looks_like_a_reference(data):
        return data
    if not re.fullmatch(PARAM_REFERENCE, data):
        document.problem(location, f"'{data}' is no parameter reference: write $name, its name a letter or _, then "
                                   f"letters, digits or _")
        return _BROKEN
    if data[1:] not in values:
        known = f"declared: {', '.join(values)}" if values else "declare it under 'params'"
        document.problem(location, f"unknown parameter '{data}' ({known})")
        return _BROKEN  # its step is not checked further: 'bad duration $blanch' would say the same again
    if data[1:] in origins:
        document.shown[location] = data + origins[data[1:]]
    return values[data[1:]]


def load_recipe(path: str | Path, vocabulary: Vocabulary | None = None, backend: str = "",
                params: dict[str, str] | None = None) -> LoadedRecipe:
    """Read and check a recipe; raise `SourceErrors` listing every problem found. ``params`` (name -> text,
    from ``--set``) override the recipe's parameters. With the ``vocabulary`` of a ``backend``, its burner,
    object, pose and kitchen item names are checked too."""
    path = Path(path)
    document = read_document(path, "recipe")
    data = document.data
    if not isinstance(data, dict):
        document.problem((), "a recipe is a mapping with 'name', 'recognizers' and 'steps'")
        raise SourceErrors(document.problems)
    declared, values, origins = _params(document, data.get("params", {}), params or {})
    header = {key: value for key, value in data.items() if key not in ("steps", "params")}
    _only_in_steps(document, header, ())
    steps = _steps(document, _substituted(document, data.get("steps"), values, origins, ("steps",)), ("steps",))
    try:
        recipe = Recipe.model_validate({**header, "steps": _PLACEHOLDER})
        recipe = recipe.model_copy(update={"steps": steps, "params": declared})
    except ValidationError as err:
        pydantic_problems(document, (), err)
        raise SourceErrors(document.problems) from None
    specs = _check_recognizers(document, recipe, path.parent)
    for step, location in walk_steps(steps, ("steps",)):
        for where, name in _watched(step):
            if name not in recipe.recognizers:
                document.problem(location + where, f"unknown recognizer '{name}' (declare it under 'recognizers')")
        if isinstance(step, ParallelStep):
            _check_parallel(document, step, location)
        if isinstance(step, RepeatStep):
            _check_repeat(document, step, location)
        if vocabulary is not None:
            _check_names(document, step, location, vocabulary, backend, recipe.needs or vocabulary.default_items,
                         specs)
    if vocabulary is not None and vocabulary.items:  # a backend that sets out its kitchen (the sim)
        for index, item in enumerate(recipe.needs):
            if item not in vocabulary.items:
                document.problem(("needs", index), f"the {backend} kitchen has no '{item}' to set out "
                                                   f"(it has: {', '.join(vocabulary.items)})")
            elif vocabulary.set_out_in.get(item, item) not in recipe.needs:
                document.problem(("needs", index), f"'{item}' is set out in the {vocabulary.set_out_in[item]}: "
                                                   f"add '{vocabulary.set_out_in[item]}' to the needs")
    if document.problems:
        raise SourceErrors(document.problems)
    return LoadedRecipe(path, recipe, specs, document.positions, {name: values[name] for name in recipe.params})
