"""What a person watching a run sees: the plain view's lines and the live view's panel (real rich)."""

import io

from rich.console import Console

from test_executive import Backend, Probe
from cookbot.executive.behaviours import Wait
from cookbot.executive.composites import Parallel, Sequence
from cookbot.executive.journal import Journal
from cookbot.executive.state import Context
from cookbot.executive.view import LiveView, PlainView

EVENTS = [  # (event, the plain view's line or None)
    ({"event": "run_started", "recipe": "soup.yaml", "backend": "sim"}, "run_started  recipe=soup.yaml, backend=sim"),
    ({"event": "step_started", "step": "soup", "kind": "sequence"}, None),
    ({"event": "step_started", "step": "1. wait 1min", "kind": "wait"}, "start     1. wait 1min"),
    ({"event": "action", "device": "stove", "burner": "front_left", "power": "high"}, None),
    ({"event": "step_finished", "step": "1. wait 1min", "kind": "wait", "outcome": "succeeded"},
     "succeeded 1. wait 1min"),
    ({"event": "step_finished", "step": "2. stir", "kind": "robot", "outcome": "failed", "reason": "arm stuck"},
     "failed    2. stir (arm stuck)"),
    ({"event": "step_finished", "step": "soup", "kind": "sequence", "outcome": "succeeded"}, None),
    ({"event": "step_finished", "step": "soup", "kind": "time_limit", "outcome": "aborted"}, "aborted   soup"),
    ({"event": "recognized", "recognizer": "water_boiling", "average": 0.8125}, "fired     water_boiling (average 0.81)"),
    ({"event": "operator_asked", "message": "Is the lid off?"}, "ask       Is the lid off?"),
    ({"event": "timeout", "step": "3. wait until boiling", "after": 600}, "timeout  step=3. wait until boiling, after=600"),
    ({"event": "step_cancelled", "step": "4. stir"}, "step_cancelled  step=4. stir"),
    ({"event": "safe_stop", "device": "stove", "done": True}, "safe_stop  device=stove, done=True"),
    ({"event": "run_finished", "outcome": "failed", "reason": "arm stuck"},
     "run_finished  outcome=failed, reason=arm stuck"),
    ({"event": "unlike_calibration", "recognizer": "butter_melted", "value": 4.78},
     "warning   butter_melted starts at 4.78, far outside its 0 to 1"),
]


def test_the_plain_view_prints_one_timed_line_per_notable_event_and_groups_only_when_they_fail():
    stream = io.StringIO()
    view = PlainView(stream)
    for t, (event, _) in enumerate(EVENTS):
        view({**event, "t": 1.5 * t, "wall": "2026-12-15T18:00:00Z", "run": "abc"})
    expected = [f"[{1.5 * t:9.1f} s] {line}" for t, (_, line) in enumerate(EVENTS) if line is not None]
    assert stream.getvalue().splitlines() == expected


def test_the_plain_view_shows_a_reading_every_ten_seconds_with_its_eta():
    stream = io.StringIO()
    view = PlainView(stream)
    for t in range(0, 31):
        view({"event": "reading", "t": float(t), "recognizer": "water", "average": t / 40,
              "eta": None if t < 20 else 40.0 - t})
    assert stream.getvalue().splitlines() == [
        "[      0.0 s]           water: 0.00", "[     10.0 s]           water: 0.25",
        "[     20.0 s]           water: 0.50, ETA 20 s", "[     30.0 s]           water: 0.75, ETA 10 s"]


def test_the_live_view_shows_each_running_step_with_its_bar_and_eta(tmp_path):
    backend = Backend()
    ctx = Context(backend, Journal(backend.clock, tmp_path / "journal.jsonl"))
    root = Sequence("soup", [Parallel("both", [Wait("1. wait 40s", 40.0), Probe("2. probe", ticks=100)])])
    root.run_tick(ctx)
    backend.clock.sleep_until(10.0)
    view = LiveView(root, ctx)
    out = Console(file=io.StringIO(), width=100, color_system=None)
    out.print(view._render())
    lines = out.file.getvalue().splitlines()
    assert "soup  t = 10.0 s" in lines[0]
    wait, probe = (next(line for line in lines if label in line) for label in ("1. wait 40s", "2. probe"))
    # A quarter of the wait done: 7.5 of the bar's 30 cells (seven full, one half).
    assert "ETA 30 s" in wait and (wait.count("━"), wait.count("╸")) == (7, 1)
    assert "ETA" not in probe and "━" not in probe  # a step without progress has no bar
    assert not any("both" in line for line in lines[1:])  # the leaves that run, not their groups


def test_the_live_view_prints_the_same_lines_above_its_panel(tmp_path, capsys):
    backend = Backend()
    ctx = Context(backend, Journal(backend.clock, tmp_path / "journal.jsonl"))
    with LiveView(Sequence("soup", [Wait("1. wait 1min", 60.0)]), ctx) as view:
        for t, (event, _) in enumerate(EVENTS):
            view({**event, "t": 1.5 * t})
    printed = [line.strip() for line in capsys.readouterr().out.splitlines() if line.strip()]
    assert printed == [f"[{1.5 * t:9.1f} s] {line}".strip() for t, (_, line) in enumerate(EVENTS) if line is not None]
