"""The main job: the broccoli recipe in the sim with no option, detections checked against the sim's ground truth."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("pybullet")
pytest.importorskip("open_clip")

ROOT = Path(__file__).resolve().parents[1]


def test_broccoli_recipe_runs_in_the_sim_and_fires_when_the_sim_says_so(tmp_path):
    log = tmp_path / "broccoli.jsonl"
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "run", str(ROOT / "recipes" / "broccoli.yaml"),
                             "--backend", "sim", "--log", str(log)], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    events = [json.loads(line) for line in log.read_text().splitlines()]
    assert events[-1]["event"] == "run_finished" and events[-1]["outcome"] == "succeeded"
    fired = {e["recognizer"]: e["t"] for e in events if e["event"] == "recognized"}
    truth = [e for e in events if e["event"] == "sim_truth"][-1]
    boiling, melted = truth["boiling_since"], truth["butter_melted_at"]
    assert boiling is not None and melted is not None
    assert (boiling, melted) == (round(boiling, 6), round(melted, 6))  # to the microsecond, as clock times are
    assert 0 <= fired["water_boiling"] - boiling <= 5.0
    assert abs(fired["butter_melted"] - melted) <= 5.0
    burners = [e for e in events if e["event"] == "action" and e["device"] == "stove"]
    assert burners[-1] == {**burners[-1], "burner": "all", "power": "off"}
