"""Where the files that ship with cookbot are: the PR2 model (``sim/``), the shipped model and
recognizers (``weights/``) and the example recipes (``recipes/``).

A checkout, or an editable install, has them at the top of the source tree; a wheel carries them
as package data in ``cookbot/_shipped/`` (``setup.py`` maps them there). Both are found the same way.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def shipped(folder: str) -> Path:
    """The shipped folder ``sim``, ``weights`` or ``recipes``: inside the installed package if it is
    there (a wheel), else at the top of the source tree."""
    installed = _PACKAGE / "_shipped" / folder
    return installed if installed.is_dir() else _PACKAGE.parent / folder
