"""Robot motions as handles (started, polled, cancelled) in the executive, on the PyBullet kitchen.

Each test drives real states on the real sim backend and reads the
journal: a motion never holds the tick loop, so a parallel branch, a time
limit, a signal and a camera all go on while an arm moves.
"""

import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

from conftest import Raise
from cookbot.executive.behaviours import RobotAction, StoveAction, Wait, WaitUntil
from cookbot.executive.composites import Parallel, Sequence, TimeLimit
from cookbot.executive.journal import Journal
from cookbot.executive.run import execute, run
from cookbot.executive.state import Context, Outcome
from cookbot.hal import MotionStatus
from cookbot.hal.motions import Finished, PlannedMotion, together

READY_SECONDS = 2.0  # tuck to ready: the largest joint turns 1.56 rad at 0.8 rad/s, in 0.1 s steps


def test_a_plan_fails_with_its_fault_and_cancelling_closes_it():
    from cookbot.hal import HardwareFault

    closed = []

    def plan(fail_at):
        try:
            for step in range(3):
                if step == fail_at:
                    raise HardwareFault(f"fault at {step}")
                yield
        finally:
            closed.append(fail_at)

    refused = PlannedMotion(plan(0))
    assert (refused.status, refused.reason) == (MotionStatus.FAILED, "fault at 0")
    failing = PlannedMotion(plan(2))
    failing.advance(0.1)
    assert failing.status is MotionStatus.RUNNING
    failing.advance(0.1)
    assert (failing.status, failing.reason) == (MotionStatus.FAILED, "fault at 2")
    cancelled = PlannedMotion(together(plan(None), plan(None)))
    cancelled.cancel()
    cancelled.cancel()
    assert cancelled.status is MotionStatus.CANCELLED and closed == [0, 2, None, None]
    assert Finished().status is MotionStatus.SUCCEEDED and Finished("no").status is MotionStatus.FAILED


@pytest.fixture
def sim(tmp_path):
    pytest.importorskip("pybullet")
    from cookbot.hal.sim.backend import SimBackend

    backend = SimBackend(seed=0)
    yield Context(backend, Journal(backend.clock, tmp_path / "journal.jsonl"))
    backend.kitchen.close()


def step_times(ctx, event, step):
    return [e["t"] for e in ctx.journal.events if e["event"] == event and e.get("step") == step]


def move(label, arm="right", pose="ready"):
    return RobotAction(label, "move", arm, pose=pose)


class Sampler(Wait):
    """A wait that records both arms' joints at every tick."""

    def __init__(self, label, seconds):
        super().__init__(label, seconds)
        self.samples = []

    def tick(self, ctx):
        kitchen = ctx.backend.kitchen
        self.samples.append((ctx.now(), np.array(kitchen.arm("r")), np.array(kitchen.arm("l"))))
        return super().tick(ctx)


def test_a_motion_and_a_wait_in_parallel_start_together_and_end_with_the_motion(sim):
    root = Parallel("p", [Sequence("arm", [move("move")]), Sequence("other", [Wait("wait", 0.5)])])
    assert execute(root, sim, lambda: False) is Outcome.SUCCEEDED
    assert step_times(sim, "step_started", "move") == step_times(sim, "step_started", "wait") == [0.0]
    assert step_times(sim, "step_finished", "wait") == [0.5]
    ended = step_times(sim, "step_finished", "p")
    assert ended == step_times(sim, "step_finished", "move") and ended[0] == pytest.approx(READY_SECONDS, abs=0.11)


def test_two_arms_in_two_branches_move_at_the_same_time(sim):
    from cookbot.hal.sim.backend import POSES
    from cookbot.hal.sim.world import mirrored

    sampler = Sampler("sample", 2.5)
    root = Parallel("p", [move("right"), move("left", "left"), sampler])
    assert execute(root, sim, lambda: False) is Outcome.SUCCEEDED
    for arm in ("right", "left"):
        assert step_times(sim, "step_finished", arm)[0] == pytest.approx(READY_SECONDS, abs=0.11)
    t0, right0, left0 = sampler.samples[0]
    mid = [(r, l) for t, r, l in sampler.samples if 0.8 <= t <= 1.2]
    assert mid and all(not np.allclose(r, right0) and not np.allclose(l, left0) for r, l in mid)
    assert all(not np.allclose(r, POSES["ready"], atol=0.05) for r, _ in mid)
    assert np.allclose(sim.backend.kitchen.arm("r"), POSES["ready"])
    assert np.allclose(sim.backend.kitchen.arm("l"), mirrored(POSES["ready"]))


def test_a_time_limit_cuts_a_motion_at_its_deadline(sim):
    stir = RobotAction("stir", "stir", "right", target="pan", times=1000)
    root = Sequence("root", [TimeLimit("limited", stir, 1.0, "continue")])
    assert execute(root, sim, lambda: False) is Outcome.SUCCEEDED
    assert step_times(sim, "step_cancelled", "stir") == [pytest.approx(1.0, abs=1e-6)]
    assert stir.commands[0].status is MotionStatus.CANCELLED
    held = np.array(sim.backend.kitchen.arm("r"))
    sim.backend.clock.sleep_until(2.0)
    assert np.allclose(sim.backend.kitchen.arm("r"), held)  # cut, not running on behind the executive's back


class Frames:
    """A stand-in watcher: records each frame's time and never fires (the model is not the point here)."""

    threshold, look_at = 0.8, "pot"

    def __init__(self):
        self.times = []

    def with_threshold(self, threshold):
        return self

    def reset(self):
        self.times = []

    def update(self, frame):
        self.times.append(frame.timestamp)
        return type("Reading", (), {"value": 0.0, "average": 0.0, "done": False})()

    def eta(self, average):
        return None


def test_a_wait_until_beside_a_motion_gets_every_frame_the_camera_gives(sim):
    watcher = Frames()
    watching = TimeLimit("limited", WaitUntil("watch", "water_boiling", watcher, "pot"), 2.5, "continue")
    root = Parallel("p", [move("move"), watching])
    assert execute(root, sim, lambda: False) is Outcome.SUCCEEDED
    moved = step_times(sim, "step_finished", "move")[0]
    assert watcher.times == pytest.approx(np.arange(26) * 0.1)  # 10 frames per simulated second, from t = 0
    assert sum(t < moved for t in watcher.times) >= 19


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_during_a_motion_cancels_it_and_the_safe_stop_starts_within_a_tick(sim, signum):
    from cookbot.hal.sim.backend import POSES

    stir = RobotAction("stir", "stir", "right", target="pan", times=1000)
    sender = Raise("signal", signum)
    root = Sequence("root", [StoveAction("on", "front_right", "high"),
                             Parallel("p", [stir, Sequence("later", [Wait("wait", 1.0), sender])])])
    ending = run(root, sim, "r.yaml")
    assert (ending.outcome, ending.reason, ending.signum) == (Outcome.PREEMPTED, f"stopped by {signum.name}", signum)
    assert stir.commands[0].status is MotionStatus.CANCELLED
    cancelled = step_times(sim, "step_cancelled", "stir")
    stop = next(e for e in sim.journal.events if e["event"] == "safe_stop_started")
    assert sender.at == pytest.approx(1.0) and 0 <= cancelled[0] - sender.at <= 0.2
    assert 0 <= stop["t"] - sender.at <= 0.2
    stops = [(e["device"], e["done"]) for e in sim.journal.events if e["event"] == "safe_stop"]
    assert stops == [("stove", True), ("robot", True)]
    assert set(sim.backend.kitchen.power.values()) == {"off"} and np.allclose(sim.backend.kitchen.arm("r"),
                                                                            POSES["safe"])


def test_ctrl_c_stops_a_thousand_strokes_at_once(tmp_path):
    """F-2 of the hostile-input review: ``stir times: 1000`` used to hold Ctrl-C for minutes."""
    pytest.importorskip("pybullet")
    recipe = tmp_path / "stir.yaml"
    recipe.write_text(yaml.safe_dump({"name": "stir", "steps": [{"robot": {"do": "stir", "target": "pan",
                                                                             "times": 1000}}]}))
    log = tmp_path / "stir.jsonl"
    process = subprocess.Popen([sys.executable, "-m", "cookbot.cli", "run", str(recipe), "--backend", "sim",
                                "--log", str(log)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 90
        while not (log.exists() and '"event": "action"' in log.read_text()):
            assert time.monotonic() < deadline and process.poll() is None, "the stir never started"
            time.sleep(0.05)
        time.sleep(1.0)
        process.send_signal(signal.SIGINT)
        sent = time.monotonic()
        out, err = process.communicate(timeout=30)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    assert time.monotonic() - sent < 3.0 and process.returncode == 130, err
    events = [json.loads(line) for line in log.read_text().splitlines()]
    names = [e["event"] for e in events]
    assert [e["step"] for e in events if e["event"] == "step_cancelled"] == ["1. robot stir pan x1000", "stir"]
    assert names.index("safe_stop_started") > max(i for i, name in enumerate(names) if name == "step_cancelled")
    assert [(e["device"], e["done"]) for e in events if e["event"] == "safe_stop"] == [("stove", True),
                                                                                       ("robot", True)]
    assert events[-1]["outcome"] == "preempted"
