"""The synthetic recordings hold the model their docstring states.

Tests, benchmarks and `cookbot synthesize` rest on it: the state follows the
paper's shapes, a sixth of the prompts respond to it with either polarity,
the rest barely, a fifth of the others drift, and a flicker is shared by all.
Each part is measured on many recordings of one prompt set (one
``prompt_seed``, many ``seed``s), where the parts that a recording draws
average out or difference away.
"""

import numpy as np
import pytest

from cookbot.perception.synthetic import SHAPES, synthetic_similarities

N_PROMPTS = 50


def _recordings(n: int, shape: str = "gradual", n_frames: int = 20, prompt_seed: int = 0,
                n_prompts: int = N_PROMPTS) -> np.ndarray:
    """(recording, frame, prompt): ``n`` recordings of one prompt set."""
    return np.stack([synthetic_similarities(shape, n_frames, n_prompts, seed=seed, prompt_seed=prompt_seed).similarities
                     for seed in range(n)])


@pytest.mark.parametrize("shape, x, progress", [
    ("gradual", [0.0, 0.3, 1.0], [0.0, 0.3, 1.0]),
    ("late", [0.0, 0.5, 0.6, 0.7, 0.9, 1.0], [0.0, 0.0, 0.15625, 0.5, 1.0, 1.0]),
    ("middle", [0.0, 0.3, 0.4, 0.5, 0.7, 1.0], [0.0, 0.0, 0.15625, 0.5, 1.0, 1.0]),
    ("early", [0.0, 0.08], [0.0, 1 - np.exp(-1)]),
])
def test_the_state_follows_the_papers_shapes(shape, x, progress):
    assert SHAPES[shape][0](np.array(x)) == pytest.approx(progress)


@pytest.mark.parametrize("shape", sorted(SHAPES))
def test_each_shape_rises_from_0_and_has_changed_at_its_end(shape):
    progress, end = SHAPES[shape]
    x = np.linspace(0, 1, 1001)
    assert progress(x)[0] == 0 and np.all(np.diff(progress(x)) >= 0)
    assert progress(np.array([end]))[0] == pytest.approx(0.95 if shape == "early" else 1.0)
    assert np.all(progress(x[x < end - 0.01]) < progress(np.array([end]))[0])


def test_frames_prompts_rate_and_the_end_of_the_change_are_as_asked():
    data = synthetic_similarities("middle", n_frames=301, n_prompts=7, fps=5.0, seed=3, prompt_seed=2)
    assert data.similarities.shape == (301, 7)
    assert data.timestamps == pytest.approx(np.arange(301) / 5.0)
    assert data.fps == 5.0
    assert data.t_data == pytest.approx(0.7 * 300 / 5.0)
    assert data.polarity.tolist() == [1, -1, 1, -1, 1, -1, 1]
    assert data.prompts[:2] == ("changed state, prompt 0", "unchanged state, prompt 1")
    data.validate()


def test_the_defaults_are_a_late_change_over_3000_frames_of_50_prompts_at_10_fps():
    data = synthetic_similarities()
    assert data.similarities.shape == (3000, 50) and data.fps == 10.0
    assert data.t_data == pytest.approx(0.9 * 2999 / 10.0)
    assert np.array_equal(data.similarities, synthetic_similarities("late", seed=0, prompt_seed=0).similarities)


def test_one_frame_is_the_state_before_the_change():
    data = synthetic_similarities("gradual", n_frames=1, n_prompts=3)
    assert data.similarities.shape == (1, 3) and np.all(np.isfinite(data.similarities))


def test_the_first_frame_is_the_start_of_the_shape_and_the_last_its_end():
    # Each prompt's gain (its similarity's rise from state 0 to 1) from two-frame recordings,
    # then the mean rise of the responders at each frame of an 11-frame late change, over it.
    two = _recordings(400, n_frames=2).mean(axis=0)
    gain = two[1] - two[0]
    responders = np.abs(gain) > 0.012
    eleven = _recordings(400, "late", n_frames=11).mean(axis=0)
    progress = ((eleven - eleven[0])[:, responders] / gain[responders]).mean(axis=1)
    assert progress == pytest.approx(SHAPES["late"][0](np.arange(11) / 10), abs=0.03)


def test_seed_draws_a_new_recording_and_prompt_seed_a_new_prompt_set():
    one = synthetic_similarities(seed=1, prompt_seed=1, n_frames=50).similarities
    assert np.array_equal(one, synthetic_similarities(seed=1, prompt_seed=1, n_frames=50).similarities)
    assert not np.allclose(one, synthetic_similarities(seed=2, prompt_seed=1, n_frames=50).similarities, atol=1e-3)
    # A recording's noise is much larger than the gap between two prompt sets' responses at
    # the start, so the prompt sets are told apart by their mean over recordings.
    first = _recordings(200, prompt_seed=1)[:, 0].mean(axis=0)
    assert np.abs(first - _recordings(200, prompt_seed=2)[:, 0].mean(axis=0)).max() > 0.02


@pytest.mark.parametrize("prompt_seed", range(4))
def test_a_sixth_of_the_prompts_respond_to_the_state_with_their_polarity(prompt_seed):
    n_frames = 20
    mean = _recordings(400, n_frames=n_frames, prompt_seed=prompt_seed).mean(axis=0)
    state = np.arange(n_frames) / (n_frames - 1)
    base, slope = np.linalg.lstsq(np.c_[np.ones(n_frames), state], mean, rcond=None)[0]
    polarity = np.where(np.arange(N_PROMPTS) % 2 == 0, 1, -1)
    gain = slope * polarity  # the rise of each prompt's similarity in the direction of its polarity
    informative = gain > 0.012
    assert informative.sum() == N_PROMPTS // 6
    assert np.all((gain[informative] > 0.018) & (gain[informative] < 0.052))
    assert np.all((gain[~informative] > -0.002) & (gain[~informative] < 0.006))
    assert np.all((base > 0.177) & (base < 0.283)) and base.min() < 0.19 and base.max() > 0.27


@pytest.mark.parametrize("n_prompts", [1, 5])
def test_a_small_prompt_set_still_has_one_prompt_that_responds(n_prompts):
    mean = _recordings(400, n_frames=2, n_prompts=n_prompts).mean(axis=0)
    rise = (mean[1] - mean[0]) * np.where(np.arange(n_prompts) % 2 == 0, 1, -1)
    assert (rise > 0.012).sum() == 1


@pytest.mark.parametrize("prompt_seed", range(4))
def test_a_fifth_of_the_others_drift_and_a_flicker_is_shared_by_all(prompt_seed):
    n_frames = 400
    recordings = _recordings(200, n_frames=n_frames, prompt_seed=prompt_seed)
    change = recordings[:, -1] - recordings[:, 0]  # (recording, prompt)
    # Less the change shared by all prompts (the flicker, the state's mean part), a prompt's
    # change over many recordings varies by its noise at two frames, and by its drift if it drifts.
    own = (change - change.mean(axis=1, keepdims=True)).var(axis=0)
    drifting = own > 5e-4
    assert drifting.sum() == N_PROMPTS // 5
    still = np.median(own[~drifting])
    assert np.sqrt(still / 2) == pytest.approx(0.01, rel=0.1)  # the noise's standard deviation
    drift_step = np.sqrt((own[drifting] - still) / (n_frames - 1))
    assert np.all((drift_step > 0.0012) & (drift_step < 0.0018))
    flicker_step = np.sqrt(change.mean(axis=1).var() / (n_frames - 1))
    assert flicker_step == pytest.approx(0.002, rel=0.15)
    # Drift is left to the prompts that do not respond: the responders' rise over these
    # recordings is their gain, never a drift's wander.
    rise = change.mean(axis=0) * np.where(np.arange(N_PROMPTS) % 2 == 0, 1, -1)
    assert not np.any(drifting & (rise > 0.012))
