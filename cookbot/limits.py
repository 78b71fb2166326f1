"""The ranges of the numbers cookbot reads from files, as field types checked where they enter.

A recipe, recognizer file, prompt set, robot config or recording's
``meta.yaml`` is validated by pydantic models built on `Strict`, which
refuses NaN and infinity in every float field; the types below add each
quantity's range, with the limits named here, so ``validate`` refuses a
value that would hang, overflow or misfire at run time.
"""

from __future__ import annotations

import functools
import unicodedata
from collections.abc import Callable, Sequence
from typing import Annotated, Literal, get_args

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, ValidationInfo, field_validator

#: The longest wait, timeout or averaging window, in seconds (24 h): longer is a typo, not a recipe.
MAX_SECONDS = 24 * 3600.0
#: The highest camera frame rate a recognizer or recording may name.
MAX_FPS = 1000.0
#: The lowest, a frame every 2.8 hours: a rate of 1e-300 collapsed the averaging window to one frame unsaid.
MIN_FPS = 1e-4
#: The most strokes one ``stir`` may take; a robot action cannot be interrupted midway.
MAX_STROKES = 1000
#: The most passes a ``repeat`` may make, and attempts a ``retry``: more is a typo, not a recipe.
MAX_PASSES = 10000
MAX_ATTEMPTS = 100
#: The largest similarity either side of 0, raw or weighted (a recognizer's ``a_min``, ``a_max`` and
#: baseline level): a cosine is at most 1 in size, so this leaves room for unnormalised scores (logits),
#: while numbers near the float limit (similarities times 1e300) overflow the fit's squares.
MAX_SIMILARITY = 1e6


#: Characters that hide what a text says: the controls (an escape sequence would drive the terminal that shows
#: it), the line and paragraph separators, and the invisible format characters that change how a text reads or
#: which text it is: zero-width spaces and joiners of words (``front`` U+200B ``left`` looks like ``frontleft``)
#: and the bidirectional overrides and isolates (U+202E shows a name backwards). Format characters that writing
#: needs are kept: the zero-width joiner and non-joiner of emoji and of Persian or Indic words, the left-to-right
#: and right-to-left marks, the soft hyphen, the tags of flag emoji.
HIDDEN_CATEGORIES = frozenset({"Cc", "Zl", "Zp"})
HIDDEN_FORMATS = frozenset("\u061c\u180e\u200b\u2060\u2061\u2062\u2063\u2064\ufeff"
                           "\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069")


def hidden(character: str) -> bool:
    """Whether ``character`` hides what a text says (`HIDDEN_CATEGORIES`, `HIDDEN_FORMATS`)."""
    return character in HIDDEN_FORMATS or unicodedata.category(character) in HIDDEN_CATEGORIES


#: The longest prompt text or encoder id, in characters: a prompt is a sentence (CLIP reads 77 tokens).
MAX_TEXT = 1000


def _said(text: str) -> str:
    if not text.strip():
        raise ValueError("must say something, not only spaces")
    if hides_characters(text):  # a tab or a line break too: a similarity file could not keep it
        raise ValueError("must be one line of visible characters")
    return text


#: A prompt's text: one line of words (not blank, nothing hidden), at most `MAX_TEXT` characters.
PromptText = Annotated[str, Field(min_length=1, max_length=MAX_TEXT), AfterValidator(_said)]


def hides_characters(text: str) -> bool:
    """Whether ``text`` holds a character that `hidden` says hides what it says: a name or a prompt is one line
    that shows all it says."""
    return any(map(hidden, text))


def printable(text: str) -> str:
    """``text`` as a terminal may show it: each `hidden` character written as its escape (``\\x1b``,
    ``\\u200b``), for a message about a name read from a file that could hold anything (a journal, a bag)."""
    return "".join(ascii(c)[1:-1] if hidden(c) else c for c in text)


class Strict(BaseModel):
    """Unknown fields are errors, values are frozen, no float may be NaN or infinite, and a number is written as
    YAML writes one (`_as_yaml_writes_numbers`)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @field_validator("*", mode="before")
    @classmethod
    def _as_yaml_writes_numbers(cls, value: object, info: ValidationInfo) -> object:
        """Where a number goes, true and false are none, and a quoted one is ASCII digits without ``_``: pydantic
        would read ``times: true`` as one stroke and ``times: "1_0"`` as ten, which YAML does not."""
        kinds = _kinds(cls.model_fields[info.field_name].annotation)
        if not kinds & {int, float} or bool in kinds:
            return value
        if _holds(value, lambda item: isinstance(item, bool)):
            raise ValueError("true and false are neither text nor numbers (quote them for text)" if str in kinds
                             else "true and false are not numbers")
        if str not in kinds and _holds(value, a_number_to_python_only):
            raise ValueError("a number is written in the digits 0 to 9, without '_'")
        return value


def a_number_to_python_only(item: object) -> bool:
    """Whether ``item`` is text that Python reads as a number and YAML does not: ``'1_000'``, Arabic-Indic or
    full-width digits."""
    if not isinstance(item, str) or item.isascii() and "_" not in item:
        return False
    try:
        float(item)
    except ValueError:
        return False
    return True


def _holds(value: object, test: Callable[[object], bool]) -> bool:
    """Whether ``value`` passes ``test``, or holds an item that does in its lists and mappings (a model's own
    fields are checked by that model)."""
    if test(value):
        return True
    items = value.values() if isinstance(value, dict) else value if isinstance(value, (list, tuple)) else ()
    return any(_holds(item, test) for item in items)


@functools.cache
def _kinds(annotation: object) -> frozenset:
    """Every type a field's annotation names, however nested (``Strokes | None``, ``dict[str, list[float]]``),
    and the types of a ``Literal``'s values (``Literal[1, -1]`` takes ints)."""
    kinds = {annotation if isinstance(annotation, type) or get_args(annotation) else type(annotation)}
    return frozenset(kinds.union(*(_kinds(part) for part in get_args(annotation))))


#: A detection threshold on a scaled similarity: 0 < t <= 1.
Probability = Annotated[float, Field(gt=0.0, le=1.0)]
#: A share or a normalised coordinate: 0 <= x <= 1.
Fraction = Annotated[float, Field(ge=0.0, le=1.0)]
#: A span of time in seconds: 0 <= s <= MAX_SECONDS.
Seconds = Annotated[float, Field(ge=0.0, le=MAX_SECONDS)]
#: A similarity, raw or weighted: -MAX_SIMILARITY <= s <= MAX_SIMILARITY.
Similarity = Annotated[float, Field(ge=-MAX_SIMILARITY, le=MAX_SIMILARITY)]
#: Frames per second: MIN_FPS <= fps <= MAX_FPS.
FrameRate = Annotated[float, Field(ge=MIN_FPS, le=MAX_FPS)]
#: Strokes of a stir: 1 to MAX_STROKES.
Strokes = Annotated[int, Field(ge=1, le=MAX_STROKES)]
#: Passes of a repeat: 1 to MAX_PASSES.
Passes = Annotated[int, Field(ge=1, le=MAX_PASSES)]
#: Attempts of a retry, the first included: 1 to MAX_ATTEMPTS.
Attempts = Annotated[int, Field(ge=1, le=MAX_ATTEMPTS)]


def _signed_one(value: object) -> object:
    """A polarity written in quotes ('+1', "-1") as its number, as pydantic reads a quoted whole number
    wherever one goes (a stir's ``times: "3"``)."""
    return int(value) if isinstance(value, str) and value.strip() in ("1", "+1", "-1") else value


#: A prompt's polarity: +1 says the change has happened, -1 that it has not.
Polarity = Annotated[Literal[1, -1], BeforeValidator(_signed_one)]


def check_box(box: Sequence[float]) -> tuple[float, float, float, float]:
    """A crop box (left, top, right, bottom) in normalised coordinates, or ValueError saying why not."""
    if len(box) != 4:
        raise ValueError(f"must be 4 numbers (left, top, right, bottom), got {len(box)}")
    left, top, right, bottom = box
    if not (0 <= left < right <= 1 and 0 <= top < bottom <= 1):
        raise ValueError(f"{list(box)} must satisfy 0 <= left < right <= 1 and 0 <= top < bottom <= 1")
    return left, top, right, bottom


#: A crop box, ordered and inside the image.
Box = Annotated[tuple[float, ...], AfterValidator(check_box)]
