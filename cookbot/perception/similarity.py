"""Similarity matrices: the interchange between encoding and optimisation.

A recording is encoded once into ``S`` (T frames x N prompts of cosine
similarities) and then optimised and evaluated many times, so this is the
one format both sides agree on (``docs/formats.md``).
"""

from __future__ import annotations

import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cookbot.errors import CookbotError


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
        if p.shape != (s.shape[1],):
            raise CookbotError(f"{source}: field 'polarity' must have one entry per prompt ({s.shape[1]}), got shape {p.shape}")
        if not np.all(np.isin(p, (-1, 1))):
            raise CookbotError(f"{source}: field 'polarity' must be +1 or -1 for every prompt, got {sorted(set(p.tolist()))}")
        if t.shape != (s.shape[0],):
            raise CookbotError(f"{source}: field 'timestamps' must have one entry per frame ({s.shape[0]}), got shape {t.shape}")
        if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise CookbotError(f"{source}: field 'timestamps' must be finite and strictly increasing")
        if self.fps is not None and not (np.isfinite(self.fps) and self.fps > 0):
            raise CookbotError(f"{source}: field 'fps' must be a positive number, got {self.fps}")
        if self.prompts is not None and len(self.prompts) != s.shape[1]:
            raise CookbotError(f"{source}: field 'prompts' must name each of the {s.shape[1]} prompts, got {len(self.prompts)}")
        return self


def _scalar(fields: dict[str, np.ndarray], name: str, path: Path) -> float | None:
    if name not in fields:
        return None
    value = fields[name]
    if value.size != 1 or not np.issubdtype(value.dtype, np.number):
        raise CookbotError(f"{path}: field '{name}' must be a single number")
    return float(value.reshape(()))


def load_similarities(path: str | Path) -> SimilarityData:
    """Read and validate a similarity file; every problem is one `CookbotError` line."""
    path = Path(path)
    if not path.is_file():
        raise CookbotError(f"{path}: no such similarity file")
    try:
        with np.load(path, allow_pickle=False) as npz:
            fields = {name: npz[name] for name in npz.files}
    except (OSError, ValueError, zipfile.BadZipFile) as err:
        raise CookbotError(f"{path}: not a readable .npz similarity file ({err})") from None
    if "similarities" not in fields or "polarity" not in fields:
        missing = [name for name in ("similarities", "polarity") if name not in fields]
        raise CookbotError(f"{path}: missing field '{missing[0]}'")
    try:
        similarities = np.asarray(fields["similarities"], dtype=np.float64)
        polarity = np.asarray(fields["polarity"], dtype=np.float64)
    except (TypeError, ValueError):
        raise CookbotError(f"{path}: fields 'similarities' and 'polarity' must be numeric") from None
    fps = _scalar(fields, "fps", path)
    if "timestamps" in fields:
        timestamps = np.asarray(fields["timestamps"], dtype=np.float64)
    elif fps is not None:
        if not fps > 0:
            raise CookbotError(f"{path}: field 'fps' must be a positive number, got {fps}")
        timestamps = np.arange(similarities.shape[0], dtype=np.float64) / fps
    else:
        raise CookbotError(f"{path}: needs field 'fps' or field 'timestamps'")
    prompts = tuple(str(text) for text in fields["prompts"]) if "prompts" in fields else None
    t_data = _scalar(fields, "t_data", path)
    encoder = str(fields["encoder"]) if "encoder" in fields else None
    roi = tuple(float(v) for v in fields["roi"]) if "roi" in fields else None
    data = SimilarityData(similarities, polarity, timestamps, fps, prompts, t_data, encoder, roi)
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
    partial = path.with_name(path.name + ".partial")
    with open(partial, "wb") as out:
        np.savez_compressed(out, **fields)
    partial.replace(path)
