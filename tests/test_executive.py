"""The state machine runtime in process: composition, time limits, cancellation, journal, safe stop."""

import json

import pytest

from cookbot.executive.behaviours import StoveAction, Wait
from cookbot.hal.clocks import VirtualClock, WallClock
from cookbot.executive.composites import Parallel, Sequence, TimeLimit
from cookbot.executive.journal import Journal
from cookbot.executive.run import execute, run, safe_stop
from cookbot.executive.state import Context, Outcome, State
from cookbot.hal import HardwareFault
from cookbot.hal.replay import ReplayRobot, ReplayStove


class Backend:
    name = "test"

    def __init__(self):
        self.clock, self.stove, self.robot, self.camera = VirtualClock(), ReplayStove(), ReplayRobot(), None


class Probe(State):
    """Runs until ``ticks`` ticks have passed, recording each life-cycle call."""

    def __init__(self, label, ticks=3, outcome=Outcome.SUCCEEDED, calls=None):
        super().__init__(label)
        self.ticks, self.outcome, self.calls, self.count = ticks, outcome, calls if calls is not None else [], 0

    def start(self, ctx):
        self.calls.append(("start", self.label))

    def tick(self, ctx):
        self.count += 1
        ctx.wake_at(ctx.now() + 1)
        return self.outcome if self.count >= self.ticks else None

    def cancel(self, ctx):
        self.calls.append(("cancel", self.label))


@pytest.fixture
def ctx(tmp_path):
    backend = Backend()
    return Context(backend, Journal(backend.clock, tmp_path / "journal.jsonl"))


def test_sequence_runs_in_order_and_stops_at_the_first_failure(ctx):
    calls = []
    root = Sequence("root", [Probe("a", 1, calls=calls), Probe("b", 2, Outcome.FAILED, calls=calls),
                             Probe("c", 1, calls=calls)])
    assert execute(root, ctx, lambda: False) is Outcome.FAILED
    assert calls == [("start", "a"), ("start", "b")]


def test_parallel_waits_for_all_and_a_failure_cancels_the_others(ctx):
    calls = []
    ok = Parallel("p", [Probe("short", 1, calls=calls), Probe("long", 4, calls=calls)])
    assert execute(ok, ctx, lambda: False) is Outcome.SUCCEEDED and ctx.now() == 3
    calls.clear()
    failing = Parallel("p", [Probe("fails", 2, Outcome.FAILED, calls=calls), Probe("runs", 10, calls=calls)])
    assert execute(failing, ctx, lambda: False) is Outcome.FAILED
    assert ("cancel", "runs") in calls and ("cancel", "fails") not in calls


def test_cancellation_reaches_every_running_state_however_deep(ctx):
    """The bug most reported against SMACH, YASMIN and BehaviorTree.CPP: a cancel that misses nested states."""
    calls = []
    inner = Parallel("inner", [Probe("deep 1", 100, calls=calls), Sequence("s", [Probe("deep 2", 100, calls=calls)])])
    root = Sequence("root", [Probe("done", 1, calls=calls),
                             Parallel("outer", [inner, Probe("side", 100, calls=calls)]),
                             Probe("never", 1, calls=calls)])
    ticks = iter(range(1000))
    assert execute(root, ctx, lambda: next(ticks) == 5) is Outcome.PREEMPTED
    cancelled = {label for call, label in calls if call == "cancel"}
    assert cancelled == {"deep 1", "deep 2", "side"}
    assert ("start", "never") not in calls
    journalled = {e["step"] for e in ctx.journal.events if e["event"] == "step_cancelled"}
    assert {"root", "outer", "inner", "s", "deep 1", "deep 2", "side"} == journalled
    assert not any(state.running for state in (root, inner))


@pytest.mark.parametrize("policy, expected", [("abort", Outcome.ABORTED), ("continue", Outcome.SUCCEEDED)])
def test_time_limit_cancels_its_child_and_applies_the_policy(ctx, policy, expected):
    calls = []
    limited = TimeLimit("limited", Probe("slow", 100, calls=calls), 5.0, policy)
    assert execute(Sequence("root", [limited]), ctx, lambda: False) is expected
    assert ctx.now() == 5.0 and ("cancel", "slow") in calls
    assert any(e["event"] == "timeout" and e["policy"] == policy for e in ctx.journal.events)


def test_wait_takes_clock_time_and_jumps_on_a_virtual_clock(ctx):
    assert execute(Sequence("root", [Wait("w", 180.0), Wait("w2", 0.5)]), ctx, lambda: False) is Outcome.SUCCEEDED
    assert ctx.now() == 180.5


def test_wall_clock_sleeps_in_short_slices():
    clock = WallClock()
    start = clock.now()
    clock.sleep_until(start + 10)
    assert 0.05 < clock.now() - start < 0.5


def test_a_hardware_fault_fails_the_step_and_run_stops_safely(ctx):
    ctx.backend.stove.set_power("front_left", "high")
    root = Sequence("root", [StoveAction("on", "back_left", "low"), StoveAction("bad", "nowhere", "high")])
    outcome, reason, _ = run(root, ctx, "recipe.yaml")
    assert outcome is Outcome.FAILED and "no burner 'nowhere'" in reason
    assert set(ctx.backend.stove.power.values()) == {"off"}
    lines = [json.loads(line) for line in ctx.journal.path.read_text().splitlines()]
    assert lines[-1]["event"] == "run_finished" and lines[-1]["outcome"] == "failed"  # already on disk


def test_safe_stop_tries_the_arms_even_when_the_stove_fails(ctx):
    def broken():
        raise HardwareFault("stove bus timeout")

    ctx.backend.stove.all_off = broken
    safe_stop(ctx.backend, ctx.journal)
    stops = [(e["device"], e["done"]) for e in ctx.journal.events if e["event"] == "safe_stop"]
    assert stops == [("stove", False), ("robot", True)]


def test_an_unexpected_error_still_ends_in_a_safe_stop(ctx):
    class Buggy(State):
        def tick(self, ctx):
            raise ZeroDivisionError("division by zero")

    ctx.backend.stove.set_power("front_left", "high")
    outcome, reason, _ = run(Sequence("root", [Buggy("buggy")]), ctx, "r.yaml")
    assert outcome is Outcome.FAILED and reason == "ZeroDivisionError: division by zero"
    assert ctx.backend.stove.power["front_left"] == "off"


def test_journal_lines_are_on_disk_as_soon_as_they_are_emitted(ctx):
    ctx.journal.emit("action", device="stove", burner="front_left", power="high")
    with open(ctx.journal.path) as handle:
        line = json.loads(handle.readline())
    assert line == {"t": 0.0, "wall": line["wall"], "run": ctx.journal.run_id, "event": "action",
                    "device": "stove", "burner": "front_left", "power": "high"}
