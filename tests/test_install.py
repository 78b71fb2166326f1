"""A built wheel carries what the main job needs: the PR2 model, the shipped model and recognizers,
and the example recipes (issue 13: `pip install .`, not only `-e`)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """The project built into a wheel and installed from it into a folder of its own."""
    work = tmp_path_factory.mktemp("wheel")
    # Built from a copy, so that setuptools' build/ folder neither lands in the checkout nor carries
    # modules from an earlier build into this wheel.
    source = work / "source"
    shutil.copytree(REPO, source, ignore=shutil.ignore_patterns(".git", ".venv", "build", "*.egg-info", "tests",
                                                                 "__pycache__"))
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                            "-w", str(work / "dist"), str(source)], capture_output=True, text=True, timeout=300)
    assert build.returncode == 0, build.stderr
    (wheel,) = (work / "dist").glob("cookbot-*.whl")
    target = work / "site"
    install = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target),
                              str(wheel)], capture_output=True, text=True, timeout=300)
    assert install.returncode == 0, install.stderr
    return target


def _cookbot(site: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    """The installed copy's CLI, run away from the source tree so nothing is found there by accident."""
    env = dict(os.environ, PYTHONPATH=str(site))
    return subprocess.run([sys.executable, "-m", "cookbot.cli", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


def test_the_wheel_finds_its_shipped_files_inside_the_package(installed, tmp_path):
    probe = subprocess.run(
        [sys.executable, "-c", "import cookbot.assets as a, cookbot.hal.sim.world as w; "
                               "print(a.__file__); print(w.URDF.is_file())"],
        cwd=tmp_path, env=dict(os.environ, PYTHONPATH=str(installed)), capture_output=True, text=True)
    module, urdf_found = probe.stdout.split()
    assert module.startswith(str(installed)) and urdf_found == "True"


def test_the_wheels_broccoli_recipe_validates_against_its_shipped_recognizers(installed, tmp_path):
    recipe = installed / "cookbot" / "_shipped" / "recipes" / "broccoli.yaml"
    result = _cookbot(installed, tmp_path, "validate", str(recipe))
    assert result.returncode == 0, result.stderr
    assert "valid" in result.stdout


def test_the_wheel_runs_the_pr2_in_the_sim(installed, tmp_path):
    pytest.importorskip("pybullet")
    (tmp_path / "arms.yaml").write_text(
        "name: arms\nsteps:\n  - stove: {burner: front_left, power: low}\n"
        "  - robot: {do: move, arm: left, pose: ready}\n  - stove: {burner: all, power: off}\n")
    result = _cookbot(installed, tmp_path, "run", "arms.yaml", "--backend", "sim")
    assert result.returncode == 0, result.stderr
    assert "succeeded" in result.stdout
