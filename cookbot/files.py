"""Reading and writing cookbot's own YAML files: versioned, validated, written atomically."""

from __future__ import annotations

from pathlib import Path

import yaml
from pydantic import ValidationError

from cookbot.errors import CookbotError


def read_versioned_yaml(path: str | Path, what: str, version_field: str, version: int) -> dict:
    """A YAML mapping whose ``version_field`` is ``version``; each problem is one `CookbotError`."""
    path = Path(path)
    if not path.is_file():
        raise CookbotError(f"{path}: no such {what} file")
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f":{mark.line + 1}:{mark.column + 1}" if mark else ""
        raise CookbotError(f"{path}{where}: not valid YAML ({getattr(err, 'problem', err)})") from None
    if not isinstance(raw, dict) or version_field not in raw:
        raise CookbotError(f"{path}: not a cookbot {what} file (no '{version_field}' version field)")
    if raw[version_field] != version:
        raise CookbotError(f"{path}: field '{version_field}': format version {raw[version_field]!r} is not "
                           f"supported (this cookbot reads version {version})")
    return raw


def validation_message(err: ValidationError, prefix: str = "") -> str:
    """The first problem pydantic found, as ``field 'a.b': message``."""
    first = err.errors()[0]
    field = ".".join(str(part) for part in (prefix, *first["loc"]) if part != "") or "(top level)"
    return f"field '{field}': {first['msg'].removeprefix('Value error, ')}"


def write_atomically(path: str | Path, text: str) -> None:
    """Write through a temporary file, so a failure never leaves a half-written file behind."""
    path = Path(path)
    partial = path.with_name(path.name + ".partial")
    partial.write_text(text)
    partial.replace(path)
