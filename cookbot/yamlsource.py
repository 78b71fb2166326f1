"""YAML read safely, with where every key and item stood: errors as ``file:line:column: message``.

Recipes and robot configs are both checked this way: composed into nodes
(never constructed into objects, so a tag such as ``!!python/object`` is an
error, not code), with YAML 1.2 booleans (``power: off`` stays the word),
and every problem collected rather than only the first.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import yaml
from pydantic import ValidationError

from cookbot.errors import CookbotError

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


class SourceErrors(CookbotError):
    """All the problems found in one file, one per line."""

    def __init__(self, problems: list[Problem]):
        self.problems = sorted(problems, key=lambda p: (p.line, p.column))
        super().__init__("\n".join(map(str, self.problems)))


_PLAIN_TAGS = ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq")


class Document:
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
        line, column = nearest(self.positions, location)
        self.problems.append(Problem(self.file, line, column, message))


def nearest(positions: dict[Location, tuple[int, int]], location: Location) -> tuple[int, int]:
    while location not in positions and location:
        location = location[:-1]
    return positions.get(location, (1, 1))


def pydantic_problems(document: Document, location: Location, err: ValidationError) -> None:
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


