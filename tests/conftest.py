import sys

import pytest

from cookbot.perception.synthetic import synthetic_similarities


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
