import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cookbot.perception.curves import SimilarityCurves, moving_average
from cookbot.perception.optimize import optimize_one
from cookbot.perception.sigmoid import (
    SigmoidFit, fit_sigmoid_scipy, fit_sigmoids, frame_index, initial_guess, logit, sigmoid,
)
from cookbot.perception.similarity import SimilarityData
from cookbot.perception.synthetic import SHAPES, synthetic_similarities


def test_sigmoid_matches_the_formula_and_never_overflows():
    t = np.array([0.0, 10.0, 20.0])
    assert sigmoid(t, 0.3, 10.0) == pytest.approx(1 / (1 + np.exp(-0.3 * (t - 10.0))))
    assert sigmoid(np.array([-1e6, 1e6]), 1.0, 0.0).tolist() == [0.0, 1.0]


def test_score_is_alpha_beta_over_sigma_and_zero_when_degenerate():
    fit = SigmoidFit(np.array([0.2, 0.2, 0.2]), np.array([50.0, 50.0, 50.0]),
                     np.array([0.1, 0.0, 0.1]), np.array([True, True, False]), 100)
    assert fit.score(0.8).tolist() == [pytest.approx(100.0), 0.0, 0.0]


def test_a_fit_that_changes_outside_the_recording_scores_zero():
    # Centres before, inside and past frames 1..100; the last is inside, but so
    # gentle that it reaches 0.8 only after the last frame.
    fit = SigmoidFit(np.array([2.0, 0.2, 2.25, 0.01]), np.array([0.5, 50.0, 29676.0, 60.0]),
                     np.full(4, 0.1), np.full(4, True), 100)
    assert fit.inside(0.8).tolist() == [False, True, False, False]
    assert fit.score(0.8).tolist() == [0.0, pytest.approx(100.0), 0.0, 0.0]
    # Reaching the threshold on the last frame still counts as inside.
    edge = SigmoidFit(np.float64(0.1), np.float64(100 - np.log(4) / 0.1), np.float64(0.1), np.bool_(True), 100)
    assert float(edge.margin(0.8)) == pytest.approx(0.0, abs=1e-12) and bool(edge.inside(0.8))


def _within_reference(fit: SigmoidFit, k: int, y: np.ndarray) -> bool:
    """The fit is on the paper's bounds, its sigma is the error of its parameters (to 1e-7; the Newton
    step's early finish reports a predicted error), and that squared error at most 0.1 % above
    scipy's (issue 16), when scipy's fit succeeds at all, or both fits within 1e-5 rms (a step
    between two frames fits ever better as alpha grows; where either fit stops means nothing)."""
    reference = fit_sigmoid_scipy(y)
    on_bounds = fit.alpha[k] >= 0 and fit.beta[k] >= 0
    sigma = np.sqrt(np.mean((y - sigmoid(frame_index(y.size), fit.alpha[k], fit.beta[k])) ** 2))
    reported = abs(fit.sigma[k] - sigma) <= 1e-7 * sigma + 1e-12
    return on_bounds and reported and (
        not reference.ok or sigma ** 2 <= reference.sigma ** 2 * (1 + 1e-3) or max(sigma, reference.sigma) <= 1e-5)


#: The shapes a scaled similarity curve takes, as functions of the normalised time x in [0, 1].
CURVE_SHAPES = {
    "flat": lambda x, p: np.full_like(x, p),
    "rising": lambda x, p: sigmoid(x, 5 + 75 * p, 0.1 + 0.8 * p),
    "decreasing": lambda x, p: sigmoid(x, -(5 + 35 * p), p),
    "early": lambda x, p: 1 - np.exp(-x / (0.02 + 0.2 * p)),
    "late": lambda x, p: sigmoid(x, 10 + 70 * p, 0.7 + 0.3 * p),
    "ramp": lambda x, p: x,
    "step": lambda x, p: (x > p).astype(float),
    "dip then rise": lambda x, p: sigmoid(x, 10 + 30 * p, 0.6) - 0.3 * np.exp(-((x - 0.3) / 0.1) ** 2),
    "already changed": lambda x, p: (x > 0.02 * p).astype(float),
    "noise": lambda x, p: np.zeros_like(x),
}


def scaled_curve(shape: str, n_frames: int, parameter: float, noise: float, window: int, seed: int) -> np.ndarray:
    """A curve as calibration fits it: a shape plus noise, a trailing average, min-max scaled."""
    rng = np.random.default_rng(seed)
    x = np.linspace(0.0, 1.0, n_frames)
    y = CURVE_SHAPES[shape](x, parameter) + rng.normal(0.0, noise, n_frames)
    y = moving_average(y, np.maximum(np.arange(n_frames) - window + 1, 0))
    span = y.max() - y.min()
    return (y - y.min()) / span if span > 0 else np.zeros(n_frames)


@st.composite
def scaled_curves(draw) -> np.ndarray:
    shape = draw(st.sampled_from(sorted(CURVE_SHAPES)))
    n_frames = draw(st.integers(20, 3000))
    parameter = draw(st.floats(0.0, 1.0))
    noise = draw(st.floats(0.0, 0.5)) if shape != "noise" else 1.0
    return scaled_curve(shape, n_frames, parameter, noise, draw(st.integers(1, 40)), draw(st.integers(0, 2 ** 32 - 1)))


@settings(max_examples=300, deadline=None)
@given(curve=scaled_curves())
def test_fit_is_never_worse_than_the_reference(curve):
    fit = fit_sigmoids(curve)
    assert _within_reference(fit, 0, curve), (fit.alpha, fit.beta, fit.sigma, fit_sigmoid_scipy(curve))


@pytest.mark.parametrize("curve", [
    # Steps from a plateau that no sigmoid reaches (a level near 0.46, then 1): a gentle and a steep
    # valley, and the first fit in the gentle one, 2 % to 4 % worse than scipy's, was not doubted.
    ("step", 764, 0.5448413160577761, 0.4739240339025287, 29, 3433962085),
    ("step", 463, 0.444132646819587, 0.37853730354385284, 15, 1195601959),
    # A near step (alpha 16 per frame): a step of 1e-3 of alpha moved the sigmoid's argument by 0.24
    # at the last frame, and the Newton step's early finish reported sigma 3e-7 off.
    ("late", 20, 0.999999999906399, 0.0, 1, 0),
    # A noisy rise: the mirror case, the first fit in the steeper valley, 1.7 % worse than scipy's.
    ("rising", 256, 0.9618975333276837, 0.3143568716038688, 21, 3271853286),
    # A step at the last frame: both fits exact to 1e-6 rms, scipy's 15 times closer.
    ("step", 2788, 0.9999999999, 0.0, 1, 0),
    # Flat curves without noise, min-max scaled rounding error: a level, a dip, then a rise to 1, whose
    # steep valley lies past the gentle fit's centre (18 frames on the second): 33 % and 1 % above scipy's
    # error before the other valley was looked for at the curve's best step, the second still with
    # sigmoids 2, 8, 32 and 128 frames wide tried there.
    ("flat", 284, 0.6967863944637107, 0.0, 14, 0),
    ("flat", 200, 0.8699170826668836, 0.0, 27, 0),
], ids=["step-764", "step-463", "near-step-20", "rising-256", "last-frame-step", "flat-284", "flat-200"])
def test_fits_that_property_runs_found_worse_than_the_reference(curve):
    y = scaled_curve(*curve)
    fit = fit_sigmoids(y)
    assert _within_reference(fit, 0, y), (fit.alpha, fit.beta, fit.sigma, fit_sigmoid_scipy(y))


#: Curves drawn as `scaled_curves` draws them whose first Levenberg-Marquardt pass ends above the
#: least-squares optimum, with that optimum as `tools/hard_curves.py`'s global search found it: a
#: few of each shape and each refit without which the fit would miss too.
HARD_CURVES = json.loads((Path(__file__).parent / "data" / "hard_curves.json").read_text())["curves"]


@pytest.mark.parametrize("hard", HARD_CURVES, ids=lambda hard: "{}-{}".format(*hard["curve"][:2]).replace(" ", "-"))
def test_every_hard_curve_is_fitted_at_its_optimum(hard):
    """At most 1e-6 of the optimum's squared error above it, on the bounds, with the sigma of its
    parameters (unless both are within 1e-5 rms: a step fits ever better as alpha grows)."""
    y = scaled_curve(*hard["curve"])
    fit = fit_sigmoids(y)
    error = float(np.sum((y - sigmoid(frame_index(y.size), fit.alpha[0], fit.beta[0])) ** 2))
    assert error <= hard["optimum"] * (1 + 1e-6) + 1e-10 * y.size, (error, hard)
    assert fit.alpha[0] >= 0 and fit.beta[0] >= 0 and fit.sigma[0] == pytest.approx(np.sqrt(error / y.size), rel=1e-7)


def _hard_curves_tool():
    import importlib.util

    spec = importlib.util.spec_from_file_location("hard_curves", Path(__file__).parents[1] / "tools" / "hard_curves.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    return tool


def test_the_hard_curves_optima_are_found_where_a_local_fit_misses_them():
    """`tools/hard_curves.py`'s global search: a clean sigmoid's own parameters, and on a noisy step
    near the last frame the steep fit 8 % below scipy's, which the fit reaches only through the
    other valley's refit."""
    tool = _hard_curves_tool()
    optimum, alpha, beta = tool.best_known(sigmoid(frame_index(500), 0.05, 320.0), starts=[])
    assert optimum < 1e-15 and (alpha, beta) == (pytest.approx(0.05, rel=1e-6), pytest.approx(320.0, rel=1e-6))
    late = next(hard for hard in HARD_CURVES if hard["curve"][:2] == ["late", 1154])
    y = scaled_curve(*late["curve"])
    reference = fit_sigmoid_scipy(y)
    optimum, alpha, beta = tool.best_known(y, starts=[])
    assert optimum < 0.95 * reference.sigma ** 2 * y.size and alpha > 10 * reference.alpha
    record = tool.examine(tuple(late["curve"]), margin=1e-6)
    assert record["optimum"] == pytest.approx(late["optimum"], rel=1e-9)
    assert not record["missed"] and record["needs"] == ["other valley"]


@pytest.mark.parametrize("recording", ["butter", "boil"])
def test_the_curves_a_ga_fits_are_fitted_at_their_optimum(recording):
    """The GA's own curves, not the property test's shapes: 12 of each of a short GA's populations
    at its random start and at generations 10 and 20, on the shipped butter recording and on a
    synthetic boil, each fitted in its population's batch and within 1e-6 of the optimum that
    `tools/hard_curves.py`'s global search finds."""
    from cookbot.perception.optimize import GASettings, evolve
    from cookbot.perception.similarity import load_similarities

    data = (load_similarities(Path(__file__).parent / "data" / "butter_melting_0.npz") if recording == "butter"
            else synthetic_similarities("late", n_frames=1000, n_prompts=30, seed=3))
    curves, generations, fitted = SimilarityCurves(data), iter(range(21)), []

    def fitness(weights):
        evaluation = curves.evaluate(weights)
        if next(generations) in (0, 10, 20):
            fitted.extend(zip(evaluation.scaled[:12].copy(), evaluation.fit.alpha[:12], evaluation.fit.beta[:12]))
        return evaluation.score

    for _ in evolve(fitness, data.similarities.shape[1], GASettings(population=40, generations=20), seed=1):
        pass
    tool = _hard_curves_tool()
    assert len(fitted) == 36
    for y, alpha, beta in fitted:
        optimum = tool.best_known(y, starts=[(alpha, beta)])[0]
        assert tool.sse(y, alpha, beta) <= optimum * (1 + 1e-6) + 1e-10 * y.size, (alpha, beta, optimum)


def test_batched_fit_of_a_mixed_batch_is_never_worse_than_the_reference():
    # Many curves in one call, as the GA fits them: a curve's neighbours in the
    # batch must not change where its fit ends.
    rng = np.random.default_rng(16)
    x = np.linspace(0.0, 1.0, 1200)
    curves = [CURVE_SHAPES[name](x, p) + rng.normal(0, noise, x.size)
              for name, p, noise in zip(rng.choice(sorted(CURVE_SHAPES), 120), rng.uniform(0, 1, 120),
                                         rng.uniform(0.0, 0.4, 120))]
    curves = np.array([(c - c.min()) / (c.max() - c.min()) for c in curves])
    fit = fit_sigmoids(curves)
    assert all(_within_reference(fit, k, y) for k, y in enumerate(curves))


def test_one_picks_the_prompt_that_carries_the_change_not_a_noise_prompt():
    # Issue 16: T = 1200, N = 40, one prompt with a sigmoid change, the rest noise.
    for seed in (1, 2, 3):
        rng = np.random.default_rng(seed)
        n_frames, n_prompts = 1200, 40
        similarities = 0.22 + rng.normal(0, 0.01, (n_frames, n_prompts))
        carrier = int(rng.integers(n_prompts))
        polarity = np.where(np.arange(n_prompts) % 2 == 0, 1.0, -1.0)
        similarities[:, carrier] += polarity[carrier] * 0.04 * sigmoid(np.linspace(0, 1, n_frames), 25, 0.6)
        curves = SimilarityCurves(SimilarityData.at_fps(similarities, polarity, 10.0))
        assert np.argmax(optimize_one(curves.score, n_prompts)) == carrier
        scores = curves.score(np.eye(n_prompts))
        assert scores[carrier] > 10 and np.delete(scores, carrier).max() == 0.0


def test_clean_sigmoid_is_recovered_exactly():
    t = frame_index(800)
    y = sigmoid(t, 0.05, 520.0)
    fit = fit_sigmoids(y)
    assert fit.alpha[0] == pytest.approx(0.05, rel=1e-6)
    assert fit.beta[0] == pytest.approx(520.0, rel=1e-6)
    assert fit.sigma[0] < 1e-6


@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_batched_fit_reaches_scipy_or_better_on_weighted_curves(shape):
    data = synthetic_similarities(shape, n_frames=1500, n_prompts=30, seed=4)
    curves = SimilarityCurves(data)
    rng = np.random.default_rng(7)
    weights = rng.uniform(0, 1, (40, data.n_prompts))
    weights[:15] **= 6  # a few dominant prompts, as in a late GA population
    result = curves.evaluate(weights)
    assert all(_within_reference(result.fit, k, y) for k, y in enumerate(result.scaled))


def test_flat_curve_scores_zero():
    data = synthetic_similarities("late", n_frames=300, n_prompts=4, seed=0)
    flat = data.similarities.copy()
    flat[:] = 0.25
    curves = SimilarityCurves(type(data)(flat, data.polarity, data.timestamps, data.fps))
    assert curves.score(np.ones((1, 4))).tolist() == [0.0]


def test_reference_reports_an_exhausted_budget_as_a_failed_fit():
    y = sigmoid(frame_index(500), 0.02, 300.0)
    fit = fit_sigmoid_scipy(y, max_evaluations=1)
    assert not fit.ok and float(fit.score(0.8)) == 0.0
    assert (float(fit.alpha), float(fit.beta), float(fit.sigma), fit.n_frames) == (0.0, 0.0, np.inf, 500)


def test_the_reference_starts_from_the_papers_slope_and_the_recordings_middle():
    # The curve that start describes is fitted in one evaluation; from anywhere else TRF needs about ten.
    for n_frames in (200, 301):
        fit = fit_sigmoid_scipy(sigmoid(frame_index(n_frames), 0.1, n_frames / 2), max_evaluations=1)
        assert bool(fit.ok) and (float(fit.alpha), float(fit.beta)) == (0.1, n_frames / 2)


def test_the_reference_is_bounded_at_zero_not_beyond():
    # A change centred half a frame before the first: beta = 0.5 lies inside the paper's bounds.
    fit = fit_sigmoid_scipy(sigmoid(frame_index(200), 0.05, 0.5))
    assert bool(fit.ok) and (float(fit.alpha), float(fit.beta)) == (pytest.approx(0.05), pytest.approx(0.5))


def test_the_references_sigma_is_the_root_mean_squared_residual():
    t = frame_index(300)
    y = np.clip(sigmoid(t, 0.05, 140.0) + np.random.default_rng(3).normal(0, 0.05, t.size), 0, 1)
    fit = fit_sigmoid_scipy(y)
    residual = y - 1 / (1 + np.exp(-float(fit.alpha) * (t - float(fit.beta))))
    assert float(fit.sigma) == pytest.approx(np.sqrt(np.mean(residual ** 2)), rel=1e-9) and 0.04 < fit.sigma < 0.06


def test_margin_is_the_least_distance_of_the_centre_and_the_crossing_from_either_end():
    # T = 101 frames; the crossing of 0.8 lies logit(0.8) / 0.1 = 13.86 frames after beta, of 0.2 as far before.
    step = logit(0.8) / 0.1
    fit = SigmoidFit(np.full(2, 0.1), np.array([21.0, 81.0]), np.full(2, 0.1), np.full(2, True), 101)
    assert fit.margin(0.8).tolist() == pytest.approx([20 / 100, (101 - 81 - step) / 100], rel=1e-12)  # beta - 1; T - crossing
    assert fit.margin(0.2).tolist() == pytest.approx([(21 - step - 1) / 100, 20 / 100], rel=1e-12)  # crossing - 1; T - beta
    one_frame = SigmoidFit(np.float64(1.0), np.float64(1.0), np.float64(0.1), np.bool_(True), 1)
    assert float(one_frame.margin(0.5)) == 0.0 and bool(one_frame.inside(0.5))
    two_frames = SigmoidFit(np.float64(1.0), np.float64(1.5), np.float64(0.1), np.bool_(True), 2)
    assert float(two_frames.margin(0.5)) == 0.5  # half a frame from either end, of the one frame between them


def test_the_start_is_read_off_each_curves_areas():
    t = frame_index(100)
    curves = np.stack([sigmoid(t, 0.2, 50.0), np.zeros(100), np.ones(100), (t > 50).astype(float)])
    alpha, beta = initial_guess(curves, t)
    assert (alpha[0], beta[0]) == (pytest.approx(0.2, rel=1e-3), pytest.approx(50.0, abs=1e-3))
    # Never rising, risen from the first frame, a step: centres clipped to the frames, the steepest start 1.
    assert beta[1:].tolist() == [100.0, 1.0, 50.5] and alpha[1:].tolist() == [1.0, 1.0, 1.0]
    # Every other frame: the areas are twice the sums.
    alpha, beta = initial_guess(curves[:1, ::2], t[::2])
    assert (alpha[0], beta[0]) == (pytest.approx(0.2, rel=1e-2), pytest.approx(50.0, abs=1e-2))
    alpha, beta = initial_guess(np.array([[0.2, 0.9]]), np.array([1.0, 3.0]))
    assert (float(alpha[0]), float(beta[0])) == (1.0, pytest.approx(1.8))


#: An individual of a GA population on the paper-sized synthetic matrix whose
#: curve dips before it rises: its fit starts on an indefinite Hessian and must
#: cross a long curved valley (Gauss-Newton steps stalled there, 0.7 % above scipy).
VALLEY_WEIGHTS = [
    0.931, 0.027, 0.293, 0.822, 0.961, 0.713, 0.069, 0.44, 0.126, 0.0, 1.0, 0.987, 0.783, 0.854, 0.935, 0.785,
    0.13, 0.998, 0.498, 0.0, 0.068, 0.522, 0.594, 0.222, 0.571, 0.462, 0.37, 0.66, 0.519, 0.002, 0.25, 0.291,
    0.067, 0.355, 0.726, 0.318, 0.005, 0.958, 1.0, 1.0, 0.634, 0.036, 0.824, 0.227, 0.601, 0.0, 0.395, 0.799,
    0.697, 0.575,
]


def test_fit_crosses_a_curved_valley_to_scipys_optimum():
    data = synthetic_similarities("late", n_frames=3000, n_prompts=50, fps=10.0, seed=0)
    result = SimilarityCurves(data).evaluate(np.array([VALLEY_WEIGHTS]))
    reference = fit_sigmoid_scipy(result.scaled[0])
    assert reference.ok and result.fit.sigma[0] <= reference.sigma * (1 + 1e-9)


def test_fit_of_a_real_recordings_curves_is_never_worse_than_the_reference():
    # `cookbot encode` of `cookbot sim record --scenario butter_melting --seed 0` with
    # openclip:cookbot-sim and weights/prompts/butter.yaml: every single prompt (ONE's
    # candidates), equal weights (ALL) and random weights (a GA population).
    from cookbot.perception.similarity import load_similarities

    data = load_similarities(Path(__file__).parent / "data" / "butter_melting_0.npz")
    rng = np.random.default_rng(18)
    weights = np.vstack([np.eye(data.n_prompts), np.ones(data.n_prompts), rng.uniform(0, 1, (40, data.n_prompts)) ** 4])
    result = SimilarityCurves(data).evaluate(weights)
    assert all(_within_reference(result.fit, k, y) for k, y in enumerate(result.scaled) if result.high[k] > result.low[k])


@pytest.mark.parametrize("noise", [0.0, 0.05, 0.2])
@pytest.mark.parametrize("centre", [0.3, 0.5, 0.8])
def test_a_falling_curve_is_fitted_on_the_bounds(centre, noise):
    """A decreasing curve pulls alpha below 0 (a falling sigmoid fits it better); the
    bound alpha >= 0 must hold all the same, at scipy's error or below."""
    rng = np.random.default_rng(int(100 * centre + 1000 * noise))
    x = np.linspace(0.0, 1.0, 500)
    y = CURVE_SHAPES["decreasing"](x, centre) + rng.normal(0.0, noise, x.size)
    y = (y - y.min()) / (y.max() - y.min())
    fit = fit_sigmoids(y)
    assert fit.alpha[0] >= 0 and fit.beta[0] >= 0, (fit.alpha, fit.beta)
    assert _within_reference(fit, 0, y)


def _clean_batch(n_frames: int, n_curves: int = 20) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(1)
    alpha = rng.uniform(4.0, 40.0, n_curves) / n_frames
    beta = rng.uniform(0.3, 0.7, n_curves) * n_frames
    return sigmoid(frame_index(n_frames)[None], alpha[:, None], beta[:, None]), alpha, beta


@pytest.mark.parametrize("n_frames", [300, 1200])
def test_a_clean_sigmoid_needs_few_full_evaluations(monkeypatch, n_frames):
    """The start read off each curve (`initial_guess`) is close: on clean sigmoids the fit
    evaluates each curve on all its frames at most 5 times, and on the coarse sample (every
    k-th frame, in float32, for curves of 600 frames or more) at most 5 times. From the paper's
    start (alpha 0.1, beta T/2) it takes 11 and 13."""
    import cookbot.perception.sigmoid as module

    evaluated = {np.float64: 0, np.float32: 0}
    real = module._derivatives

    def counted(curves, basis, alpha, beta):
        evaluated[curves.dtype.type] += len(curves)
        return real(curves, basis, alpha, beta)

    monkeypatch.setattr(module, "_derivatives", counted)
    curves, alpha, beta = _clean_batch(n_frames)
    fit = fit_sigmoids(curves)
    assert fit.alpha == pytest.approx(alpha, rel=1e-9) and fit.beta == pytest.approx(beta, rel=1e-9)
    assert evaluated[np.float64] <= 5 * len(curves), evaluated
    assert evaluated[np.float32] <= 5 * len(curves), evaluated


def test_a_fit_is_doubted_on_each_of_its_five_signs_and_only_past_their_bounds():
    """`_doubtful` (which sends a fit to the restarts) at and just past each bound: steeper than 0.5 per
    frame, a rise under a half over the recording, an error over half the curve's variance; and alpha on
    0 or a centre off frames 1..T, each of which also leaves a rise of at most a half."""
    from scipy.optimize import brentq

    from cookbot.perception.sigmoid import _doubtful

    n = 100
    y = sigmoid(frame_index(n), 0.1, 50.0)
    variance = float(np.sum(y * y) - np.sum(y) ** 2 / n)
    half_rise = brentq(lambda a: sigmoid(n, a, 50.0) - sigmoid(1, a, 50.0) - 0.5, 1e-4, 0.1)
    cases = [  # (alpha, beta, sse), doubted?
        ((0.1, 50.0, 0.0), False), ((0.0, 50.0, 0.0), True), ((0.1, 0.999, 0.0), True), ((0.1, 100.001, 0.0), True),
        ((0.5, 50.0, 0.0), False), ((0.5001, 50.0, 0.0), True),
        ((half_rise * 1.0001, 50.0, 0.0), False), ((half_rise * 0.9999, 50.0, 0.0), True),
        ((0.1, 50.0, 0.5 * variance), False), ((0.1, 50.0, 0.5001 * variance), True),
    ]
    alpha, beta, sse = (np.array(column) for column in zip(*(fit for fit, _ in cases)))
    doubted = [expected for _, expected in cases]
    assert _doubtful(np.tile(y, (len(cases), 1)), alpha, beta, sse).tolist() == doubted


def _noisy_batch() -> np.ndarray:
    """200 noisy curves of every shape that changes, 1200 frames, smoothed by a 30-frame average and
    min-max scaled, as calibration fits them."""
    rng = np.random.default_rng(16)
    x = np.linspace(0.0, 1.0, 1200)
    shapes = sorted(set(CURVE_SHAPES) - {"noise"})
    curves = []
    for name, p, noise in zip(rng.choice(shapes, 200), rng.uniform(0.2, 0.8, 200), rng.uniform(0.05, 0.4, 200)):
        y = moving_average(CURVE_SHAPES[name](x, p) + rng.normal(0, noise, x.size), np.maximum(np.arange(x.size) - 29, 0))
        curves.append((y - y.min()) / (y.max() - y.min()))
    return np.array(curves)


def test_each_fit_ends_where_no_nearby_point_is_better():
    """A fit stops at a minimum, not a step short of it: moving either parameter by 1e-5 or 1e-4 of
    itself lowers no curve's squared error by more than 1e-9 of it (today's worst is 3e-10; taking
    the Newton step's early finish backwards gives 4e-6)."""
    curves = _noisy_batch()
    fit = fit_sigmoids(curves)
    t = frame_index(curves.shape[1])

    def sse(alpha, beta):
        return ((curves - sigmoid(t, alpha[:, None], beta[:, None])) ** 2).sum(axis=1)

    at_fit = sse(fit.alpha, fit.beta)
    for d in (1e-5, 1e-4):
        for da, db in ((1 + d, 1), (1 - d, 1), (1, 1 + d), (1, 1 - d)):
            assert np.all(at_fit - sse(fit.alpha * da, fit.beta * db) <= 1e-9 * at_fit), (d, da, db)


def test_noisy_curves_are_fitted_within_the_evaluation_budget_the_ga_is_timed_with(monkeypatch):
    """On `_noisy_batch` the fit evaluates each curve on all its frames 28.3 times on average (the
    restarts of doubtful fits included) and on the coarse sample 11.0 times; the budget allows 5 % more
    (without the Newton step's early finish it is 30.2): the GA's speed rests on this count."""
    import cookbot.perception.sigmoid as module

    evaluated = {np.float64: 0, np.float32: 0}
    real = module._derivatives

    def counted(curves, basis, alpha, beta):
        evaluated[curves.dtype.type] += len(curves)
        return real(curves, basis, alpha, beta)

    curves = _noisy_batch()
    monkeypatch.setattr(module, "_derivatives", counted)
    fit_sigmoids(curves)
    assert evaluated[np.float64] <= 1.05 * 28.3 * len(curves), evaluated
    assert evaluated[np.float32] <= 1.05 * 11.0 * len(curves), evaluated


def test_a_refit_from_the_other_valley_is_kept_only_where_it_ends_better(monkeypatch):
    """Offered, for every curve, a start at 10^4 times its fit's slope (a saturated step, from which
    Levenberg-Marquardt stalls on the plateau), the fit keeps its first result (with no fit doubted,
    so that the restarts cannot mend a wrongly kept refit)."""
    import cookbot.perception.sigmoid as module

    curves, alpha, beta = _clean_batch(300)
    monkeypatch.setattr(module, "_other_valley", lambda curves, t, a, b: (a * 1e4, b, np.ones(len(a), bool)))
    monkeypatch.setattr(module, "_doubtful", lambda curves, a, b, sse: np.zeros(len(a), bool))
    fit = fit_sigmoids(curves)
    assert fit.alpha == pytest.approx(alpha, rel=1e-9) and fit.beta == pytest.approx(beta, rel=1e-9)


def test_the_other_valley_is_looked_for_at_the_centre_of_the_curves_best_step():
    """A gentle fit of a step is offered the step itself: its centre half way between the probe's
    samples around it (every 10th frame of 1000), 0 for a curve risen before its first frame and
    half a stride past the last sample for one that never rises, each with the narrowest width."""
    from cookbot.perception.sigmoid import _other_valley

    t = frame_index(1000)
    curves = np.stack([(t > 700.3).astype(float), np.ones(1000), np.zeros(1000), (t > 995.0).astype(float)])
    alpha, beta, beaten = _other_valley(curves, t, np.full(4, 0.001), np.full(4, 500.0))
    assert beta.tolist() == [696.0, 0.0, 996.0, 996.0] and alpha.tolist() == [2.0] * 4 and beaten.all()
    # The best step in least squares, not the first crossing of 1/2: levels 0.2 up to frame 300, 0.7 to
    # 400, 0.4 to 500, then 1 (each sample costs y^2 before the step, (1 - y)^2 after it).
    levels = np.select([t <= 300, t <= 400, t <= 500], [0.2, 0.7, 0.4], 1.0)
    _, beta, _ = _other_valley(levels[None], t, np.array([0.001]), np.array([900.0]))
    assert beta.tolist() == [296.0]
    levels = np.select([t <= 300, t <= 400, t <= 500], [0.2, 0.7, 0.2], 1.0)  # now the dip outweighs the rise
    _, beta, _ = _other_valley(levels[None], t, np.array([0.001]), np.array([900.0]))
    assert beta.tolist() == [496.0]
    # A fit the probe cannot better keeps its valley.
    _, _, beaten = _other_valley(sigmoid(t, 0.02, 400.0)[None], t, np.array([0.02]), np.array([400.0]))
    assert not beaten[0]


def test_three_iterations_fit_a_clean_sigmoid():
    """On a curve too short for the coarse fit the start is `initial_guess` itself, so three
    Levenberg-Marquardt iterations are enough (from the paper's start they leave alpha 60 % off)."""
    curves, alpha, beta = _clean_batch(300)
    fit = fit_sigmoids(curves, max_iterations=3)
    assert fit.alpha == pytest.approx(alpha, rel=1e-2) and fit.beta == pytest.approx(beta, rel=1e-3)
