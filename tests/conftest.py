import sys
from pathlib import Path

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
