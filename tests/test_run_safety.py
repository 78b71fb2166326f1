"""The safe stop against everything else failing, and outputs checked before work starts.

Real `cookbot` subprocesses on the replay and PyBullet backends: a full
disk, a journal folder deleted mid-run, each stop signal, a second run on
the same journal, a closed stdout; bad options; ``sim record`` stopped by
SIGTERM; ``train-encoder`` over the shipped model. Every wait on a
subprocess has a deadline, so a hang fails the test instead of hanging it.
"""

import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path

import pytest
import yaml

from conftest import cooking_frames
from cookbot.errors import CookbotError
from cookbot.executive.behaviours import StoveAction, Wait
from cookbot.hal.clocks import VirtualClock
from cookbot.executive.journal import Journal, JournalFile
from cookbot.executive.run import STOP_SIGNALS, run
from cookbot.executive.state import Context, Outcome, State
from cookbot.executive.composites import Parallel, Sequence
from cookbot.hal.replay import ReplayRobot, ReplayStove

ROOT = Path(__file__).resolve().parents[1]
DAY = 86400.0  # the longest wait a recipe may ask for


def cli(*args, cwd=None, timeout=120) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "cookbot.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


@contextmanager
def started_cli(*args, preexec_fn=None) -> Iterator[subprocess.Popen]:
    """A `cookbot` subprocess, killed at the end of the block if it is still running (a failed test)."""
    process = subprocess.Popen([sys.executable, "-m", "cookbot.cli", *map(str, args)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=preexec_fn)
    try:
        yield process
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()


def wait_for(predicate, seconds: float, what: str) -> None:
    deadline = time.monotonic() + seconds
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f"gave up after {seconds} s waiting for {what}")
        time.sleep(0.05)


def strict_json(line: str) -> dict:
    """Parse one journal line as JSON proper: Infinity and NaN are not JSON."""
    def refuse(constant):
        raise ValueError(f"not JSON: {constant}")

    return json.loads(line, parse_constant=refuse)


def journal(path: Path) -> list[dict]:
    return [strict_json(line) for line in path.read_text().splitlines()]


def journal_on_stderr(stderr: str) -> list[dict]:
    return [strict_json(line) for line in stderr.splitlines() if line.startswith("{")]


def no_traceback(result) -> None:
    assert "Traceback" not in result.stderr, result.stderr


def has_started(log: Path, step: str):
    return lambda: log.exists() and f'"step": "{step}"' in log.read_text()


@pytest.fixture(scope="module")
def kitchen(tmp_path_factory):
    """A folder with a recording (the replay backend needs one) and recipes with no recognizers."""
    root = tmp_path_factory.mktemp("safety")
    from cookbot.media import write_folder

    write_folder(cooking_frames(20), root / "frames", fps=10.0)

    def recipe(name: str, steps: list) -> Path:
        path = root / f"{name}.yaml"
        path.write_text(yaml.safe_dump({"name": name, "steps": steps}, sort_keys=False))
        return path

    hour = recipe("hour", [{"stove": {"burner": "front_left", "power": "high"}}, {"wait": "1h"},
                           {"stove": {"burner": "all", "power": "off"}}])
    days = recipe("days", [{"stove": {"burner": "front_left", "power": "high"}},
                           *({"wait": "24h"} for _ in range(5)), {"stove": {"burner": "all", "power": "off"}}])
    return root, hour, days


def replay(kitchen, recipe, *args):
    root = kitchen[0]
    return ("run", recipe, "--frames", root / "frames", *args)


# ----- the journal: a record you can trust -----

def test_every_line_has_wall_time_and_the_run_id_and_two_runs_are_told_apart(kitchen, tmp_path):
    root, hour, _ = kitchen
    log = tmp_path / "two runs.jsonl"
    before = datetime.now(timezone.utc)
    for _ in range(2):
        result = cli(*replay(kitchen, hour, "--log", log))
        assert result.returncode == 0, result.stderr
    events = journal(log)
    runs = [e["run"] for e in events]
    first, second = runs[0], runs[-1]
    assert first != second and runs == [first] * runs.count(first) + [second] * runs.count(second)
    for event in events:
        wall = datetime.fromisoformat(event["wall"])
        assert event["wall"].endswith("Z") and before <= wall <= datetime.now(timezone.utc)
    assert [e["event"] for e in events if e["event"] in ("run_started", "run_finished")] == \
        ["run_started", "run_finished"] * 2


def test_numbers_that_json_cannot_hold_are_written_as_null(tmp_path):
    clock = VirtualClock()
    journal_ = Journal(clock, tmp_path / "j.jsonl")
    journal_.emit("reading", value=float("nan"), eta=float("inf"), nested={"a": [1.5, -float("inf")]})
    clock.sleep_until(float("inf"))
    journal_.emit("run_finished", outcome="succeeded")
    journal_.close()
    reading, finished = journal(tmp_path / "j.jsonl")
    assert (reading["value"], reading["eta"], reading["nested"]) == (None, None, {"a": [1.5, None]})
    assert finished["t"] is None


def test_a_second_run_on_the_same_journal_is_refused_before_it_starts(kitchen, tmp_path):
    root, hour, _ = kitchen
    log = tmp_path / "busy.jsonl"
    with started_cli(*replay(kitchen, hour, "--log", log, "--speed", "1")) as first:
        wait_for(has_started(log, "2. wait 1h"), 60, "the first run's wait")
        second = cli(*replay(kitchen, hour, "--log", log))
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=30)
    assert second.returncode == 2 and second.stdout == ""
    assert second.stderr.strip().splitlines() == [
        f"cookbot: error: journal {log}: another cookbot run is writing it; "
        f"wait for that run to end or choose another file"]
    assert first.returncode == 130
    events = journal(log)
    assert len({e["run"] for e in events}) == 1 and events[-1]["outcome"] == "preempted"


def test_a_journal_file_is_free_for_the_next_run_once_closed_and_closing_twice_is_harmless(tmp_path):
    first = JournalFile(tmp_path / "run.jsonl")
    with pytest.raises(CookbotError, match="another cookbot run is writing it"):
        JournalFile(tmp_path / "run.jsonl")  # held: its lock is per open file, so this process too is refused
    first.close()
    first.close()
    second = JournalFile(tmp_path / "run.jsonl")
    second.write('{"event": "run_started"}\n')
    second.close()
    assert (tmp_path / "run.jsonl").read_text() == '{"event": "run_started"}\n'


def test_a_journal_is_readable_by_all_and_its_times_are_to_the_microsecond(tmp_path):
    previous = os.umask(0o022)
    try:
        journal = Journal(VirtualClock(), tmp_path / "run.jsonl")
    finally:
        os.umask(previous)
    journal.emit("run_started", t=1.23456789)
    journal.emit("run_finished", outcome="succeeded")
    assert os.stat(tmp_path / "run.jsonl").st_mode & 0o777 == 0o644
    assert [e["t"] for e in map(json.loads, (tmp_path / "run.jsonl").read_text().splitlines())] == [1.234568, 0.0]


def test_a_closed_stdout_does_not_turn_success_into_failure(kitchen, tmp_path):
    root, hour, _ = kitchen
    log = tmp_path / "piped.jsonl"
    process = subprocess.Popen([sys.executable, "-m", "cookbot.cli", *map(str, replay(kitchen, hour, "--log", log))],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()  # like `| head -0`: nobody reads the summary
    err = process.communicate(timeout=60)[1].decode()
    assert process.returncode == 0, err
    assert err == "" and journal(log)[-1]["outcome"] == "succeeded"


# ----- the safe stop does not depend on the journal -----

class Backend:
    name = "test"

    def __init__(self):
        self.clock, self.stove, self.robot, self.camera = VirtualClock(), ReplayStove(), ReplayRobot(), None


class DeleteJournal(State):
    """Deletes the journal's folder, as a careless clean-up script might during a run."""

    def tick(self, ctx):
        shutil.rmtree(ctx.journal.path.parent)
        return Outcome.SUCCEEDED


def test_a_journal_lost_after_the_stove_went_on_still_ends_in_a_safe_stop(tmp_path, capsys):
    backend = Backend()
    (tmp_path / "logs").mkdir()
    ctx = Context(backend, Journal(backend.clock, tmp_path / "logs" / "j.jsonl"))
    root = Sequence("root", [StoveAction("on", "front_left", "high"), DeleteJournal("rm"), Wait("wait", 60.0)])
    ending = run(root, ctx, "r.yaml")
    assert set(backend.stove.power.values()) == {"off"}
    assert ending.outcome is Outcome.FAILED and "the file was deleted during the run" in ending.reason
    err = capsys.readouterr().err
    assert err.startswith("cookbot: error: cannot write the journal (")
    lines = journal_on_stderr(err)  # everything the file did not take, the first lost line included
    assert lines[0]["event"] == "step_finished" and lines[0]["step"] == "rm"
    assert [(e["device"], e["done"]) for e in lines if e["event"] == "safe_stop"] == [("stove", True),
                                                                                      ("robot", True)]
    assert lines[-1]["event"] == "run_finished"


@pytest.mark.parametrize("wait", [float("nan"), float("inf")])
def test_a_wait_that_is_not_finite_fails_the_run_instead_of_spinning(tmp_path, wait):
    backend = Backend()
    ctx = Context(backend, Journal(backend.clock, tmp_path / "j.jsonl"))
    ending = run(Sequence("root", [StoveAction("on", "front_left", "high"), Wait("wait", wait)]), ctx, "r.yaml")
    assert ending.outcome is Outcome.FAILED and "every wait must be finite" in ending.reason
    assert set(backend.stove.power.values()) == {"off"} and math.isfinite(backend.clock.now())


@pytest.mark.parametrize("first, second", [(float("nan"), float("inf")), (float("inf"), float("nan"))])
def test_of_two_waits_that_are_not_finite_the_first_is_named(tmp_path, first, second):
    backend = Backend()
    ctx = Context(backend, Journal(backend.clock, tmp_path / "j.jsonl"))
    ending = run(Parallel("both", [Wait("one", first), Wait("two", second)]), ctx, "r.yaml")
    assert f"wait until t = {first}:" in ending.reason


class TwoSignals(State):
    """Sends the process SIGTERM and then SIGINT within one tick, as a user pressing Ctrl-C after a kill would."""

    def tick(self, ctx):
        os.kill(os.getpid(), signal.SIGTERM)
        os.kill(os.getpid(), signal.SIGINT)
        return Outcome.SUCCEEDED


def test_the_first_of_two_stop_signals_stops_the_run_and_the_handlers_are_given_back(tmp_path):
    before = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    backend = Backend()
    ctx = Context(backend, Journal(backend.clock, tmp_path / "j.jsonl"))
    ending = run(Sequence("root", [StoveAction("on", "front_left", "high"), TwoSignals("kill"), Wait("wait", 60.0)]),
                 ctx, "r.yaml")
    assert ending.outcome is Outcome.PREEMPTED and ending.signum == signal.SIGTERM
    assert ending.reason == "stopped by SIGTERM" and set(backend.stove.power.values()) == {"off"}
    assert {s: signal.getsignal(s) for s in STOP_SIGNALS} == before  # Ctrl-C interrupts the caller again


def test_dev_full_as_the_journal_gives_one_error_line_and_a_safe_stop(kitchen):
    root, hour, _ = kitchen
    result = cli(*replay(kitchen, hour, "--log", "/dev/full"))
    assert result.returncode == 1
    no_traceback(result)
    messages = [line for line in result.stderr.splitlines() if not line.startswith("{")]
    assert messages == ["cookbot: error: cannot write the journal (/dev/full: No space left on device); "
                        "stopping the run safely, the rest of its journal follows on stderr"]
    events = journal_on_stderr(result.stderr)
    assert [(e["device"], e["done"]) for e in events if e["event"] == "safe_stop"] == [("stove", True),
                                                                                       ("robot", True)]
    assert events[-1]["event"] == "run_finished" and events[-1]["outcome"] == "failed"


def _mount_tmpfs(folder: Path, options: str) -> None:
    if os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("mounting a tmpfs needs root")
    folder.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(folder)], capture_output=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.decode().strip()}")


@pytest.fixture
def tiny_disk(tmp_path):
    """A 64 KiB file system: a sim run's journal fills it within a few hundred simulated seconds."""
    folder = tmp_path / "disk"
    _mount_tmpfs(folder, "size=64k")
    yield folder
    subprocess.run(["umount", "-l", str(folder)], check=True)


def test_a_full_disk_in_the_sim_still_switches_the_stove_off(kitchen, tiny_disk):
    pytest.importorskip("pybullet")
    root, _, days = kitchen
    log = tiny_disk / "run.jsonl"
    result = cli("run", days, "--backend", "sim", "--log", log)
    assert result.returncode == 1, result.stderr[-3000:]
    no_traceback(result)
    assert [line for line in result.stderr.splitlines() if not line.startswith("{")] == [
        f"cookbot: error: cannot write the journal ({log}: No space left on device); "
        f"stopping the run safely, the rest of its journal follows on stderr"]
    on_disk = journal(log)  # every line whole: the fragment the disk cut off was taken back
    assert on_disk and log.read_text().endswith("\n") and on_disk[0]["event"] == "run_started"
    rest = journal_on_stderr(result.stderr)
    assert {e["run"] for e in on_disk} == {e["run"] for e in rest}
    stops = [e for e in rest if e["event"] == "safe_stop"]
    assert [(e["device"], e["done"]) for e in stops] == [("stove", True), ("robot", True)]
    truth = [e for e in rest if e["event"] == "sim_truth"][-1]
    assert set(truth["burners"].values()) == {"off"} and rest.index(truth) > rest.index(stops[-1])
    assert rest[-1]["outcome"] == "failed" and "No space left on device" in rest[-1]["reason"]
    assert rest[-1]["t"] < DAY  # stopped when the disk filled, not at the end of the wait


def test_a_journal_folder_deleted_mid_run_stops_the_run_safely(kitchen, tmp_path):
    root, hour, _ = kitchen
    folder = tmp_path / "logs"
    folder.mkdir()
    log = folder / "run.jsonl"
    with started_cli(*replay(kitchen, hour, "--log", log, "--speed", "1")) as process:
        wait_for(has_started(log, "2. wait 1h"), 60, "the wait")
        shutil.rmtree(folder)
        deleted = time.monotonic()
        out, err = process.communicate(timeout=30)
    assert time.monotonic() - deleted < 5  # at once, not at the end of the hour-long wait
    assert process.returncode == 1, err
    assert "Traceback" not in err
    assert [line for line in err.splitlines() if not line.startswith("{")] == [
        f"cookbot: error: cannot write the journal ({log}: the file was deleted during the run); "
        f"stopping the run safely, the rest of its journal follows on stderr"]
    events = journal_on_stderr(err)
    assert [e["step"] for e in events if e["event"] == "step_cancelled"][0] == "2. wait 1h"
    assert [(e["device"], e["done"]) for e in events if e["event"] == "safe_stop"] == [("stove", True),
                                                                                       ("robot", True)]
    assert "failed at t =" in out


# ----- every stop signal, in the sim, however long the wait -----

@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT])
def test_each_stop_signal_interrupts_a_long_sim_wait_and_stops_safely(kitchen, tmp_path, signum):
    pytest.importorskip("pybullet")
    root, _, days = kitchen
    log = tmp_path / "signal.jsonl"
    with started_cli("run", days, "--backend", "sim", "--log", log) as process:
        wait_for(has_started(log, "2. wait 24h"), 90, "the first wait")
        time.sleep(0.3)
        process.send_signal(signum)
        sent = time.monotonic()
        out, err = process.communicate(timeout=30)
    assert time.monotonic() - sent < 1.5
    assert process.returncode == 128 + signum, err
    events = journal(log)
    started = next(e["t"] for e in events if e.get("step") == "2. wait 24h")
    cancelled = next(e["t"] for e in events if e["event"] == "step_cancelled")
    assert 0 < cancelled - started < DAY  # cut short, not simulated to its end
    stops = [e for e in events if e["event"] == "safe_stop"]
    assert [(e["device"], e["done"]) for e in stops] == [("stove", True), ("robot", True)]
    # By position, not `events.index`: a periodic truth within the same millisecond equals the last one.
    last_truth = max(i for i, e in enumerate(events) if e["event"] == "sim_truth")
    last_stop = max(i for i, e in enumerate(events) if e["event"] == "safe_stop")
    assert set(events[last_truth]["burners"].values()) == {"off"} and last_truth > last_stop
    assert events[-1]["outcome"] == "preempted" and events[-1]["reason"] == f"stopped by {signum.name}"
    assert "days: preempted at t =" in out


def test_a_run_started_under_nohup_still_stops_safely_on_sighup(kitchen, tmp_path):
    """`nohup` ignores SIGHUP for the run; the run handles it all the same (docs/recipes.md, Signals)."""
    pytest.importorskip("pybullet")
    log = tmp_path / "nohup.jsonl"
    with started_cli("run", kitchen[2], "--backend", "sim", "--log", log,
                     preexec_fn=lambda: signal.signal(signal.SIGHUP, signal.SIG_IGN)) as process:
        wait_for(has_started(log, "2. wait 24h"), 90, "the first wait")
        process.send_signal(signal.SIGHUP)
        process.communicate(timeout=30)
    assert process.returncode == 128 + signal.SIGHUP and journal(log)[-1]["reason"] == "stopped by SIGHUP"


def test_a_terminal_that_closes_under_the_live_view_stops_the_run_safely_with_sighup_s_status(kitchen, tmp_path):
    """The run's own terminal (a pseudo-terminal here) hangs up while the live view draws on it: the kernel
    sends SIGHUP, and every later write to stdout and stderr fails with EIO. The run stops safely and exits
    129; before, the failing writes made it exit 1."""
    import pty
    import select

    pytest.importorskip("pybullet")
    _, _, days = kitchen
    log = tmp_path / "hangup.jsonl"
    pid, terminal = pty.fork()  # the child leads a session whose controlling terminal is the pty
    if pid == 0:
        os.execv(sys.executable, [sys.executable, "-m", "cookbot.cli", "run", str(days), "--backend", "sim",
                                  "--log", str(log)])
    drawn, deadline = b"", time.monotonic() + 90
    try:
        while b"wait 24h" not in drawn and time.monotonic() < deadline:  # the live view's bar for the wait
            if select.select([terminal], [], [], 0.5)[0]:
                drawn += os.read(terminal, 65536)
    finally:
        os.close(terminal)  # the terminal hangs up
    closed = time.monotonic()
    while (ended := os.waitpid(pid, os.WNOHANG))[0] == 0:
        if time.monotonic() - closed > 30:
            os.kill(pid, signal.SIGKILL)
        time.sleep(0.05)
    events = journal(log)
    assert b"wait 24h" in drawn, drawn[-500:]
    assert os.waitstatus_to_exitcode(ended[1]) == 128 + signal.SIGHUP
    assert time.monotonic() - closed < 5
    assert [(e["device"], e["done"]) for e in events if e["event"] == "safe_stop"] == [("stove", True), ("robot", True)]
    assert events[-1]["reason"] == "stopped by SIGHUP"


def test_a_run_whose_terminal_hangs_up_without_a_sighup_goes_on_and_keeps_its_exit_status(tmp_path):
    """A run in a session of its own (``setsid``) draws on a terminal that then hangs up: no SIGHUP comes,
    every later write fails with EIO, and the run goes to its end. A terminal that has gone is a reader that
    has gone, so the run's success stands (it exited 1: once hung up, the terminal was no longer a tty)."""
    import pty
    import select

    pytest.importorskip("pybullet")
    recipe, log = tmp_path / "day.yaml", tmp_path / "day.jsonl"
    recipe.write_text("name: day\nsteps:\n  - stove: {burner: front_left, power: high}\n  - wait: 24h\n"
                      "  - stove: {burner: front_left, power: 'off'}\n")
    terminal, its_end = pty.openpty()
    process = subprocess.Popen([sys.executable, "-m", "cookbot.cli", "run", str(recipe), "--backend", "sim",
                                "--log", str(log)], stdin=subprocess.DEVNULL, stdout=its_end, stderr=its_end,
                               start_new_session=True)
    os.close(its_end)
    drawn, deadline = b"", time.monotonic() + 90
    try:
        while b"wait 24h" not in drawn and time.monotonic() < deadline:
            if select.select([terminal], [], [], 0.5)[0]:
                drawn += os.read(terminal, 65536)
    finally:
        os.close(terminal)  # the terminal hangs up
        try:
            process.wait(90)
        finally:
            process.kill()
    events = journal(log)
    assert b"wait 24h" in drawn and "step_cancelled" not in {e["event"] for e in events}  # hung up mid-wait
    assert process.returncode == 0 and events[-1]["outcome"] == "succeeded"


def test_the_sim_clock_returns_to_the_loop_within_a_slice_and_lands_exactly():
    pytest.importorskip("pybullet")
    from cookbot.hal import SLEEP_SLICE
    from cookbot.hal.sim.backend import SimBackend

    with SimBackend() as backend:
        clock = backend.clock
        started = time.monotonic()
        clock.sleep_until(10 * DAY)
        assert time.monotonic() - started < SLEEP_SLICE + 0.2 and 0 < clock.now() < 10 * DAY
        target = clock.now() + 12.34
        while clock.now() < target:
            clock.sleep_until(target)
        assert clock.now() == target


# ----- options and outputs checked before work starts -----

@pytest.fixture
def read_only(tmp_path):
    """A folder nothing may be written in: a read-only tmpfs as root, a mode-555 folder otherwise."""
    folder = tmp_path / "read-only"
    if os.geteuid() == 0:
        _mount_tmpfs(folder, "ro,size=64k")
        yield folder
        subprocess.run(["umount", "-l", str(folder)], check=True)
    else:
        folder.mkdir(mode=0o555)
        yield folder
        folder.chmod(0o755)


def test_a_bad_log_is_one_line_before_the_model_loads(kitchen, tmp_path, read_only):
    """The shipped recipe with an encoder that cannot load: a --log checked first is the error reported."""
    root = kitchen[0]
    (tmp_path / "a folder").mkdir()
    cases = {tmp_path / "no such folder" / "run.jsonl": f"there is no folder {tmp_path / 'no such folder'}",
             tmp_path / "a folder": "is a directory; name a file in it",
             read_only / "run.jsonl": "cannot be written (Read-only file system)"
             if os.geteuid() == 0 else "cannot be written (Permission denied)"}
    for log, message in cases.items():
        result = cli("run", ROOT / "recipes" / "broccoli.yaml", "--frames", root / "frames", "--log", log,
                     "--encoder", f"openclip:{tmp_path / 'missing.json'}/{tmp_path / 'missing.pt'}")
        assert result.returncode == 2 and result.stdout == ""
        assert result.stderr.splitlines() == [f"cookbot: error: journal {log}: {message}"]


def test_a_discarded_journal_is_removed_only_if_this_open_made_it_and_nothing_was_written(tmp_path):
    """`JournalFile.discard` (a run that fails before it starts): the empty file it made goes; one written to,
    one that was there before, and another file put in its place since stay; a file already gone is no error."""
    made = JournalFile(tmp_path / "made.jsonl")
    assert os.stat(made.path).st_mode & 0o777 == 0o644 & ~_umask()  # readable by all, written by its owner
    made.discard()
    assert not made.path.exists()
    written = JournalFile(tmp_path / "written.jsonl")
    written.write('{"t": 0.0, "run": "r", "event": "run_started"}\n')
    written.discard()
    assert written.path.read_text().startswith('{"t": 0.0')
    (tmp_path / "before.jsonl").touch()
    before = JournalFile(tmp_path / "before.jsonl")
    before.discard()
    assert before.path.exists()
    (tmp_path / "older").touch()  # another empty file, made before the journal (an inode number below its) ...
    for other in ("older", "newer"):
        replaced = JournalFile(tmp_path / "replaced.jsonl")
        (tmp_path / "newer").touch()  # ... or after it
        (tmp_path / other).replace(replaced.path)  # now under the journal's name
        replaced.discard()
        assert replaced.path.exists()
        replaced.path.unlink()
    gone = JournalFile(tmp_path / "gone.jsonl")
    gone.path.unlink()
    gone.discard()  # never raises
    assert not gone.path.exists()


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_two_recordings_for_the_same_waits_are_refused_not_decided_by_the_last(kitchen):
    root, hour, _ = kitchen
    frames = root / "frames"
    result = cli("run", hour, "--frames", frames, "--frames", frames)
    assert (result.returncode, result.stdout) == (2, "")
    assert result.stderr.splitlines() == [f"cookbot: error: --frames {frames} and --frames {frames} are both for "
                                          f"every wait_until: give one"]


def test_a_log_that_names_a_file_holding_something_else_is_refused_and_the_file_kept(kitchen, tmp_path):
    """--log naming the recipe itself, its frames' index, a recognizer or any other file by mistake appended JSON
    to it (the recipe then no longer read); a file that holds a journal, an empty one or /dev/null take the run."""
    root, _, _ = kitchen
    recipe = tmp_path / "the recipe.yaml"
    recipe.write_text((root / "hour.yaml").read_text().replace("1h", "1s"))
    for log in (recipe, root / "frames" / "frames.csv", ROOT / "weights" / "water_boiling.yaml",
                ROOT / "weights" / "cookbot-sim.pt"):
        before = log.read_bytes()
        result = cli(*replay(kitchen, recipe, "--log", log))
        assert result.returncode == 2 and result.stdout == "", result.stdout
        assert result.stderr.splitlines() == [f"cookbot: error: journal {log}: this file holds something else (its "
                                              f"first line is no journal event), which the run would append to; name a "
                                              f"new file or an earlier journal"]
        assert log.read_bytes() == before
    empty = tmp_path / "empty.jsonl"
    empty.touch()
    for log in (tmp_path / "new.jsonl", tmp_path / "new.jsonl", empty, Path(os.devnull)):
        assert cli(*replay(kitchen, recipe, "--log", log)).returncode == 0
    assert [e["event"] for e in journal(tmp_path / "new.jsonl")].count("run_started") == 2
    assert journal(empty)[0]["event"] == "run_started"
    # A journal's first line, however long (a parameter's long default), and one of a journal from before lines had
    # "wall" and "run", are a journal's.
    long = tmp_path / "long.jsonl"
    long.write_text(json.dumps({"t": 0.0, "wall": "2026-12-21T20:44:30.487Z", "run": "0da6b825d0a2",
                                "event": "run_started", "params": {"note": "x" * 70000}}) + "\n")
    old = tmp_path / "old.jsonl"
    old.write_text('{"t": 0.0, "event": "run_started", "recipe": "r.yaml"}\n')
    for log in (long, old):
        JournalFile(log).close()


def test_a_journal_cut_off_mid_line_takes_the_next_run_on_a_line_of_its_own(kitchen, tmp_path):
    """A run killed mid-line left a fragment: the next run's first line was glued to it, and `report` then refused
    the whole journal, the new run's lines intact though they were."""
    root, _, _ = kitchen
    recipe = tmp_path / "short.yaml"
    recipe.write_text((root / "hour.yaml").read_text().replace("1h", "1s"))
    log = tmp_path / "run.jsonl"
    assert cli(*replay(kitchen, recipe, "--log", log)).returncode == 0
    log.write_bytes(log.read_bytes()[:-40])  # the last line cut short, as by a crash
    assert cli(*replay(kitchen, recipe, "--log", log)).returncode == 0
    lines = log.read_text().splitlines()
    runs = [json.loads(line)["run"] for line in lines[-3:]]
    assert json.loads(lines[-1])["event"] == "run_finished" and len(set(runs)) == 1
    cut = next(number for number, line in enumerate(lines) if not line.endswith("}"))
    assert json.loads(lines[cut + 1])["event"] == "run_started"  # the fragment ends its own line
    drawn = cli("report", log, "--out", tmp_path / "run.png")
    assert drawn.returncode == 0 and (tmp_path / "run.png").is_file(), drawn.stderr


def test_a_named_pipe_as_a_journal_is_refused_at_once_without_a_reader_and_written_with_one(kitchen, tmp_path):
    """Opening a pipe that nobody reads (or, for `report`, writes) waited for ever."""
    import threading

    root, _, _ = kitchen
    recipe = tmp_path / "short.yaml"
    recipe.write_text((root / "hour.yaml").read_text().replace("1h", "1s"))
    pipe = tmp_path / "pipe.jsonl"
    os.mkfifo(pipe)
    result = cli(*replay(kitchen, recipe, "--log", pipe))
    assert (result.returncode, result.stderr.splitlines()) == (
        2, [f"cookbot: error: journal {pipe}: a named pipe that nobody reads; start its reader first"])
    drawn = cli("report", pipe, "--out", tmp_path / "run.png")
    assert (drawn.returncode, drawn.stderr) == (2, f"cookbot: error: {pipe}: the journal is empty\n")
    heard: list[bytes] = []
    reader = threading.Thread(target=lambda: heard.append(pipe.read_bytes()))  # waits in open() for a writer
    reader.start()
    try:
        assert cli(*replay(kitchen, recipe, "--log", pipe)).returncode == 0  # a second's start: the reader is there
    finally:
        reader.join(30)
    assert [json.loads(line)["event"] for line in heard[0].splitlines()][-1] == "run_finished"


@pytest.mark.parametrize("args", [
    ("--speed", "0"), ("--speed", "-1"), ("--speed", "nan"), ("--speed", "inf"),
    ("--camera-timeout", "0"), ("--camera-timeout", "-5"), ("--camera-timeout", "nan"), ("--seed", "-1")])
def test_run_refuses_numbers_that_would_hang_or_crash(kitchen, args):
    root, hour, _ = kitchen
    result = cli(*replay(kitchen, hour, *args))
    assert result.returncode == 2
    no_traceback(result)
    assert f"argument {args[0]}: must be" in result.stderr.splitlines()[-1]


@pytest.mark.parametrize("args", [("--fps", "-5"), ("--fps", "0"), ("--fps", "nan"), ("--seed", "-3")])
def test_sim_record_refuses_numbers_that_would_run_forever_or_crash(tmp_path, args):
    out = tmp_path / "recording"
    result = cli("sim", "record", "--scenario", "butter_melting", "--out", out, *args)
    assert result.returncode == 2 and not out.exists()
    no_traceback(result)
    assert f"argument {args[0]}: must be" in result.stderr.splitlines()[-1]


def test_sim_record_refuses_a_file_as_its_folder(tmp_path):
    out = tmp_path / "a file.txt"
    out.write_text("keep me")
    result = cli("sim", "record", "--scenario", "butter_melting", "--out", out)
    assert result.returncode == 2 and out.read_text() == "keep me"
    assert result.stderr.splitlines() == [f"cookbot: error: {out}: is a file, not a folder; choose another --out"]


def test_sigterm_during_sim_record_removes_the_partial_folder(tmp_path):
    pytest.importorskip("pybullet")
    out = tmp_path / "partial"
    with started_cli("sim", "record", "--scenario", "water_boiling", "--out", out) as process:
        wait_for(lambda: out.is_dir() and len(list(out.glob("*.png"))) > 20, 90, "some frames")
        process.send_signal(signal.SIGTERM)
        _, err = process.communicate(timeout=30)
    assert process.returncode == 143 and not out.exists()
    assert err.splitlines()[-1] == f"cookbot: stopped by SIGTERM; removed the partial recording {out}"
    assert "Traceback" not in err


def test_train_encoder_will_not_overwrite_a_model_without_force(tmp_path):
    shipped = ROOT / "weights" / "cookbot-sim.pt"
    before = shipped.stat()
    result = cli("train-encoder", "--steps", "1", "--scene-seeds", "1", "--states", "2", "--batch-size", "4",
                 cwd=ROOT, timeout=60)
    assert result.returncode == 2 and shipped.stat().st_mtime_ns == before.st_mtime_ns
    assert result.stderr.splitlines() == [
        "cookbot: error: weights/cookbot-sim.pt already exists: pass --force to overwrite it, or choose another "
        "--out (weights/ holds the shipped model, which the shipped recognizers were calibrated with)"]


def test_train_encoder_with_force_replaces_the_model_whole(tmp_path):
    pytest.importorskip("pybullet")
    pytest.importorskip("open_clip")
    (tmp_path / "cookbot-sim.pt").write_bytes(b"an old model")
    result = cli("train-encoder", "--out", tmp_path, "--force", "--steps", "1", "--scene-seeds", "1", "--states",
                 "2", "--batch-size", "4", timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    import torch

    state = torch.load(tmp_path / "cookbot-sim.pt", weights_only=True)
    assert state and sorted(p.name for p in tmp_path.iterdir()) == ["cookbot-sim.json", "cookbot-sim.pt"]


def test_an_empty_recording_is_refused_before_the_stove_is_touched(tmp_path):
    # F-28: found when the run is assembled, not when its wait_until starts with a burner on.
    (tmp_path / "empty").mkdir()
    recipe = Path(__file__).resolve().parents[1] / "recipes" / "broccoli.yaml"
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "run", str(recipe), "--frames", "empty",
                             "--log", "run.jsonl"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and result.stderr.strip() == "cookbot: error: empty: the recording holds no frames"
    assert not (tmp_path / "run.jsonl").exists() or '"action"' not in (tmp_path / "run.jsonl").read_text()
