"""Recognizer files and the online recognizer a ``wait_until`` state feeds frame by frame.

A recognizer file (YAML) holds everything inference needs -- prompts with
polarity and weight, the averaging window, the ``a_min``/``a_max`` scaling
from calibration, the threshold -- plus the fit and where it was calibrated,
so a result can be traced back. `Recognizer.update` computes, one frame at a
time, exactly what `Recognizer.replay` computes for a whole recording.

With a ``baseline``, the scaling is re-anchored on each run: ``a_min``
moves by the difference between the mean weighted similarity of the run's
first seconds and the calibration's, and ``a_max`` by ``follow`` times as
much, so a dimmer kitchen or more butter starts from the same place; the
recognizer does not fire before those seconds are over (the state is
assumed unchanged during them).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
import yaml
from pydantic import Field, ValidationInfo, field_validator

from cookbot.errors import CookbotError
from cookbot.files import read_versioned_yaml, write_atomically
from cookbot.limits import (
    MAX_SECONDS, Box, Fraction, FrameRate, Polarity, Probability, PromptText, Seconds, Similarity, Strict,
)
from cookbot.perception.curves import (
    EDGE_TOLERANCE, THRESHOLD, anchored_bounds, baseline_frames, spans, window_starts,
)
from cookbot.perception.similarity import SimilarityData
from cookbot.yamlsource import validated

FORMAT_VERSION = 1


class WindowSum:
    """The exact sum of a window of floats that values enter and leave, kept as non-overlapping
    partials (Shewchuk's algorithm, which `math.fsum` uses): `total` is the correctly rounded sum
    of the values in it however many have passed through. A running total drifts (by 1e-12 over an
    hour of frames), enough to put an average that is exactly the threshold just under it."""

    def __init__(self) -> None:
        self._partials: list[float] = []

    def add(self, value: float) -> None:
        partials = []
        for partial in self._partials:
            if abs(value) < abs(partial):
                value, partial = partial, value
            high = value + partial
            low = partial - (high - value)  # exactly what the rounding of high lost
            if low:
                partials.append(low)
            value = high
        partials.append(value)
        self._partials = partials

    def remove(self, value: float) -> None:
        self.add(-value)

    @property
    def total(self) -> float:
        return math.fsum(self._partials)


def window_means(values: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """The mean of ``values`` over each frame's window, from ``starts`` to that frame, summed as
    `Recognizer.update` sums its own (`WindowSum`), so offline and online give the same floats."""
    window, first, sums = WindowSum(), 0, []
    values = values.tolist()
    for value, start in zip(values, starts.tolist()):
        window.add(value)
        for leaving in values[first:start]:
            window.remove(leaving)
        first = start
        sums.append(window.total)
    return np.array(sums) / (np.arange(1, len(values) + 1) - starts)


class WeightedPrompt(Strict):
    text: PromptText
    polarity: Polarity
    weight: Fraction


class SigmoidSummary(Strict):
    """The sigmoid fitted at calibration; ``alpha``/``beta`` in frames and in seconds."""

    alpha: float = Field(ge=0.0)
    beta: float = Field(ge=0.0)
    alpha_per_second: float = Field(ge=0.0)
    beta_seconds: float
    sigma: float = Field(ge=0.0)
    E: float = Field(ge=0.0)


class Baseline(Strict):
    """The run-time baseline: the scaling is re-anchored on each run's first ``seconds``."""

    seconds: float = Field(gt=0.0, le=MAX_SECONDS)
    level: Similarity = Field(description="the calibration recordings' mean weighted similarity over their "
                                          "first seconds, the level a_min and a_max go with")
    follow: Fraction = Field(default=1.0, description="how far a_max moves with a_min (1: as far; 0: not at all)")


class CalibrationRecording(Strict):
    """One of several calibration recordings, and how well the chosen weights fit it."""

    source: str
    frames: int = Field(ge=2)
    E: float = Field(ge=0.0)


class Calibration(Strict):
    """Where and how the weights were found, so a result can be reproduced.

    ``source`` and ``frames`` name the recording ``fit`` was fitted on; of
    several (``recordings``), the one with the lowest ``E``.
    """

    method: Literal["ga", "one", "all"]
    source: str
    date: str
    frames: int = Field(ge=2)
    recordings: list[CalibrationRecording] | None = Field(default=None, min_length=2)
    seed: int | None = None
    settings: dict[str, float] | None = None
    seconds: float = Field(ge=0.0)


class RecognizerSpec(Strict):
    """The recognizer file's contents, validated field by field on load (ranges: `cookbot.limits`)."""

    cookbot_recognizer: Literal[1] = FORMAT_VERSION
    name: str = Field(min_length=1)
    encoder: str | None = None
    roi: Box | None = Field(
        default=None, description="crop box (left, top, right, bottom), normalised, applied before encoding")
    look_at: str | None = Field(default=None, min_length=1,
                                description="what the camera should be aimed at (e.g. pot), for backends that aim it")
    prompts: list[WeightedPrompt] = Field(min_length=1)
    window_seconds: Seconds
    fps: FrameRate | None = None
    a_min: Similarity
    a_max: Similarity
    baseline: Baseline | None = None
    threshold: Probability = THRESHOLD
    fit: SigmoidSummary
    calibration: Calibration

    @field_validator("prompts")
    @classmethod
    def _some_weight(cls, prompts: list[WeightedPrompt]) -> list[WeightedPrompt]:
        if sum(p.weight for p in prompts) <= 0:
            raise ValueError("at least one weight must be positive")
        return prompts

    @field_validator("a_max")
    @classmethod
    def _above_a_min(cls, a_max: float, info: ValidationInfo) -> float:
        a_min = info.data.get("a_min")
        if a_min is not None and not spans(a_min, a_max):  # a range of 5e-324 scales by infinity: it never fires
            raise ValueError(f"must be greater than a_min ({a_min})" if not a_max > a_min else
                             f"must exceed a_min ({a_min}) by {np.finfo(np.float64).tiny:.3g} at least, as calibrate's "
                             f"scaling does")
        return a_max

    @property
    def weights(self) -> np.ndarray:
        return np.array([p.weight for p in self.prompts])

    @property
    def polarity(self) -> np.ndarray:
        return np.array([p.polarity for p in self.prompts], dtype=np.float64)

    def save(self, path: str | Path) -> None:
        """Write the file atomically, so a failed run leaves no half-written recognizer."""
        write_atomically(path, yaml.safe_dump(self.model_dump(mode="json"), sort_keys=False, allow_unicode=True))


def load_recognizer(path: str | Path) -> RecognizerSpec:
    """Read a recognizer file; raise `SourceErrors` naming each bad field as ``file:line:column``."""
    return validated(read_versioned_yaml(path, "recognizer", "cookbot_recognizer", FORMAT_VERSION), RecognizerSpec)


@dataclass(frozen=True)
class Reading:
    """One frame's result: scaled similarity, its trailing average, and whether the
    average has reached the threshold (at this frame or any before it)."""

    timestamp: float
    value: float
    average: float
    done: bool


class Recognizer:
    """The online recognizer: feed one frame at a time, read progress and done.

    Args:
        spec: the recognizer file's contents.
        prompt_embeddings: (N, D) unit text embeddings of ``spec.prompts``, needed
            only to feed image embeddings to `update`.
        threshold: where `Reading.done` turns true; None for the file's. A recipe's
            ``wait_until`` may set its own, once, when it is compiled.
    """

    def __init__(self, spec: RecognizerSpec, prompt_embeddings: np.ndarray | None = None,
                 threshold: float | None = None):
        self.spec = spec
        self.prompt_embeddings = prompt_embeddings
        self.threshold = spec.threshold if threshold is None else threshold
        self._signed_weights = spec.polarity * spec.weights / spec.weights.sum()
        self._window_frames = max(round(spec.window_seconds * spec.fps), 1) if spec.fps else None
        self.reset()

    def reset(self) -> None:
        """Forget every frame seen, as before the first `update` (a new run's baseline begins)."""
        self._window: deque[tuple[float, float]] = deque()
        self._sum = WindowSum()
        self._done = False
        self._baseline_until: float | None = None
        self._baseline_total, self._baseline_count = 0.0, 0
        self._shift = 0.0

    def weighted(self, similarities: np.ndarray) -> np.ndarray:
        """``a_t(w)`` for similarity rows (..., N), each row summed on its own: the same float for a
        frame online and offline (a matrix product's sums depend on how many rows it is given)."""
        return (np.asarray(similarities, dtype=np.float64) * self._signed_weights).sum(axis=-1)

    def _scaled(self, weighted: np.ndarray | float, shift: np.ndarray | float) -> np.ndarray:
        """``a_hat``: weighted similarity under the calibration's scaling, anchored on a baseline
        ``shift`` above the calibration's level (0 without a baseline)."""
        follow = self.spec.baseline.follow if self.spec.baseline else 1.0
        low, high = anchored_bounds(self.spec.a_min, self.spec.a_max, shift, follow)
        return (weighted - low) / (high - low)

    def update(self, embedding: np.ndarray, timestamp: float) -> Reading:
        """Feed one frame's unit image embedding (D,) taken at ``timestamp`` seconds."""
        if self.prompt_embeddings is None:
            raise CookbotError(f"recognizer '{self.spec.name}' has no prompt embeddings; feed similarity rows instead")
        return self.update_similarities(self.prompt_embeddings @ np.asarray(embedding), timestamp)

    def update_similarities(self, row: np.ndarray, timestamp: float) -> Reading:
        """Feed one frame's similarities to the N prompts (N,) taken at ``timestamp`` seconds."""
        weighted = float(self.weighted(row))
        armed = self._take_baseline(weighted, timestamp)
        # The calibration's frames (at most its fps x window) and, where frames were dropped (a camera
        # slower than the recording, a busy machine), only those of the last window_seconds.
        while self._window and (len(self._window) == self._window_frames
                                or self._window[0][0] <= timestamp - self.spec.window_seconds + EDGE_TOLERANCE):
            self._sum.remove(self._window.popleft()[1])
        self._window.append((timestamp, weighted))
        self._sum.add(weighted)
        mean = self._sum.total / len(self._window)
        average = float(self._scaled(mean, self._shift))
        self._done = self._done or (armed and average >= self.threshold)
        return Reading(timestamp, float(self._scaled(weighted, self._shift)), average, self._done)

    def _take_baseline(self, weighted: float, timestamp: float) -> bool:
        """Count a frame of the baseline's first seconds into the shift (the first frame always, as
        `baseline_frames` does offline); True once they are over (at once without a baseline), when
        the recognizer may fire."""
        baseline = self.spec.baseline
        if baseline is None:
            return True
        if self._baseline_until is None:
            self._baseline_until = timestamp + baseline.seconds
        if self._baseline_count == 0 or timestamp < self._baseline_until - EDGE_TOLERANCE:
            self._baseline_total += weighted
            self._baseline_count += 1
            self._shift = self._baseline_total / self._baseline_count - baseline.level
            return False
        return True

    def replay(self, data: SimilarityData) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Scaled values, their trailing averages and whether the recognizer is done, per frame of a
        whole recording, offline."""
        weighted = self.weighted(data.similarities)
        shift, armed = np.zeros(len(weighted)), np.ones(len(weighted), dtype=bool)
        if self.spec.baseline is not None:
            first = baseline_frames(data.timestamps, self.spec.baseline.seconds)
            shift[:first] = np.cumsum(weighted[:first]) / np.arange(1, first + 1)
            shift[first:] = shift[first - 1]
            shift -= self.spec.baseline.level
            armed[:first] = False
        # The frames `update` keeps: those of the last window_seconds, and at most the calibration's.
        starts = window_starts(data.timestamps, self.spec.window_seconds)
        if self._window_frames is not None:
            starts = np.maximum(starts, np.arange(len(starts)) - self._window_frames + 1)
        averages = self._scaled(window_means(weighted, starts), shift)
        done = np.logical_or.accumulate(armed & (averages >= self.threshold))
        return self._scaled(weighted, shift), averages, done
