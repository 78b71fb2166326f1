"""From similarities and prompt weights to the scaled, averaged curve the sigmoid is fitted to.

``method.md``: ``a_t(w) = sum_i p_i w_i s_ti / sum_i w_i``, its trailing
moving average ``m_t(w)`` over a 3 s window, and the min/max scaling
``(m - a_min) / (a_max - a_min)``. The moving average is linear, so it is
taken once per prompt column when `SimilarityCurves` is built; a whole
population of weight vectors then costs a single matrix product.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from threadpoolctl import ThreadpoolController

from cookbot.errors import CookbotError
from cookbot.perception.sigmoid import SigmoidFit, fit_sigmoids
from cookbot.perception.similarity import SimilarityData

#: The paper's averaging window in seconds.
WINDOW_SECONDS = 3.0
#: The paper's detection threshold ``C_thre`` on the averaged scaled similarity.
THRESHOLD = 0.8
#: Timestamps closer than this to a window's edge count as on it (float noise).
EDGE_TOLERANCE = 1e-9


def window_starts(timestamps: np.ndarray, window_seconds: float, fps: float | None = None) -> np.ndarray:
    """Index of the first frame in each frame's trailing window ``(t - window, t]``.

    Fixed-rate data uses ``round(window * fps)`` frames, irregular data the
    timestamps; either way at least the frame itself, and fewer frames at the start.
    """
    index = np.arange(len(timestamps))
    if fps is not None:
        length = max(round(window_seconds * fps), 1)
        return np.maximum(index - length + 1, 0)
    starts = np.searchsorted(timestamps, timestamps - window_seconds + EDGE_TOLERANCE, side="right")
    return np.minimum(starts, index)


def moving_average(values: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """Trailing mean along axis 0 of ``values`` over the windows that begin at ``starts``."""
    totals = np.concatenate([np.zeros((1,) + values.shape[1:]), np.cumsum(values, axis=0)])
    ends = np.arange(1, len(values) + 1)
    counts = (ends - starts).reshape((-1,) + (1,) * (values.ndim - 1))
    return (totals[ends] - totals[starts]) / counts


def check_window(data: SimilarityData, window_seconds: float, source: str) -> None:
    """Refuse a recording too short to hold one full averaging window."""
    if window_seconds < 0:
        raise CookbotError(f"{source}: the averaging window must be >= 0 s, got {window_seconds}")
    if data.duration < window_seconds:
        raise CookbotError(
            f"{source}: recording of {data.n_frames} frames ({data.duration:.2f} s) is too short "
            f"for the {window_seconds:g} s averaging window")


@dataclass(frozen=True)
class Evaluation:
    """The curves of a population of weight vectors and their sigmoid fits.

    ``low``/``high`` are the min and max of ``m_t(w)`` per weight vector
    (``a_min``, ``a_max``), ``scaled`` is ``(m_t(w) - low) / (high - low)``
    (P x T), ``fit`` its sigmoid fit; ``score`` is ``E``, 0 where the curve
    is flat, the fit failed or it describes no change that reaches
    ``threshold`` inside the recording.
    """

    scaled: np.ndarray
    low: np.ndarray
    high: np.ndarray
    fit: SigmoidFit
    threshold: float

    @property
    def score(self) -> np.ndarray:
        return np.where(self.high > self.low, self.fit.score(self.threshold), 0.0)


class SimilarityCurves:
    """One recording's similarities, ready to turn weight vectors into fitted curves.

    Args:
        data: the optimisation recording.
        window_seconds: the trailing moving-average window (0 for one frame, as for onion).
        threshold: the detection threshold a fit must cross inside the recording to score.
    """

    def __init__(self, data: SimilarityData, window_seconds: float = WINDOW_SECONDS, threshold: float = THRESHOLD):
        self.data = data
        self.window_seconds = window_seconds
        self.threshold = threshold
        self.starts = window_starts(data.timestamps, window_seconds, data.fps)
        self.signed = data.similarities * data.polarity
        self.signed_averaged = moving_average(self.signed, self.starts)

    def weighted(self, weights: np.ndarray) -> np.ndarray:
        """``a_t(w)`` for each row of ``weights`` (P x N) -> (P x T)."""
        return _weighted(self.signed, weights)

    def averaged(self, weights: np.ndarray) -> np.ndarray:
        """``m_t(w)``, the trailing moving average of ``a_t(w)`` -> (P x T)."""
        return _weighted(self.signed_averaged, weights)

    def evaluate(self, weights: np.ndarray) -> Evaluation:
        """Scale each weight vector's averaged curve to [0, 1] and fit the sigmoid.

        Runs on one BLAS thread: its matrix products are small, and waking a
        second thread for each costs more than it saves (measured 1.5x slower
        on 2 cores).
        """
        with _blas_controller().limit(limits=1, user_api="blas"):
            scaled = self.averaged(np.atleast_2d(weights))
            low, high = scaled.min(axis=1), scaled.max(axis=1)
            scaled -= low[:, None]
            scaled *= 1.0 / np.where(high > low, high - low, 1.0)[:, None]
            fit = fit_sigmoids(scaled)
        return Evaluation(scaled, low, high, fit, self.threshold)

    def score(self, weights: np.ndarray) -> np.ndarray:
        """``E(w)`` for each row of ``weights``: the genetic algorithm's fitness."""
        return self.evaluate(weights).score


@functools.cache
def _blas_controller() -> ThreadpoolController:
    return ThreadpoolController()


def _weighted(signed: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``sum_i w_i s_ti / sum_i w_i`` per row of ``weights``; 0 where the weights sum to 0."""
    weights = np.atleast_2d(np.asarray(weights, dtype=np.float64))
    totals = weights.sum(axis=1, keepdims=True)
    normalised = np.divide(weights, totals, out=np.zeros_like(weights), where=totals > 0)
    return normalised @ signed.T
