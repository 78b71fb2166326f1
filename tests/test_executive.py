"""The state machine runtime in process: composition, time limits, repeats, retries and fallbacks, cancellation,
journal, safe stop."""

import json
import os
import signal
import time

import pytest

from test_behaviours import camera_ctx, drive, events
from cookbot.executive.behaviours import MOTION_POLL, StoveAction, Wait
from cookbot.hal.clocks import VirtualClock, WallClock
from cookbot.executive.composites import Fallback, Parallel, Repeat, Retry, Sequence, TimeLimit
from cookbot.executive.journal import Journal
from cookbot.executive.run import SAFE_POSE_SECONDS, execute, run, safe_stop, settle
from cookbot.executive.state import Context, Outcome, State
from cookbot.hal import HardwareFault, MotionStatus
from cookbot.hal.motions import PlannedMotion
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
    [timeout] = [e for e in ctx.journal.events if e["event"] == "timeout"]
    assert timeout["policy"] == policy and timeout["after"] == 5.0
    # An abort says why, and that is the run's reason; a timeout the recipe carries on from is none.
    assert timeout.get("reason") == ("slow timed out after 5 s" if policy == "abort" else None)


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


def test_run_started_names_the_recipe_backend_and_only_the_params_given(ctx, tmp_path):
    assert run(Sequence("root", []), ctx, "soup.yaml", params={"burner": "back_left", "blanch": 120.0}) == (
        Outcome.SUCCEEDED, None, None)
    assert "reason" not in ctx.journal.events[-1] and ctx.journal.events[-1]["outcome"] == "succeeded"
    other = Context(ctx.backend, Journal(ctx.backend.clock, tmp_path / "other.jsonl"))
    run(Sequence("root", []), other, "soup.yaml")
    started = [next(e for e in c.journal.events if e["event"] == "run_started") for c in (ctx, other)]
    assert [(e["recipe"], e["backend"], e.get("params")) for e in started] == [
        ("soup.yaml", "test", {"burner": "back_left", "blanch": 120.0}), ("soup.yaml", "test", None)]
    assert "params" not in started[1]


def test_a_run_that_recovers_from_a_failed_step_succeeds_without_its_reason(ctx):
    root = Fallback("root", StoveAction("bad", "nowhere", "high"), StoveAction("on", "back_left", "low"))
    assert run(root, ctx, "soup.yaml") == (Outcome.SUCCEEDED, None, None)
    assert any("no burner 'nowhere'" in e.get("reason", "") for e in ctx.journal.events)  # the step's failure is kept
    assert "reason" not in ctx.journal.events[-1]


def test_a_step_that_asks_for_no_wake_up_is_polled_as_the_clock_runs(ctx):
    class UntilOneSecond(State):  # never calls wake_at
        def tick(self, ctx):
            return Outcome.SUCCEEDED if ctx.now() >= 1.0 else None

    assert execute(UntilOneSecond("poll"), ctx, lambda: False) is Outcome.SUCCEEDED
    assert ctx.now() == pytest.approx(1.0, abs=0.2)


def test_every_journal_line_goes_to_each_listener_as_written(tmp_path):
    heard, also = [], []
    journal = Journal(VirtualClock(), tmp_path / "run.jsonl", listeners=[heard.append, also.append])
    journal.emit("run_started", recipe="soup.yaml")
    journal.emit("run_finished", outcome="succeeded")
    written = [json.loads(line) for line in (tmp_path / "run.jsonl").read_text().splitlines()]
    assert heard == also == written and [e["event"] for e in heard] == ["run_started", "run_finished"]


class EndsAs(State):
    """Does ``also`` (a signal, the journal lost) in its first tick and ends with ``outcome`` in the same tick."""

    def __init__(self, outcome, also):
        super().__init__("1. step")
        self.outcome, self.also = outcome, also

    def tick(self, ctx):
        self.also(ctx)
        return self.outcome


@pytest.mark.parametrize("outcome", [Outcome.SUCCEEDED, Outcome.ABORTED, Outcome.FAILED])
def test_a_run_that_ends_as_a_stop_signal_arrives_keeps_its_outcome_and_exit(ctx, outcome):
    # The signal lands after the last tick has decided the run: no signal number (the CLI's exit
    # status 128 + signum) is reported for a run that was not stopped by it.
    ending = run(EndsAs(outcome, lambda ctx: os.kill(os.getpid(), signal.SIGTERM)), ctx, "soup.yaml")
    assert ending == (outcome, None, None)  # nor a reason that names the signal


@pytest.mark.parametrize("outcome", [Outcome.SUCCEEDED, Outcome.ABORTED])
def test_a_run_that_ends_as_its_journal_is_lost_keeps_its_outcome(ctx, outcome):
    ending = run(EndsAs(outcome, lambda ctx: ctx.journal.path.unlink()), ctx, "soup.yaml")
    assert ending.outcome is outcome and ctx.journal.failure
    assert ending.reason is None or "cannot write the journal" not in ending.reason


def stuck_motion(closed: list, clock) -> PlannedMotion:
    """A motion whose plan never ends (a controller that never answers); ``closed`` gets the clock time
    at which it is cancelled."""
    def plan():
        try:
            while True:
                yield
        finally:
            closed.append(clock.now())

    return PlannedMotion(plan())


def test_a_motion_that_never_ends_is_cancelled_at_its_clock_deadline(ctx):
    # On a virtual clock the deadline is the clock's: reached at once, not after as much wall time.
    closed, start, wall = [], ctx.now(), time.monotonic()
    motion = stuck_motion(closed, ctx.backend.clock)
    with pytest.raises(HardwareFault, match="the robot's motion did not end within 7 s"):
        settle(ctx.backend, motion, 7.0)
    assert motion.status is MotionStatus.CANCELLED and closed == [start + 7.0]
    assert time.monotonic() - wall < 3.5


def test_safe_stop_gives_up_on_a_safe_pose_that_never_ends_after_the_burners_are_off(ctx):
    closed = []
    ctx.backend.stove.set_power("front_left", "high")
    ctx.backend.robot.safe_pose = lambda: stuck_motion(closed, ctx.backend.clock)
    start = ctx.now()
    safe_stop(ctx.backend, ctx.journal)
    stops = [(e["device"], e["t"] - start, e["done"], e.get("reason")) for e in ctx.journal.events
             if e["event"] == "safe_stop"]
    assert stops == [("stove", 0.0, True, None),
                     ("robot", SAFE_POSE_SECONDS, False, f"the robot's motion did not end within {SAFE_POSE_SECONDS:g} s")]
    assert set(ctx.backend.stove.power.values()) == {"off"} and closed == [start + SAFE_POSE_SECONDS]


def test_safe_stop_reports_a_safe_pose_that_fails_with_the_robot_s_reason(ctx):
    from cookbot.hal.motions import Finished

    ctx.backend.robot.safe_pose = lambda: Finished("the left arm is blocked")
    safe_stop(ctx.backend, ctx.journal)
    assert [(e["device"], e["done"], e.get("reason")) for e in ctx.journal.events if e["event"] == "safe_stop"] == [
        ("stove", True, None), ("robot", False, "the left arm is blocked")]


def test_a_motion_on_a_clock_that_has_stopped_is_given_up_after_as_much_wall_time(ctx):
    class StoppedClock:  # time no longer passes (a sim that has died): the wall deadline must end the wait
        def now(self):
            return 5.0

        def sleep_until(self, t):
            time.sleep(0.01)

    ctx.backend.clock, closed, wall = StoppedClock(), [], time.monotonic()
    with pytest.raises(HardwareFault, match="did not end within 0.3 s"):
        settle(ctx.backend, stuck_motion(closed, ctx.backend.clock), 0.3)
    assert 0.3 <= time.monotonic() - wall < 3 and closed == [5.0]


class AnsweredAfter:
    """A stove command its driver answers on its own, at the ``polls``-th look (as a ROS 2 command moves on
    at each poll); ``then`` runs as it does."""

    def __init__(self, polls, then):
        self.polls, self.then, self.reason = polls, then, None

    @property
    def status(self):
        self.polls -= 1
        if self.polls > 0:
            return MotionStatus.RUNNING
        if self.polls == 0:
            self.then()
        return MotionStatus.SUCCEEDED

    def cancel(self):
        self.polls = 10**9


def test_the_safe_stop_waits_for_the_burners_in_wall_time_when_the_clock_fails(ctx):
    class FailingClock(VirtualClock):  # a simulator gone away: sleeping on its clock is a fault
        def sleep_until(self, t):
            raise HardwareFault("simulated time (/clock) has not moved for 5 s")

    stove = ctx.backend.stove
    stove.set_power("front_left", "high")
    switch_off = stove.all_off
    stove.all_off = lambda: AnsweredAfter(5, then=switch_off)
    ctx.backend.clock = FailingClock()
    safe_stop(ctx.backend, ctx.journal)
    assert set(stove.power.values()) == {"off"}
    assert [(e["device"], e["done"]) for e in ctx.journal.events if e["event"] == "safe_stop"] == [
        ("stove", True), ("robot", True)]


def test_a_command_polled_in_wall_time_is_given_up_and_cancelled_after_its_seconds(ctx):
    closed, wall = [], time.monotonic()
    with pytest.raises(HardwareFault, match="the stove's all off did not end within 0.3 s"):
        settle(ctx.backend, stuck_motion(closed, ctx.backend.clock), 0.3, on_clock=False, what="the stove's all off")
    assert 0.3 <= time.monotonic() - wall < 3 and closed == [ctx.now()]  # the virtual clock never moved


def test_a_failed_run_gives_its_step_s_reason_even_when_the_safe_stop_fails_too(ctx):
    def broken():
        raise HardwareFault("stove bus timeout")

    ctx.backend.stove.all_off = broken
    outcome, reason, _ = run(Sequence("root", [StoveAction("bad", "nowhere", "high")]), ctx, "r.yaml")
    assert outcome is Outcome.FAILED and reason.startswith("this stove has no burner 'nowhere'")
    assert ctx.journal.events[-1]["reason"] == reason
    assert [e.get("reason") for e in ctx.journal.events if e["event"] == "safe_stop"] == ["stove bus timeout", None]


def test_a_motion_is_given_up_at_its_clock_deadline_on_a_clock_faster_than_wall_time(ctx):
    class FastClock:  # a simulator running 100 times real time: each reading a newly computed float
        def __init__(self):
            self.start = time.monotonic()

        def now(self):
            return (time.monotonic() - self.start) * 100.0

        def sleep_until(self, t):
            time.sleep(max(min(t - self.now(), 5.0) / 100.0, 0.0))

    ctx.backend.clock, closed, wall = FastClock(), [], time.monotonic()
    with pytest.raises(HardwareFault, match="did not end within 30 s"):
        settle(ctx.backend, stuck_motion(closed, ctx.backend.clock), 30.0)
    assert time.monotonic() - wall < 3 and 30.0 <= closed[0] < 40.0  # about 0.3 s of wall time, not 30


def test_a_command_waited_for_in_wall_time_is_polled_every_hundredth_of_a_second(ctx):
    wall = time.monotonic()
    settle(ctx.backend, AnsweredAfter(5, then=lambda: None), 5.0, on_clock=False, what="the stove's all off")
    assert time.monotonic() - wall < 0.5  # answered at the fifth poll, 0.04 s in (a poll of 0.5 s takes 2 s)


def test_an_unexpected_error_still_ends_in_a_safe_stop(ctx):
    class Buggy(State):
        def tick(self, ctx):
            raise ZeroDivisionError("division by zero")

    ctx.backend.stove.set_power("front_left", "high")
    outcome, reason, _ = run(Sequence("root", [Buggy("buggy")]), ctx, "r.yaml")
    assert outcome is Outcome.FAILED and reason == "ZeroDivisionError: division by zero"
    assert ctx.backend.stove.power["front_left"] == "off"


def test_a_device_that_fails_between_the_ticks_ends_the_run_with_its_own_words_and_a_safe_stop(ctx, monkeypatch):
    """A clock that stands still (the ROS 2 kitchen killed) raises between the steps' ticks: the reason is the
    fault's message, as a step's would be, not the name of an exception class."""
    def stalled(t):
        raise HardwareFault("simulated time (/clock) has not moved for 5 s: the simulator is not running")

    ctx.backend.stove.set_power("front_left", "high")
    monkeypatch.setattr(ctx.backend.clock, "sleep_until", stalled)
    outcome, reason, _ = run(Sequence("root", [Wait("wait", 60.0)]), ctx, "r.yaml")
    assert outcome is Outcome.FAILED
    assert reason == "simulated time (/clock) has not moved for 5 s: the simulator is not running"
    assert ctx.backend.stove.power["front_left"] == "off"


def test_journal_lines_are_on_disk_as_soon_as_they_are_emitted(ctx):
    ctx.journal.emit("action", device="stove", burner="front_left", power="high")
    with open(ctx.journal.path) as handle:
        line = json.loads(handle.readline())
    assert line == {"t": 0.0, "wall": line["wall"], "run": ctx.journal.run_id, "event": "action",
                    "device": "stove", "burner": "front_left", "power": "high"}


# ----- repeat, retry, on_failure -----

#: Scaled values rising to the exact threshold (0.75) of `exact_spec`'s 3-frame window at the 5th frame.
RISING = [0.5, 0.5, 0.5, 0.75, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]


def test_repeat_reads_one_frame_after_each_pass_and_ends_the_pass_it_fired(tmp_path):
    """The onion protocol: a stir, then one frame; the recognizer's average reaches 0.75 at its 5th frame."""
    ctx, watcher = camera_ctx(tmp_path / "f", RISING)
    calls = []
    repeat = Repeat("stir until done", Sequence("pass", [Probe("stir", 3, calls=calls)]), "water_boiling", watcher,
                    most=40, during=False)
    assert drive(repeat, ctx)[0] is Outcome.SUCCEEDED
    assert repeat.passes == 5 and calls.count(("start", "stir")) == 5
    assert len(events(ctx, "reading")) == 5 and len(events(ctx, "recognized")) == 1


@pytest.mark.parametrize("during", [dict(during=True), {}], ids=["during", "by default"])
def test_repeat_during_its_passes_reads_every_frame_and_still_finishes_the_pass(tmp_path, during):
    ctx, watcher = camera_ctx(tmp_path / "f", RISING)
    repeat = Repeat("stir until done", Sequence("pass", [Wait("stir", 3.0)]), "water_boiling", watcher, **during)
    assert drive(repeat, ctx)[0] is Outcome.SUCCEEDED
    fired = events(ctx, "recognized")[0]["t"]
    assert fired == 4.0 and ctx.now() == 6.0 and repeat.passes == 2  # fired in the 2nd pass, which ran to its end
    assert [r["frame_time"] for r in events(ctx, "reading")] == [0.0, 1.0, 2.0, 3.0, 4.0]


@pytest.mark.parametrize("policy, expected", [("abort", Outcome.ABORTED), ("continue", Outcome.SUCCEEDED)])
def test_repeat_at_its_most_passes_without_firing_applies_the_policy(tmp_path, policy, expected):
    ctx, watcher = camera_ctx(tmp_path / "f", [0.5] * 10)
    repeat = Repeat("r", Sequence("pass", [Wait("stir", 1.0)]), "water_boiling", watcher, most=3, during=False,
                    on_timeout=policy)
    assert drive(repeat, ctx)[0] is expected
    assert [(e["passes"], e["policy"]) for e in events(ctx, "timeout")] == [(3, policy)]
    assert events(ctx, "timeout")[0].get("reason") == (
        "r ran 3 passes without water_boiling firing" if policy == "abort" else None)


def test_repeat_without_a_recognizer_makes_exactly_its_passes(ctx):
    calls = []
    repeat = Repeat("three times", Sequence("pass", [Probe("stir", 1, calls=calls)]), most=3)
    assert execute(repeat, ctx, lambda: False) is Outcome.SUCCEEDED
    assert calls.count(("start", "stir")) == 3 and not [e for e in ctx.journal.events if e["event"] == "timeout"]


def test_a_repeat_of_instant_steps_lets_the_clock_run_so_its_time_limit_ends_it(ctx):
    repeat = Repeat("spin", Sequence("pass", [StoveAction("on", "front_left", "high")]), most=10_000)
    outcome = execute(TimeLimit("limited", repeat, 2.0, "abort"), ctx, lambda: False)
    assert outcome is Outcome.ABORTED and ctx.now() == 2.0 and repeat.passes == pytest.approx(2.0 / MOTION_POLL, abs=1)


def test_repeat_stops_at_a_failing_pass(ctx):
    calls = []
    repeat = Repeat("r", Sequence("pass", [Probe("ok", 1, calls=calls), Probe("bad", 1, Outcome.FAILED, calls=calls)]),
                    most=5)
    assert execute(repeat, ctx, lambda: False) is Outcome.FAILED and calls.count(("start", "ok")) == 1


class Flaky(State):
    """Fails (a `HardwareFault`, as a robot's grasp does) its first ``failures`` times, then succeeds."""

    def __init__(self, label, failures):
        super().__init__(label)
        self.failures, self.tries = failures, 0

    def tick(self, ctx):
        self.tries += 1
        if self.tries <= self.failures:
            raise HardwareFault(f"nothing grasped (try {self.tries})")
        return Outcome.SUCCEEDED


@pytest.mark.parametrize("failures, outcome", [(2, Outcome.SUCCEEDED), (3, Outcome.FAILED)])
def test_retry_starts_again_until_its_attempts_are_spent(ctx, failures, outcome):
    grasp = Flaky("grasp", failures)
    assert execute(Retry("retry", Sequence("attempt", [grasp]), 3), ctx, lambda: False) is outcome
    assert grasp.tries == min(failures + 1, 3)
    retries = [(e["attempt"], e["of"], e["after"]) for e in ctx.journal.events if e["event"] == "retry"]
    assert retries == [(2, 3, "failed"), (3, 3, "failed")][:grasp.tries - 1]


def test_retry_does_not_retry_a_stop_signal(ctx):
    calls = []
    retry = Retry("retry", Sequence("attempt", [Probe("long", 100, calls=calls)]), 3)
    ticks = iter(range(100))
    assert execute(retry, ctx, lambda: next(ticks) == 3) is Outcome.PREEMPTED
    assert calls == [("start", "long"), ("cancel", "long")]


def test_only_a_failure_or_an_abort_is_recoverable():
    assert [outcome for outcome in Outcome if outcome.recoverable is True] == [Outcome.ABORTED, Outcome.FAILED]
    assert all(outcome.recoverable is False for outcome in (Outcome.SUCCEEDED, Outcome.PREEMPTED))


@pytest.mark.parametrize("body_outcome", [Outcome.SUCCEEDED, Outcome.PREEMPTED])
def test_a_body_that_succeeds_or_is_preempted_is_neither_retried_nor_recovered(ctx, body_outcome):
    calls = []
    assert execute(Retry("retry", Probe("once", 1, body_outcome, calls=calls), 3), ctx, lambda: False) is body_outcome
    fallback = Fallback("pick", Probe("pick", 1, body_outcome, calls=calls),
                        Sequence("on failure", [Probe("move away", 1, calls=calls)]))
    assert execute(fallback, ctx, lambda: False) is body_outcome
    assert calls == [("start", "once"), ("start", "pick")]
    assert [e["event"] for e in ctx.journal.events if e["event"] in ("retry", "on_failure")] == []


@pytest.mark.parametrize("body_outcome", [Outcome.FAILED, Outcome.ABORTED])
def test_on_failure_runs_the_recovery_then_carries_on(ctx, body_outcome):
    calls = []
    fallback = Fallback("pick [on failure]", Probe("pick", 1, body_outcome, calls=calls),
                        Sequence("on failure", [Probe("move away", 1, calls=calls)]))
    root = Sequence("root", [fallback, Probe("next", 1, calls=calls)])
    assert execute(root, ctx, lambda: False) is Outcome.SUCCEEDED
    assert [label for call, label in calls if call == "start"] == ["pick", "move away", "next"]
    assert [(e["step"], e["outcome"], e["then"]) for e in ctx.journal.events if e["event"] == "on_failure"] == [
        ("pick", body_outcome.value, "continue")]


def test_on_failure_then_fail_ends_the_run_as_the_step_did_and_the_safe_stop_still_runs(ctx):
    calls = []
    fallback = Fallback("pick", Flaky("pick", 1), Sequence("on failure", [Probe("move away", 1, calls=calls)]),
                        then="fail")
    root = Sequence("root", [StoveAction("on", "front_left", "high"), fallback, Probe("never", 1, calls=calls)])
    outcome, reason, _ = run(root, ctx, "recipe.yaml")
    assert outcome is Outcome.FAILED and reason == "nothing grasped (try 1)"
    assert ("start", "move away") in calls and ("start", "never") not in calls
    assert ctx.backend.stove.power["front_left"] == "off"
    assert [e["event"] for e in ctx.journal.events][-4:] == ["safe_stop_started", "safe_stop", "safe_stop",
                                                             "run_finished"]


def test_a_recovery_that_fails_ends_the_block_and_a_stop_signal_skips_it(ctx):
    fallback = Fallback("pick", Flaky("pick", 1), Sequence("on failure", [Flaky("move away", 1)]))
    assert execute(fallback, ctx, lambda: False) is Outcome.FAILED
    calls = []
    fallback = Fallback("long", Probe("long", 100, calls=calls), Sequence("on failure", [Probe("r", 1, calls=calls)]))
    ticks = iter(range(100))
    assert execute(fallback, ctx, lambda: next(ticks) == 3) is Outcome.PREEMPTED
    assert ("start", "r") not in calls and ("cancel", "long") in calls


def test_a_cancel_during_the_recovery_reaches_the_recovery(ctx):
    calls = []
    fallback = Fallback("pick", Flaky("pick", 1), Sequence("on failure", [Probe("slow recovery", 100, calls=calls)]))
    ticks = iter(range(100))
    assert execute(fallback, ctx, lambda: next(ticks) == 3) is Outcome.PREEMPTED
    assert calls == [("start", "slow recovery"), ("cancel", "slow recovery")]


def tick_until(state, ctx, done, max_ticks=1000):
    """Tick ``state`` (sleeping to the earliest wake-up between ticks) until ``done()``; its outcome so far."""
    for _ in range(max_ticks):
        ctx.wake_times.clear()
        outcome = state.run_tick(ctx)
        if done() or outcome is not None:
            return outcome
        ctx.backend.clock.sleep_until(min(ctx.wake_times))
    raise AssertionError(f"{state.label}: not done in {max_ticks} ticks")


def test_a_sequence_shows_the_step_it_is_in():
    ctx = Context(Backend(), Journal(VirtualClock()))
    steps = [Probe("a", 1), Probe("b", 3), Probe("c", 1)]
    sequence = Sequence("s", steps)
    assert tick_until(sequence, ctx, lambda: steps[1].count == 1) is None
    assert sequence.progress(ctx) == {"step": 2, "of": 3}


def test_a_repeat_shows_its_pass_of_its_most_and_what_it_watches(tmp_path):
    ctx = Context(Backend(), Journal(VirtualClock()))
    counted = Repeat("three times", Sequence("pass", [Wait("stir", 2.0)]), most=3)
    assert tick_until(counted, ctx, lambda: counted.passes == 1 and counted.body.running) is None
    assert counted.progress(ctx) == {"step": 2, "of": 3}
    endless = Repeat("stir", Sequence("pass", [Wait("stir", 2.0)]))
    assert tick_until(endless, ctx, lambda: endless.passes == 1) is None
    assert endless.progress(ctx) == {"step": 2}
    ctx, watcher = camera_ctx(tmp_path / "f", RISING)
    watching = Repeat("stir until done", Sequence("pass", [Wait("stir", 3.0)]), "water_boiling", watcher, most=40)
    assert tick_until(watching, ctx, lambda: ctx.now() >= 1.0) is None
    assert watching.progress(ctx) == {"step": 1, "of": 40, "fraction": pytest.approx(0.5 / 0.75), "value": 0.5,
                                      "eta": watcher.eta(0.5)}


def test_a_repeat_of_more_passes_than_python_caches_small_integers_for_ends_at_its_most(ctx):
    repeat = Repeat("300 times", Sequence("pass", [Probe("stir", 1)]), most=300)
    outcome = execute(TimeLimit("limited", repeat, 1000 * MOTION_POLL, "abort"), ctx, lambda: False)
    assert outcome is Outcome.SUCCEEDED and repeat.passes == 300


def test_counts_beyond_pythons_small_integer_cache_are_compared_by_value(ctx):
    """300 steps in a sequence, 300 attempts of a retry: CPython shares the int objects up to 256 only."""
    calls = []
    assert execute(Sequence("long", [Probe(f"p{i}", 1, calls=calls) for i in range(300)]), ctx,
                   lambda: False) is Outcome.SUCCEEDED
    assert len(calls) == 300
    grasp = Flaky("grasp", 300)
    assert execute(Retry("retry", Sequence("attempt", [grasp]), 300), ctx, lambda: False) is Outcome.FAILED
    assert grasp.tries == 300


def test_on_failure_then_fail_is_read_by_value(ctx):
    """A ``then`` read from a file is equal to "fail" without being the same object as the literal."""
    then = "".join(["fa", "il"])
    fallback = Fallback("pick", Flaky("pick", 1), Sequence("on failure", [Probe("move away", 1)]), then=then)
    assert execute(fallback, ctx, lambda: False) is Outcome.FAILED


def test_a_parallel_of_300_branches_and_a_policy_read_from_a_file_are_compared_by_value(ctx):
    assert execute(Parallel("wide", [Probe(f"p{i}", 1) for i in range(300)]), ctx, lambda: False) is Outcome.SUCCEEDED
    policy = "".join(["con", "tinue"])  # equal to "continue", not the same object
    limited = TimeLimit("limited", Probe("slow", 100), 5.0, policy)
    assert execute(limited, ctx, lambda: False) is Outcome.SUCCEEDED and ctx.now() == 5.0


def test_a_time_limit_on_the_wall_clock_ends_when_the_clock_is_past_its_deadline(tmp_path):
    """A wall clock never wakes exactly at the deadline: the limit must end the step once it is past."""
    backend = Backend()
    backend.clock = WallClock()
    ctx = Context(backend, Journal(backend.clock, tmp_path / "journal.jsonl"))
    probe = Probe("slow", 100)
    assert execute(TimeLimit("limited", probe, 0.05, "abort"), ctx, lambda: False) is Outcome.ABORTED
    assert probe.count < 100
