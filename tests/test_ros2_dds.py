"""The ros2 backend against the kitchen served over real DDS (`cookbot sim serve`), each in its own process.

Traffic stays on this machine (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``)
in a domain of this test run's own; every wait is bounded and every process
started is stopped. Needs the ``ros2`` extra and ``cookbot ros2 setup``.
"""

import json
import os
import random
import re
import signal
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import pytest

for module in ("rclpy", "control_msgs.action", "moveit_msgs.srv", "pybullet"):
    pytest.importorskip(module, reason="needs pip install -e '.[ros2,sim]' and 'cookbot ros2 setup'")

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "sim" / "ros2_robot.yaml"
COOKBOT = [sys.executable, "-m", "cookbot.cli"]
ENV = {**os.environ, "ROS_DOMAIN_ID": str(random.randrange(1, 101)), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
       "RCUTILS_LOGGING_BUFFERED_STREAM": "0"}


@contextmanager
def kitchen(tmp_path: Path, *options: str):
    """`cookbot sim serve` in the background; its log (stderr and stdout) read back on demand."""
    log = tmp_path / "kitchen.log"
    with open(log, "w") as out:
        server = subprocess.Popen([*COOKBOT, "sim", "serve", *options], stdout=out, stderr=subprocess.STDOUT,
                                  env=ENV)
    try:
        wait_for(lambda: "Ctrl-C stops it" in log.read_text(), 60, "the kitchen to start")
        yield server, log
    finally:
        if server.poll() is None:
            server.send_signal(signal.SIGINT)
            try:
                stopped = server.wait(15)
            except subprocess.TimeoutExpired:
                server.kill()
                server.wait()
                raise AssertionError("the kitchen did not stop within 15 s of SIGINT") from None
            assert stopped == 130, f"the kitchen exited {stopped} on SIGINT"


def wait_for(condition, seconds: float, what: str) -> None:
    deadline = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.05)


def run_recipe(tmp_path: Path, recipe: Path, *options: str, timeout: float = 120):
    log = tmp_path / "run.jsonl"
    done = subprocess.run([*COOKBOT, "run", str(recipe), "--backend", "ros2", "--config", str(CONFIG), "--log",
                           str(log), *options], capture_output=True, text=True, timeout=timeout, env=ENV)
    return done, [json.loads(line) for line in log.read_text().splitlines()]


def start_recipe(tmp_path: Path, recipe: Path, config: Path = CONFIG):
    log = tmp_path / "run.jsonl"
    process = subprocess.Popen([*COOKBOT, "run", str(recipe), "--backend", "ros2", "--config", str(config),
                                "--log", str(log)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               env=ENV)
    return process, log


def journal(log: Path) -> list[dict]:
    return [json.loads(line) for line in log.read_text().splitlines()] if log.exists() else []


def recipe_file(tmp_path: Path, *steps: str) -> Path:
    path = tmp_path / "recipe.yaml"
    path.write_text("name: test\nsteps:\n" + "".join(f"  - {s}\n" for s in steps))
    return path


def safe_stop_done(events: list[dict]) -> bool:
    stops = {e["device"]: e["done"] for e in events if e["event"] == "safe_stop"}
    return stops.get("stove") is True


def test_the_main_job_over_ros2_fires_when_the_sim_says_so(tmp_path):
    with kitchen(tmp_path, "--rate", "5") as (_, log):
        done, events = run_recipe(tmp_path, ROOT / "recipes" / "broccoli.yaml", timeout=900)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert events[-1]["event"] == "run_finished" and events[-1]["outcome"] == "succeeded"
    fired = {e["recognizer"]: e["t"] for e in events if e["event"] == "recognized"}
    truth = [e for e in events if e["event"] == "sim_truth"][-1]
    # Never early; over DDS which frames arrive varies run to run, and the water's lag spans 1.3-6.8 s over the
    # sim's seeds (docs/experiments.md): 5 s failed once at 5.2 s in a CI run, so the bound is the measured spread.
    assert 0 <= fired["water_boiling"] - truth["boiling_since"] <= 7.0
    assert abs(fired["butter_melted"] - truth["butter_melted_at"]) <= 5.0
    assert truth["burners"]["front_left"] == "off"
    assert "stove: front_left high" in log.read_text()  # the driver was commanded over DDS


def test_a_rejected_goal_fails_the_run_with_the_safe_stop(tmp_path):
    recipe = recipe_file(tmp_path, "stove: {burner: front_left, power: high}", "robot: {do: move, pose: ready}")
    with kitchen(tmp_path, "--fault", "reject-arm-goals") as (_, log):
        done, events = run_recipe(tmp_path, recipe)
        wait_for(lambda: "stove: front_left off" in log.read_text(), 10, "the burner to go off")
    assert done.returncode == 1 and events[-1]["outcome"] == "failed"
    assert "rejected the goal" in events[-1]["reason"] and safe_stop_done(events)
    assert "goal rejected: the controller is told to reject arm goals" in log.read_text()


def test_a_goal_aborted_mid_motion_fails_the_run_with_the_safe_stop(tmp_path):
    recipe = recipe_file(tmp_path, "stove: {burner: front_left, power: high}", "robot: {do: move, pose: ready}")
    with kitchen(tmp_path, "--fault", "abort-arm-goals-after=0.5") as (_, log):
        done, events = run_recipe(tmp_path, recipe)
        wait_for(lambda: "stove: front_left off" in log.read_text(), 10, "the burner to go off")
    assert done.returncode == 1 and "aborted the motion" in events[-1]["reason"] and safe_stop_done(events)
    assert re.search(r"goal abort: aborted 0\.\d s into the motion", log.read_text())


def test_a_silent_camera_fails_the_wait_with_the_safe_stop(tmp_path):
    recipe = tmp_path / "silent.yaml"
    recipe.write_text("name: silent\nencoder: openclip:cookbot-sim\n"
                      f"recognizers: {{water_boiling: {ROOT / 'weights' / 'water_boiling.yaml'}}}\n"
                      "steps:\n  - stove: {burner: front_left, power: high}\n"
                      "  - wait_until: {recognizer: water_boiling, timeout: 20min}\n")
    with kitchen(tmp_path, "--fault", "camera-silent-after=1") as (_, log):
        done, events = run_recipe(tmp_path, recipe, "--camera-timeout", "2")
        wait_for(lambda: "stove: front_left off" in log.read_text(), 10, "the burner to go off")
    assert done.returncode == 1 and events[-1]["outcome"] == "failed" and safe_stop_done(events)
    assert "camera" in events[-1]["reason"]


def test_ctrl_c_during_a_motion_cancels_its_goal_and_runs_the_safe_stop(tmp_path):
    recipe = recipe_file(tmp_path, "stove: {burner: front_left, power: high}", "robot: {do: move, pose: ready}")
    with kitchen(tmp_path) as (_, log):
        process, journal_path = start_recipe(tmp_path, recipe)
        try:
            wait_for(lambda: any(e["event"] == "step_started" and "robot" in e.get("step", "")
                                 for e in journal(journal_path)), 60, "the arm motion to start")
            time.sleep(0.5)
            process.send_signal(signal.SIGINT)
            process.wait(60)
        finally:
            if process.poll() is None:
                process.kill()
        wait_for(lambda: "follow_joint_trajectory: cancel requested" in log.read_text(), 10,
                 "the server to see the cancel")
        wait_for(lambda: "stove: front_left off" in log.read_text(), 10, "the burner to go off")
    events = journal(journal_path)
    assert process.returncode == 130 and events[-1]["reason"] == "stopped by SIGINT" and safe_stop_done(events)


def test_ctrl_c_while_a_burner_waits_for_its_driver_stops_at_once_and_never_switches_it_on(tmp_path):
    """No driver listens yet when the burner is commanded on; Ctrl-C comes, and only then does a driver
    appear. The command was cancelled at the signal, so the driver hears the safe stop's off and nothing
    else (a blocking command would have gone on waiting, sent ``high`` once the driver came, and only
    then seen the signal)."""
    import rclpy
    from std_msgs.msg import Empty, String

    from cookbot.hal.ros2.spinner import Spinner

    config = tmp_path / "robot.yaml"
    config.write_text("cookbot_robot: 1\nstove: {front_left: {interface: topic, name: /late/front_left}}\n"
                      "heartbeat: {topic: /late/heartbeat}\nserver_timeout: 30\n")
    process, journal_path = start_recipe(tmp_path, recipe_file(tmp_path, "stove: {burner: front_left, power: high}"),
                                         config)
    heard: list[str] = []
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=int(ENV["ROS_DOMAIN_ID"]))
    try:
        wait_for(lambda: any(e["event"] == "step_started" and e["kind"] == "stove" for e in journal(journal_path)),
                 60, "the stove step to start")
        time.sleep(1.0)
        process.send_signal(signal.SIGINT)
        signalled = time.monotonic()
        time.sleep(0.5)
        node = rclpy.create_node("late_stove_driver", context=context)
        node.create_subscription(String, "/late/front_left", lambda m: heard.append(m.data), 10)
        node.create_subscription(Empty, "/late/heartbeat", lambda m: None, 10)
        spinner = Spinner(node)
        try:
            process.wait(40)
            wait_for(lambda: heard, 5, "the safe stop's off")
            time.sleep(0.5)  # anything sent after it would have arrived by now
        finally:
            spinner.stop()
    finally:
        if process.poll() is None:
            process.kill()
        rclpy.shutdown(context=context)
    events = journal(journal_path)
    assert process.returncode == 130 and events[-1]["reason"] == "stopped by SIGINT" and safe_stop_done(events)
    assert heard == ["off"]
    stop = next(e for e in events if e["event"] == "safe_stop_started")
    started = next(e for e in events if e["event"] == "step_started" and e["kind"] == "stove")
    assert stop["t"] - started["t"] < 1.0 + 1.0  # the step ended at the signal, not when the driver came
    assert time.monotonic() - signalled < 30


@contextmanager
def service_stove(refuse: str | None = None, answer_after: float = 0.0):
    """A stove driver of the other interface, one `std_srvs/SetBool` per burner (on for any power but off), in
    this process; it refuses every command with ``refuse`` where given, and takes ``answer_after`` seconds
    over each answer. Yields the requests' ``data``."""
    import rclpy
    from std_msgs.msg import Empty
    from std_srvs.srv import SetBool

    from cookbot.hal.ros2.spinner import Spinner

    asked: list[bool] = []

    def answer(request, response):
        asked.append(request.data)
        time.sleep(answer_after)
        response.success, response.message = refuse is None, refuse or "done"
        return response

    context = rclpy.Context()
    rclpy.init(context=context, domain_id=int(ENV["ROS_DOMAIN_ID"]))
    node = rclpy.create_node("service_stove_driver", context=context)
    node.create_service(SetBool, "/svc/front_left", answer)
    node.create_subscription(Empty, "/svc/heartbeat", lambda m: None, 10)
    spinner = Spinner(node)
    try:
        yield asked
    finally:
        spinner.stop()
        rclpy.shutdown(context=context)


def run_on_service_stove(tmp_path: Path, *steps: str, refuse: str | None = None, answer_after: float = 0.0):
    """A recipe of ``steps`` run to its end against `service_stove`: the process, its journal and what the
    driver was asked."""
    config = tmp_path / "robot.yaml"
    config.write_text("cookbot_robot: 1\nstove: {front_left: {interface: service, name: /svc/front_left}}\n"
                      "heartbeat: {topic: /svc/heartbeat}\nserver_timeout: 20\n")
    with service_stove(refuse, answer_after) as asked:
        process, journal_path = start_recipe(tmp_path, recipe_file(tmp_path, *steps), config)
        try:
            process.wait(60)
        finally:
            if process.poll() is None:
                process.kill()
    return process, journal(journal_path), asked


def test_a_service_stove_is_switched_on_and_off_through_its_service(tmp_path):
    process, events, asked = run_on_service_stove(tmp_path, "stove: {burner: front_left, power: medium}",
                                                  "stove: {burner: front_left, power: 'off'}")
    assert process.returncode == 0 and events[-1]["outcome"] == "succeeded", process.stderr.read()[-2000:]
    assert asked == [True, False]


def test_a_service_stove_that_refuses_fails_the_run_with_its_message_and_is_still_told_off(tmp_path):
    process, events, asked = run_on_service_stove(tmp_path, "stove: {burner: front_left, power: high}",
                                                  "wait: 10min", refuse="the lid sensor is open")
    assert process.returncode == 1 and events[-1]["reason"] == "stove refused front_left high: the lid sensor is open"
    stops = {e["device"]: (e["done"], e.get("reason")) for e in events if e["event"] == "safe_stop"}
    assert stops["stove"] == (False, "stove refused front_left off: the lid sensor is open")
    assert asked == [True, False]  # the safe stop asked for off even so


def test_a_service_stove_s_on_cut_short_by_a_time_limit_that_continues_is_followed_by_off(tmp_path):
    """The driver takes 3 s over each answer; the step's time limit (1 s) cancels the on while its call is in
    flight (the first step's off has found the service, however slow discovery is). The call cannot be taken
    back, so off follows it once answered, though the run has ended by then (the node waits for it)."""
    process, events, asked = run_on_service_stove(
        tmp_path, "stove: {burner: front_left, power: 'off'}",
        "repeat: {steps: [{stove: {burner: front_left, power: high}}], max: 1, timeout: 1s, on_timeout: continue}",
        "wait: 1s", answer_after=3.0)
    assert process.returncode == 0 and events[-1]["outcome"] == "succeeded", process.stderr.read()[-2000:]
    assert any(e["event"] == "timeout" for e in events)
    assert asked == [False, True, False]


def test_a_killed_executive_leaves_the_burner_on_for_at_most_dead_man_seconds(tmp_path):
    recipe = recipe_file(tmp_path, "stove: {burner: front_left, power: high}", "wait: 10min")
    with kitchen(tmp_path, "--dead-man", "2") as (_, log):
        process, journal_path = start_recipe(tmp_path, recipe)
        try:
            wait_for(lambda: "stove: front_left high" in log.read_text(), 60, "the burner to go on")
            time.sleep(1.0)
            killed = time.time()
            process.kill()
            process.wait(10)
        finally:
            if process.poll() is None:
                process.kill()
        wait_for(lambda: "no heartbeat for 2 s" in log.read_text(), 10, "the dead man's switch")
    line = next(x for x in log.read_text().splitlines() if "no heartbeat for 2 s" in x)
    switched_off = float(re.search(r"\[(\d+\.\d+)\]", line).group(1))
    assert 1.4 <= switched_off - killed <= 2.3  # the last beat came up to one period (0.5 s) before the kill


def test_the_kitchen_s_driver_grants_a_first_on_after_a_silence_dead_man_seconds_once():
    """A run's first beat travels on another topic and may come after its first on, also when a run
    before it beat last (a second run on one kitchen lost its heat in 15 of 31 tries): the driver waits
    dead_man seconds for it, once per silence, so a sender that never beats gets no more."""
    import threading

    import rclpy

    from cookbot.hal.sim.backend import SimBackend
    from cookbot.lab.kitchen_server import StoveDriver

    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node("stove_driver_test", context=context)
        with SimBackend() as sim:
            check_grace(StoveDriver(node, sim, threading.Lock(), "/stove_driver_test/heartbeat", dead_man=0.3),
                        sim.kitchen.power)
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)


def check_grace(driver, power: dict) -> None:
    """The steps of the test above, on a `StoveDriver` of 0.3 s whose kitchen has burners ``power``."""
    driver._beat()  # the last beat of a run before
    time.sleep(0.4)
    driver._command("front_left", "high")  # the next run's first on, its first beat still on the way
    driver._watch()
    assert power["front_left"] == "high"
    time.sleep(0.4)  # no beat came
    driver._watch()
    assert power["front_left"] == "off"
    driver._command("front_left", "high")  # the same silence: no second grace
    driver._watch()
    assert power["front_left"] == "off"
    driver._beat()
    driver._command("front_left", "high")
    driver._watch()
    assert power["front_left"] == "high"


def test_a_killed_kitchen_fails_the_run_within_the_server_timeout(tmp_path):
    recipe = recipe_file(tmp_path, "stove: {burner: front_left, power: high}", "wait: 10min")
    with kitchen(tmp_path) as (server, log):
        process, journal_path = start_recipe(tmp_path, recipe)
        try:
            wait_for(lambda: "stove: front_left high" in log.read_text(), 60, "the burner to go on")
            server.kill()
            killed = time.monotonic()
            process.wait(30)
            ended = time.monotonic()
        finally:
            if process.poll() is None:
                process.kill()
    events = journal(journal_path)
    assert process.returncode == 1 and events[-1]["outcome"] == "failed"
    # server_timeout (5 s) for the stalled clock, then at most that for the stove and for the arms
    assert "/clock" in events[-1]["reason"] and ended - killed <= 3 * 5.0 + 3.0


def in_order_within(values: list[float], sequence: list[float]) -> bool:
    """Whether `values` appear in `sequence` in the same order, gaps allowed (a subscriber may miss some)."""
    remaining = iter(sequence)
    return all(any(value == pytest.approx(item) for item in remaining) for value in values)


def test_a_run_is_shown_on_ros_topics_while_it_runs(tmp_path):
    import rclpy
    from rclpy.qos import DurabilityPolicy, QoSProfile
    from std_msgs.msg import Float64, String

    from cookbot.hal.ros2.spinner import Spinner

    recipe = tmp_path / "shown.yaml"
    recipe.write_text("name: shown\nencoder: openclip:cookbot-sim\n"
                      f"recognizers: {{water_boiling: {ROOT / 'weights' / 'water_boiling.yaml'}}}\n"
                      "steps:\n  - stove: {burner: front_left, power: high}\n"
                      "  - wait_until: {recognizer: water_boiling, timeout: 8s, on_timeout: continue}\n"
                      "  - stove: {burner: front_left, power: 'off'}\n")
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=int(ENV["ROS_DOMAIN_ID"]))
    seen: dict[str, list] = {"running": [], "outcome": [], "average": [], "events": []}
    node = rclpy.create_node("introspection_test", context=context)
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    node.create_subscription(String, "/cookbot/running", lambda m: seen["running"].append(json.loads(m.data)), latched)
    node.create_subscription(String, "/cookbot/outcome", lambda m: seen["outcome"].append(m.data), latched)
    node.create_subscription(String, "/cookbot/events", lambda m: seen["events"].append(json.loads(m.data)), 100)
    node.create_subscription(Float64, "/cookbot/recognizers/water_boiling/average",
                             lambda m: seen["average"].append(m.data), 10)
    spinner = Spinner(node)
    try:
        with kitchen(tmp_path, "--rate", "2"):
            done, events = run_recipe(tmp_path, recipe)
            wait_for(lambda: seen["outcome"], 10, "the outcome on /cookbot/outcome")
    finally:
        spinner.stop()
        rclpy.shutdown(context=context)
    assert done.returncode == 0 and seen["outcome"] == ["succeeded"]
    assert ["shown", "2. wait_until water_boiling (timeout 8s)", "2. wait_until water_boiling"] in seen["running"]
    assert seen["running"][-1] == []
    readings = [e["average"] for e in events if e["event"] == "reading"]
    # DDS may match the run's publisher late on a loaded machine (Fast DDS re-announces every few seconds),
    # so what arrives is the journal's readings from some point on, in order, ending with the last one.
    assert len(seen["average"]) >= 5 and seen["average"][-1] == pytest.approx(readings[-1])
    assert in_order_within(seen["average"], readings)
    assert [e["event"] for e in seen["events"]][-1] == "run_finished"


def test_a_confirm_step_is_answered_through_the_operator_service(tmp_path):
    recipe = recipe_file(tmp_path, "confirm: Put the egg in the pan", "stove: {burner: front_right, power: low}",
                         "stove: {burner: front_right, power: 'off'}")
    with kitchen(tmp_path):
        process, journal_path = start_recipe(tmp_path, recipe)
        try:
            wait_for(lambda: any(e["event"] == "operator_asked" for e in journal(journal_path)), 60,
                     "the question")
            call = [sys.executable, "-c", "import sys, rclpy; from std_srvs.srv import SetBool; rclpy.init(); "
                    "n = rclpy.create_node('answer'); c = n.create_client(SetBool, '/cookbot/operator/answer'); "
                    "assert c.wait_for_service(timeout_sec=10); f = c.call_async(SetBool.Request(data=True)); "
                    "rclpy.spin_until_future_complete(n, f, timeout_sec=10); print(f.result().message)"]
            answered = subprocess.run(call, capture_output=True, text=True, timeout=60, env=ENV)
            process.wait(60)
        finally:
            if process.poll() is None:
                process.kill()
    assert answered.stdout.strip() == "answered 'Put the egg in the pan'", answered.stderr[-1000:]
    events = journal(journal_path)
    assert process.returncode == 0 and events[-1]["outcome"] == "succeeded"
    assert any(e["event"] == "operator_answered" and e.get("by") == "ros2" for e in events)
    assert ("cookbot: Put the egg in the pan\ncookbot: answer through the /cookbot/operator/answer service "
            "(std_srvs/SetBool: true when it is done, false to decline)\n") in process.stderr.read()
