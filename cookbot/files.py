"""Reading and writing cookbot's own files: versioned, validated, written atomically."""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from cookbot.errors import CookbotError
from cookbot.yamlsource import Document, SourceErrors, read_document


def pyplot():
    """matplotlib's pyplot for pictures written to files: off-screen (Agg), and every text drawn as written, since
    names come from files (a recipe ``soup_$^$.yaml`` is no formula, and mathtext refused to draw it)."""
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["text.parse_math"] = False
    import matplotlib.pyplot as plt

    return plt


def check_is_file(path: Path, what: str) -> None:
    """Refuse ``path`` where something other than a file is there: opening a pipe waits for a writer for ever
    (numpy's, OpenCV's and SQLite's opens too), and a folder or a broken link would fail later, or be passed over."""
    if path.is_file() or not (path.exists() or path.is_symlink()):
        return  # a file, or nothing at all, which each reader answers in its own way
    kind = "a folder" if path.is_dir() else "a pipe, socket or device" if path.exists() else "a broken link"
    raise CookbotError(f"{path}: not a file ({kind}); {what}")


def check_reachable(path: Path, what: str) -> None:
    """Raise a one-line `CookbotError` unless ``path`` is there: ``no such {what}``, or why it cannot be reached
    (a symlink loop, a folder without permission), which ``Path.exists`` would call missing."""
    try:
        path.stat()
    except FileNotFoundError:
        raise CookbotError(f"{path}: no such {what}") from None
    except OSError as err:
        raise CookbotError(f"{path}: cannot read the {what} ({err.strerror})") from None


def read_versioned_yaml(path: str | Path, what: str, version_field: str, version: int) -> Document:
    """A YAML mapping (read by `read_document`) whose ``version_field`` is ``version``."""
    document = read_document(path, what)
    raw = document.data
    if not isinstance(raw, dict) or version_field not in raw:
        document.problem((), f"not a cookbot {what} file (no '{version_field}' version field)")
    elif raw[version_field] == str(version):
        document.problem((version_field,), f"field '{version_field}': the format version is the number {version}, "
                                           f"not the text '{version}'; write it without quotes")
    elif raw[version_field] != version:
        document.problem((version_field,), f"field '{version_field}': format version {raw[version_field]!r} is "
                                           f"not supported (this cookbot reads version {version})")
    if document.problems:
        raise SourceErrors(document.problems)
    return document


def output_target(path: str | Path) -> Path:
    """The file a write to ``path`` replaces: the one a symbolic link points at (a recipe may name it through the
    link), else ``path`` itself; a link that loops is a one-line `CookbotError`."""
    try:
        return Path(os.path.realpath(path, strict=True))
    except FileNotFoundError:  # a new file, or a link to one not made yet
        return Path(os.path.realpath(path))
    except OSError as err:
        raise CookbotError(f"{path}: cannot write it ({err.strerror})") from None


@contextmanager
def atomic_output(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path`` to write to; it replaces ``path`` only if the block succeeds.

    A failure (a full disk, Ctrl-C) leaves the old file, or none, never a
    half-written one, and removes the temporary file; one that the system
    reports (no space, no permission) is a one-line `CookbotError`. A symbolic link is followed: the file it
    points at is replaced, as a plain write would, not the link (which a recipe may point through).
    """
    path, target = Path(path), output_target(path)
    partial = target.with_name(target.name + ".partial")
    try:
        yield partial
        partial.replace(target)
    except BaseException as err:
        partial.unlink(missing_ok=True)
        if isinstance(err, OSError):
            raise CookbotError(f"{path}: cannot write it ({err.strerror or err})") from None
        raise


def write_atomically(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` through `atomic_output`."""
    with atomic_output(path) as partial:
        partial.write_text(text)
