"""`cookbot report`: a run's journal drawn; what it shows read back from the SVG's elements and the PNG's pixels."""

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from conftest import cooking_frames
from test_runner import FiresAfter
from cookbot.executive.journal import JournalFile
from cookbot.executive.report import read_journal, summarize, truth_while_watched
from cookbot.hal.operators import AutoOperator
from cookbot.hal.replay import ReplayBackend
from cookbot.media import open_recording, write_folder
from cookbot.recipe.loader import load_recipe
from cookbot.runner import RecipeRun

ROOT = Path(__file__).resolve().parents[1]

RECIPE = """name: report
steps:
  - stove: {burner: front_left, power: high}
  - wait_until: {recognizer: water_boiling, timeout: 20min}
  - parallel:
      - - robot: {do: pick, object: spatula, arm: left}
        - robot: {do: stir, target: pan, arm: left}
      - - confirm: Put the egg in the pan
        - wait: 30s
  - stove: {burner: front_left, power: low}
  - wait_until: {recognizer: butter_melted, threshold: 0.5}
  - stove: {burner: all, power: off}
"""


@pytest.fixture(scope="module")
def run_journal(tmp_path_factory):
    """The journal file of a real run of `RECIPE` on the replay backend, with stand-in watchers."""
    folder = tmp_path_factory.mktemp("report")
    recipe = folder / "report.yaml"
    broccoli = (ROOT / "recipes" / "broccoli.yaml").read_text()
    header = broccoli[:broccoli.index("steps:")].replace("../weights/", f"{ROOT}/weights/")
    recipe.write_text(header + RECIPE[RECIPE.index("steps:"):])
    frames = open_recording(write_folder(cooking_frames(40), folder / "pot", fps=10.0))
    log = folder / "run.jsonl"
    run = RecipeRun(load_recipe(recipe), ReplayBackend({}, frames),
                    {"water_boiling": FiresAfter(12), "butter_melted": FiresAfter(5)}, JournalFile(log),
                    operator=AutoOperator())
    assert run.start().outcome.value == "succeeded"
    return log


def test_the_summary_holds_each_recognizer_and_each_lane(run_journal):
    events = read_journal(run_journal)
    summary = summarize(events)
    fired = {e["recognizer"]: e["t"] for e in events if e["event"] == "recognized"}
    assert {name: s.fired for name, s in summary.series.items()} == {name: [t] for name, t in fired.items()}
    assert (summary.series["water_boiling"].threshold, summary.series["butter_melted"].threshold) == (0.8, 0.5)
    assert len(summary.series["water_boiling"].times) == 12 and summary.outcome == "succeeded"
    assert summary.lanes == ["arm left", "burner front_left", "camera", "timer", "operator"]
    burner = [(b.label, b.start, b.end) for b in summary.bars if b.lane == "burner front_left"]
    low_at = next(e["t"] for e in events if e["event"] == "action" and e.get("power") == "low")
    assert burner == [("high", 0.0, low_at), ("low", low_at, summary.end)]
    assert [b.label for b in summary.bars if b.lane == "arm left"] == ["3.1.1. robot pick spatula (left arm)",
                                                                       "3.1.2. robot stir pan x1 (left arm)"]
    assert [b.label for b in summary.bars if b.lane == "timer"] == ["3.2.2. wait 30s"]


def test_the_ground_truth_is_drawn_where_its_recognizer_watched():
    events = [{"t": 0.0, "event": "run_started", "recipe": "r"},
              *({"t": float(t), "event": "reading", "recognizer": "water_boiling", "value": 0.1, "average": 0.1}
                for t in range(0, 120)),
              *({"t": float(t), "event": "reading", "recognizer": "butter_melted", "value": 0.1, "average": 0.1}
                for t in range(400, 500)),
              {"t": 500.0, "event": "sim_truth", "boiling_since": 100.0, "butter_melted_at": 480.0, "bubbles": 1.0,
               "egg_set_at": None}]
    summary = summarize(events)
    assert summary.truth == {"boiling_since": 100.0, "butter_melted_at": 480.0}
    assert truth_while_watched(summary, summary.series["water_boiling"]) == {"boiling_since": 100.0}
    assert truth_while_watched(summary, summary.series["butter_melted"]) == {"butter_melted_at": 480.0}


def report(journal, out):
    return subprocess.run([sys.executable, "-m", "cookbot.cli", "report", str(journal), "--out", str(out)],
                          capture_output=True, text=True, timeout=120)


def test_report_writes_an_svg_with_every_part_named(run_journal, tmp_path):
    result = report(run_journal, tmp_path / "run.svg")
    assert result.returncode == 0, result.stderr
    assert "2 recognizers" in result.stdout and "on 5 lanes" in result.stdout
    ids = {element.get("id") for element in ET.parse(tmp_path / "run.svg").iter() if element.get("id")}
    for name in ("water_boiling", "butter_melted"):
        assert {f"value:{name}", f"average:{name}", f"threshold:{name}", f"fired:{name}"} <= ids
    assert {f"lane:{lane}" for lane in ("arm left", "burner front_left", "camera", "timer", "operator")} <= ids


def test_report_writes_a_png_that_reads_back(run_journal, tmp_path):
    import matplotlib.image

    assert report(run_journal, tmp_path / "run.png").returncode == 0
    image = matplotlib.image.imread(tmp_path / "run.png")
    assert image.shape[1] == 1200 and image.shape[0] > 500  # 12 in at 100 dpi; two panels and the timeline
    assert len({tuple(pixel) for pixel in image.reshape(-1, image.shape[2])[::97]}) > 20  # drawn, not blank


@pytest.mark.parametrize("text, message", [
    ('{"t": 0, "event": "run_started"}\nnot json\n', "bad.jsonl:2:1: not a journal line"),
    ('[1, 2]\n', "bad.jsonl:1:1: not a journal line (an object with 'event' and 't')"),
    ('', "bad.jsonl: the journal is empty"),
])
def test_a_file_that_is_not_a_journal_is_one_line(tmp_path, text, message):
    (tmp_path / "bad.jsonl").write_text(text)
    result = report(tmp_path / "bad.jsonl", tmp_path / "out.png")
    assert result.returncode == 2 and message in result.stderr and len(result.stderr.splitlines()) == 1
    assert not (tmp_path / "out.png").exists()
