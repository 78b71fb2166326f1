"""Operators a confirm step asks: the terminal (read without blocking), the automatic yes of --yes, and both
from the real `cookbot run` in a subprocess."""

import io
import json
import os
import select
import subprocess
import sys

import pytest

from conftest import cooking_frames
from cookbot.hal import HardwareFault
from cookbot.hal.operators import AutoOperator, TerminalOperator
from cookbot.media import write_folder


@pytest.fixture
def pipe():
    read, write = os.pipe()
    yield os.fdopen(read, closefd=False), write
    for fd in (read, write):
        try:
            os.close(fd)
        except OSError:
            pass


def test_the_terminal_takes_the_next_line_after_the_question(pipe):
    stdin, write = pipe
    prompt = io.StringIO()
    operator = TerminalOperator(stdin, prompt)
    os.write(write, b"\n")  # typed ahead, before any question: not an answer
    request = operator.ask("Put the egg in the pan")
    assert "Put the egg in the pan" in prompt.getvalue() and "press Enter" in prompt.getvalue()
    assert request.answer is None
    os.write(write, b"\n")
    assert request.answer is True
    declined = operator.ask("Put the onion in the pan")
    os.write(write, b" No \n")
    assert declined.answer is False and request.answer is True  # an answer, once given, stays


def test_the_terminal_says_no_one_can_answer_once_its_input_closes(pipe):
    stdin, write = pipe
    request = TerminalOperator(stdin, io.StringIO()).ask("Put the egg in the pan")
    os.close(write)
    with pytest.raises(HardwareFault, match="input has closed.*--yes"):
        request.answer


def test_auto_says_yes_at_once():
    assert AutoOperator().ask("anything").answer is True and AutoOperator.name == "auto"


RECIPE = """name: egg
steps:
  - stove: {burner: front_right, power: medium}
  - confirm: {message: "Put the egg in the pan", timeout: 10min}
  - stove: {burner: all, power: off}
"""


@pytest.fixture
def egg(tmp_path):
    (tmp_path / "egg.yaml").write_text(RECIPE)
    write_folder(cooking_frames(5), tmp_path / "frames", fps=10.0)
    return tmp_path


def _run(folder, *options, speed="1", stdin=subprocess.PIPE):
    return subprocess.Popen([sys.executable, "-m", "cookbot.cli", "run", "egg.yaml", "--frames", "frames",
                             "--log", "run.jsonl", "--plain", "--speed", speed, *options], cwd=folder,
                            stdin=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _journal(folder):
    return [json.loads(line) for line in (folder / "run.jsonl").read_text().splitlines()]


def _wait_for_question(process):
    """The stderr lines up to the question's 'press Enter' line."""
    seen = b""
    while b"press Enter" not in seen:
        ready = select.select([process.stderr], [], [], 60)[0]
        assert ready, f"no question after 60 s; stderr so far: {seen!r}"
        chunk = os.read(process.stderr.fileno(), 4096)
        assert chunk, f"stderr closed before the question: {seen!r}"
        seen += chunk
    return seen.decode()


@pytest.mark.parametrize("answer, status, outcome", [(b"\n", 0, "succeeded"), (b"no\n", 1, "failed")])
def test_run_asks_at_the_terminal_and_goes_on_as_the_person_answers(egg, answer, status, outcome):
    process = _run(egg)
    assert "cookbot: Put the egg in the pan" in _wait_for_question(process)
    process.stdin.write(answer)
    process.stdin.flush()
    stdout, _ = process.communicate(timeout=120)
    assert process.returncode == status, stdout.decode()
    events = _journal(egg)
    answered = [e for e in events if e["event"] == "operator_answered"]
    assert [(e["answer"], e["by"]) for e in answered] == [("yes" if status == 0 else "no", "terminal")]
    assert events[-1]["outcome"] == outcome
    if status:  # declined: the burner it had switched on is off again
        assert [e["device"] for e in events if e["event"] == "safe_stop"] == ["stove", "robot"]


def test_run_with_its_input_closed_fails_safely_and_says_to_use_yes(egg):
    process = _run(egg, stdin=subprocess.DEVNULL)
    stdout, stderr = process.communicate(timeout=120)
    assert process.returncode == 1 and "Traceback" not in stderr.decode()
    events = _journal(egg)
    assert "--yes" in events[-1]["reason"] and any(e["event"] == "safe_stop" for e in events)


def test_run_yes_confirms_at_once_and_journals_who_did(egg):
    process = _run(egg, "--yes", speed="1000")
    stdout, stderr = process.communicate(timeout=120)
    assert process.returncode == 0, stderr.decode()
    answered = [e for e in _journal(egg) if e["event"] == "operator_answered"]
    assert [(e["answer"], e["by"], e["after"]) for e in answered] == [("yes", "auto", 0.0)]
    assert b"press Enter" not in stderr
