import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cookbot.errors import CookbotError
from cookbot.perception.curves import (
    EDGE_TOLERANCE, SimilarityCurves, check_window, moving_average, spans, window_starts,
)
from cookbot.perception.similarity import SimilarityData


def test_fixed_rate_window_is_round_window_times_fps():
    starts = window_starts(np.arange(10) / 10.0, 0.3, fps=10.0)
    assert starts.tolist() == [0, 0, 0, 1, 2, 3, 4, 5, 6, 7]


def test_timestamp_window_is_trailing_and_half_open():
    t = np.array([0.0, 1.0, 2.5, 3.0, 3.1, 7.0])
    # window (t - 3, t]: at t=3.0 the frame at 0.0 is out, at t=3.1 the frame at 0.0 too
    assert window_starts(t, 3.0).tolist() == [0, 0, 0, 1, 1, 5]
    assert window_starts(t, 0.0).tolist() == [0, 1, 2, 3, 4, 5]


def test_moving_average_by_hand():
    values = np.array([1.0, 2.0, 3.0, 4.0, 10.0])
    starts = np.array([0, 0, 0, 1, 2])
    assert moving_average(values, starts).tolist() == pytest.approx([1.0, 1.5, 2.0, 3.0, 17 / 3])


def test_weighted_similarity_is_the_papers_formula(boiling):
    curves = SimilarityCurves(boiling)
    w = np.linspace(0.1, 1.0, boiling.n_prompts)
    expected = (boiling.similarities * boiling.polarity * w).sum(axis=1) / w.sum()
    assert curves.weighted(w[None])[0] == pytest.approx(expected, rel=1e-12)
    averaged = moving_average(expected, window_starts(boiling.timestamps, 3.0, 10.0))
    assert curves.averaged(w[None])[0] == pytest.approx(averaged, rel=1e-10)


def test_scaling_uses_min_and_max_of_the_average(boiling):
    curves = SimilarityCurves(boiling)
    w = np.linspace(1.0, 0.1, boiling.n_prompts)[None]
    averaged = curves.averaged(w)[0]
    result = curves.evaluate(w)
    assert result.low[0] == pytest.approx(averaged.min()) and result.high[0] == pytest.approx(averaged.max())
    assert result.scaled[0] == pytest.approx((averaged - averaged.min()) / (averaged.max() - averaged.min()))


def test_zero_weights_give_zero_score(boiling):
    assert SimilarityCurves(boiling).score(np.zeros((1, boiling.n_prompts))).tolist() == [0.0]


def test_recording_shorter_than_the_window_is_refused():
    data = SimilarityData.at_fps(np.ones((20, 2)), np.array([1.0, -1.0]), fps=10.0)
    with pytest.raises(CookbotError, match="too short for the 3 s averaging window"):
        check_window(data, 3.0, "short.npz")
    check_window(data, 0.0, "short.npz")


def _starts_by_loop(timestamps, window_seconds, fps):
    """Each frame's trailing window ``(t - window, t]`` by the definition, frame by frame."""
    starts = []
    for i, now in enumerate(timestamps):
        if fps is not None:
            starts.append(max(i - max(round(window_seconds * fps), 1) + 1, 0))
        else:
            inside = [j for j in range(i + 1) if timestamps[j] > now - window_seconds + EDGE_TOLERANCE]
            starts.append(inside[0] if inside else i)
    return starts


#: Gaps between frames: any, or whole seconds, whose windows end exactly on frames.
gaps = st.one_of(st.lists(st.floats(0.001, 5.0), min_size=1, max_size=200),
                 st.lists(st.integers(1, 3).map(float), min_size=1, max_size=200))


@settings(max_examples=200, deadline=None)
@given(gaps=gaps, first=st.one_of(st.just(0.0), st.floats(-100.0, 100.0)),
       window=st.one_of(st.floats(0.0, 30.0), st.integers(0, 10)), fixed=st.booleans(), fps=st.floats(0.5, 60.0))
def test_window_starts_are_the_trailing_windows(gaps, first, window, fixed, fps):
    timestamps = first + np.cumsum(gaps)
    if fixed:
        timestamps = first + np.arange(len(gaps)) / fps
    starts = window_starts(timestamps, window, fps if fixed else None)
    assert starts.tolist() == _starts_by_loop(timestamps.tolist(), window, fps if fixed else None)


@settings(max_examples=200, deadline=None)
@given(data=st.data(), n_frames=st.integers(1, 200), n_columns=st.integers(0, 3))
def test_moving_average_is_the_mean_of_each_window(data, n_frames, n_columns):
    shape = (n_frames,) if n_columns == 0 else (n_frames, n_columns)
    values = np.array(data.draw(st.lists(st.floats(-1.0, 1.0), min_size=int(np.prod(shape)),
                                         max_size=int(np.prod(shape))))).reshape(shape)
    # Any trailing windows: each starts at or after the one before, and at or before its own frame.
    lengths = data.draw(st.lists(st.integers(1, 50), min_size=n_frames, max_size=n_frames))
    starts = np.maximum.accumulate(np.maximum(np.arange(n_frames) - np.array(lengths) + 1, 0))
    averaged = moving_average(values, starts)
    expected = [sum(values[j] for j in range(start, i + 1)) / (i + 1 - start) for i, start in enumerate(starts)]
    assert averaged.shape == values.shape
    assert np.allclose(averaged, np.array(expected).reshape(shape), rtol=0, atol=1e-12)


def test_a_recording_exactly_one_window_long_is_enough():
    data = SimilarityData.at_fps(np.ones((31, 2)), np.array([1.0, -1.0]), fps=10.0)  # 0.0 .. 3.0 s
    assert data.duration == 3.0
    check_window(data, 3.0, "exact.npz")
    with pytest.raises(CookbotError, match="too short"):
        check_window(data, 3.0 + 1e-9, "exact.npz")


def test_a_population_is_weighted_row_by_row(boiling):
    curves = SimilarityCurves(boiling)
    rng = np.random.default_rng(3)
    population = rng.uniform(0, 1, (5, boiling.n_prompts))
    weighted, averaged = curves.weighted(population), curves.averaged(population)
    assert weighted.shape == averaged.shape == (5, boiling.n_frames)
    for row, w in enumerate(population):
        assert weighted[row] == pytest.approx(curves.weighted(w[None])[0], rel=1e-12)
        assert averaged[row] == pytest.approx(curves.averaged(w[None])[0], rel=1e-12)


def test_weights_that_sum_to_zero_give_a_zero_curve(boiling):
    curves = SimilarityCurves(boiling)
    weights = np.zeros((2, boiling.n_prompts))
    weights[1, 0] = 1.0
    weighted = curves.weighted(weights)
    assert weighted[0].tolist() == [0.0] * boiling.n_frames
    assert weighted[1] == pytest.approx(boiling.similarities[:, 0] * boiling.polarity[0])


def test_the_score_of_a_changing_curve_is_its_fits_E(boiling):
    curves = SimilarityCurves(boiling)
    assert curves.threshold == 0.8  # the paper's C_thre
    weights = np.vstack([np.ones(boiling.n_prompts), np.zeros(boiling.n_prompts)])
    result = curves.evaluate(weights)
    fit = result.fit
    expected = fit.alpha[0] * fit.beta[0] / fit.sigma[0]
    assert result.score[0] == pytest.approx(expected, rel=1e-12) and expected > 10
    assert bool(fit.inside(0.8)[0])
    assert result.score[1] == 0.0 and curves.score(weights).tolist() == result.score.tolist()


def test_a_flat_curve_is_scaled_to_zeros_and_scores_zero():
    data = SimilarityData.at_fps(np.full((50, 2), 0.25), np.array([1.0, -1.0]), fps=10.0)
    result = SimilarityCurves(data, window_seconds=0.5).evaluate(np.array([[1.0, 0.0], [0.5, 0.5]]))
    assert (result.high == result.low).all()
    assert result.scaled.tolist() == [[0.0] * 50] * 2  # not 0/0
    assert result.score.tolist() == [0.0, 0.0]


def test_the_least_range_that_scales_is_the_smallest_normal_float():
    """A range of exactly 2.2e-308 scales (its inverse, 4.5e307, is finite); one below it is flat (subnormal:
    the inverse overflows), as is none."""
    tiny = np.finfo(np.float64).tiny
    low = np.array([0.0, 0.0, 0.0, 5.0])
    assert spans(low, np.array([tiny, np.nextafter(tiny, 0), 0.0, 5.0])).tolist() == [True, False, False, False]


@pytest.mark.parametrize("window", [-1e-9, -0.5, -3.0])
def test_a_negative_window_is_refused(window):
    data = SimilarityData.at_fps(np.ones((40, 2)), np.array([1.0, -1.0]), fps=10.0)
    with pytest.raises(CookbotError, match="the averaging window must be >= 0 s"):
        check_window(data, window, "w.npz")


def test_an_evaluation_is_frozen(boiling):
    result = SimilarityCurves(boiling).evaluate(np.ones((1, boiling.n_prompts)))
    with pytest.raises(AttributeError):
        result.threshold = 0.5
