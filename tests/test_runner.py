"""A recipe run in process (`cookbot.runner`): the shipped recipe from file to journal, on the replay
and sim backends, with stand-in watchers (no model needed), watched and cancelled."""

import threading
from pathlib import Path

import pytest

from conftest import cooking_frames
from cookbot.executive.state import Outcome
from cookbot.hal.replay import ReplayBackend
from cookbot.perception.recognizer import Reading
from cookbot.media import open_recording, write_folder
from cookbot.recipe.loader import load_recipe
from cookbot.runner import RecipeRun

ROOT = Path(__file__).resolve().parents[1]


class FiresAfter:
    """A stand-in watcher: done at its ``frames``-th frame, its average rising to its threshold on the way."""

    look_at = None

    def __init__(self, frames: int, threshold: float = 0.8):
        self.frames, self.threshold, self.seen = frames, threshold, 0

    def with_threshold(self, threshold):
        return FiresAfter(self.frames, self.threshold if threshold is None else threshold)

    def reset(self):
        self.seen = 0

    def update(self, frame):
        self.seen += 1
        average = self.threshold * min(self.seen / self.frames, 1.0)
        return Reading(frame.timestamp, average, average, self.seen >= self.frames)

    def eta(self, average):
        return None


@pytest.fixture(scope="module")
def frames(tmp_path_factory):
    return open_recording(write_folder(cooking_frames(40), tmp_path_factory.mktemp("frames") / "pot", fps=10.0))


def test_the_shipped_recipe_runs_in_process_on_recorded_frames(frames):
    loaded = load_recipe(ROOT / "recipes" / "broccoli.yaml")
    assert set(loaded.recognizers) == {"water_boiling", "butter_melted"}  # read once, by the loader
    backend = ReplayBackend({}, frames)
    recipe_run = RecipeRun(loaded, backend, {"water_boiling": FiresAfter(12), "butter_melted": FiresAfter(5)})
    seen = []
    recipe_run.watch(seen.append)
    ending = recipe_run.start()
    assert ending.outcome is Outcome.SUCCEEDED and ending.reason is None
    events = recipe_run.journal.events
    assert seen == events
    fired = [(e["recognizer"], e["t"]) for e in events if e["event"] == "recognized"]
    assert fired == [("water_boiling", pytest.approx(1.1)), ("butter_melted", pytest.approx(181.5))]
    robot = [e["do"] for e in events if e["event"] == "action" and e["device"] == "robot"]
    assert robot == ["pick", "place", "pick", "pour", "pick", "stir"]
    assert set(backend.stove.power.values()) == {"off"} and events[-1]["event"] == "run_finished"


def test_a_run_cancelled_from_another_thread_stops_safely(frames, tmp_path):
    recipe = tmp_path / "hour.yaml"
    recipe.write_text("name: hour\nsteps:\n  - stove: {burner: front_left, power: high}\n  - wait: 1h\n")
    backend = ReplayBackend({}, frames, speed=1.0)
    recipe_run = RecipeRun(load_recipe(recipe), backend)
    threading.Timer(0.3, recipe_run.cancel).start()
    ending = recipe_run.start()
    assert (ending.outcome, ending.reason, ending.signum) == (Outcome.PREEMPTED, "cancelled", None)
    assert set(backend.stove.power.values()) == {"off"} and backend.clock.now() < 5
    stops = [(e["device"], e["done"]) for e in recipe_run.journal.events if e["event"] == "safe_stop"]
    assert stops == [("stove", True), ("robot", True)]


def test_the_sims_ground_truth_is_journalled_through_its_hook(tmp_path):
    pytest.importorskip("pybullet")
    from cookbot.hal.sim.backend import SimBackend

    recipe = tmp_path / "warm.yaml"
    recipe.write_text("name: warm\nsteps:\n  - stove: {burner: front_left, power: high}\n  - wait: 12s\n"
                      "  - stove: {burner: all, power: off}\n")
    recipe_run = RecipeRun(load_recipe(recipe), SimBackend())
    assert recipe_run.start().outcome is Outcome.SUCCEEDED
    truths = [e for e in recipe_run.journal.events if e["event"] == "sim_truth"]
    assert [e["t"] for e in truths] == pytest.approx([0.1, 5.0, 10.0, 12.0], abs=0.11)  # every 5 s, and the end
    assert truths[1]["burners"]["front_left"] == "high" and set(truths[-1]["burners"].values()) == {"off"}
    assert truths[-1]["water_temperature"] > truths[0]["water_temperature"]
