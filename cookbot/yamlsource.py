"""Every YAML file cookbot reads, read one safe way, with where every key and item stood.

Recipes, recognizer files, prompt sets, robot configs and recordings'
``meta.yaml`` all come through `read_document`. The YAML is composed into
nodes, never constructed into objects, so hostile input is refused cheaply
and with its position (``file:line:column: message``):

- any tag (``!!python/object/apply:os.system``, on keys too): no YAML
  construction beyond plain scalars ever runs;
- anchors and aliases (``&a``, ``*a``): no "billion laughs" expansion, no
  recursive structure;
- nesting deeper than `MAX_DEPTH`, files larger than `MAX_BYTES`, duplicate
  keys (reported at the second one), NUL and other control characters,
  invisible characters (a zero-width space, a right-to-left override), and
  bytes that are not UTF-8.

Scalars are plain: strings, numbers, ``null`` and, as in YAML 1.2, only
``true``/``false`` as booleans (``power: off`` stays the word); dates stay
strings and ``<<`` is an ordinary key. A plain number that YAML 1.1 (PyYAML,
ROS 1) and YAML 1.2 read as different values is refused, saying both readings
and what to write (`_read_apart`): an octal leading zero (``010`` is 8 to
one, 10 to the other), base 60 (``1:30``, 90 or text), ``_`` between
digits, binary and a signed hexadecimal.
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from cookbot.errors import CookbotError
from cookbot.limits import hidden

Location = tuple  # a path of keys and indices into the document
Model = TypeVar("Model", bound=BaseModel)

#: The largest YAML file cookbot reads (1 MiB): its own files are a few kilobytes.
MAX_BYTES = 1 << 20
#: The deepest nesting of mappings, lists and their scalars (a recipe's nested sequences included).
MAX_DEPTH = 64

def _hidden(text: str) -> str | None:
    """The first character of ``text`` no text in a cookbot YAML file may hold (`limits.hidden`, but tab and line
    feed), or None."""
    if text.isascii():
        control = _CONTROL.search(text)
        return control.group() if control else None
    return next((c for c in text if hidden(c) and c not in "\t\n"), None)


#: The ASCII controls but tab and line feed.
_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f]")

_CORE_TAGS = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float", "tag:yaml.org,2002:null")

#: An integer written with a leading zero: octal to YAML 1.1 (text where a digit is 8 or 9), decimal to YAML 1.2.
_LEADING_ZERO = re.compile(r"[-+]?0[0-9]+\Z")


class _Refused(yaml.MarkedYAMLError):
    """Valid YAML that cookbot does not read: a tag, an anchor or alias, a duplicate key, deep nesting, a number
    YAML 1.1 and 1.2 read apart."""

    def __init__(self, problem: str, mark: yaml.Mark):
        super().__init__(problem=problem, problem_mark=mark)


class _Loader(yaml.SafeLoader):
    """Composes nodes only, refusing tags, anchors, aliases and nesting deeper than `MAX_DEPTH`."""

    def __init__(self, text: str):
        super().__init__(text)
        self._depth = 0

    def compose_node(self, parent: yaml.Node | None, index: object) -> yaml.Node:
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent) or event.anchor is not None:
            raise _Refused("anchors and aliases (&name, *name) are not allowed; write the value out", event.start_mark)
        if event.tag is not None:
            tag = event.tag.replace("tag:yaml.org,2002:", "!!")
            raise _Refused(f"tag '{tag}' is not allowed", event.start_mark)
        if self._depth >= MAX_DEPTH:
            raise _Refused(f"nested more than {MAX_DEPTH} levels deep", event.start_mark)
        self._depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


_Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag in _CORE_TAGS]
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


def cut(value: object) -> str:
    """``value`` as text for a message, cut short past 40 characters: a message is one line that a terminal shows."""
    text = str(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _read_apart(text: str, value: object) -> str | None:
    """Why the plain scalar ``text``, ``value`` to YAML 1.1, is refused where YAML 1.2 reads it otherwise; None
    where the two agree.

    The words take YAML 1.2's reading because no field gets another value
    from it (a yes/no field converts ``off`` itself). Numbers are refused
    instead: a robot acts on them, and ``wait: 010`` read either way is a
    wait of 8 s or of 10 s that the file's other readers (PyYAML, a YAML 1.2
    editor) would not agree on; one edit at the line named ends that. Forms
    that only YAML 1.2 reads as numbers (``1e3``, ``0o17``, ``-.5``) stay
    text, as YAML 1.1 reads them, for the field to convert or refuse, and so
    does ``08`` (not octal, so text to YAML 1.1): PyYAML writes it plain, and
    files cookbot wrote so (a recognizer named ``08``) must read back.
    """
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    if number and ":" in text:
        one, two, write = f"{cut(value)} (base 60)", "text", f"{cut(value)}, or quote it for text"
    elif number and "_" in text:
        one, two, write = cut(value), "text", f"{cut(value)}, without the _"
    elif number and _LEADING_ZERO.match(text):
        decimal = int(text)
        one, two = f"{cut(value)} (octal)", cut(decimal)
        write = f"{cut(decimal)}{'' if decimal == value else f' or {cut(value)}'}, without the leading zero"
    elif number and re.match(r"[-+]?0b", text):
        one, two, write = f"{cut(value)} (binary)", "text", cut(value)
    elif number and re.match(r"[-+]0x", text):
        one, two, write = cut(value), "text", cut(value)
    else:
        return None
    return f"'{cut(text)}' is not allowed: YAML 1.1 reads it as {one}, YAML 1.2 as {two}; write {write}"


def _line_column(text: str, index: int) -> tuple[int, int]:
    """1-based line and column of ``text[index]``."""
    return text.count("\n", 0, index) + 1, index - (text.rfind("\n", 0, index) + 1) + 1


class Document:
    """Plain data from YAML nodes, with the 1-based line and column of every key and item."""

    def __init__(self, file: Path, text: str):
        self.file = file
        self.positions: dict[Location, tuple[int, int]] = {}
        self.problems: list[Problem] = []
        #: How messages show a value the file does not write itself: a ``$name`` and where its value comes from.
        self.shown: dict[Location, str] = {}
        self.data = None
        loader = None
        try:
            loader = _Loader(text)
            node = loader.get_single_node()
            self.data = None if node is None else self._convert(loader, node, ())
        except yaml.reader.ReaderError as err:
            line, column = _line_column(text, err.position)
            self.problems.append(Problem(file, line, column, f"character U+{err.character:04X} is not allowed "
                                                             f"(control characters such as NUL cannot appear in YAML)"))
        except yaml.MarkedYAMLError as err:
            mark = err.problem_mark or err.context_mark
            message = err.problem if isinstance(err, _Refused) else f"not valid YAML: {err.problem or err.context}"
            self.problems.append(Problem(file, mark.line + 1 if mark else 1, mark.column + 1 if mark else 1, message))
        finally:
            if loader is not None:
                loader.dispose()

    def _mark(self, location: Location, node: yaml.Node) -> None:
        self.positions[location] = (node.start_mark.line + 1, node.start_mark.column + 1)

    def _convert(self, loader: _Loader, node: yaml.Node, location: Location):
        self._mark(location, node)
        if isinstance(node, yaml.MappingNode):
            result = {}
            for key_node, value_node in node.value:
                if not isinstance(key_node, yaml.ScalarNode):
                    raise _Refused("a key must be a plain value", key_node.start_mark)
                key = self._scalar(loader, key_node)
                if key is None or isinstance(key, bool):  # '~:' or 'true:' for a name; a number may label something
                    raise _Refused(f"a key must be text, not {str(key).lower() if key is not None else 'null'}; write "
                                   f"it in quotes if it is a name ('{key_node.value}')", key_node.start_mark)
                if key in result:
                    first_line = self.positions[location + (key,)][0]
                    raise _Refused(f"duplicate key '{key}' (first at line {first_line})", key_node.start_mark)
                result[key] = self._convert(loader, value_node, location + (key,))
                self._mark(location + (key,), key_node)
            return result
        if isinstance(node, yaml.SequenceNode):
            return [self._convert(loader, item, location + (i,)) for i, item in enumerate(node.value)]
        return self._scalar(loader, node)

    @staticmethod
    def _scalar(loader: _Loader, node: yaml.Node) -> object:
        try:
            value = loader.construct_object(node)
            read_apart = _read_apart(node.value, value) if node.style is None else None
        except ValueError:  # only an integer of more digits than Python will convert
            raise _Refused("a number with thousands of digits", node.start_mark) from None
        if read_apart:
            raise _Refused(read_apart, node.start_mark)
        found = _hidden(value) if isinstance(value, str) else None
        if found:  # a control written as YAML's escapes ("\0", "\e": a path with a NUL cannot be opened), or an
            # invisible character, which YAML allows as it is
            why = ("a control character, written as an escape" if unicodedata.category(found) == "Cc"
                   else "an invisible character, which hides what the text says")
            raise _Refused(f"character U+{ord(found):04X} is not allowed ({why})", node.start_mark)
        return value

    def problem(self, location: Location, message: str) -> None:
        """Note a problem at the line of ``location``; one about a value the file does not write itself (a
        ``$name``) says where that value comes from, unless the message shows it already."""
        line, column = nearest(self.positions, location)
        if location in self.shown and "(got " not in message:
            message += f" (got {self.shown[location]})"
        self.problems.append(Problem(self.file, line, column, message))


def read_document(path: str | Path, what: str) -> Document:
    """Read the YAML file ``path`` (a ``what``: "recipe", "recognizer", ...) safely and within the limits.

    Raises `CookbotError` for a file that cannot be read and `SourceErrors`
    for one that is too large, not UTF-8, or not YAML cookbot accepts; the
    document returned has no problems yet, for its reader to add its own.
    """
    path = Path(path)
    if path.exists() and not path.is_file() and not path.is_dir():  # a pipe's read would wait for a writer
        raise CookbotError(f"{path}: not a file (a pipe, socket or device); the {what} must be a YAML file")
    try:
        with open(path, "rb") as handle:
            data = handle.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise CookbotError(f"{path}: no such {what} file") from None
    except OSError as err:
        raise CookbotError(f"{path}: cannot read the {what} file ({err.strerror})") from None
    if len(data) > MAX_BYTES:
        raise SourceErrors([Problem(path, 1, 1, f"larger than {MAX_BYTES // 1024} KiB, the most a cookbot "
                                                f"YAML file may be")])
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        before = data[:err.start].decode("utf-8")
        line, column = _line_column(before, len(before))
        raise SourceErrors([Problem(path, line, column, f"byte 0x{data[err.start]:02x} is not UTF-8; "
                                                        f"save the file as UTF-8")]) from None
    document = Document(path, text)
    if document.problems:
        raise SourceErrors(document.problems)
    return document


def nearest(positions: dict[Location, tuple[int, int]], location: Location) -> tuple[int, int]:
    while location not in positions and location:
        location = location[:-1]
    return positions.get(location, (1, 1))


def _written(data: object, location: Location) -> object:
    """The value at ``location`` in ``data`` as the file wrote it, or None where there is none."""
    for part in location:
        try:
            data = data[part]  # type: ignore[index]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def pydantic_problems(document: Document, location: Location, err: ValidationError) -> None:
    """Add each of pydantic's errors to ``document`` at the line of the field it names.

    A value out of range is shown as written (``'1000h'``, not the seconds it
    was parsed into), cut short if long.
    """
    for error in err.errors():
        message = error["msg"].removeprefix("Value error, ")
        if error["type"] == "model_type":  # pydantic's names the class ("or instance of StoveCommand")
            message = "Input should be a mapping of its fields"
        where = location + tuple(error["loc"])
        field_name = ".".join(str(part) for part in error["loc"])
        if error["type"] == "extra_forbidden":
            message = f"unknown field '{error['loc'][-1]}'"
        elif field_name:
            got = _written(document.data, where) if where in document.positions else error.get("input")
            shown = str(got).lower() if isinstance(got, bool) else repr(got)  # as YAML writes true and false
            shown = shown if len(shown) <= 40 else shown[:37] + "..."
            if (where not in document.shown  # `Document.problem` says where a $name's value came from
                    and isinstance(got, (str, int, float, bool)) and error["type"] != "missing"
                    and f"'{got}'" not in message):
                message += f" (got {shown})"
            message = f"{field_name}: {message}"
        document.problem(where, message)


def validated(document: Document, model: type[Model]) -> Model:
    """The whole document as ``model``; raise `SourceErrors` naming each bad field's line."""
    try:
        return model.model_validate(document.data)
    except ValidationError as err:
        pydantic_problems(document, (), err)
        raise SourceErrors(document.problems) from None
