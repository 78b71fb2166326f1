"""The real `cookbot` command in subprocesses: the round trip and every bad input."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


def _one_clean_error_line(result):
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert "Traceback" not in result.stderr
    return lines[-1]


def test_synthesize_calibrate_evaluate_round_trip(cookbot, tmp_path):
    assert cookbot("synthesize", "--frames", "1200", "--prompts", "24", "--out", "opt.npz").returncode == 0
    assert cookbot("synthesize", "--frames", "1200", "--prompts", "24", "--seed", "1", "--out", "eval.npz").returncode == 0
    result = cookbot("calibrate", "--similarities", "opt.npz", "--method", "ga", "--population", "30",
                     "--generations", "25", "--seed", "2", "--out", "water.yaml", "--json")
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    assert {"E", "alpha", "beta", "sigma", "weights", "method", "seconds"} <= summary.keys()
    assert summary["method"] == "ga" and sum(summary["weights"]) == pytest.approx(1.0)
    assert summary["E"] == pytest.approx(summary["alpha"] * summary["beta"] / summary["sigma"])
    again = json.loads(cookbot("calibrate", "--similarities", "opt.npz", "--population", "30",
                               "--generations", "25", "--seed", "2", "--out", "again.yaml", "--json").stdout)
    assert again["weights"] == summary["weights"]

    judged = cookbot("evaluate", "water.yaml", "--similarities", "eval.npz", "--plot", "eval.png", "--json")
    assert judged.returncode == 0, judged.stderr
    report = json.loads(judged.stdout)
    assert report["t_detected"] is not None
    assert report["t_diff"] == pytest.approx(abs(report["t_detected"] - report["t_data"]))
    assert (tmp_path / "eval.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = cookbot("evaluate", "water.yaml", "--similarities", "eval.npz", "--t-data", "50").stdout
    assert "t_data = 50.0 s" in text and re.search(r"t_diff = \d+\.\d s \((early|late)\)", text), text
    fired = report["t_detected"]
    for t_data, side in ((fired + 5, "early"), (fired - 5, "late")):
        said = cookbot("evaluate", "water.yaml", "--similarities", "eval.npz", "--t-data", str(t_data)).stdout
        assert f"t_diff = 5.0 s ({side})" in said, said


def test_calibrate_writes_no_recognizer_whose_fit_describes_no_change(cookbot, tmp_path):
    """E = 0 for the GA's best (here changed and unchanged swapped, so every curve falls; a recording cut
    before the change does it too): the weights fire at once or never, so nothing is written, and the one
    line says what to check. Before, a warning and exit 0. (ALL, which takes its weights without E, still
    writes with a warning.)"""
    cookbot("synthesize", "--frames", "1000", "--out", "s.npz")
    data = dict(np.load(tmp_path / "s.npz"))
    np.savez(tmp_path / "swapped.npz", **{**data, "polarity": -data["polarity"]})
    result = cookbot("calibrate", "--similarities", "swapped.npz", "--generations", "10", "--out", "r.yaml")
    assert result.returncode == 2 and result.stderr.count("\n") == 1, result.stderr
    assert result.stderr.startswith("cookbot: error: swapped.npz: the best fit describes no change inside the "
                                    "recording") and result.stderr.endswith("nothing written\n")
    assert not (tmp_path / "r.yaml").exists()


def test_never_detected_is_null_not_zero(cookbot, tmp_path):
    cookbot("synthesize", "--frames", "600", "--prompts", "6", "--out", "opt.npz")
    assert cookbot("calibrate", "--similarities", "opt.npz", "--method", "all", "--out", "r.yaml").returncode == 0
    np.savez(tmp_path / "still.npz", similarities=np.full((600, 6), 0.2), polarity=[1, -1] * 3, fps=10.0)
    report = json.loads(cookbot("evaluate", "r.yaml", "--similarities", "still.npz", "--t-data", "30",
                                "--json").stdout)
    assert report["t_detected"] is None and report["t_diff"] is None


@pytest.mark.parametrize("fields, message", [
    (None, "no such similarity file"),
    (dict(similarities=np.ones((50, 3, 2)), polarity=[1, -1, 1], fps=10.0), "T x N matrix"),
    (dict(similarities=np.full((50, 2), np.nan), polarity=[1, -1], fps=10.0), "NaN"),
    (dict(similarities=np.ones((50, 2)), polarity=[1, 2], fps=10.0), "+1 or -1"),
    (dict(similarities=np.random.default_rng(0).random((20, 2)), polarity=[1, -1], fps=10.0), "too short"),
])
def test_bad_similarities_exit_2_with_one_line(cookbot, tmp_path, fields, message):
    if fields is not None:
        np.savez(tmp_path / "bad.npz", **fields)
    result = cookbot("calibrate", "--similarities", "bad.npz", "--out", "r.yaml")
    line = _one_clean_error_line(result)
    assert message in line and "bad.npz" in line
    assert not (tmp_path / "r.yaml").exists()


def test_bad_recognizer_file_exit_2_with_one_line(cookbot, tmp_path):
    cookbot("synthesize", "--frames", "300", "--prompts", "4", "--out", "s.npz")
    (tmp_path / "r.yaml").write_text("cookbot_recognizer: 1\nname: [unclosed\n")
    line = _one_clean_error_line(cookbot("evaluate", "r.yaml", "--similarities", "s.npz"))
    assert line.startswith("r.yaml:3:1: not valid YAML")


@pytest.mark.parametrize("args, message", [
    (("calibrate", "--similarities", "s.npz", "--out", "r.yaml", "--mutation-probability", "2"), "between 0 and 1"),
    (("calibrate", "--similarities", "s.npz", "--out", "r.yaml", "--generations", "-1"), "0 or more"),
    (("calibrate", "--similarities", "s.npz", "--out", "r.yaml", "--threshold", "0"), "above 0 and at most 1"),
    (("calibrate", "--similarities", "s.npz", "--out", "missing/r.yaml"), "folder missing does not exist"),
    (("calibrate", "--similarities", "s.npz", "--out", "."), "is a folder, not a file"),
    (("evaluate", "r.yaml", "--similarities", "s.npz", "--plot", "missing/p.png"), "folder missing does not exist"),
    (("synthesize", "--fps", "0", "--out", "s.npz"), "finite number above 0"),
    (("synthesize", "--fps", "nan", "--out", "s.npz"), "finite number above 0"),
    (("synthesize", "--frames", "1", "--out", "s.npz"), "must be 2 to"),
    (("synthesize", "--frames", "100000000", "--out", "s.npz"), "must be 2 to"),
])
def test_bad_option_values_are_one_line_before_any_work(cookbot, args, message):
    result = cookbot(*args)
    line = _one_clean_error_line(result)
    assert len(result.stderr.strip().splitlines()) == 1 and message in line


def _without_room(limit: int = 2048):
    """For a child process: files stop growing at ``limit`` bytes (EFBIG, as a full disk gives ENOSPC), the
    signal that would kill it instead ignored."""
    import resource
    import signal

    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))


@pytest.mark.parametrize("args, out", [
    (("synthesize", "--frames", "3000", "--prompts", "8", "--out", "big.npz"), "big.npz"),
    (("calibrate", "--similarities", "s.npz", "--method", "all", "--out", "r.yaml"), "r.yaml"),
    (("evaluate", "ok.yaml", "--similarities", "s.npz", "--plot", "p.svg"), "p.svg"),
    (("evaluate", "ok.yaml", "--similarities", "s.npz", "--plot", "p.png"), "p.png"),
])
def test_a_file_that_cannot_be_written_whole_is_one_line_and_leaves_nothing(cookbot, tmp_path, args, out):
    import subprocess
    import sys

    cookbot("synthesize", "--frames", "200", "--prompts", "50", "--out", "s.npz")
    cookbot("calibrate", "--similarities", "s.npz", "--method", "all", "--out", "ok.yaml")
    before = set(tmp_path.iterdir())
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", *args], cwd=tmp_path, capture_output=True,
                            text=True, timeout=300, preexec_fn=_without_room)
    line = _one_clean_error_line(result)
    assert line == f"cookbot: error: {out}: cannot write it (File too large)"
    assert set(tmp_path.iterdir()) == before


def test_an_output_through_a_symbolic_link_replaces_the_file_it_points_at(cookbot, tmp_path):
    """calibrate --out LINK replaced the link with a file, and the recognizer the link pointed at, which a recipe
    may name, kept its old weights."""
    (tmp_path / "recognizers").mkdir()
    cookbot("synthesize", "--frames", "200", "--prompts", "6", "--out", "s.npz")
    assert cookbot("calibrate", "--similarities", "s.npz", "--method", "all", "--out", "recognizers/w.yaml",
                   "--name", "old").returncode == 0
    (tmp_path / "link.yaml").symlink_to("recognizers/w.yaml")
    assert cookbot("calibrate", "--similarities", "s.npz", "--method", "one", "--out", "link.yaml",
                   "--name", "new").returncode == 0
    assert (tmp_path / "link.yaml").is_symlink() and "name: new" in (tmp_path / "recognizers" / "w.yaml").read_text()
    assert sorted(p.name for p in (tmp_path / "recognizers").iterdir()) == ["w.yaml"]  # no .partial left
    # A link into a folder that does not exist, or one that loops, is refused before the fit, as a path is.
    (tmp_path / "dangling.yaml").symlink_to("nowhere/w.yaml")
    (tmp_path / "loop.yaml").symlink_to("again.yaml")
    (tmp_path / "again.yaml").symlink_to("loop.yaml")
    for link, why in (("dangling.yaml", f"folder {tmp_path / 'nowhere'} does not exist"),
                      ("loop.yaml", "cannot write it (Too many levels of symbolic links)")):
        result = cookbot("calibrate", "--similarities", "s.npz", "--out", link)
        assert _one_clean_error_line(result) == (f"cookbot calibrate: error: argument --out: {link}: {why} "
                                                 f"(see 'cookbot calibrate --help')")
        assert (tmp_path / link).is_symlink()


def test_an_output_that_is_a_pipe_or_names_no_picture_format_is_refused_before_any_work(cookbot, tmp_path):
    import os

    os.mkfifo(tmp_path / "pipe")
    cookbot("synthesize", "--frames", "200", "--prompts", "4", "--out", "s.npz")
    for args, message in [(("synthesize", "--out", "pipe"), "pipe is a device, pipe or socket, not a file"),
                          (("evaluate", "r.yaml", "--similarities", "s.npz", "--plot", "p.txt"),
                           "p.txt: a picture is .png, .svg, .pdf"),
                          (("report", "run.jsonl", "--out", "r.jpg"), "r.jpg: a picture is .png, .svg, .pdf")]:
        result = cookbot(*args)
        assert message in _one_clean_error_line(result) and len(result.stderr.strip().splitlines()) == 1
    assert (tmp_path / "pipe").is_fifo() and not (tmp_path / "p.txt").exists()


def test_help_explains_each_command(cookbot):
    result = cookbot("calibrate", "--help")
    assert result.returncode == 0 and "--generations" in result.stdout and "paper" in result.stdout


def test_run_reads_its_recordings_with_the_same_options_as_encode():
    # F-31: the replay error tells the user to pass --fps; run must take it (and --topic, --ros-distro).
    from cookbot.cli import build_parser

    args = build_parser().parse_args(["run", "r.yaml", "--frames", "rec", "--fps", "10", "--topic", "/cam",
                                      "--ros-distro", "foxy"])
    assert (args.fps, args.topic, args.ros_distro) == (10.0, "/cam", "foxy")
    with pytest.raises(SystemExit):
        build_parser().parse_args(["run", "r.yaml", "--fps", "-5"])


@pytest.mark.parametrize("args, option, backend", [
    (("run", "--seed", "3"), "--seed", "sim"),  # the default backend is replay: a forgotten --backend sim
    (("run", "--seed", "0"), "--seed", "sim"),  # given at its default value, and as ignored
    (("run", "--backend", "sim", "--ros-distro", "humble"), "--ros-distro", "replay"),
    (("run", "--backend", "replay", "--gui"), "--gui", "sim"),
    (("run", "--backend", "sim", "--config", "robot.yaml"), "--config", "ros2"),
    (("run", "--backend", "sim", "--speed", "2"), "--speed", "replay"),
    (("run", "--backend", "ros2", "--frames", "rec"), "--frames", "replay"),
    (("run", "--backend", "sim", "--ros-distro", "jazzy"), "--ros-distro", "replay"),
    (("validate", "--config", "robot.yaml"), "--config", "ros2"),
    (("validate", "--backend", "sim", "--config", "robot.yaml"), "--config", "ros2"),
])
def test_an_option_of_another_backend_is_refused_not_ignored(cookbot, args, option, backend):
    """A --seed with the default replay backend, or a --config without --backend ros2, would be ignored
    without a word, and the user would think it applied."""
    command, *options = args
    result = cookbot(command, ROOT / "recipes" / "broccoli.yaml", *options)
    line = _one_clean_error_line(result)
    assert line.startswith(f"cookbot {command}: error: {option} is read with --backend {backend} only"), line
    assert result.stdout == ""


@pytest.mark.parametrize("method, option, value", [("one", "--generations", "7"), ("all", "--seed", "7"),
                                                   ("one", "--population", "7"), ("all", "--tournament-size", "7"),
                                                   ("one", "--population", "300"), ("all", "--seed", "0")])
def test_a_genetic_algorithm_setting_for_another_method_is_refused_not_ignored(cookbot, method, option, value):
    result = cookbot("calibrate", "--similarities", "x.npz", "--out", "r.yaml", "--method", method, option, value)
    assert _one_clean_error_line(result) == (f"cookbot calibrate: error: {option} is read with --method ga only, "
                                             f"and this one is {method} (see 'cookbot calibrate --help')")


@pytest.mark.parametrize("command, option, value", [
    (("evaluate", "weights/water_boiling.yaml"), "--encoder", "openclip:cookbot-sim"),
    (("evaluate", "weights/water_boiling.yaml"), "--fps", "10"),
    (("evaluate", "weights/water_boiling.yaml"), "--ros-distro", "humble"),  # at its default value
    (("evaluate", "weights/water_boiling.yaml"), "--no-cache", None),
    (("calibrate", "--out", "r.yaml"), "--prompts", "p.yaml"),
    (("calibrate", "--out", "r.yaml", "--method", "one"), "--topic", "/camera"),
    (("calibrate", "--out", "r.yaml"), "--batch-size", "16"),
])
def test_a_recording_option_without_a_recording_is_refused_not_ignored(cookbot, command, option, value):
    """`--similarities` are encoded already: how to read and encode a recording would be ignored without a word."""
    result = cookbot(*command, "--similarities", "x.npz", option, *([value] if value else []))
    assert _one_clean_error_line(result) == (f"cookbot {command[0]}: error: {option} is read with --recording only, "
                                             f"and none is given (see 'cookbot {command[0]} --help')")


@pytest.mark.parametrize("option, value", [("--name", ""), ("--name", "\x1b[2J"), ("--look-at", ""),
                                           ("--look-at", "a\nb"), ("--look-at", "pot\u202e")])
def test_a_recognizer_name_or_look_at_that_cannot_be_read_back_is_refused_before_the_fit(cookbot, tmp_path,
                                                                                           option, value):
    """An empty --look-at was a pydantic traceback after the GA; an escape sequence in --name was written into a
    file that evaluate then refused (and repainted the terminal that showed it)."""
    assert cookbot("synthesize", "--frames", "200", "--prompts", "6", "--out", "x.npz").returncode == 0
    result = cookbot("calibrate", "--similarities", "x.npz", "--out", "r.yaml", f"{option}={value}")
    assert _one_clean_error_line(result) == (f"cookbot calibrate: error: argument {option}: must be a name of "
                                             f"printable characters, got {value!r} (see 'cookbot calibrate --help')")
    assert not (tmp_path / "r.yaml").exists()


@pytest.mark.parametrize("command", [("encode", "rec", "--prompts", "p.yaml", "--encoder", "e", "--out", "s.npz"),
                                     ("synthesize", "--out", "s.npz"), ("sim", "record", "--scenario", "water_boiling",
                                                                        "--out", "rec")])
@pytest.mark.parametrize("fps", ["5000", "1e-300"])
def test_a_frame_rate_no_file_may_hold_is_refused_as_the_option_is_read(cookbot, command, fps):
    """`--fps 5000` was refused only after the model had loaded and every frame was encoded, naming a field the
    user never wrote; `--fps 1e-300` was taken."""
    line = _one_clean_error_line(cookbot(*command, "--fps", fps))
    assert f"error: argument --fps: must be 0.0001 to 1000 frames per second, got {fps}" in line, line


@pytest.mark.parametrize("value", ["nan", "inf", "-5"])
def test_evaluate_refuses_a_t_data_that_is_no_moment(cookbot, value):
    """--t-data nan was judged 't_diff = nan s (late)', and --json then printed NaN, which is not JSON."""
    result = cookbot("evaluate", ROOT / "weights" / "butter_melted.yaml", "--similarities",
                     ROOT / "tests" / "data" / "butter_melting_0.npz", "--t-data", value, "--json")
    assert _one_clean_error_line(result) == (f"cookbot evaluate: error: argument --t-data: must be a finite number "
                                             f">= 0, got {value} (see 'cookbot evaluate --help')")


def test_a_set_value_with_a_control_character_is_refused(cookbot):
    """Files refuse control characters; a --set value went to the terminal raw (an escape cleared it)."""
    result = cookbot("validate", ROOT / "recipes" / "broccoli.yaml", "--set", "burner=\x1b[2Jfront_left")
    assert _one_clean_error_line(result) == ("cookbot validate: error: argument --set: 'burner=\\x1b[2Jfront_left' "
                                             "holds a control or invisible character (see 'cookbot validate --help')")


def test_a_model_that_fails_to_load_leaves_no_journal_behind(cookbot, tmp_path):
    """--log is opened and locked before the model loads (F-13), so a model that then failed to load left an
    empty journal; a file that was there before is kept as it was, even an empty one."""
    (tmp_path / "earlier.jsonl").touch()
    missing = f"openclip:{tmp_path / 'missing.json'}/{tmp_path / 'missing.pt'}"
    for log in ("run.jsonl", "earlier.jsonl"):
        result = cookbot("run", ROOT / "recipes" / "broccoli.yaml", "--log", log, "--encoder", missing)
        assert _one_clean_error_line(result) == f"cookbot: error: {tmp_path / 'missing.json'}: no such OpenCLIP " \
                                                f"model config"
    assert sorted(path.name for path in tmp_path.iterdir()) == ["earlier.jsonl"]
    assert (tmp_path / "earlier.jsonl").read_bytes() == b""


@pytest.mark.parametrize("args, status", [
    (("schema",), 0),
    (("graph", ROOT / "recipes" / "broccoli.yaml"), 0),
    (("synthesize", "--frames", "200", "--prompts", "4", "--out", "s.npz"), 0),
    (("validate", ROOT / "recipes" / "broccoli.yaml", "bad.yaml"), 2),
])
def test_a_reader_that_has_gone_is_no_failure_of_any_command(tmp_path, args, status):
    """As for `run` (F-27), the work alone sets the exit status: a closed output pipe (``cookbot schema |
    head -c 10``) made every other command exit 1, and `validate` stopped before its next file."""
    (tmp_path / "bad.yaml").write_text("name: bad\nsteps:\n  - wait: soon\n")
    process = subprocess.Popen([sys.executable, "-m", "cookbot.cli", *map(str, args)], cwd=tmp_path,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    process.stdout.close()  # the reader gone before the first line, as `head -c 10` is once it has its bytes
    err = process.communicate(timeout=120)[1]
    assert process.returncode == status, err
    if status == 0:
        assert err == ""
    else:
        assert err.startswith("bad.yaml:3:5: wait: bad duration 'soon'") and err.count("\n") == 1, err
    assert (tmp_path / "s.npz").exists() == ("synthesize" in args)


@pytest.mark.parametrize("args, status", [
    (("schema",), 1),
    (("--help",), 1),
    (("validate", ROOT / "recipes" / "broccoli.yaml", "bad.yaml"), 2),
    (("run", "short.yaml", "--backend", "sim", "--log", "run.jsonl"), 1),
])
def test_output_lost_to_a_full_disk_is_one_line_and_a_failure_but_no_run_is_cut_short(tmp_path, args, status):
    """A stdout that cannot be written (``> /dev/full``) ended in a traceback. Output someone wanted is
    lost: one line says so, and exit status 1 where the work had succeeded (a bad file's 2 stands); a run
    still goes to its end, its outcome in the journal."""
    if "run" in args:
        pytest.importorskip("pybullet")
    (tmp_path / "bad.yaml").write_text("name: bad\nsteps:\n  - wait: soon\n")
    (tmp_path / "short.yaml").write_text("name: short\nsteps:\n  - stove: {burner: front_left, power: high}\n"
                                         "  - wait: 2s\n  - stove: {burner: front_left, power: 'off'}\n")
    with open("/dev/full", "w") as full:
        result = subprocess.run([sys.executable, "-m", "cookbot.cli", *map(str, args)], cwd=tmp_path,
                                stdout=full, stderr=subprocess.PIPE, text=True, timeout=120)
    assert result.returncode == status, result.stderr
    assert result.stderr.endswith("cookbot: error: the output to stdout was lost (No space left on device)\n")
    assert "Traceback" not in result.stderr and result.stderr.count("\n") == (2 if status == 2 else 1)
    if "run" in args:
        assert json.loads((tmp_path / "run.jsonl").read_text().splitlines()[-1])["outcome"] == "succeeded"


@pytest.mark.parametrize("closed", [0, 1, 2])
def test_a_command_started_with_a_standard_stream_closed_runs_as_with_dev_null_there(tmp_path, closed):
    """``<&-``, ``>&-`` or ``2>&-``: a run ended in a traceback (stdin, stdout), leaving an empty journal, and
    errors went to stdout (stderr). Now the closed stream is /dev/null, so a run's journal, opened first, never
    takes the descriptor: all of it is JSON, PyBullet's banner goes nowhere."""
    pytest.importorskip("pybullet")
    (tmp_path / "short.yaml").write_text("name: short\nsteps:\n  - stove: {burner: front_left, power: high}\n"
                                         "  - wait: 2s\n  - stove: {burner: front_left, power: 'off'}\n")
    command = [sys.executable, "-m", "cookbot.cli"]
    ran = subprocess.run([*command, "run", "short.yaml", "--backend", "sim", "--log", "run.jsonl"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=120, preexec_fn=lambda: os.close(closed))
    refused = subprocess.run([*command, "validate", "missing.yaml"], cwd=tmp_path, capture_output=True,
                             text=True, timeout=120, preexec_fn=lambda: os.close(closed))
    assert ran.returncode == 0 and "Traceback" not in ran.stderr, ran.stderr
    events = [json.loads(line) for line in (tmp_path / "run.jsonl").read_text().splitlines()]
    assert events[-1]["outcome"] == "succeeded"
    assert refused.returncode == 2 and refused.stdout == ""


def test_a_stderr_that_cannot_be_written_leaves_the_exit_status_to_the_work(tmp_path):
    """With stderr on a full disk, a bad recipe's one line is lost, but its status 2 stands (it was a
    traceback and 1), and output lost on stdout too still fails a command that had succeeded."""
    (tmp_path / "bad.yaml").write_text("name: bad\nsteps:\n  - wait: soon\n")
    with open("/dev/full", "w") as full:
        refused, lost = (subprocess.run([sys.executable, "-m", "cookbot.cli", *args], cwd=tmp_path, stdout=out,
                                        stderr=full, timeout=120).returncode
                         for args, out in ((["validate", "bad.yaml"], subprocess.DEVNULL), (["schema"], full)))
    assert (refused, lost) == (2, 1)
