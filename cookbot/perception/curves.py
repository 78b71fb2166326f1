"""From similarities and prompt weights to the scaled, averaged curve the sigmoid is fitted to.

``method.md``: ``a_t(w) = sum_i p_i w_i s_ti / sum_i w_i``, its trailing
moving average ``m_t(w)`` over a 3 s window, and the min/max scaling
``(m - a_min) / (a_max - a_min)``. The moving average is linear, so it is
taken once per prompt column when `SimilarityCurves` is built; a whole
population of weight vectors then costs a single matrix product.

`CalibrationCurves` goes beyond the paper: several recordings of the same
change scored as one, under one scaling, optionally re-anchored on each
recording's first seconds (the run-time baseline, ``docs/recognition.md``).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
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
#: The least share of the calibrated range a run-time baseline leaves to climb (`anchored_bounds`).
MIN_RANGE_FRACTION = 0.25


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


def baseline_frames(timestamps: np.ndarray, seconds: float) -> int:
    """How many frames the run-time baseline averages: those of the first ``seconds`` after the first
    frame (``[t0, t0 + seconds)``), and at least that first frame."""
    return max(int(np.searchsorted(timestamps, timestamps[0] + seconds - EDGE_TOLERANCE, side="left")), 1)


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
    """The curves of a population of weight vectors on one recording and their sigmoid fits.

    ``low``/``high`` are the scaling's bounds per weight vector (``a_min``,
    ``a_max``; on one recording the min and max of ``m_t(w)``), ``scaled`` is
    ``(m_t(w) - low) / (high - low)`` (P x T), ``fit`` its sigmoid fit;
    ``score`` is ``E``, 0 where the curve is flat, the fit failed or it
    describes no change that reaches ``threshold`` inside the recording.
    """

    scaled: np.ndarray
    low: np.ndarray
    high: np.ndarray
    fit: SigmoidFit
    threshold: float

    @property
    def score(self) -> np.ndarray:
        return np.where(spans(self.low, self.high), self.fit.score(self.threshold), 0.0)


def spans(low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Whether a curve from ``low`` to ``high`` changes enough to be scaled to [0, 1]: a range of 0, or one so
    small (subnormal, below 2.2e-308) that its inverse overflows, is flat."""
    return (high - low) >= np.finfo(np.float64).tiny


def _scaled_and_fitted(averaged: np.ndarray, low: np.ndarray, high: np.ndarray, threshold: float) -> Evaluation:
    """Scale each row of ``averaged`` (P x T, overwritten) by its ``low``/``high`` and fit the sigmoid."""
    averaged -= low[:, None]
    averaged *= 1.0 / np.where(spans(low, high), high - low, 1.0)[:, None]
    return Evaluation(averaged, low, high, fit_sigmoids(averaged), threshold)


def _one_blas_thread():
    """The curves' matrix products are small: waking a second BLAS thread for each costs more than
    it saves (measured 1.5x slower on 2 cores)."""
    return _blas_controller().limit(limits=1, user_api="blas")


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

    def baseline(self, weights: np.ndarray, seconds: float) -> np.ndarray:
        """The run-time baseline of each row of ``weights``: the mean of ``a_t(w)`` over the first ``seconds``."""
        first = baseline_frames(self.data.timestamps, seconds)
        return _weighted(self.signed[:first].mean(axis=0, keepdims=True), weights)[:, 0]

    def evaluate(self, weights: np.ndarray) -> Evaluation:
        """Scale each weight vector's averaged curve to [0, 1] by its own min and max, and fit the sigmoid."""
        with _one_blas_thread():
            averaged = self.averaged(np.atleast_2d(weights))
            return _scaled_and_fitted(averaged, averaged.min(axis=1), averaged.max(axis=1), self.threshold)

    def score(self, weights: np.ndarray) -> np.ndarray:
        """``E(w)`` for each row of ``weights``: the genetic algorithm's fitness."""
        return self.evaluate(weights).score


def anchored_bounds(a_min: np.ndarray | float, a_max: np.ndarray | float, shift: np.ndarray | float,
                    follow: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """The scaling's bounds in a kitchen whose baseline lies ``shift`` above the calibration's level.

    The low bound moves with the baseline; the high one by ``follow`` times as
    much (1: the whole scaling moves, as under other light; 0: the changed
    state looks the same whatever the start). A start so high that less than
    `MIN_RANGE_FRACTION` of the calibrated range is left to climb keeps that much.
    """
    low = a_min + shift
    span = np.maximum((a_max - a_min) + (np.asarray(follow) - 1.0) * shift, MIN_RANGE_FRACTION * (a_max - a_min))
    return low, low + span


def baseline_follow(shifts: np.ndarray, highs: np.ndarray) -> np.ndarray:
    """How far the changed state's level follows the baseline from kitchen to kitchen: per weight vector,
    the least-squares slope of the recordings' maxima (K x P) on their baseline shifts (K x P, mean 0),
    kept in [0, 1]; 1 where the recordings cannot tell (one recording, equal baselines)."""
    spread = (shifts ** 2).sum(axis=0)
    slope = np.divide((shifts * highs).sum(axis=0), spread,  # the shifts' mean 0 centres it
                      out=np.ones(shifts.shape[1]), where=spread > 0)
    return np.clip(slope, 0.0, 1.0)


@dataclass(frozen=True)
class CalibrationEvaluation:
    """A population of weight vectors on each calibration recording, under one scaling.

    ``recordings`` holds one `Evaluation` per recording (its ``low``/``high``
    are the shared bounds, anchored on that recording's baseline); ``a_min``
    and ``a_max`` are the bounds a recognizer file stores, ``level`` the
    baseline level they go with and ``follow`` how far ``a_max`` follows the
    baseline (both None without a baseline). ``scores`` is ``E`` per
    recording (K x P), ``score`` the worst of them.
    """

    recordings: tuple[Evaluation, ...]
    a_min: np.ndarray
    a_max: np.ndarray
    level: np.ndarray | None
    follow: np.ndarray | None

    @property
    def scores(self) -> np.ndarray:
        return np.array([evaluation.score for evaluation in self.recordings])

    @property
    def score(self) -> np.ndarray:
        return self.scores.min(axis=0)


class CalibrationCurves:
    """Several recordings of one state change, scored as one for calibration.

    All share one scaling: ``a_min`` and ``a_max`` are the means over the
    recordings of the min and max of their averaged curves ``m_k(w)``, so a
    weight vector whose range depends on one kitchen's light fits the others
    badly. The fitness is the worst recording's ``E``: weights are only as
    good as the kitchen they do worst in. With a baseline, each recording's
    bounds are anchored on the mean of ``a_t(w)`` over its first
    ``baseline_seconds`` (`anchored_bounds`), as they will be at run time.
    On one recording without a baseline, this is exactly the paper's
    `SimilarityCurves`.

    Args:
        recordings: the calibration recordings (same prompts, same encoder).
        window_seconds: the trailing moving-average window.
        threshold: the detection threshold a fit must cross inside each recording to score.
        baseline_seconds: the run-time baseline's length, or None for the paper's fixed scaling.
    """

    def __init__(self, recordings: Sequence[SimilarityData], window_seconds: float = WINDOW_SECONDS,
                 threshold: float = THRESHOLD, baseline_seconds: float | None = None):
        self.curves = [SimilarityCurves(data, window_seconds, threshold) for data in recordings]
        self.threshold = threshold
        self.baseline_seconds = baseline_seconds

    def evaluate(self, weights: np.ndarray) -> CalibrationEvaluation:
        """Each recording's curves under the shared scaling, and their sigmoid fits."""
        weights = np.atleast_2d(weights)
        with _one_blas_thread():
            averaged = [curves.averaged(weights) for curves in self.curves]
            lows = np.array([m.min(axis=1) for m in averaged])
            highs = np.array([m.max(axis=1) for m in averaged])
            a_min, a_max = lows.mean(axis=0), highs.mean(axis=0)
            if self.baseline_seconds is None:
                bounds = [(a_min, a_max)] * len(averaged)
                level = follow = None
            else:
                levels = np.array([curves.baseline(weights, self.baseline_seconds) for curves in self.curves])
                level = levels.mean(axis=0)
                follow = baseline_follow(levels - level, highs)
                bounds = [anchored_bounds(a_min, a_max, shift, follow) for shift in levels - level]
            recordings = tuple(_scaled_and_fitted(m, low, high, self.threshold)
                               for m, (low, high) in zip(averaged, bounds))
        return CalibrationEvaluation(recordings, a_min, a_max, level, follow)

    def score(self, weights: np.ndarray) -> np.ndarray:
        """The worst recording's ``E(w)`` for each row of ``weights``: the genetic algorithm's fitness."""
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
