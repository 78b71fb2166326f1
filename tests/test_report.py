"""`cookbot report`: a run's journal drawn; what it shows read back from the SVG's elements and the PNG's pixels."""

import errno
import json
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from conftest import cooking_frames
from test_runner import FiresAfter
from cookbot.errors import CookbotError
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


def test_the_ground_truth_is_drawn_where_its_recognizer_watched(tmp_path):
    events = [{"t": 0.0, "event": "run_started", "recipe": "r"},
              *({"t": float(t), "event": "reading", "recognizer": "water_boiling", "value": 0.1, "average": 0.1}
                for t in range(0, 120)),
              *({"t": float(t), "event": "reading", "recognizer": "butter_melted", "value": 0.1, "average": 0.1}
                for t in range(400, 500)),
              {"t": 500.0, "event": "sim_truth", "boiling_since": 100.0, "butter_melted_at": 480.0, "bubbles": 1.0,
               "egg_set_at": None}]
    summary = summarize(from_file(tmp_path, events))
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


def write_journal(path: Path, events: list[dict]) -> Path:
    path.write_text("".join(json.dumps(event) + "\n" for event in events))
    return path


def from_file(folder: Path, events: list[dict]) -> list[dict]:
    """``events`` as `cookbot report` reads them: from a journal file, their strings new objects, not literals."""
    return read_journal(write_journal(folder / "journal.jsonl", events))


def test_only_the_journal_s_last_run_is_read_even_one_that_wrote_a_single_line(tmp_path):
    # Run ids are random hex: the last run's may sort before the earlier ones'.
    earlier = [{"t": 0.0, "run": "f00d", "event": "run_started", "recipe": "first"},
               {"t": 9.0, "run": "f00d", "event": "run_finished", "outcome": "succeeded"}]
    last = [{"t": 0.0, "run": "0a1b", "event": "run_started", "recipe": "second"}]
    events = read_journal(write_journal(tmp_path / "run.jsonl", earlier + last))
    assert events == last
    assert (summarize(events).recipe, summarize(events).outcome, summarize(events).end) == ("second", "running", 0.0)
    assert summarize([{"t": 0.5, "event": "run_started", "recipe": "r"}]).end == 0.5


def test_an_earlier_run_cut_off_mid_line_is_passed_over_but_a_bad_line_of_the_last_run_is_not(tmp_path):
    earlier = json.dumps({"t": 0.0, "run": "aa", "event": "run_started", "recipe": "first"})
    last = [{"t": 0.0, "run": "bb", "event": "run_started", "recipe": "second"},
            {"t": 1.0, "run": "bb", "event": "run_finished", "outcome": "succeeded"}]
    path = tmp_path / "run.jsonl"
    path.write_text(earlier + "\n" + '{"t": 3.0, "run": "aa", "ev\n' + "".join(json.dumps(e) + "\n" for e in last))
    assert read_journal(path) == last
    path.write_text(earlier + "\n" + json.dumps(last[0]) + "\n" + '{"t": 3.0, "run": "bb", "ev\n')  # last run's own
    with pytest.raises(CookbotError, match=r"run.jsonl:3:\d+: not a journal line"):
        read_journal(path)


def test_a_journal_read_from_a_named_pipe_waits_for_its_writer_but_not_for_one_that_never_comes(tmp_path):
    """Opening a pipe nobody writes to waited for ever; one that is written is read whole, however slowly."""
    import os
    import threading
    import time

    pipe = tmp_path / "pipe.jsonl"
    os.mkfifo(pipe)
    code = f"from cookbot.executive.report import read_journal; read_journal({str(pipe)!r})"
    alone = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert alone.returncode == 1 and alone.stderr.endswith(f"CookbotError: {pipe}: the journal is empty\n")
    events = [{"t": 0.0, "run": "aa", "event": "run_started", "recipe": "r"}]
    holder = os.open(pipe, os.O_RDONLY | os.O_NONBLOCK)  # a reader, so that the writer opens before the journal's
    writer = os.open(pipe, os.O_WRONLY)
    read: list[list[dict]] = []
    reader = threading.Thread(target=lambda: read.append(read_journal(pipe)))
    try:
        reader.start()
        time.sleep(0.5)  # the journal's reader waits on an empty pipe by now
        os.write(writer, (json.dumps(events[0]) + "\n").encode())
    finally:
        os.close(writer)
        reader.join(10)
        os.close(holder)
    assert read == [events]


def test_an_event_without_a_clock_time_is_not_a_journal_line(tmp_path):
    path = write_journal(tmp_path / "run.jsonl", [{"t": 0.0, "event": "run_started"}, {"event": "run_finished"}])
    with pytest.raises(CookbotError, match=r"run.jsonl:2:1: not a journal line \(an object with 'event' and 't'\)"):
        read_journal(path)


def stove(t: float, burner: str, power: str) -> dict:
    return {"t": t, "event": "action", "device": "stove", "burner": burner, "power": power}


def burner_bars(summary) -> list[tuple[str, float, float, str]]:
    return [(bar.lane, bar.start, bar.end, bar.label) for bar in summary.bars if bar.lane.startswith("burner")]


def test_all_off_ends_every_burner_that_is_on_and_a_burner_left_on_runs_to_the_end(tmp_path):
    events = [{"t": 0.0, "event": "run_started", "recipe": "r"}, stove(0.0, "front_left", "high"),
              stove(5.0, "back_right", "low"), stove(10.0, "all", "off"), stove(12.0, "front_right", "medium"),
              {"t": 20.0, "event": "run_finished", "outcome": "succeeded"}]
    assert burner_bars(summarize(from_file(tmp_path, events))) == [("burner front_left", 0.0, 10.0, "high"),
                                              ("burner back_right", 5.0, 10.0, "low"),
                                              ("burner front_right", 12.0, 20.0, "medium")]
    # All to a power sets every burner the journal has named, those switched off before too.
    events = [stove(0.0, "front_left", "high"), stove(4.0, "front_left", "off"), stove(10.0, "all", "low"),
              {"t": 15.0, "event": "run_finished", "outcome": "succeeded"}]
    assert burner_bars(summarize(from_file(tmp_path, events))) == [("burner front_left", 0.0, 4.0, "high"),
                                              ("burner front_left", 10.0, 15.0, "low")]


def test_a_stove_that_failed_to_stop_is_drawn_on_to_the_end_and_the_robot_s_stop_moves_no_arm(tmp_path):
    events = [{"t": 0.0, "event": "run_started", "recipe": "r"}, stove(0.0, "front_left", "high"),
              {"t": 1.0, "event": "step_started", "step": "2. robot stir pan", "kind": "robot"},
              {"t": 1.0, "event": "action", "device": "robot", "do": "stir", "arm": "left"},
              {"t": 5.0, "event": "safe_stop_started"},
              {"t": 5.0, "event": "safe_stop", "device": "stove", "done": False, "reason": "no answer"},
              {"t": 6.0, "event": "safe_stop", "device": "robot", "done": True},
              {"t": 7.0, "event": "run_finished", "outcome": "aborted"}]
    summary = summarize(from_file(tmp_path, events))
    assert burner_bars(summary) == [("burner front_left", 0.0, 7.0, "high")]
    assert [(bar.lane, bar.label, bar.outcome) for bar in summary.bars if not bar.lane.startswith("burner")] == [
        ("arm left", "2. robot stir pan", "running")]
    # Beside a timer opened first, the robot's action names the arm of its own step, the last opened;
    # a burner switched while both run is drawn too.
    beside = [events[0], {"t": 0.5, "event": "step_started", "step": "1. wait 1min", "kind": "wait"}, *events[2:4],
              stove(3.0, "back_left", "low"), *events[4:]]
    summary = summarize(from_file(tmp_path, beside))
    assert [(bar.lane, bar.label) for bar in summary.bars if not bar.lane.startswith("burner")] == [
        ("timer", "1. wait 1min"), ("arm left", "2. robot stir pan")]
    assert burner_bars(summary) == [("burner back_left", 3.0, 7.0, "low")]
    stopped = events[:5] + [{**events[5], "done": True, "t": 5.5}] + events[6:]
    assert burner_bars(summarize(from_file(tmp_path, stopped))) == [("burner front_left", 0.0, 5.5, "high")]


def test_the_svg_puts_each_bar_on_the_timeline_by_its_times_in_its_heat_or_outcome_colour(tmp_path):
    from cookbot.executive.report import draw

    # A reading without a value (a frame the camera dropped) is a gap: 30 of water's 40 have one, and
    # its average, without a value at 0, 10, 20 and 30 s, is four lines.
    readings = [{"t": float(t), "event": "reading", "recognizer": name, "value": None if t % 4 == 0 else 0.1,
                 "average": None if t % 10 == 0 else 0.1} for name in ("water", "butter") for t in range(40)]
    events = [{"t": 0.0, "event": "run_started", "recipe": "r"}, stove(0.0, "front_left", "high"),
              {"t": 10.0, "event": "step_started", "step": "2. wait 20s", "kind": "wait"},
              {"t": 30.0, "event": "step_finished", "step": "2. wait 20s", "outcome": "succeeded"},
              stove(30.0, "front_left", "low"), *readings, {"t": 40.0, "event": "sim_truth", "boiling_since": 20.0},
              {"t": 40.0, "event": "run_finished", "outcome": "failed"}]
    root = ET.parse(draw(summarize(events), tmp_path / "run.svg")).getroot()
    axes = [g for g in root.iter() if (g.get("id") or "").startswith("axes_")]
    assert [g.get("id") for g in axes] == ["axes_1", "axes_2", "axes_3"]  # a panel per recognizer, the timeline
    group = {g.get("id"): g for g in root.iter() if g.get("id")}
    assert len([use for use in group["value:water"].iter() if use.tag.endswith("use")]) == 30
    average = [path.get("d") for path in group["average:water"].iter() if path.get("d")]
    assert len(average) == 1 and average[0].count("M") == 4 and average[0].count("L") == 4 * 8
    assert {"truth:water:boiling_since", "truth:butter:boiling_since"} <= group.keys()
    bars = [(g.get("id"), re.search(r"fill: (#\w+)", path.get("style")).group(1),
             *map(float, re.findall(r"[-\d.]+", path.get("d"))[0:3:2]))
            for g in axes[-1].iter() if (g.get("id") or "").startswith("lane:") for path in g.iter() if path.get("d")]
    assert {bar[:2] for bar in bars} == {("lane:burner front_left", "#b03a2e"), ("lane:burner front_left", "#f5b7b1"),
                                         ("lane:timer", "#4c9a5b")}
    assert not any((g.get("id") or "").startswith("lane:") for panel in axes[:-1] for g in panel.iter())
    (_, _, high_from, high_to), (_, _, low_from, low_to), (_, _, wait_from, wait_to) = sorted(
        bars, key=lambda bar: (bar[0], bar[2]))
    per_second = (high_to - high_from) / 30
    assert high_to == pytest.approx(low_from) and (low_to - low_from) / per_second == pytest.approx(10, rel=1e-3)
    assert ((wait_from - high_from) / per_second, (wait_to - wait_from) / per_second) == pytest.approx((10, 20), rel=1e-3)
    rows = {lane: float(re.findall(r"[-\d.]+", path.get("d"))[1]) for lane, g in group.items() if lane.startswith("lane:")
            for path in g.iter() if path.get("d")}
    assert rows["lane:burner front_left"] < rows["lane:timer"]  # lanes top down in their order: burners above the timer


def test_a_missing_journal_and_blank_lines(tmp_path):
    with pytest.raises(CookbotError, match=r"nowhere.jsonl: no such journal file$"):
        read_journal(tmp_path / "nowhere.jsonl")
    with pytest.raises(CookbotError, match=r"folder: cannot read the journal \(Is a directory\)$"):
        read_journal(tmp_path.joinpath("folder").mkdir() or tmp_path / "folder")
    (tmp_path / "latin1.jsonl").write_bytes(b'{"t": 0, "event": "run_started", "recipe": "caf\xe9"}\n')
    with pytest.raises(CookbotError, match=r"latin1.jsonl: cannot read the journal \('utf-8' codec can't decode"):
        read_journal(tmp_path / "latin1.jsonl")
    path = tmp_path / "run.jsonl"
    path.write_text('{"t": 0, "event": "run_started"}\n\n   \n{"t": 1, "event": "run_finished", "outcome": "failed"}\n')
    assert [event["event"] for event in read_journal(path)] == ["run_started", "run_finished"]


def test_a_recognizer_watched_beside_a_timer_moves_only_its_own_step_onto_the_camera_lane(tmp_path):
    events = [{"t": 0.0, "event": "step_started", "step": "1.1.1. wait 1min", "kind": "wait"},
              {"t": 0.0, "event": "step_started", "step": "1.2.1. wait until boiling", "kind": "wait_until"},
              {"t": 0.0, "event": "watching", "recognizer": "boiling", "threshold": 0.8},
              {"t": 60.0, "event": "step_finished", "step": "1.1.1. wait 1min", "outcome": "succeeded"},
              {"t": 70.0, "event": "step_finished", "step": "1.2.1. wait until boiling", "outcome": "succeeded"}]
    assert [(bar.lane, bar.label) for bar in summarize(from_file(tmp_path, events)).bars] == [
        ("timer", "1.1.1. wait 1min"), ("camera", "1.2.1. wait until boiling")]


def test_the_ground_truth_s_margin_is_a_tenth_of_the_watch_and_30_s_either_side(tmp_path):
    # Watched from 100 s to 200 s: the margin is 40 s, so truth from 60 s to 240 s is shown, both ends included.
    events = [*({"t": float(t), "event": "reading", "recognizer": "w", "value": 0.5, "average": 0.5}
                for t in range(100, 201)),
              {"t": 201.0, "event": "sim_truth", "a_at": 60.0, "b_at": 59.5, "c_at": 240.0, "d_at": 240.5}]
    summary = summarize(from_file(tmp_path, events))
    assert truth_while_watched(summary, summary.series["w"]) == {"a_at": 60.0, "c_at": 240.0}


def test_a_report_that_cannot_be_written_is_one_line(tmp_path):
    from cookbot.executive.report import draw

    summary = summarize([{"t": 0.0, "event": "run_started", "recipe": "r"}, stove(0.0, "front_left", "high")])
    with pytest.raises(CookbotError, match=r"nowhere/run.png: cannot write it \(No such file or directory\)$"):
        draw(summary, tmp_path / "nowhere" / "run.png")
    lanes = [stove(0.0, f"burner_{i}", "low") for i in range(1500)]  # 675 in tall at 100 dpi
    with pytest.raises(CookbotError, match=r"run.png: 0 recognizers and 1500 lanes are too many to draw in one "
                                           r"picture$"):
        draw(summarize(lanes), tmp_path / "run.png")
    assert not (tmp_path / "run.png").exists()


@pytest.fixture(scope="module")
def journal_lines(run_journal):
    """`run_journal`'s lines, with the sim's ground truth (a moment that happened and one that has not) added
    before the run's end: a valid journal holding every event `summarize` reads."""
    lines = run_journal.read_text().splitlines()
    last = json.loads(lines[-1])
    truth = {"t": last["t"], "run": last["run"], "event": "sim_truth", "boiling_since": 2.0, "egg_set_at": None}
    return [*lines[:-1], json.dumps(truth), lines[-1]]


def corrupted(lines: list[str], folder: Path, event: str, name: str, raw: str | None) -> tuple[Path, int]:
    """A journal of ``lines`` whose first ``event`` line has ``name`` set to the JSON text ``raw`` (removed, for
    None), and that line's number."""
    index = next(i for i, line in enumerate(lines) if json.loads(line)["event"] == event)
    record = {key: value for key, value in json.loads(lines[index]).items() if key != name}
    line = json.dumps(record) if raw is None else json.dumps({**record, name: "@@"}).replace('"@@"', raw)
    path = folder / "run.jsonl"
    path.write_text("\n".join([*lines[:index], line, *lines[index + 1:]]) + "\n")
    return path, index + 1


@pytest.mark.parametrize("event, name, raw, said", [
    ("reading", "recognizer", None, "a 'reading' event needs 'recognizer', a string"),
    ("reading", "recognizer", '{"name": "water_boiling"}', "'recognizer' must be a string"),
    ("watching", "threshold", '"high"', "'threshold' must be a number from -1e6 to 1e6, or null"),
    ("recognized", "threshold", "1e308", "'threshold' must be a number"),
    ("reading", "value", "1e308", "'value' must be a number from -1e6 to 1e6, or null"),
    ("reading", "average", "-Infinity", "'average' must be a number"),
    ("reading", "average", "NaN", "'average' must be a number"),
    ("recognized", "average", "1e308", "'average' must be a number"),
    ("reading", "t", "1" * 400, "'t' must be a clock time in seconds from -1e12 to 1e12"),
    ("reading", "t", "NaN", "'t' must be a clock time"),
    ("reading", "t", "1000000000000.5", "'t' must be a clock time"),  # just past the bound
    ("reading", "value", "-1000000.5", "'value' must be a number from -1e6 to 1e6"),
    ("step_started", "kind", '["robot"]', "'kind' must be a string"),
    ("step_started", "step", '["1. stove front_left high"]', "'step' must be a string"),
    ("step_finished", "outcome", '["succeeded"]', "'outcome' must be a string"),
    ("action", "burner", '["front_left"]', "'burner' must be a string"),
    ("action", "power", "3", "'power' must be a string"),
    ("run_started", "recipe", '{"name": "report"}', "'recipe' must be a string"),
    ("run_finished", "outcome", "null", "'outcome' must be a string"),
    ("run_finished", "run", "[1]", "'run' must be a string"),
    ("sim_truth", "boiling_since", "1" * 400, "'boiling_since' must be a clock time in seconds"),
    ("sim_truth", "egg_set_at", '"soon"', "'egg_set_at' must be a clock time in seconds"),
    ("reading", "frame_time", "9" * 5000, "(an integer with too many digits)"),
    ("reading", "value", "[" * 100_000, "(arrays or objects nested too deep)"),
])
def test_a_journal_line_with_a_field_summarize_cannot_read_is_one_line(journal_lines, tmp_path, event, name, raw,
                                                                        said):
    path, number = corrupted(journal_lines, tmp_path, event, name, raw)
    result = report(path, tmp_path / "run.png")
    assert result.returncode == 2 and "Traceback" not in result.stderr, result.stderr[-2000:]
    assert re.fullmatch(rf"cookbot: error: {re.escape(str(path))}:{number}:\d+: not a journal line \(.+\)\n",
                        result.stderr), result.stderr[-2000:]
    assert said in result.stderr
    assert [file.name for file in tmp_path.iterdir()] == ["run.jsonl"]  # no picture, whole or partial


def test_a_long_recipe_name_is_cut_short_in_the_title(journal_lines, tmp_path):
    # A megabyte of title took matplotlib over a minute to lay out; the name is cut to 120 characters.
    path, _ = corrupted(journal_lines, tmp_path, "run_started", "recipe", json.dumps("soup " * 200_000))
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "report", str(path), "--out",
                             str(tmp_path / "run.svg")], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr[-2000:]
    title = ("soup " * 24)[:119] + "\u2026: succeeded at t = "
    assert title in (tmp_path / "run.svg").read_text() and "soup " * 25 not in (tmp_path / "run.svg").read_text()
    assert sorted(file.name for file in tmp_path.iterdir()) == ["run.jsonl", "run.svg"]


@pytest.mark.parametrize("event, name, text", [("run_started", "recipe", "soup_$^$"),
                                               ("recognized", "recognizer", "$\\frac{$")])
def test_a_name_with_dollar_signs_is_drawn_as_written_not_as_a_formula(journal_lines, tmp_path, event, name, text):
    """matplotlib read '$...$' as mathtext: a recipe file called soup_$^$.yaml ran, and its report failed with 52
    lines of ParseSyntaxException."""
    path, _ = corrupted(journal_lines, tmp_path, event, name, json.dumps(text))
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "report", str(path), "--out",
                             str(tmp_path / "run.svg")], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr[-2000:]
    assert f"<!-- {text}" in (tmp_path / "run.svg").read_text()  # the title or the axis label, as written


def test_names_from_a_journal_reach_the_terminal_with_their_escape_sequences_written_out(journal_lines, tmp_path):
    """A journal's recipe name or key with an escape sequence repainted the terminal that ran `report`."""
    path, _ = corrupted(journal_lines, tmp_path, "run_started", "recipe", json.dumps("soup\u001b[2J\u200b"))
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "report", str(path), "--out",
                             str(tmp_path / "run.png")], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and "soup\\x1b[2J\\u200b (succeeded)" in result.stdout, result.stdout
    path, number = corrupted(journal_lines, tmp_path, "sim_truth", "\u001b[31mred_at", '"soon"')
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "report", str(path), "--out",
                             str(tmp_path / "run.png")], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and "\x1b" not in result.stderr, result.stderr
    assert "'\\x1b[31mred_at' must be a clock time" in result.stderr


def test_a_name_is_cut_short_past_its_longest_only():
    from cookbot.executive.report import _LONGEST_NAME, _short

    assert _short("x" * _LONGEST_NAME) == "x" * _LONGEST_NAME
    assert _short("x" * (_LONGEST_NAME + 1)) == "x" * (_LONGEST_NAME - 1) + "\u2026"


def test_numbers_at_their_bounds_and_the_fields_that_may_be_null_or_missing_are_read(tmp_path):
    from cookbot.executive.report import draw

    events = [{"t": -1e12, "event": "run_started"},
              {"t": -1e12, "event": "watching", "recognizer": "w", "threshold": None},
              {"t": -1e12, "event": "reading", "recognizer": "w", "value": -1e6, "average": None},
              {"t": 10 ** 12, "event": "reading", "recognizer": "w", "value": None, "average": 10 ** 6},
              {"t": 1e12, "event": "recognized", "recognizer": "w", "threshold": 1e6},
              {"t": 1e12, "event": "step_started", "step": "1. wait 1s"},
              {"t": 1e12, "event": "watching", "recognizer": "w", "seen_since": "dawn"},  # not read, so anything
              {"t": 1e12, "event": "action", "device": "stove", "due_at": "soon"},  # (the moments are sim_truth's)
              {"t": 1e12, "event": "sim_truth", "boiling_since": -1e12, "egg_set_at": None, "bubbles": "many"},
              {"t": 1e12, "event": "step_finished"}, {"t": 1e12, "event": "run_finished"}]
    summary = summarize(from_file(tmp_path, events))
    assert summary.series["w"].averages == [None, 10 ** 6] and summary.truth == {"boiling_since": -1e12}
    assert draw(summary, tmp_path / "run.png").stat().st_size > 0


def test_a_report_that_fails_mid_write_leaves_the_last_one_and_no_partial_file(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    from cookbot.executive.report import draw

    def full_disk(figure, fname, **options):
        with open(fname, "wb") if isinstance(fname, (str, Path)) else fname as file:
            file.write(b"\x89PNG, then the disk filled up")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", full_disk)
    (tmp_path / "run.png").write_bytes(b"the last report")
    summary = summarize([{"t": 0.0, "event": "run_started", "recipe": "r"}, stove(0.0, "front_left", "high")])
    with pytest.raises(CookbotError, match=r"run.png: cannot write it \(No space left on device\)$"):
        draw(summary, tmp_path / "run.png")
    assert [file.name for file in tmp_path.iterdir()] == ["run.png"]
    assert (tmp_path / "run.png").read_bytes() == b"the last report"
