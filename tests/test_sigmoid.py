import numpy as np
import pytest

from cookbot.perception.curves import SimilarityCurves
from cookbot.perception.sigmoid import SigmoidFit, fit_sigmoid_scipy, fit_sigmoids, frame_index, sigmoid
from cookbot.perception.synthetic import SHAPES, synthetic_similarities


def test_sigmoid_matches_the_formula_and_never_overflows():
    t = np.array([0.0, 10.0, 20.0])
    assert sigmoid(t, 0.3, 10.0) == pytest.approx(1 / (1 + np.exp(-0.3 * (t - 10.0))))
    assert sigmoid(np.array([-1e6, 1e6]), 1.0, 0.0).tolist() == [0.0, 1.0]


def test_score_is_alpha_beta_over_sigma_and_zero_when_degenerate():
    fit = SigmoidFit(np.array([0.2, 0.2, 0.2]), np.array([50.0, 50.0, 50.0]),
                     np.array([0.1, 0.0, 0.1]), np.array([True, True, False]))
    assert fit.score.tolist() == [pytest.approx(100.0), 0.0, 0.0]


def _matches_reference(fit: SigmoidFit, k: int, reference: SigmoidFit) -> bool:
    """Same optimum (1e-4 relative, beta near 0 compared absolutely) or a fit at least as good."""
    same = (abs(fit.alpha[k] - reference.alpha) <= 1e-4 * reference.alpha
            and abs(fit.beta[k] - reference.beta) <= 1e-4 * max(reference.beta, 1.0)
            and abs(fit.sigma[k] - reference.sigma) <= 1e-4 * reference.sigma)
    return same or fit.sigma[k] ** 2 <= reference.sigma ** 2 * (1 + 1e-9)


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
    fit = result.fit
    for k, y in enumerate(result.scaled):
        reference = fit_sigmoid_scipy(y)
        if reference.ok:
            assert _matches_reference(fit, k, reference), (k, fit.alpha[k], fit.beta[k], reference)


def test_flat_curve_scores_zero():
    data = synthetic_similarities("late", n_frames=300, n_prompts=4, seed=0)
    flat = data.similarities.copy()
    flat[:] = 0.25
    curves = SimilarityCurves(type(data)(flat, data.polarity, data.timestamps, data.fps))
    assert curves.score(np.ones((1, 4))).tolist() == [0.0]


def test_reference_reports_an_exhausted_budget_as_a_failed_fit():
    y = sigmoid(frame_index(500), 0.02, 300.0)
    fit = fit_sigmoid_scipy(y, max_evaluations=1)
    assert not fit.ok and float(fit.score) == 0.0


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
    assert reference.ok and _matches_reference(result.fit, 0, reference)
