"""Similarity matrices: the interchange between encoding and optimisation.

A recording is encoded once into ``S`` (T frames x N prompts of cosine
similarities) and then optimised and evaluated many times, so this is the
one format both sides agree on (``docs/formats.md``).
"""

from __future__ import annotations

import math
import zipfile
from collections import Counter
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cookbot.errors import CookbotError
from cookbot.files import atomic_output, check_is_file, check_reachable
from cookbot.limits import MAX_FPS, MAX_SIMILARITY, MAX_TEXT, MIN_FPS, check_box, hides_characters


@dataclass(frozen=True)
class SimilarityData:
    """Cosine similarities of T frames against N prompts, with their timing.

    Attributes:
        similarities: (T, N) float64, ``v_t . q_i``.
        polarity: (N,) +1 for prompts saying the change happened, -1 otherwise.
        timestamps: (T,) seconds, strictly increasing.
        fps: the fixed frame rate, or None for irregular frames (e.g. one per stir).
        prompts: the N prompt texts, when known.
        t_data: the annotated time the state change ends, when known.
        encoder: id of the encoder that produced the similarities, when known.
        roi: the crop box (left, top, right, bottom, normalised) frames were encoded with.
    """

    similarities: np.ndarray
    polarity: np.ndarray
    timestamps: np.ndarray
    fps: float | None = None
    prompts: tuple[str, ...] | None = None
    t_data: float | None = None
    encoder: str | None = None
    roi: tuple[float, float, float, float] | None = None

    @classmethod
    def at_fps(cls, similarities: np.ndarray, polarity: np.ndarray, fps: float, **kwargs) -> SimilarityData:
        """Frames at a fixed rate, the first at t = 0."""
        return cls(similarities, polarity, np.arange(len(similarities)) / fps, fps=fps, **kwargs)

    @property
    def n_frames(self) -> int:
        return self.similarities.shape[0]

    @property
    def n_prompts(self) -> int:
        return self.similarities.shape[1]

    @property
    def duration(self) -> float:
        return float(self.timestamps[-1] - self.timestamps[0])

    def validate(self, source: str = "similarities") -> SimilarityData:
        """Raise `CookbotError` naming ``source`` and the field at fault; return self."""
        s, p, t = self.similarities, self.polarity, self.timestamps
        if s.ndim != 2 or s.shape[0] < 2 or s.shape[1] < 1:
            raise CookbotError(f"{source}: field 'similarities' must be a T x N matrix with T >= 2, got shape {s.shape}")
        if not np.all(np.isfinite(s)):
            row = int(np.argwhere(~np.isfinite(s))[0, 0])
            raise CookbotError(f"{source}: field 'similarities' holds NaN or infinity (first at frame {row})")
        if np.abs(s).max() > MAX_SIMILARITY:
            row = int(np.argwhere(np.abs(s) > MAX_SIMILARITY)[0, 0])
            raise CookbotError(f"{source}: field 'similarities' holds numbers past {MAX_SIMILARITY:g} either side of 0 "
                               f"(first at frame {row}), which no similarity reaches")
        if p.shape != (s.shape[1],):
            raise CookbotError(f"{source}: field 'polarity' must have one entry per prompt ({s.shape[1]}), got shape {p.shape}")
        if not np.all(np.isin(p, (-1, 1))):
            raise CookbotError(f"{source}: field 'polarity' must be +1 or -1 for every prompt, got {sorted(set(p.tolist()))}")
        if t.shape != (s.shape[0],):
            raise CookbotError(f"{source}: field 'timestamps' must have one entry per frame ({s.shape[0]}), got shape {t.shape}")
        if self.fps is not None and not (np.isfinite(self.fps) and MIN_FPS <= self.fps <= MAX_FPS):
            raise CookbotError(f"{source}: field 'fps' must be a frame rate from {MIN_FPS:g} to {MAX_FPS:g}, "
                               f"got {self.fps}")
        if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise CookbotError(f"{source}: field 'timestamps' must be finite and strictly increasing")
        if self.fps is not None and not keeps_rate(t, self.fps):
            raise CookbotError(f"{source}: field 'fps' ({self.fps:g}) disagrees with field 'timestamps' (frames "
                               f"{1 / self.fps:g} s apart from {t[0]:g} s); give one, or both alike")
        if self.prompts is not None and len(self.prompts) != s.shape[1]:
            raise CookbotError(f"{source}: field 'prompts' must name each of the {s.shape[1]} prompts, got {len(self.prompts)}")
        for what, text in [*(("prompts", prompt) for prompt in self.prompts or ()), ("encoder", self.encoder or "-")]:
            if not text.strip() or hides_characters(text) or len(text) > MAX_TEXT:
                raise CookbotError(f"{source}: field '{what}' holds {_unfit(text)}; a recognizer file could not "
                                   f"keep it")
        if self.t_data is not None and not np.isfinite(self.t_data):
            raise CookbotError(f"{source}: field 't_data' must be a finite number of seconds, got {self.t_data}")
        if self.roi is not None:
            try:
                check_box(self.roi)
            except ValueError as err:
                raise CookbotError(f"{source}: field 'roi': {err}") from None
        return self


def keeps_rate(timestamps: np.ndarray, fps: float) -> bool:
    """Whether ``timestamps`` are frames at ``fps`` from the first (to a microsecond, or 1e-5 of the time since
    the first: a clock that counts from 1970 must not widen it), one rate, or irregular frames that the averaging
    window must follow by their times."""
    return np.allclose(timestamps - timestamps[0], np.arange(len(timestamps)) / fps, atol=1e-6)


#: The most frames times prompts a similarity file may hold (400 MB as float64: a day at 10 fps against 50
#: prompts), and the most prompts, its columns (calibrating on ONE builds a prompts x prompts matrix).
MAX_ELEMENTS = 50_000_000
MAX_COLUMNS = 1000
#: The fields of a similarity file (`save_similarities`); any other is refused, as a misspelt one would be lost.
FIELDS = ("similarities", "polarity", "timestamps", "fps", "prompts", "t_data", "encoder", "roi")


def _unfit(text: str) -> str:
    """What makes ``text`` no prompt or encoder id, for a message that must not print it raw."""
    if len(text) > MAX_TEXT:
        return f"a text of {len(text):,} characters (at most {MAX_TEXT})"
    return "an empty text" if not text.strip() else f"a control or invisible character ({ascii(text)[:60]})"


def _check_sizes(npz: np.lib.npyio.NpzFile, path: Path) -> None:
    """Refuse, from the members' .npy headers and before any is decompressed, a field this module does not read
    and a shape beyond the limits: a file of kilobytes can claim terabytes (numpy allocates a header's shape)."""
    names = [name.removesuffix(".npy") for name in npz.zip.namelist()]
    unknown = next((name for name in names if name not in FIELDS), None)
    if unknown is not None:
        raise CookbotError(f"{path}: unknown field {ascii(unknown)} (a similarity file has {', '.join(FIELDS)})")
    twice = next((name for name, count in Counter(names).items() if count > 1), None)
    if twice is not None:
        raise CookbotError(f"{path}: field '{twice}' is given twice")
    for member in npz.zip.namelist():
        with npz.zip.open(member) as stream:
            magic = stream.read(8)
            if len(magic) < 8 or not magic.startswith(b"\x93NUMPY"):
                continue  # no .npy member: refused as such once read
            read_header = np.lib.format.read_array_header_1_0 if magic[6] == 1 else np.lib.format.read_array_header_2_0
            shape, _, dtype = read_header(stream)
        name, count = member.removesuffix(".npy"), math.prod(shape)
        # Prompts from 1 to MAX_COLUMNS also bound the frames: (10^13, 0) holds no number but 10^13 frame times;
        # and bytes as many as of MAX_ELEMENTS numbers bound the texts ('<U1000000' holds 4 MB each).
        if count > MAX_ELEMENTS or count * dtype.itemsize > 8 * MAX_ELEMENTS or name == "similarities" and len(
                shape) == 2 and not 1 <= shape[1] <= MAX_COLUMNS:
            raise CookbotError(f"{path}: field '{name}' has shape {shape}, past the limits of a similarity file "
                               f"({MAX_ELEMENTS:,} numbers, {MAX_COLUMNS} prompts)")


#: How the files numpy reads begin: a zip (an .npz; an empty one), a .npy array, a pickle (protocol 2 or later).
#: numpy tries anything else as a pickle, so a text file would be said to hold pickled objects.
_STARTS = (b"PK\x03\x04", b"PK\x05\x06", b"\x93NUMPY", b"\x80")

_KINDS = {0: "one real number", 1: "a list of real numbers", 2: "a T x N matrix of real numbers"}


def _numbers(fields: dict[str, np.ndarray], name: str, path: Path, ndim: int) -> np.ndarray | None:
    """Field ``name`` as float64 of ``ndim`` dimensions (0: one number), or None where it is absent."""
    if name not in fields:
        return None
    value = fields[name]
    if ndim == 0 and value.size == 1:
        value = value.reshape(())
    if value.dtype.kind not in "iuf" or value.ndim != ndim:
        raise CookbotError(f"{path}: field '{name}' must be {_KINDS[ndim]}, got shape {value.shape} of {value.dtype}")
    return value.astype(np.float64)


def _texts(fields: dict[str, np.ndarray], name: str, path: Path, ndim: int) -> np.ndarray | None:
    """Field ``name`` as strings of ``ndim`` dimensions (0: one string, 1: one per prompt), or None."""
    if name not in fields:
        return None
    value = fields[name]
    if value.dtype.kind != "U" or value.ndim != ndim:
        raise CookbotError(f"{path}: field '{name}' must be {'one string' if ndim == 0 else 'a list of strings'}, "
                           f"got shape {value.shape} of {value.dtype}")
    return value


def load_similarities(path: str | Path) -> SimilarityData:
    """Read and validate a similarity file; every problem is one `CookbotError` line naming the field."""
    path = Path(path)
    check_reachable(path, "similarity file")
    check_is_file(path, "a similarity file is a .npz")
    try:
        with open(path, "rb") as handle:
            start = handle.read(max(map(len, _STARTS)))
        if start and not start.startswith(_STARTS):
            raise CookbotError(f"{path}: not a readable .npz similarity file (it is not an .npz archive, which is a "
                               f"zip of .npy arrays)")
        loaded = np.load(path, allow_pickle=False)
        if not isinstance(loaded, np.lib.npyio.NpzFile):
            raise CookbotError(f"{path}: a single .npy array, not a .npz similarity file")
        with loaded as npz:
            _check_sizes(npz, path)
            fields = {name: npz[name] for name in npz.files}
    except MemoryError:  # a member's header that claims a shape far beyond this machine's memory
        raise CookbotError(f"{path}: not a readable .npz similarity file (a field claims more memory than "
                           f"there is)") from None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, zlib.error, NotImplementedError, RuntimeError) as err:
        # RuntimeError: an encrypted member; NotImplementedError: a compression method zipfile cannot read
        reason = "it holds pickled objects, which cookbot never loads" if "pickle" in str(err) else \
            str(err) or type(err).__name__
        raise CookbotError(f"{path}: not a readable .npz similarity file ({reason})") from None
    raw = next((name for name, value in fields.items() if not isinstance(value, np.ndarray)), None)
    if raw is not None:  # numpy hands a member without the .npy header back as its bytes
        raise CookbotError(f"{path}: field '{raw}' is not a numpy array (no .npy header)")
    missing = [name for name in ("similarities", "polarity") if name not in fields]
    if missing:
        raise CookbotError(f"{path}: missing field '{missing[0]}'")
    similarities = _numbers(fields, "similarities", path, 2)
    fps = _numbers(fields, "fps", path, 0)
    timestamps = _numbers(fields, "timestamps", path, 1)
    if timestamps is None and fps is None:
        raise CookbotError(f"{path}: needs field 'fps' or field 'timestamps'")
    if timestamps is None:
        with np.errstate(divide="ignore", invalid="ignore"):  # validate() names a bad fps first
            timestamps = np.arange(similarities.shape[0]) / fps
    prompts, encoder = _texts(fields, "prompts", path, 1), _texts(fields, "encoder", path, 0)
    t_data, roi = _numbers(fields, "t_data", path, 0), _numbers(fields, "roi", path, 1)
    data = SimilarityData(
        similarities, _numbers(fields, "polarity", path, 1), timestamps, None if fps is None else float(fps),
        None if prompts is None else tuple(prompts.tolist()), None if t_data is None else float(t_data),
        None if encoder is None else str(encoder), None if roi is None else tuple(roi.tolist()))
    return data.validate(str(path))


def save_similarities(path: str | Path, data: SimilarityData) -> None:
    """Write ``data`` in the `.npz` similarity format (atomically: no half-written file)."""
    path = Path(path)
    fields: dict[str, np.ndarray] = {
        "similarities": data.similarities,
        "polarity": data.polarity.astype(np.int8),
        "timestamps": data.timestamps,
    }
    if data.fps is not None:
        fields["fps"] = np.float64(data.fps)
    if data.prompts is not None:
        fields["prompts"] = np.array(data.prompts, dtype=str)
    if data.t_data is not None:
        fields["t_data"] = np.float64(data.t_data)
    if data.encoder is not None:
        fields["encoder"] = np.array(data.encoder)
    if data.roi is not None:
        fields["roi"] = np.array(data.roi, dtype=np.float64)
    with atomic_output(path) as partial, open(partial, "wb") as out:
        np.savez_compressed(out, **fields)
