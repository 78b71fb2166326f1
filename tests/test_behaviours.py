"""The leaf states: stove and robot actions, fixed waits, waiting on a recognizer fed by a camera, and asking
the operator.

Each state is driven tick by tick here, as the executive's loop drives it
(sleep until the earliest wake-up asked for), but with a bound on the ticks,
so a state that never finishes fails its test instead of hanging it.
"""

import math
import signal

import numpy as np
import pytest

from conftest import AT_THRESHOLD, Raise, exact_spec
from cookbot.executive.behaviours import MOTION_POLL, Confirm, RobotAction, StoveAction, Wait, WaitUntil
from cookbot.executive.composites import Parallel, Sequence, TimeLimit
from cookbot.hal.clocks import VirtualClock
from cookbot.executive.journal import Journal
from cookbot.executive.run import run
from cookbot.executive.state import Context, Outcome
from cookbot.hal import HardwareFault, MotionStatus
from cookbot.hal.motions import Finished, PlannedMotion
from cookbot.hal.replay import BURNERS, ReplayBackend, ReplayStove
from cookbot.media import open_recording, write_folder
from cookbot.perception.recognizer import Recognizer
from cookbot.perception.watcher import Watcher


class Robot:
    """A robot that remembers what it was asked to do (the replay robot forgets); each motion ends at once."""

    def __init__(self):
        self.calls = []

    def __getattr__(self, name):
        def verb(*args):
            self.calls.append((name, *args))
            return Finished()

        return verb


class Backend:
    name = "test"

    def __init__(self):
        self.clock, self.stove, self.robot, self.camera = VirtualClock(), ReplayStove(), Robot(), None


def drive(state, ctx, max_ticks=1000):
    """Tick ``state`` to its outcome, sleeping to the earliest wake-up between ticks; the clock times of the ticks."""
    times = []
    for _ in range(max_ticks):
        ctx.wake_times.clear()
        times.append(ctx.now())
        outcome = state.run_tick(ctx)
        if outcome is not None:
            return outcome, times
        assert ctx.wake_times, f"{state.label} asked for no wake-up"
        ctx.backend.clock.sleep_until(min(ctx.wake_times))
    raise AssertionError(f"{state.label} did not finish in {max_ticks} ticks")


@pytest.fixture
def ctx():
    backend = Backend()
    return Context(backend, Journal(backend.clock))


def events(ctx, name):
    return [e for e in ctx.journal.events if e["event"] == name]


def test_stove_action_sets_one_burner_and_says_so(ctx):
    assert drive(StoveAction("stove front_left high", "front_left", "high"), ctx)[0] is Outcome.SUCCEEDED
    assert ctx.backend.stove.power == {**dict.fromkeys(BURNERS, "off"), "front_left": "high"}
    assert [(e["device"], e["burner"], e["power"]) for e in events(ctx, "action")] == [("stove", "front_left", "high")]


def test_stove_action_on_all_burners(ctx):
    drive(StoveAction("all medium", "all", "medium"), ctx)
    assert set(ctx.backend.stove.power.values()) == {"medium"}
    drive(StoveAction("all off", "all", "off"), ctx)
    assert set(ctx.backend.stove.power.values()) == {"off"}


def test_stove_action_on_a_missing_burner_is_a_hardware_fault(ctx):
    outcome, _ = drive(StoveAction("bad", "nowhere", "high"), ctx)
    assert outcome is Outcome.FAILED
    assert events(ctx, "step_finished")[-1]["reason"] == (
        "this stove has no burner 'nowhere' (it has front_left, front_right, back_left, back_right)")
    assert set(ctx.backend.stove.power.values()) == {"off"}


@pytest.mark.parametrize("do, fields, call", [
    ("pick", {"object": "sieve"}, ("pick", "sieve", "right")),
    ("place", {"object": "sieve", "into": "pot"}, ("place", "sieve", "pot", "right")),
    ("pour", {"object": "cup", "into": "pan"}, ("pour", "cup", "pan", "right")),
    ("stir", {"target": "pot", "times": 3}, ("stir", "pot", 3, "right")),
    ("stir", {"target": "pot"}, ("stir", "pot", 1, "right")),
    ("move", {"pose": "home"}, ("move_to", "home", "right")),
])
def test_robot_action_calls_the_robot_with_its_fields(ctx, do, fields, call):
    unset = dict.fromkeys(("object", "into", "target", "times", "pose"))  # as the compiler passes them
    assert drive(RobotAction(f"robot {do}", do, "right", 7, **{**unset, **fields}), ctx)[0] is Outcome.SUCCEEDED
    assert ctx.backend.robot.calls == [call]
    assert events(ctx, "action") == [{**events(ctx, "action")[0], "device": "robot", "do": do, "arm": "right",
                                      **fields}]


def test_robot_action_uses_the_arm_it_names(ctx):
    drive(RobotAction("pick left", "pick", "left", object="lid"), ctx)
    assert ctx.backend.robot.calls == [("pick", "lid", "left")]


def test_wait_ends_on_the_clock_time_it_was_given(ctx):
    ctx.backend.clock.sleep_until(2.0)
    wait = Wait("wait 3s", 3.0)
    outcome, times = drive(wait, ctx)
    assert outcome is Outcome.SUCCEEDED and times == [2.0, 5.0]


def test_a_wait_of_zero_ends_at_once(ctx):
    outcome, times = drive(Wait("wait 0s", 0.0), ctx)
    assert outcome is Outcome.SUCCEEDED and times == [0.0]
    assert Wait("wait 0s", 0.0).progress(ctx) == {"fraction": 1.0, "eta": 0.0}


def test_wait_progress_is_the_share_of_its_time_gone(ctx):
    wait = Wait("wait 4s", 4.0)
    wait.run_tick(ctx)
    ctx.backend.clock.sleep_until(1.0)
    assert wait.progress(ctx) == {"fraction": 0.25, "eta": 3.0}
    ctx.backend.clock.sleep_until(9.0)
    assert wait.progress(ctx) == {"fraction": 1.0, "eta": 0.0}


class Brightness:
    """A two-dimensional encoder: every prompt's similarity to an image is its mean brightness / 200,
    so frames of brightness 100, 150 and 200 give the similarities 0.5, 0.75 and 1 exactly."""

    id = "test:brightness"

    def embed_images(self, images):
        c = np.array([image.mean() / 200.0 for image in images])
        return np.stack([c, np.sqrt(1.0 - c * c)], axis=1).astype(np.float32)

    def embed_texts(self, texts):
        return np.tile(np.array([1.0, 0.0], np.float32), (len(texts), 1))


def recording(folder, values, stamps=None):
    """A recording folder of 4x4 frames, one per second unless ``stamps`` says otherwise, showing ``values``."""
    frames = [(np.full((4, 4, 3), round(200 * v), np.uint8), float(t))
              for v, t in zip(values, range(len(values)) if stamps is None else stamps)]
    return open_recording(write_folder(frames, folder, fps=1.0 if stamps is None else None))


def camera_ctx(folder, values, stamps=None, spec_threshold=0.75):
    backend = ReplayBackend({"water_boiling": recording(folder, values, stamps)})
    watcher = Watcher(exact_spec(spec_threshold), Brightness())
    return Context(backend, Journal(backend.clock)), watcher


@pytest.mark.parametrize("spec_threshold, recipe_threshold", [(0.75, None), (0.8, 0.75)],
                         ids=["the recognizer's threshold", "the recipe's threshold"])
def test_wait_until_succeeds_when_the_average_is_exactly_the_threshold(tmp_path, spec_threshold, recipe_threshold):
    ctx, watcher = camera_ctx(tmp_path / "boil", AT_THRESHOLD, spec_threshold=spec_threshold)
    state = WaitUntil("wait_until water_boiling", "water_boiling", watcher.with_threshold(recipe_threshold))
    outcome, times = drive(state, ctx)
    assert outcome is Outcome.SUCCEEDED and times == [0.0, 1.0, 2.0, 3.0, 4.0]
    readings = events(ctx, "reading")
    assert [r["average"] for r in readings] == [0.5, 0.5, 0.5, round(7 / 12, 6), 0.75]
    assert [r["value"] for r in readings] == AT_THRESHOLD[:5]
    assert [r["frame_time"] for r in readings] == [0.0, 1.0, 2.0, 3.0, 4.0]
    assert [(e["t"], e["recognizer"], e["average"], e["threshold"]) for e in events(ctx, "recognized")] == [
        (4.0, "water_boiling", 0.75, 0.75)]


@pytest.mark.parametrize("a_min, a_max, warned", [(0.0, 1.0, []), (0.0, 0.2, [2.5]), (0.9, 1.0, [-4.0]),
                                                  (0.0, 0.25, []), (0.75, 1.0, [])],
                         ids=["as calibrated", "far above", "far below", "at the upper edge", "at the lower edge"])
def test_a_wait_whose_first_reading_is_far_outside_its_calibration_says_so_once(tmp_path, a_min, a_max, warned):
    """A view unlike the calibration's (other objects set out, the camera aimed elsewhere) reads far outside
    0 to 1 from its first frame, and such a recognizer fires at once or never: journalled, once per wait, as
    ``unlike_calibration`` (the views show it); 1 beyond either end is still the calibration's range."""
    spec = exact_spec(0.75).model_copy(update={"a_min": a_min, "a_max": a_max})
    backend = ReplayBackend({"water_boiling": recording(tmp_path / "boil", [0.5, 0.6, 0.5, 0.7])})
    ctx = Context(backend, Journal(backend.clock))
    state = WaitUntil("wait_until water_boiling", "water_boiling", Watcher(spec, Brightness()))
    try:
        drive(state, ctx)  # it fires, or the recording ends first: either way, every frame has been read
    except HardwareFault:
        pass
    assert len(events(ctx, "reading")) == 4 or events(ctx, "recognized")
    assert [(e["recognizer"], e["value"]) for e in events(ctx, "unlike_calibration")] == [
        ("water_boiling", value) for value in warned]


def test_wait_until_a_higher_threshold_waits_longer(tmp_path):
    ctx, watcher = camera_ctx(tmp_path / "boil", AT_THRESHOLD, spec_threshold=0.75)
    outcome, times = drive(WaitUntil("wait_until water_boiling", "water_boiling", watcher.with_threshold(0.9)), ctx)
    assert outcome is Outcome.SUCCEEDED and times[-1] == 5.0


def test_the_threshold_a_step_sets_is_the_one_its_eta_and_journal_use(tmp_path):
    """A recipe threshold below the recognizer's: the step fires at it, and its last reading's ETA is 0, not
    the time still left to the recognizer file's threshold."""
    ctx, watcher = camera_ctx(tmp_path / "boil", AT_THRESHOLD, spec_threshold=0.9)
    outcome, _ = drive(WaitUntil("wait_until water_boiling", "water_boiling", watcher.with_threshold(0.75)), ctx)
    assert outcome is Outcome.SUCCEEDED
    assert (events(ctx, "reading")[-1]["average"], events(ctx, "reading")[-1]["eta"]) == (0.75, 0.0)
    assert events(ctx, "recognized")[0]["threshold"] == 0.75


def test_wait_until_starts_afresh_each_time(tmp_path):
    """A watcher reused by a second wait_until forgets the first one's frames."""
    ctx, watcher = camera_ctx(tmp_path / "boil", AT_THRESHOLD)
    first = drive(WaitUntil("first", "water_boiling", watcher), ctx)[1]
    second = drive(WaitUntil("second", "water_boiling", watcher), ctx)[1]
    assert [t - first[0] for t in first] == [t - second[0] for t in second] == [0.0, 1.0, 2.0, 3.0, 4.0]


def test_wait_until_reads_every_frame_that_is_due_in_one_tick(tmp_path):
    ctx, watcher = camera_ctx(tmp_path / "boil", AT_THRESHOLD)
    state = WaitUntil("wait_until water_boiling", "water_boiling", watcher)
    state.run_tick(ctx)  # frame 0
    ctx.backend.clock.sleep_until(3.5)
    ctx.wake_times.clear()
    assert state.run_tick(ctx) is None
    assert [r["frame_time"] for r in events(ctx, "reading")] == [0.0, 1.0, 2.0, 3.0]
    assert ctx.wake_times == [4.0]  # the next frame's time, before the camera deadline


def test_wait_until_progress_is_the_average_over_the_target(tmp_path):
    ctx, watcher = camera_ctx(tmp_path / "boil", AT_THRESHOLD)
    watcher = watcher.with_threshold(0.8)
    state = WaitUntil("wait_until water_boiling", "water_boiling", watcher)
    assert state.progress(ctx) == {"fraction": 0.0}
    state.run_tick(ctx)
    assert state.progress(ctx) == {"fraction": 0.5 / 0.8, "value": 0.5, "eta": watcher.eta(0.5)}
    assert watcher.eta(0.5) == pytest.approx(math.log(4))  # logit(0.8) - logit(0.5) at 1 per second
    outcomes = []
    for t in (1.0, 2.0, 3.0, 4.0, 5.0):
        ctx.backend.clock.sleep_until(t)
        outcomes.append(state.run_tick(ctx))
    assert outcomes == [None] * 4 + [Outcome.SUCCEEDED]
    assert state.progress(ctx) == {"fraction": 1.0, "value": pytest.approx(11 / 12), "eta": 0.0}


def test_wait_until_with_no_frame_for_the_camera_timeout_is_a_fault(tmp_path):
    ctx, watcher = camera_ctx(tmp_path / "gap", [0.5, 0.5, 0.5, 1.0], stamps=[0.0, 1.0, 2.0, 30.0])
    ctx.camera_timeout = 5.0
    outcome, times = drive(WaitUntil("wait_until water_boiling", "water_boiling", watcher), ctx)
    assert outcome is Outcome.FAILED and times == [0.0, 1.0, 2.0, 7.0]
    assert events(ctx, "step_finished")[-1]["reason"] == "no camera frame for 5 s while waiting for 'water_boiling'"


def test_a_context_without_a_camera_timeout_waits_five_seconds_as_the_cli_does(tmp_path):
    ctx, watcher = camera_ctx(tmp_path / "gap", [0.5, 0.5, 0.5, 1.0], stamps=[0.0, 1.0, 2.0, 30.0])
    outcome, times = drive(WaitUntil("wait_until water_boiling", "water_boiling", watcher), ctx)
    assert outcome is Outcome.FAILED and times == [0.0, 1.0, 2.0, 7.0]


def test_wait_until_names_the_recording_it_watches(tmp_path):
    ctx, watcher = camera_ctx(tmp_path / "boil", AT_THRESHOLD)
    outcome, _ = drive(WaitUntil("wait_until egg", "egg_fried", watcher), ctx)
    assert outcome is Outcome.FAILED
    assert "no recording to replay for 'egg_fried'" in events(ctx, "step_finished")[-1]["reason"]



class Stove(ReplayStove):
    """The replay stove, remembering each command as well as the settings."""

    def __init__(self):
        super().__init__()
        self.calls = []

    def set_power(self, burner, power):
        self.calls.append(("set_power", burner, power))
        return super().set_power(burner, power)

    def all_off(self):
        self.calls.append(("all_off",))
        return super().all_off()


def parsed(text: str) -> str:
    """``text`` as a new string object, as a recipe's parsed fields are (not the interned literal)."""
    return "".join(list(text))


def test_all_burners_off_is_the_stoves_own_all_off(ctx):
    ctx.backend.stove = Stove()
    drive(StoveAction("all off", parsed("all"), parsed("off")), ctx)
    drive(StoveAction("all high", parsed("all"), parsed("high")), ctx)
    assert ctx.backend.stove.calls == [("all_off",)] + [("set_power", burner, "high") for burner in BURNERS]


def test_robot_action_fields_parsed_from_a_recipe(ctx):
    for do, fields in [("pick", {"object": "a"}), ("place", {"object": "a", "into": "b"}),
                       ("pour", {"object": "a", "into": "b"}), ("stir", {"target": "b", "times": 2}),
                       ("move", {"pose": "home"})]:
        drive(RobotAction(do, parsed(do), parsed("left"), **fields), ctx)
    assert [call[0] for call in ctx.backend.robot.calls] == ["pick", "place", "pour", "stir", "move_to"]


class LiveCamera:
    """A camera that serves each of its frames once the clock reaches it, and cannot tell
    when the next will come (``next_frame_time`` None), as a live camera cannot."""

    def __init__(self, clock, frames):
        self.clock, self.frames = clock, list(frames)

    def watch(self, target, look_at=None):
        pass

    def read(self):
        if self.frames and self.frames[0].timestamp <= self.clock.now():
            return self.frames.pop(0)
        return None

    def next_frame_time(self):
        return None


def test_wait_until_polls_a_camera_that_cannot_say_when_its_next_frame_comes(tmp_path):
    ctx, watcher = camera_ctx(tmp_path / "boil", AT_THRESHOLD)
    ctx.backend.clock.sleep_until(10.0)
    ctx.backend.camera = LiveCamera(ctx.backend.clock, [])
    state = WaitUntil("wait_until water_boiling", "water_boiling", watcher)
    assert state.run_tick(ctx) is None
    assert ctx.wake_times == [pytest.approx(10.05)]  # POLL: 50 ms later, well before the camera deadline


class FloodingCamera(LiveCamera):
    """A live topic faster than the recognizer: a frame is always waiting."""

    def read(self):
        from cookbot.hal import Frame

        return Frame(np.zeros((4, 4, 3), np.uint8), self.clock.now())


def test_a_camera_that_always_has_a_frame_cannot_hold_a_tick_forever(tmp_path):
    from cookbot.executive.behaviours import FRAMES_PER_TICK

    ctx, watcher = camera_ctx(tmp_path / "flood", [0.0])
    ctx.backend.camera = FloodingCamera(ctx.backend.clock, [])
    state = WaitUntil("wait_until water_boiling", "water_boiling", watcher)
    assert state.run_tick(ctx) is None  # returned, so the loop sees signals and time limits between ticks
    assert len(events(ctx, "reading")) == FRAMES_PER_TICK


def test_a_tick_past_the_camera_deadline_is_a_fault(tmp_path):
    ctx, watcher = camera_ctx(tmp_path / "gap", [0.5, 0.5, 1.0], stamps=[0.0, 1.0, 30.0])
    state = WaitUntil("wait_until water_boiling", "water_boiling", watcher)
    state.run_tick(ctx)
    ctx.backend.clock.sleep_until(1.0)
    assert state.run_tick(ctx) is None
    ctx.backend.clock.sleep_until(9.5)  # the deadline (1 + 5 s) went by between ticks
    assert state.run_tick(ctx) is Outcome.FAILED


def test_readings_are_journalled_to_the_microsecond_with_their_eta(tmp_path):
    values = [0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
    stamps = [0.1234567 * (1 + i) for i in range(len(values))]
    ctx, watcher = camera_ctx(tmp_path / "fine", values, stamps=stamps, spec_threshold=0.75)
    outcome, _ = drive(WaitUntil("wait_until water_boiling", "water_boiling", watcher), ctx)
    assert outcome is Outcome.SUCCEEDED
    readings, recognized = events(ctx, "reading"), events(ctx, "recognized")
    averages = [0.5, 0.55, 0.6, 0.7, 0.8]  # of the frames as stored: brightness 100, 120, 140, 160, 180
    # The replay camera serves a recording from the clock's start: frame times are offset by the first's.
    assert [r["frame_time"] for r in readings] == [round(t + (0.0 - stamps[0]), 6) for t in stamps[:5]]
    assert readings[1]["frame_time"] == 0.123457
    assert [r["average"] for r in readings] == [round(a, 6) for a in averages]
    assert [r["eta"] for r in readings] == [round(watcher.eta(a), 3) for a in averages]
    assert all(r["eta"] is not None for r in readings) and readings[0]["eta"] > 0
    assert recognized == [{**recognized[0], "recognizer": "water_boiling", "average": round(averages[-1], 6)}]


class SlowRobot:
    """A robot whose every motion is a real `PlannedMotion` of ``steps`` waits, failing at ``fail_at``;
    the test advances it, as the sim's clock or a robot's controllers would."""

    def __init__(self, steps=2, fail_at=None):
        self.steps, self.fail_at, self.motions = steps, fail_at, []

    def __getattr__(self, name):
        def verb(*args):
            def plan():
                for step in range(self.steps):
                    if step == self.fail_at:
                        raise HardwareFault(f"{name}: the gripper closed on nothing")
                    yield

            self.motions.append(PlannedMotion(plan()))
            return self.motions[-1]

        return verb


def test_a_running_motion_is_polled_until_it_ends(ctx):
    ctx.backend.robot = SlowRobot(steps=2)
    action = RobotAction("move", "move", "right", pose="home")
    assert MOTION_POLL == 0.1  # a signal or a time limit cuts a motion within 0.1 s of clock time
    assert action.run_tick(ctx) is None and ctx.wake_times == [pytest.approx(MOTION_POLL)]
    motion = ctx.backend.robot.motions[0]
    motion.advance()
    ctx.backend.clock.sleep_until(MOTION_POLL)
    ctx.wake_times.clear()
    assert action.run_tick(ctx) is None and ctx.wake_times == [pytest.approx(2 * MOTION_POLL)]
    motion.advance()
    assert motion.status is MotionStatus.SUCCEEDED and action.run_tick(ctx) is Outcome.SUCCEEDED


def test_a_failed_motion_fails_the_step_with_its_reason(ctx):
    ctx.backend.robot = SlowRobot(steps=3, fail_at=1)
    action = RobotAction("pick", "pick", "left", object="lid")
    assert action.run_tick(ctx) is None
    ctx.backend.robot.motions[0].advance()
    assert action.run_tick(ctx) is Outcome.FAILED
    assert events(ctx, "step_finished")[-1]["reason"] == "pick: the gripper closed on nothing"


def test_a_motion_cancelled_elsewhere_fails_the_step_and_says_so(ctx):
    ctx.backend.robot = SlowRobot(steps=3)
    action = RobotAction("stir", "stir", "right", target="pot")
    action.run_tick(ctx)
    ctx.backend.robot.motions[0].cancel()  # e.g. the robot's own controller gave up
    assert action.run_tick(ctx) is Outcome.FAILED
    assert events(ctx, "step_finished")[-1]["reason"] == "the robot's 'stir' ended cancelled"


def test_cancelling_the_step_cancels_its_motion(ctx):
    ctx.backend.robot = SlowRobot(steps=3)
    action = RobotAction("move", "move", "right", pose="home")
    action.run_tick(ctx)
    action.run_cancel(ctx)
    assert ctx.backend.robot.motions[0].status is MotionStatus.CANCELLED


def test_values_and_averages_are_journalled_to_six_places_and_progress_never_goes_below_zero(tmp_path):
    """With a_min 0.25 and a_max 1 the scaled values are thirds: none is exact in six places."""
    ctx, watcher = camera_ctx(tmp_path / "thirds", [0.0, 0.5, 1.0, 1.0, 1.0])
    spec = watcher.recognizer.spec.model_copy(update={"a_min": 0.25})
    watcher.recognizer = Recognizer(spec, watcher.recognizer.prompt_embeddings, 0.75)
    state = WaitUntil("wait_until water_boiling", "water_boiling", watcher)
    state.run_tick(ctx)
    assert state.progress(ctx)["fraction"] == 0.0  # the first value, -1/3, is below a_min
    outcome, _ = drive(state, ctx)
    values = [-1 / 3, 1 / 3, 1.0, 1.0]
    averages = [-1 / 3, 0.0, 1 / 3, 7 / 9]
    readings = events(ctx, "reading")
    assert outcome is Outcome.SUCCEEDED
    assert [r["value"] for r in readings] == [round(v, 6) for v in values]
    assert [r["average"] for r in readings] == [round(a, 6) for a in averages]
    assert events(ctx, "recognized")[0]["average"] == round(7 / 9, 6)


def test_a_burner_is_set_alone_whatever_its_name(ctx):
    ctx.backend.stove = ReplayStove(burners=("aft", "bow"))  # "aft" sorts before "all"
    drive(StoveAction("stove aft high", parsed("aft"), parsed("high")), ctx)
    assert ctx.backend.stove.power == {"aft": "high", "bow": "off"}


def test_a_wait_ticked_after_its_time_has_passed_ends(ctx):
    wait = Wait("wait 3s", 3.0)
    assert wait.run_tick(ctx) is None
    ctx.backend.clock.sleep_until(4.5)  # ticked late: another step held the loop
    assert wait.run_tick(ctx) is Outcome.SUCCEEDED


class Says:
    """An operator who gives ``answer`` to every question at once, and remembers what was asked."""

    name = "test"

    def __init__(self, answer):
        self.answer, self.asked = answer, []

    def ask(self, message):
        from cookbot.hal.operators import Answered

        self.asked.append(message)
        return Answered(self.answer)


def test_confirm_asks_the_operator_and_journals_the_answer(ctx):
    ctx.operator = Says(True)
    assert drive(Confirm("confirm egg", "Put the egg in the pan"), ctx)[0] is Outcome.SUCCEEDED
    assert ctx.operator.asked == ["Put the egg in the pan"]
    assert [e["message"] for e in events(ctx, "operator_asked")] == ["Put the egg in the pan"]
    assert [(e["answer"], e["by"]) for e in events(ctx, "operator_answered")] == [("yes", "test")]


class AnswersYesAfter:
    """An operator who says yes ``seconds`` of clock time after each question (itself the pending answer)."""

    name = "slow"

    def __init__(self, clock, seconds):
        self.clock, self.seconds, self.at = clock, seconds, None

    def ask(self, message):
        self.at = self.clock.now() + self.seconds
        return self

    @property
    def answer(self):
        return True if self.clock.now() >= self.at else None


def test_confirm_notices_a_late_answer_within_a_tenth_of_a_second_and_journals_how_long_it_took(ctx):
    ctx.backend.clock.sleep_until(7.0)
    ctx.operator = AnswersYesAfter(ctx.backend.clock, 2.5)
    outcome, times = drive(Confirm("confirm egg", "Put the egg in the pan"), ctx)
    assert outcome is Outcome.SUCCEEDED and 9.5 <= times[-1] < 9.6
    assert [e["after"] for e in events(ctx, "operator_answered")] == [pytest.approx(times[-1] - 7.0, abs=1e-3)]


def test_confirm_answered_no_fails_the_step_and_with_no_operator_it_cannot_run(ctx):
    ctx.operator = Says(False)
    state = Confirm("confirm egg", "Put the egg in the pan")
    assert drive(state, ctx)[0] is Outcome.FAILED
    assert events(ctx, "step_finished")[-1]["reason"] == "the operator answered no to 'Put the egg in the pan'"
    ctx.operator = None
    assert drive(state, ctx)[0] is Outcome.FAILED
    assert events(ctx, "step_finished")[-1]["reason"] == "no operator to ask 'Put the egg in the pan'"


@pytest.mark.parametrize("policy, expected", [("abort", Outcome.ABORTED), ("continue", Outcome.SUCCEEDED)])
def test_a_confirm_no_one_answers_times_out_and_is_withdrawn(ctx, policy, expected):
    import os

    from cookbot.hal.operators import TerminalOperator

    read, write = os.pipe()
    try:
        ctx.operator = TerminalOperator(os.fdopen(read, closefd=False), prompt=open(os.devnull, "w"))
        confirm = Confirm("confirm egg", "Put the egg in the pan")
        outcome, times = drive(TimeLimit("limited", confirm, 2.0, policy), ctx)
        assert outcome is expected and times[-1] == 2.0
        os.write(write, b"\n")  # an answer after the time limit is nobody's
        assert confirm.request.answer is None and not events(ctx, "operator_answered")
    finally:
        os.close(read)
        os.close(write)


class SlowStove(ReplayStove):
    """A stove whose driver answers a command only after ``polls`` polls (a ROS 2 driver not yet
    discovered): each command is a real `PlannedMotion` that sets the burner as its plan ends, so one
    cancelled before then never reaches the burner; ``fail`` fails each with that reason instead."""

    def __init__(self, polls=2, fail=None):
        super().__init__()
        self.polls, self.fail, self.commands = polls, fail, []

    def _command(self, apply):
        def plan():
            for _ in range(self.polls):
                yield
            if self.fail:
                raise HardwareFault(self.fail)
            apply()

        self.commands.append(PlannedMotion(plan()))
        return self.commands[-1]

    def set_power(self, burner, power):
        return self._command(lambda: super(SlowStove, self).set_power(burner, power))

    def all_off(self):
        return self._command(lambda: super(SlowStove, self).all_off())


def test_a_stove_command_is_polled_until_its_driver_answers(ctx):
    ctx.backend.stove = SlowStove(polls=2)
    action = StoveAction("stove front_left high", "front_left", "high")
    assert action.run_tick(ctx) is None and ctx.wake_times == [pytest.approx(MOTION_POLL)]
    command = ctx.backend.stove.commands[0]
    command.advance()
    assert action.run_tick(ctx) is None and ctx.backend.stove.power["front_left"] == "off"  # not there yet
    command.advance()
    assert action.run_tick(ctx) is Outcome.SUCCEEDED and ctx.backend.stove.power["front_left"] == "high"


def test_a_stove_step_cancelled_before_its_driver_answers_never_sets_the_burner(ctx):
    ctx.backend.stove = SlowStove(polls=2)
    action = StoveAction("stove front_left high", "front_left", "high")
    action.run_tick(ctx)
    action.run_cancel(ctx)  # a stop signal: the executive cancels every running step
    command = ctx.backend.stove.commands[0]
    command.advance()
    command.advance()
    assert command.status is MotionStatus.CANCELLED and set(ctx.backend.stove.power.values()) == {"off"}
    assert events(ctx, "step_cancelled")[-1]["step"] == "stove front_left high"


def test_every_burner_is_commanded_at_once_and_the_step_ends_when_all_have_answered(ctx):
    ctx.backend.stove = SlowStove(polls=1)
    action = StoveAction("all low", "all", "low")
    assert action.run_tick(ctx) is None and len(ctx.backend.stove.commands) == len(BURNERS)
    for command in ctx.backend.stove.commands[:-1]:
        command.advance()
    assert action.run_tick(ctx) is None  # one burner has not answered yet
    ctx.backend.stove.commands[-1].advance()
    assert action.run_tick(ctx) is Outcome.SUCCEEDED and set(ctx.backend.stove.power.values()) == {"low"}


@pytest.mark.parametrize("burner, power", [("front_right", "medium"), ("all", "off")])
def test_a_stove_command_that_fails_fails_the_step_with_its_reason(ctx, burner, power):
    ctx.backend.stove = SlowStove(polls=1, fail="no stove driver listens on /stove/x")
    action = StoveAction("stove", burner, power)
    action.run_tick(ctx)
    ctx.backend.stove.commands[0].advance()
    assert action.run_tick(ctx) is Outcome.FAILED
    assert events(ctx, "step_finished")[-1]["reason"] == "no stove driver listens on /stove/x"


def test_a_stove_command_cancelled_elsewhere_fails_the_step_and_says_which(ctx):
    ctx.backend.stove = SlowStove(polls=1)
    action = StoveAction("stove back_left low", "back_left", "low")
    action.run_tick(ctx)
    ctx.backend.stove.commands[0].cancel()
    assert action.run_tick(ctx) is Outcome.FAILED
    assert events(ctx, "step_finished")[-1]["reason"] == "the stove's 'back_left low' ended cancelled"


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_while_a_burner_waits_for_its_driver_stops_the_run_within_a_tick_and_the_burner_stays_off(
        ctx, signum):
    class DriverNotYetListening(SlowStove):
        all_off = ReplayStove.all_off  # the safe stop's off is heard at once

    ctx.backend.stove = DriverNotYetListening(polls=10**9)
    sender = Raise("signal", signum)
    root = Parallel("p", [StoveAction("stove front_left high", "front_left", "high"),
                          Sequence("later", [Wait("wait", 1.0), sender])])
    ending = run(root, ctx, "r.yaml")
    assert (ending.outcome, ending.signum) == (Outcome.PREEMPTED, signum)
    assert ctx.backend.stove.commands[0].status is MotionStatus.CANCELLED
    stop = next(e for e in ctx.journal.events if e["event"] == "safe_stop_started")
    assert sender.at == 1.0 and stop["t"] == pytest.approx(sender.at + MOTION_POLL)  # the next poll
    assert set(ctx.backend.stove.power.values()) == {"off"}


class OneBurnerFails(ReplayStove):
    """Every burner's command waits for its driver (a `PlannedMotion` that needs many polls); ``failing``'s
    driver refuses the command at the first poll."""

    def __init__(self, failing):
        super().__init__()
        self.failing, self.commands = failing, {}

    def set_power(self, burner, power):
        def plan():
            yield
            if burner == self.failing:
                raise HardwareFault(f"stove refused {burner} {power}")
            for _ in range(100):
                yield
            ReplayStove.set_power(self, burner, power)

        self.commands[burner] = PlannedMotion(plan())
        return self.commands[burner]


def test_a_stove_step_that_fails_leaves_none_of_its_commands_running(ctx):
    """`stove: all, power: high` where one burner's driver refuses: the step fails and cancels the other
    burners' commands (no later cancel would reach a step that has ended, and a handle polled later would
    still switch its burner on)."""
    backend = ctx.backend
    backend.stove = OneBurnerFails(failing="front_right")
    action = StoveAction("all high", "all", "high")
    assert action.run_tick(ctx) is None
    for command in backend.stove.commands.values():
        command.advance()
    assert action.run_tick(ctx) is Outcome.FAILED
    action.run_cancel(ctx)  # the recipe's stop: nothing reaches a step that is not running
    left = {burner: command.status for burner, command in backend.stove.commands.items()
            if command.status is MotionStatus.RUNNING}
    assert left == {}
