import os
import signal
import sys

import pytest
from hypothesis import settings

from cookbot.executive.state import Outcome, State
from cookbot.perception.synthetic import synthetic_similarities

# Property tests draw the same examples on every run, so CI and a mutation run's baseline cannot
# fail by chance on an example no run before met; HYPOTHESIS_PROFILE=explore draws new ones.
settings.register_profile("fixed", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "fixed"))


@pytest.fixture(scope="session")
def boiling():
    """A water-boiling-shaped recording: 1200 frames at 10 fps, 24 prompts."""
    return synthetic_similarities("late", n_frames=1200, n_prompts=24, seed=0)


@pytest.fixture
def cookbot(tmp_path):
    """Run the real `cookbot` CLI in a subprocess inside tmp_path."""
    import subprocess

    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "cookbot.cli", *map(str, args)], cwd=tmp_path,
                              capture_output=True, text=True, timeout=300)

    return run


def cooking_frames(n: int = 40, size: int = 48, fps: float = 10.0, seed: int = 0):
    """RGB frames of a pot whose contents brighten and bubble as time goes on, with timestamps."""
    import numpy as np

    rng = np.random.default_rng(seed)
    yy, xx = np.mgrid[:size, :size]
    pot = (yy - size / 2) ** 2 + (xx - size / 2) ** 2 < (size / 3) ** 2
    frames = []
    for i in range(n):
        progress = i / max(n - 1, 1)
        image = np.full((size, size, 3), 90, np.uint8)
        image[pot] = (np.array([40, 60, 160]) * (1 - progress) + np.array([230, 230, 240]) * progress).astype(np.uint8)
        bubbles = pot & (rng.random((size, size)) < 0.3 * progress)
        image[bubbles] = 255
        frames.append((image, i / fps))
    return frames


@pytest.fixture(scope="session")
def tiny_clip(tmp_path_factory):
    """A few-layer OpenCLIP model made here and saved as a checkpoint; its encoder spec string."""
    open_clip = pytest.importorskip("open_clip")
    import json

    import torch

    folder = tmp_path_factory.mktemp("tiny_clip")
    config = folder / "cookbot-test-tiny.json"
    config.write_text(json.dumps({
        "embed_dim": 32,
        "vision_cfg": {"image_size": 32, "layers": 2, "width": 64, "head_width": 32, "patch_size": 8},
        "text_cfg": {"context_length": 16, "vocab_size": 49408, "width": 32, "heads": 2, "layers": 2},
    }))
    open_clip.add_model_config(config)
    torch.manual_seed(0)
    model = open_clip.create_model("cookbot-test-tiny")
    checkpoint = folder / "tiny.pt"
    torch.save(model.state_dict(), checkpoint)
    return f"openclip:{config}/{checkpoint}"


def expectations(path) -> list[tuple[int, int, str]]:
    """A corpus file's ``# expect: LINE:COLUMN: message`` comments: the problems loading it must report."""
    import re

    found = re.findall(r"^# expect: (\d+):(\d+): (.*)$", path.read_text(errors="replace"), re.MULTILINE)
    return [(int(line), int(column), text) for line, column, text in found]


#: Scaled values, all quarters (exact in binary), whose trailing 3-frame average is
#: 0.5, 0.5, 0.5, 7/12, exactly 0.75 at frame 4, then 11/12 and 1.
AT_THRESHOLD = [0.5, 0.5, 0.5, 0.75, 1.0, 1.0, 1.0]


def exact_spec(threshold: float = 0.75, fps: float | None = 1.0):
    """A recognizer of one prompt of weight 1 and the identity scaling (a_min 0, a_max 1), a 3 s window:
    its scaled value is the similarity itself, so `AT_THRESHOLD` reaches ``threshold`` 0.75 exactly."""
    from cookbot.perception.recognizer import Calibration, RecognizerSpec, SigmoidSummary, WeightedPrompt

    return RecognizerSpec(
        name="exact", prompts=[WeightedPrompt(text="boiling water", polarity=1, weight=1.0)],
        window_seconds=3.0, fps=fps, a_min=0.0, a_max=1.0, threshold=threshold,
        fit=SigmoidSummary(alpha=1.0, beta=4.0, alpha_per_second=1.0, beta_seconds=3.0, sigma=0.1, E=40.0),
        calibration=Calibration(method="all", source="by hand", date="2024-01-01T00:00:00+00:00", frames=7,
                                seconds=0.0))


class Raise(State):
    """Sends this process a signal and remembers the clock time it did."""

    def __init__(self, label, signum):
        super().__init__(label)
        self.signum, self.at = signum, None

    def tick(self, ctx):
        self.at = ctx.now()
        signal.raise_signal(self.signum)
        return Outcome.SUCCEEDED
