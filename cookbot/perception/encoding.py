"""From a recording and a prompt set to a similarity file, computing each image embedding once.

Image embeddings are cached on disk (SQLite), keyed by the encoder's id, the
region of interest and each frame's content key, so re-encoding a recording
-- with the same prompts or others -- never runs the image model again, and
a different encoder or crop never reads a stale entry.
"""

from __future__ import annotations

import os
import sqlite3
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cookbot.errors import CookbotError
from cookbot.limits import check_box
from cookbot.perception.encoders import Encoder
from cookbot.perception.prompts import Prompt
from cookbot.media import RecordedFrame, Recording, checked_frames, report_corrupt
from cookbot.perception.similarity import SimilarityData, keeps_rate


def default_cache_path() -> Path:
    """``$COOKBOT_CACHE/embeddings.sqlite``, by default under ``~/.cache/cookbot``."""
    return Path(os.environ.get("COOKBOT_CACHE", "~/.cache/cookbot")).expanduser() / "embeddings.sqlite"


class EmbeddingCache:
    """Image embeddings on disk, in namespaces (encoder id and crop) of content keys.

    Any problem with the file -- not a database, unreadable, read-only, a
    vector of the wrong size -- is one `CookbotError` that names it and says
    it is safe to delete: it holds nothing that cannot be computed again.
    """

    def __init__(self, path: str | Path):
        self.path = Path(path)
        with self._guarded():
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._db = sqlite3.connect(self.path)
            self._db.execute("CREATE TABLE IF NOT EXISTS embeddings (namespace TEXT, key TEXT, vector BLOB, "
                             "PRIMARY KEY (namespace, key))")

    def _broken(self, reason: object) -> CookbotError:
        return CookbotError(f"{self.path}: cannot use this embedding cache ({reason}); it only holds embeddings "
                            f"cookbot can compute again: delete it, choose another with --cache or "
                            f"COOKBOT_CACHE, or pass --no-cache")

    @contextmanager
    def _guarded(self) -> Iterator[None]:
        try:
            yield
        except (sqlite3.Error, OSError) as err:
            raise self._broken(err) from None

    def get(self, namespace: str, keys: Sequence[str]) -> dict[str, np.ndarray]:
        found: dict[str, np.ndarray] = {}
        with self._guarded():
            for start in range(0, len(keys), 500):
                chunk = list(keys[start:start + 500])
                rows = self._db.execute(
                    f"SELECT key, vector FROM embeddings WHERE namespace = ? AND key IN ({','.join('?' * len(chunk))})",
                    [namespace, *chunk])
                found.update((key, np.frombuffer(vector, np.float32)) for key, vector in rows
                             if isinstance(vector, bytes))
        return found

    def put(self, namespace: str, items: dict[str, np.ndarray]) -> None:
        with self._guarded(), self._db:
            self._db.executemany("INSERT OR REPLACE INTO embeddings VALUES (?, ?, ?)",
                                 [(namespace, key, np.asarray(v, np.float32).tobytes()) for key, v in items.items()])

    def check_size(self, vectors: Sequence[np.ndarray]) -> None:
        """Refuse cached vectors whose size differs from the encoder's (a cache from another build)."""
        if len({np.shape(v) for v in vectors}) > 1:
            raise self._broken("its embeddings differ in size from the encoder's")

    def close(self) -> None:
        self._db.close()


@dataclass(frozen=True)
class RegionOfInterest:
    """A crop box in normalised image coordinates (0..1), applied before encoding."""

    left: float
    top: float
    right: float
    bottom: float

    def __post_init__(self) -> None:
        try:
            check_box(self.as_list())
        except ValueError as err:
            raise CookbotError(f"region of interest {err}") from None

    @classmethod
    def parse(cls, text: str) -> RegionOfInterest:
        """``"left,top,right,bottom"``, e.g. ``"0.25,0.4,0.75,0.9"``."""
        try:
            values = [float(part) for part in text.split(",")]
        except ValueError:
            values = []
        if len(values) != 4:
            raise CookbotError(f"region of interest '{text}' must be four numbers: left,top,right,bottom")
        return cls(*values)

    def as_list(self) -> list[float]:
        return [self.left, self.top, self.right, self.bottom]

    def crop(self, image: np.ndarray) -> np.ndarray:
        """The box's pixels: at least one row and one column, however thin the box, even at an edge."""
        height, width = image.shape[:2]
        top, left = min(round(self.top * height), height - 1), min(round(self.left * width), width - 1)
        bottom, right = max(round(self.bottom * height), top + 1), max(round(self.right * width), left + 1)
        return image[top:bottom, left:right]


#: Frames looked up and encoded together.
_CHUNK = 64


def embed_recording(
    recording: Recording,
    encoder: Encoder,
    roi: RegionOfInterest | None = None,
    cache: EmbeddingCache | None = None,
    on_corrupt: str = "skip",
    progress: Callable[[int], None] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Timestamps (T,) and unit image embeddings (T, D) of the recording's usable frames.

    ``progress`` is called with the number of frames done after each chunk.
    """
    namespace = f"{encoder.id}|roi={roi.as_list() if roi else 'full'}"
    stamps: list[float] = []
    vectors: list[np.ndarray] = []
    chunk: list[RecordedFrame] = []

    def flush() -> None:
        cached = cache.get(namespace, [f.key for f in chunk]) if cache else {}
        missing, images = [], []
        for frame in chunk:
            if frame.key in cached:
                continue
            image = frame.image()
            if image is None:
                report_corrupt(recording, frame, on_corrupt)
                continue
            missing.append(frame)
            images.append(roi.crop(image) if roi else image)
        fresh = dict(zip((f.key for f in missing), encoder.embed_images(images))) if images else {}
        if cache and fresh:
            cache.put(namespace, fresh)
        for frame in chunk:
            vector = cached.get(frame.key, fresh.get(frame.key))
            if vector is not None:
                stamps.append(frame.timestamp)
                vectors.append(vector)
        if progress:
            progress(len(chunk))
        chunk.clear()

    for frame in checked_frames(recording, on_corrupt):
        chunk.append(frame)
        if len(chunk) == _CHUNK:
            flush()
    flush()
    if not vectors:
        raise CookbotError(f"{recording.path}: no frame of the recording could be decoded")
    if cache:
        cache.check_size(vectors)
    return np.array(stamps), np.stack(vectors).astype(np.float32)


def embed_texts(encoder: Encoder, texts: Sequence[str], cache: EmbeddingCache | None = None) -> np.ndarray:
    """Text embeddings, from the cache where it has them (keyed by encoder id and text)."""
    namespace = f"{encoder.id}|text"
    cached = cache.get(namespace, list(texts)) if cache else {}
    missing = [text for text in dict.fromkeys(texts) if text not in cached]
    if missing:
        fresh = dict(zip(missing, encoder.embed_texts(missing)))
        if cache:
            cache.put(namespace, fresh)
        cached.update(fresh)
    vectors = [cached[text] for text in texts]
    if cache:
        cache.check_size(vectors)
    return np.stack(vectors)


def encode_recording(
    recording: Recording,
    prompts: Sequence[Prompt],
    encoder: Encoder,
    roi: RegionOfInterest | None = None,
    cache: EmbeddingCache | None = None,
    on_corrupt: str = "skip",
    progress: Callable[[int], None] | None = None,
) -> SimilarityData:
    """The recording's similarity matrix against ``prompts``, with its ``t_data`` when annotated."""
    timestamps, embeddings = embed_recording(recording, encoder, roi, cache, on_corrupt, progress)
    if len(timestamps) < 2:
        raise CookbotError(f"{recording.path}: needs at least two usable frames, found {len(timestamps)}")
    text = embed_texts(encoder, [p.text for p in prompts], cache)
    fps = recording.fps
    # Skipped frames or irregular timestamps: the averaging window follows the timestamps instead.
    if fps is not None and not keeps_rate(timestamps, fps):
        fps = None
    return SimilarityData(
        (embeddings @ text.T).astype(np.float64), np.array([p.polarity for p in prompts], np.float64),
        timestamps, fps, tuple(p.text for p in prompts), recording.t_data, encoder.id,
        tuple(roi.as_list()) if roi else None).validate(str(recording.path))
