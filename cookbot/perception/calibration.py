"""Calibrating a recognizer on one recording or several, and judging it on another.

``calibrate`` is the paper's optimisation step (no labels: it only needs
recordings of one state change; several make weights and a scaling that hold
in other kitchens); ``evaluate`` is its evaluation step (the annotated
``t_data`` is needed only to report ``t_diff``).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from datetime import datetime, timezone

import numpy as np

from cookbot.errors import CookbotError
from cookbot.perception.curves import THRESHOLD, WINDOW_SECONDS, CalibrationCurves, check_window, spans
from cookbot.perception.optimize import GASettings, normalised, optimize_all, optimize_ga, optimize_one
from cookbot.perception.recognizer import (
    Baseline, Calibration, CalibrationRecording, Recognizer, RecognizerSpec, SigmoidSummary, WeightedPrompt,
)
from cookbot.perception.sigmoid import SigmoidFit, fit_sigmoids
from cookbot.perception.similarity import SimilarityData

#: A calibrated fit whose change lies closer than this fraction of the
#: recording to its first or last frame is near the edge where it would score 0.
EDGE_MARGIN = 0.05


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


def _names(source: str | Sequence[str], count: int) -> list[str]:
    """What to call each recording in messages and in the file ("recording k" where none is given)."""
    given = [source] if isinstance(source, str) else list(source)
    default = ["recording"] if count == 1 else [f"recording {k + 1}" for k in range(count)]
    return [given[k] if k < len(given) and given[k] else default[k] for k in range(count)]


def _check_alike(recordings: Sequence[SimilarityData], sources: Sequence[str]) -> None:
    """Refuse calibration recordings that were not encoded alike: one scaling and one set of weights
    mean something only over the same prompts, encoder and crop."""
    first = recordings[0]
    for data, source in zip(recordings[1:], sources[1:]):
        differs = [what for what, same in (
            ("prompts", np.array_equal(data.polarity, first.polarity)  # as many prompts, each of the same sign
             and (data.prompts is None or first.prompts is None or data.prompts == first.prompts)),
            ("encoder", data.encoder == first.encoder),
            ("roi", data.roi == first.roi)) if not same]
        if differs:
            raise CookbotError(f"{source}: its {' and '.join(differs)} differ from {sources[0]}'s; calibrate on "
                               f"recordings encoded with the same prompts, encoder and crop")


def calibrate(
    data: SimilarityData | Sequence[SimilarityData],
    method: str = "ga",
    *,
    name: str = "recognizer",
    source: str | Sequence[str] = "",
    window_seconds: float = WINDOW_SECONDS,
    threshold: float = THRESHOLD,
    settings: GASettings = GASettings(),
    seed: int = 0,
    look_at: str | None = None,
    baseline_seconds: float | None = None,
) -> RecognizerSpec:
    """Find prompt weights on ``data`` by ``method`` (``ga``, ``one`` or ``all``) and
    return the recognizer file's contents; ``look_at`` names what the camera should watch.

    ``data`` may be several recordings of the same change (``source`` then
    names each): they are scored as one, by `CalibrationCurves` (one scaling,
    the worst recording's E). ``baseline_seconds`` re-anchors the scaling on
    each run's first seconds (None: the paper's fixed scaling).
    """
    recordings = [data] if isinstance(data, SimilarityData) else list(data)
    if not recordings:
        raise CookbotError("calibrate needs at least one recording")
    sources = _names(source, len(recordings))
    _check_alike(recordings, sources)
    for recording, text in zip(recordings, sources):
        check_window(recording, window_seconds, text)
        if baseline_seconds is not None and baseline_seconds >= recording.duration:
            raise CookbotError(f"{text}: the {baseline_seconds:g} s baseline is not shorter than the recording "
                               f"({recording.duration:.1f} s)")
    started = time.perf_counter()
    curves = CalibrationCurves(recordings, window_seconds, threshold, baseline_seconds)
    n_prompts = recordings[0].n_prompts
    if method == "ga":
        weights = optimize_ga(curves.score, n_prompts, settings, seed)
    elif method == "one":
        weights = optimize_one(curves.score, n_prompts)
    elif method == "all":
        weights = optimize_all(curves.score, n_prompts)
    else:
        raise CookbotError(f"unknown optimisation method '{method}' (choose ga, one or all)")
    weights = normalised(weights)
    result = curves.evaluate(weights[None])
    if not spans(result.a_min[0], result.a_max[0]):
        raise CookbotError(f"{', '.join(sources)}: the weighted similarity is flat; nothing to calibrate on")
    scores = result.scores[:, 0]
    worst = int(scores.argmin())
    first = recordings[0]
    texts = next((r.prompts for r in recordings if r.prompts), None) or tuple(f"prompt {i}" for i in range(n_prompts))
    fps = {recording.fps for recording in recordings}
    return RecognizerSpec(
        name=name,
        encoder=first.encoder,
        look_at=look_at,
        roi=first.roi,
        prompts=[WeightedPrompt(text=text, polarity=int(p), weight=float(w))
                 for text, p, w in zip(texts, first.polarity, weights)],
        window_seconds=window_seconds,
        fps=fps.pop() if len(fps) == 1 else None,
        a_min=float(result.a_min[0]),
        a_max=float(result.a_max[0]),
        baseline=None if result.level is None else Baseline(seconds=baseline_seconds, level=float(result.level[0]),
                                                                 follow=float(result.follow[0])),
        threshold=threshold,
        fit=_summary(result.recordings[worst].fit, float(scores[worst]), recordings[worst]),
        calibration=Calibration(
            method=method, source=sources[worst], date=datetime.now(timezone.utc).isoformat(timespec="seconds"),
            frames=recordings[worst].n_frames,
            recordings=None if len(recordings) == 1 else [
                CalibrationRecording(source=text, frames=recording.n_frames, E=float(score))
                for text, recording, score in zip(sources, recordings, scores)],
            seed=seed if method == "ga" else None,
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
    differs = [what for what, same in (
        ("prompt texts", data.prompts is None or data.prompts == tuple(prompt.text for prompt in spec.prompts)),
        ("crop (roi)", data.roi == (tuple(spec.roi) if spec.roi else None))) if not same]
    if differs:  # another recipe's prompts of the same signs, say: the weights would score what they were not fit to
        raise CookbotError(f"{source or 'similarities'}: its {' and '.join(differs)} differ from those of recognizer "
                           f"'{spec.name}'; encode the recording with the recognizer's (evaluate --recording does)")
    recognizer = Recognizer(spec)
    values, averages, done = recognizer.replay(data)
    t_detected = float(data.timestamps[done.argmax()]) if done.any() else None
    return Judgement(data.timestamps, values, averages, t_detected,
                     data.t_data if t_data is None else t_data, fit_sigmoids(averages[None]), recognizer.threshold)
