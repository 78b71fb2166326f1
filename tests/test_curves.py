import numpy as np
import pytest

from cookbot.errors import CookbotError
from cookbot.perception.curves import SimilarityCurves, check_window, moving_average, window_starts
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
