"""Recipes run through the real CLI on the replay backend, including every way a run can end badly."""

import json
import signal
import subprocess
import sys
import time

import pytest
import yaml

from conftest import cooking_frames
from cookbot.media import write_folder

pytest.importorskip("open_clip")


@pytest.fixture(scope="module")
def kitchen(tmp_path_factory, tiny_clip):
    """A folder with two recognizers calibrated on recordings made here, the recordings, and an encoder spec."""
    from cookbot.perception.calibration import calibrate
    from cookbot.perception.encoders import load_encoder
    from cookbot.perception.encoding import encode_recording
    from cookbot.perception.optimize import GASettings
    from cookbot.perception.prompts import PromptSpec, generate_prompts
    from cookbot.media import open_recording

    root = tmp_path_factory.mktemp("kitchen")
    encoder = load_encoder(tiny_clip)
    for name, obj, changed, unchanged, seed in (
            ("water_boiling", "water", ["boiling"], ["still"], 0), ("butter_melted", "butter", ["melted"], ["solid"], 1)):
        frames = cooking_frames(80, seed=seed)
        write_folder(frames, root / f"{name}_opt", fps=10.0, t_data=6.0)
        write_folder(cooking_frames(80, seed=seed + 10), root / f"{name}_run", fps=10.0, t_data=6.0)
        prompts = generate_prompts(PromptSpec(object=obj, container="pot", changed=changed, unchanged=unchanged))
        data = encode_recording(open_recording(root / f"{name}_opt"), prompts, encoder)
        spec = calibrate(data, "ga", name=name, window_seconds=1.0, settings=GASettings(population=30, generations=10))
        spec.save(root / f"{name}.yaml")
    return root, tiny_clip


def write_recipe(folder, steps, name="test recipe", encoder=None, recognizers=("water_boiling", "butter_melted")):
    recipe = {"name": name, "encoder": encoder,
              "recognizers": {r: f"{r}.yaml" for r in recognizers}, "steps": steps}
    path = folder / f"{abs(hash(json.dumps(steps, default=str)))}.yaml"
    path.write_text(yaml.safe_dump(recipe, sort_keys=False))
    return path


def run_cli(*args, cwd=None, timeout=300):
    return subprocess.run([sys.executable, "-m", "cookbot.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


def journal(path):
    return [json.loads(line) for line in path.read_text().splitlines()]


BROCCOLI_STEPS = [
    {"stove": {"burner": "front_left", "power": "high"}},
    {"wait_until": {"recognizer": "water_boiling", "timeout": "20min", "on_timeout": "abort"}},
    {"robot": {"do": "place", "object": "broccoli_sieve", "into": "pot"}},
    {"wait": "3min"},
    {"robot": {"do": "pick", "object": "broccoli_sieve"}},
    {"stove": {"burner": "front_right", "power": "medium"}},
    {"wait_until": {"recognizer": "butter_melted", "timeout": "10min"}},
    {"robot": {"do": "place", "object": "broccoli_sieve", "into": "pan"}},
    {"robot": {"do": "stir", "target": "pan", "times": 8}},
    {"stove": {"burner": "all", "power": "off"}},
]


def test_replay_runs_the_whole_recipe_in_recording_time(kitchen):
    root, spec = kitchen
    recipe = write_recipe(root, BROCCOLI_STEPS, encoder=spec)
    log = root / "run.jsonl"
    result = run_cli("run", recipe, "--backend", "replay", "--frames", f"water_boiling={root / 'water_boiling_run'}",
                     "--frames", f"butter_melted={root / 'butter_melted_run'}", "--log", log)
    assert result.returncode == 0, result.stderr + result.stdout
    events = journal(log)
    assert events[-1]["event"] == "run_finished" and events[-1]["outcome"] == "succeeded"
    fired = [e for e in events if e["event"] == "recognized"]
    assert [e["recognizer"] for e in fired] == ["water_boiling", "butter_melted"]
    # the 3 min wait took clock time between the two detections, and waits follow the recording
    assert fired[1]["t"] - fired[0]["t"] >= 180
    readings = [e for e in events if e["event"] == "reading" and e["recognizer"] == "water_boiling"]
    assert [round(e["frame_time"] - readings[0]["frame_time"], 6) for e in readings[:3]] == [0.0, 0.1, 0.2]
    actions = [e for e in events if e["event"] == "action"]
    assert len(actions) == 7 and actions[-1] == {**actions[-1], "burner": "all", "power": "off"}
    assert not any(e["event"] == "safe_stop_started" for e in events)
    assert "water_boiling fired at t =" in result.stdout


def test_replay_reads_a_bag_from_before_iron(kitchen, tmp_path):
    # Issue 19: the same run recording as a rosbag2 that stores no message definitions (Humble and before).
    pytest.importorskip("rosbags")
    from test_recordings import _make_pre_iron, _write_bag

    root, spec = kitchen
    _write_bag(tmp_path / "bag", cooking_frames(80, seed=10), ("/head_camera/image",))
    _make_pre_iron(tmp_path / "bag")
    recipe = write_recipe(root, BROCCOLI_STEPS[:2] + [{"stove": {"burner": "all", "power": "off"}}], encoder=spec,
                          recognizers=("water_boiling",))
    log = tmp_path / "run.jsonl"
    result = run_cli("run", recipe, "--backend", "replay", "--frames", f"water_boiling={tmp_path / 'bag'}",
                     "--log", log)
    assert result.returncode == 0, result.stderr + result.stdout
    fired = [e for e in journal(log) if e["event"] == "recognized"]
    assert [e["recognizer"] for e in fired] == ["water_boiling"]


@pytest.mark.parametrize("case", ["timeout_abort", "hardware_fault", "camera_ends", "camera_stalls",
                                  "timeout_continue"])
def test_bad_endings_switch_every_burner_off(kitchen, case):
    root, spec = kitchen
    steps = [{"stove": {"burner": "front_left", "power": "high"}}]
    if case == "timeout_abort":
        steps.append({"wait_until": {"recognizer": "water_boiling", "timeout": "2s", "on_timeout": "abort"}})
    elif case == "timeout_continue":
        steps.append({"wait_until": {"recognizer": "water_boiling", "timeout": "2s", "on_timeout": "continue"}})
        steps.append({"stove": {"burner": "all", "power": "off"}})
    elif case == "hardware_fault":
        steps.append({"stove": {"burner": "rear_middle", "power": "low"}})
    else:
        steps.append({"wait_until": {"recognizer": "water_boiling", "threshold": 1.0}})
    frames = root / "water_boiling_run"
    if case == "camera_stalls":  # the camera delivers nothing for 10 s after 2 s
        frames = write_folder([(image, t if t < 2 else t + 10) for image, t in cooking_frames(40)], root / "stall")
    recipe = write_recipe(root, steps, encoder=spec)
    log = root / f"{case}.jsonl"
    result = run_cli("run", recipe, "--frames", frames, "--log", log, "--camera-timeout", "5")
    events = journal(log)
    final = events[-1]
    if case == "timeout_continue":
        assert result.returncode == 0 and final["outcome"] == "succeeded"
        assert any(e["event"] == "timeout" and e["policy"] == "continue" for e in events)
        return
    expected = {"timeout_abort": "aborted", "hardware_fault": "failed", "camera_ends": "failed",
                "camera_stalls": "failed"}[case]
    assert result.returncode == 1 and final["outcome"] == expected, result.stdout + result.stderr
    stops = [e for e in events if e["event"] == "safe_stop"]
    assert [(e["device"], e["done"]) for e in stops] == [("stove", True), ("robot", True)]
    assert events.index(stops[0]) < len(events) - 1  # before the run finished
    if case == "hardware_fault":
        assert "no burner 'rear_middle'" in final["reason"]
    if case == "camera_ends":
        assert "recording ended" in final["reason"]
    if case == "camera_stalls":
        assert "no camera frame for 5 s" in final["reason"] and final["t"] == pytest.approx(6.9, abs=0.01)


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signals_preempt_every_running_state_and_stop_safely(kitchen, signum):
    root, spec = kitchen
    steps = [{"stove": {"burner": "front_left", "power": "high"}},
             {"parallel": [[{"wait": "1h"}], [{"stove": {"burner": "back_left", "power": "low"}}, {"wait": "2h"}]]}]
    recipe = write_recipe(root, steps, encoder=spec)
    log = root / f"signal{signum}.jsonl"
    process = subprocess.Popen([sys.executable, "-m", "cookbot.cli", "run", str(recipe), "--frames",
                                str(root / "water_boiling_run"), "--log", str(log), "--speed", "1"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (log.exists() and "back_left" in log.read_text()):
        time.sleep(0.1)
    process.send_signal(signum)
    out, err = process.communicate(timeout=60)
    assert process.returncode == 128 + signum, out + err  # 130 for SIGINT, 143 for SIGTERM
    events = journal(log)
    cancelled = {e["step"] for e in events if e["event"] == "step_cancelled"}
    assert {"2.1.1. wait 1h", "2.2.2. wait 2h"} <= cancelled
    assert events[-1]["outcome"] == "preempted" and signal.Signals(signum).name in events[-1]["reason"]
    assert [e["device"] for e in events if e["event"] == "safe_stop"] == ["stove", "robot"]


def test_repeat_until_a_real_recognizer_reads_one_frame_after_each_pass(kitchen):
    """The onion protocol on the replay backend: a stir, then one frame, until the recognizer fires."""
    root, spec = kitchen
    steps = [{"stove": {"burner": "front_right", "power": "high"}},
             {"repeat": {"steps": [{"robot": {"do": "stir", "target": "pan", "times": 2}}],
                         "until": "water_boiling", "max": 200, "read": "after_each"}},
             {"stove": {"burner": "all", "power": "off"}}]
    log = root / "repeat.jsonl"
    result = run_cli("run", write_recipe(root, steps, encoder=spec), "--frames", root / "water_boiling_run",
                     "--log", log)
    assert result.returncode == 0, result.stderr + result.stdout
    events = journal(log)
    stirs = [e for e in events if e["event"] == "action" and e.get("do") == "stir"]
    readings = [e for e in events if e["event"] == "reading"]
    assert len(readings) == len(stirs) > 10  # exactly one frame per pass, frame after frame of the recording
    assert [r["frame_time"] for r in readings] == sorted({r["frame_time"] for r in readings})
    assert sum(e["event"] == "recognized" for e in events) == 1 and events[-1]["outcome"] == "succeeded"


def test_a_repeat_that_never_fires_aborts_at_its_max_and_the_safe_stop_runs(kitchen):
    root, spec = kitchen
    steps = [{"stove": {"burner": "front_right", "power": "high"}},
             {"repeat": {"steps": [{"robot": {"do": "stir", "target": "pan"}}], "until": "water_boiling", "max": 3,
                         "read": "after_each"}}]
    log = root / "never.jsonl"
    result = run_cli("run", write_recipe(root, steps, encoder=spec), "--frames", root / "water_boiling_run",
                     "--log", log)
    assert result.returncode == 1
    events = journal(log)
    assert [(e["passes"], e["policy"]) for e in events if e["event"] == "timeout"] == [(3, "abort")]
    assert events[-1]["outcome"] == "aborted" and any(e["event"] == "safe_stop" and e["device"] == "stove"
                                                      for e in events)
    reason = "2. repeat until water_boiling (max 3) ran 3 passes without water_boiling firing"
    assert events[-1]["reason"] == reason and result.stdout.rstrip().endswith(f"({reason})"), result.stdout


@pytest.mark.parametrize("then, status, outcome", [("continue", 0, "succeeded"), ("fail", 1, "failed")])
def test_retry_then_on_failure_then_the_run_goes_on_or_ends_safely(kitchen, then, status, outcome):
    """A burner the stove does not have fails every attempt; the recovery runs, then the recipe's choice."""
    root, spec = kitchen
    steps = [{"stove": {"burner": "front_left", "power": "high"}},
             {"retry": {"attempts": 3, "steps": [{"stove": {"burner": "middle", "power": "high"}}]},
              "on_failure": {"steps": [{"stove": {"burner": "front_left", "power": "low"}}], "then": then}},
             {"wait": "1min"}]
    log = root / f"retry_{then}.jsonl"
    result = run_cli("run", write_recipe(root, steps, encoder=spec, recognizers=()), "--frames",
                     root / "water_boiling_run", "--log", log)
    assert result.returncode == status, result.stderr + result.stdout
    events = journal(log)
    assert [e["attempt"] for e in events if e["event"] == "retry"] == [2, 3]
    assert [(e["outcome"], e["then"]) for e in events if e["event"] == "on_failure"] == [("failed", then)]
    assert [e["power"] for e in events if e["event"] == "action" and e["burner"] == "front_left"] == ["high", "low"]
    assert events[-1]["outcome"] == outcome
    stops = [e for e in events if e["event"] == "safe_stop"]
    assert [s["device"] for s in stops] == (["stove", "robot"] if status else [])
    if status:
        assert events[-1]["reason"] == "this stove has no burner 'middle' (it has front_left, front_right, " \
                                       "back_left, back_right)"
