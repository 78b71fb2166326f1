"""Synthetic similarity matrices with a known state change.

They stand in for an encoded recording where none is at hand: in tests, in
benchmarks, and for trying ``cookbot calibrate`` without a camera
(``cookbot synthesize``). Each has the four ingredients that make prompt
weighting matter: a few informative prompts of either polarity, many weak
ones, some that drift for reasons unrelated to the state, and a lighting
flicker shared by all prompts (which opposite-polarity pairs cancel).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from cookbot.perception.similarity import SimilarityData


def _smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3 - 2 * x)


#: State progress (0 -> 1) over the normalised time x in [0, 1], and the x at
#: which the change ends: the paper's Fig. 3 shapes (i)-(iv).
SHAPES: dict[str, tuple[Callable[[np.ndarray], np.ndarray], float]] = {
    "gradual": (lambda x: x, 1.0),  # (i) onion stir-frying
    "late": (lambda x: _smoothstep((x - 0.5) / 0.4), 0.9),  # (ii) water boiling
    "early": (lambda x: 1 - np.exp(-x / 0.08), 0.08 * np.log(20)),  # (iii) egg frying
    "middle": (lambda x: _smoothstep((x - 0.3) / 0.4), 0.7),  # (iv) butter melting
}


def synthetic_similarities(
    shape: str = "late",
    n_frames: int = 3000,
    n_prompts: int = 50,
    fps: float = 10.0,
    seed: int = 0,
    prompt_seed: int = 0,
) -> SimilarityData:
    """A T x N similarity matrix whose state follows ``SHAPES[shape]``, with ``t_data`` set.

    ``prompt_seed`` fixes how each prompt responds (the prompt set and model);
    ``seed`` fixes one recording's noise, drift and flicker, so two seeds with
    one ``prompt_seed`` are an optimisation and evaluation pair.
    """
    progress, end = SHAPES[shape]
    prompts_rng = np.random.default_rng(prompt_seed)
    polarity = np.where(np.arange(n_prompts) % 2 == 0, 1.0, -1.0)
    gain = prompts_rng.uniform(0.0, 0.004, n_prompts)
    informative = prompts_rng.choice(n_prompts, size=max(n_prompts // 6, 1), replace=False)
    gain[informative] = prompts_rng.uniform(0.02, 0.05, informative.size)
    others = np.setdiff1d(np.arange(n_prompts), informative)
    drifting = prompts_rng.choice(others, size=n_prompts // 5, replace=False)
    base = prompts_rng.uniform(0.18, 0.28, n_prompts)
    rng = np.random.default_rng([prompt_seed, seed])
    state = progress(np.arange(n_frames) / max(n_frames - 1, 1))
    drift = np.zeros((n_frames, n_prompts))
    drift[:, drifting] = np.cumsum(rng.normal(0, 0.0015, (n_frames, drifting.size)), axis=0)
    flicker = np.cumsum(rng.normal(0, 0.002, n_frames))
    similarities = (
        base
        + polarity * gain * state[:, None]
        + drift
        + flicker[:, None]
        + rng.normal(0, 0.01, (n_frames, n_prompts))
    )
    prompts = tuple(f"{'changed' if p > 0 else 'unchanged'} state, prompt {i}" for i, p in enumerate(polarity))
    return SimilarityData.at_fps(similarities, polarity, fps, prompts=prompts, t_data=end * (n_frames - 1) / fps)
