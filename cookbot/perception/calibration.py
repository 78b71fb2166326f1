"""Calibrating a recognizer on one recording, and judging it on another.

``calibrate`` is the paper's optimisation step (no labels: it only needs the
recording of one state change); ``evaluate`` is its evaluation step (the
annotated ``t_data`` is needed only to report ``t_diff``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from datetime import datetime, timezone

import numpy as np

from cookbot.errors import CookbotError
from cookbot.perception.curves import THRESHOLD, WINDOW_SECONDS, SimilarityCurves, check_window
from cookbot.perception.optimize import GASettings, optimize_all, optimize_ga, optimize_one
from cookbot.perception.recognizer import Calibration, Recognizer, RecognizerSpec, SigmoidSummary, WeightedPrompt
from cookbot.perception.sigmoid import SigmoidFit, fit_sigmoids

#: A calibrated fit whose change lies closer than this fraction of the
#: recording to its first or last frame is near the edge where it would score 0.
EDGE_MARGIN = 0.05
from cookbot.perception.similarity import SimilarityData


def _seconds_per_frame(data: SimilarityData) -> float:
    """The frame period (the mean one for irregular frames), to express the fit in seconds."""
    return 1.0 / data.fps if data.fps else data.duration / (data.n_frames - 1)


def _summary(fit: SigmoidFit, score: float, data: SimilarityData) -> SigmoidSummary:
    period = _seconds_per_frame(data)
    alpha, beta = float(fit.alpha[0]), float(fit.beta[0])
    return SigmoidSummary(
        alpha=alpha, beta=beta, alpha_per_second=alpha / period,
        beta_seconds=float(data.timestamps[0] + (beta - 1) * period),
        sigma=float(fit.sigma[0]), E=float(score))


def calibrate(
    data: SimilarityData,
    method: str = "ga",
    *,
    name: str = "recognizer",
    source: str = "",
    window_seconds: float = WINDOW_SECONDS,
    threshold: float = THRESHOLD,
    settings: GASettings = GASettings(),
    seed: int = 0,
    look_at: str | None = None,
) -> RecognizerSpec:
    """Find prompt weights on ``data`` by ``method`` (``ga``, ``one`` or ``all``) and
    return the recognizer file's contents; ``look_at`` names what the camera should watch."""
    check_window(data, window_seconds, source or "recording")
    started = time.perf_counter()
    curves = SimilarityCurves(data, window_seconds, threshold)
    if method == "ga":
        weights = optimize_ga(curves.score, data.n_prompts, settings, seed)
    elif method == "one":
        weights = optimize_one(curves.score, data.n_prompts)
    elif method == "all":
        weights = optimize_all(curves.score, data.n_prompts)
    else:
        raise CookbotError(f"unknown optimisation method '{method}' (choose ga, one or all)")
    weights = weights / weights.sum() if weights.sum() > 0 else np.full(data.n_prompts, 1.0 / data.n_prompts)
    result = curves.evaluate(weights[None])
    if not result.high[0] > result.low[0]:
        raise CookbotError(f"{source or 'recording'}: the weighted similarity is flat; nothing to calibrate on")
    texts = data.prompts or tuple(f"prompt {i}" for i in range(data.n_prompts))
    return RecognizerSpec(
        name=name,
        encoder=data.encoder,
        look_at=look_at,
        roi=data.roi,
        prompts=[WeightedPrompt(text=text, polarity=int(p), weight=float(w))
                 for text, p, w in zip(texts, data.polarity, weights)],
        window_seconds=window_seconds,
        fps=data.fps,
        a_min=float(result.low[0]),
        a_max=float(result.high[0]),
        threshold=threshold,
        fit=_summary(result.fit, float(result.score[0]), data),
        calibration=Calibration(
            method=method, source=source, date=datetime.now(timezone.utc).isoformat(timespec="seconds"),
            frames=data.n_frames, seed=seed if method == "ga" else None,
            settings=settings.as_dict() if method == "ga" else None,
            seconds=time.perf_counter() - started),
    )


def fit_caution(spec: RecognizerSpec) -> str | None:
    """A one-line warning when the calibrated fit describes no change inside its
    recording, or one within `EDGE_MARGIN` of its ends (a recording cut too
    short, or weights that follow noise); None when the fit is well inside."""
    fit = SigmoidFit(np.float64(spec.fit.alpha), np.float64(spec.fit.beta), np.float64(spec.fit.sigma),
                     np.bool_(True), spec.calibration.frames)
    margin = float(fit.margin(spec.threshold))
    if margin >= EDGE_MARGIN:
        return None
    where = (f"centre at frame {spec.fit.beta:.0f}, reaching {spec.threshold:g} at frame "
             f"{float(fit.crossing(spec.threshold)):.0f}, of {spec.calibration.frames}")
    if margin < 0:
        return f"the best fit describes no change inside the recording ({where}): E = 0, the weights follow nothing"
    return (f"the best fit's change lies within {EDGE_MARGIN:.0%} of the recording's ends ({where}): "
            f"record from well before the change to well after it")


@dataclass(frozen=True)
class Judgement:
    """A recognizer's behaviour on one recording.

    ``values`` is the scaled similarity ``a_hat`` and ``averages`` its trailing
    average, per frame; ``t_detected`` the first time the average reaches the
    threshold (None: never); ``t_diff`` its distance from ``t_data`` (None when
    either is unknown); ``fit`` the sigmoid fitted to the averages, whose ``E``
    is for reference only off the calibration recording; ``threshold`` the
    recognizer's.
    """

    timestamps: np.ndarray
    values: np.ndarray
    averages: np.ndarray
    t_detected: float | None
    t_data: float | None
    fit: SigmoidFit
    threshold: float

    @property
    def t_diff(self) -> float | None:
        if self.t_detected is None or self.t_data is None:
            return None
        return abs(self.t_detected - self.t_data)

    @property
    def score(self) -> float:
        return float(self.fit.score(self.threshold)[0])

    @property
    def inside(self) -> bool:
        """Whether the sigmoid fitted to the averages changes inside this recording."""
        return bool(self.fit.inside(self.threshold)[0])


def evaluate(spec: RecognizerSpec, data: SimilarityData, t_data: float | None = None, source: str = "") -> Judgement:
    """Run the recognizer over ``data`` as it would run online and report when it fires."""
    if data.n_prompts != len(spec.prompts):
        raise CookbotError(
            f"{source or 'similarities'}: has {data.n_prompts} prompts but recognizer '{spec.name}' "
            f"has {len(spec.prompts)}")
    if not np.array_equal(data.polarity, spec.polarity):
        raise CookbotError(f"{source or 'similarities'}: prompt polarities differ from recognizer '{spec.name}'")
    if data.encoder and spec.encoder and data.encoder != spec.encoder:
        raise CookbotError(f"{source or 'similarities'}: encoded with '{data.encoder}' but recognizer "
                           f"'{spec.name}' was calibrated with '{spec.encoder}'")
    recognizer = Recognizer(spec)
    values, averages = recognizer.replay(data)
    reached = np.flatnonzero(averages >= recognizer.threshold)
    t_detected = float(data.timestamps[reached[0]]) if reached.size else None
    return Judgement(data.timestamps, values, averages, t_detected,
                     data.t_data if t_data is None else t_data, fit_sigmoids(averages[None]), recognizer.threshold)
