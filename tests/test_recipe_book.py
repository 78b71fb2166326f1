"""The recipe book in the sim, each recipe run through the real CLI like the main job, its recognizers checked
against the sim's ground truth."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BOOK = sorted((ROOT / "recipes").glob("*.yaml"))


def test_every_recipe_in_the_book_validates_for_the_sim():
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "validate", *map(str, BOOK), "--backend", "sim"],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert len(result.stdout.splitlines()) == len(BOOK) >= 4


def run_in_sim(tmp_path, recipe, *options):
    pytest.importorskip("pybullet")
    pytest.importorskip("open_clip")
    log = tmp_path / "run.jsonl"
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "run", str(ROOT / "recipes" / recipe), "--backend",
                             "sim", "--log", str(log), "--plain", *options], capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    events = [json.loads(line) for line in log.read_text().splitlines()]
    assert events[-1]["event"] == "run_finished" and events[-1]["outcome"] == "succeeded"
    truth = [e for e in events if e["event"] == "sim_truth"][-1]
    assert set(truth["burners"].values()) == {"off"}
    return events, truth


def fired(events):
    return {e["recognizer"]: e["t"] for e in events if e["event"] == "recognized"}


def test_fried_egg_fires_when_the_white_has_set(tmp_path):
    events, truth = run_in_sim(tmp_path, "fried_egg.yaml", "--yes")
    assert [(e["answer"], e["by"]) for e in events if e["event"] == "operator_answered"] == [("yes", "auto")]
    assert truth["egg_set_at"] is not None and abs(fired(events)["egg_white_set"] - truth["egg_set_at"]) <= 5.0


def test_onion_is_stirred_and_looked_at_until_it_is_cooked(tmp_path):
    events, truth = run_in_sim(tmp_path, "onion_stir_fry.yaml")
    stirs = [e for e in events if e["event"] == "action" and e.get("do") == "stir"]
    readings = [e for e in events if e["event"] == "reading"]
    assert len(readings) == len(stirs) > 50  # one frame after each pass of two strokes
    assert "onion_cooked" in fired(events)
    # it fires while the onion browns, before the sim's "cooked" line (browning 0.9): docs/recipes.md says how far
    assert 0.6 <= truth["onion_browning"] < 0.9


def test_broccoli_with_both_arms_and_a_shorter_blanch(tmp_path):
    events, truth = run_in_sim(tmp_path, "broccoli_together.yaml", "--set", "blanch=2min")
    times = fired(events)
    assert 0 <= times["water_boiling"] - truth["boiling_since"] <= 5.0
    assert abs(times["butter_melted"] - truth["butter_melted_at"]) <= 5.0
    spatula = next(e for e in events if e["event"] == "action" and e.get("object") == "spatula")
    assert spatula["arm"] == "left" and spatula["t"] < times["water_boiling"]  # fetched while the water heated
    waits = [e for e in events if e["event"] == "step_started" and e["kind"] == "wait"]
    assert [e["step"] for e in waits] == ["4. wait 2min"]
    assert next(e for e in events if e["event"] == "run_started")["params"] == {"blanch": 120.0, "strokes": 8}
