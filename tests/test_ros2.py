"""The ROS 2 backend's parts that run without ROS: config checking, message conversions, the missing-rclpy path,
the goal and stove plans on stand-in futures, publishers and service clients."""

import importlib.util
import subprocess
import sys
import threading
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from cookbot.executive.run import SAFE_STOVE_SECONDS, settle
from cookbot.hal import HardwareFault
from cookbot.hal.clocks import VirtualClock
from cookbot.hal.ros2.backend import RosStove
from cookbot.hal.ros2.config import MAX_SERVER_TIMEOUT, RobotConfig, load_robot_config
from cookbot.hal.ros2.messages import (
    TrajectoryTypes, frame_from_message, joint_trajectory, trajectory_end, waypoints,
)
from cookbot.yamlsource import SourceErrors

EXAMPLE = Path(__file__).resolve().parents[1] / "docs" / "examples" / "pr2_robot.yaml"
WATER = Path(__file__).resolve().parents[1] / "weights" / "water_boiling.yaml"


def test_the_documented_pr2_config_is_valid():
    config = load_robot_config(EXAMPLE)
    assert config.arms["right"].joints[0] == "r_shoulder_pan_joint" and config.camera.compressed
    assert set(config.stove) == {"front_left", "front_right"} and config.heartbeat.dead_man == 2.0


def test_a_minimal_config_gets_the_pr2_defaults(tmp_path):
    path = tmp_path / "robot.yaml"
    path.write_text("cookbot_robot: 1\nstove:\n  front_left: {interface: service, name: /stove/front_left}\n")
    config = load_robot_config(path)
    assert config.arms["left"].trajectory_action == "/l_arm_controller/follow_joint_trajectory"
    assert config.arms["left"].joints[-1] == "l_wrist_roll_joint"


@pytest.mark.parametrize("body, where, message", [
    ("cookbot_robot: 1\nstove:\n  a: {interface: pigeon, name: /x}\n", "3:7:", "interface"),
    ("cookbot_robot: 1\nstove: {a: {interface: topic, name: /x}}\nposes:\n  tuck: {right: [0, 1]}\n", "4:10:",
     "poses.tuck.right: 2 angles for the right arm's 7 joints"),
    ("cookbot_robot: 1\nstove: {a: {interface: topic, name: /x}}\nobjects: {pot: [0.5, 0.1, 0.9], pan: [1, 2]}\n"
     "poses:\n  tuck: {right: [0, 0, 0, 0, 0, 0, 0], left: [0]}\n", "3:33:", "objects.pan: needs [x, y, z], got 2 numbers"),
    ("cookbot_robot: 1\nstove: {a: {interface: topic, name: /x}}\nobjects: {pot: [0.5, 0.1, 0.9], pan: [1, 2]}\n"
     "poses:\n  tuck: {right: [0, 0, 0, 0, 0, 0, 0], left: [0]}\n", "5:40:", "poses.tuck.left: 1 angle for the left arm's 7 joints"),
    ("cookbot_robot: 1\nstove: {a: {interface: topic, name: /x}}\narms:\n  right: {joints: [j1], trajectory_action: /t, gripper_action: /g}\n"
     "poses:\n  tuck: {left: [0]}\n", "6:10:", "poses.tuck.left: this robot has no left arm"),
    ("cookbot_robot: 1\nstove: {a: {interface: topic, name: /x}}\nheartbeat: {period: 1.0, dead_man: 1.5}\n",
     "3:1:", "must be longer than two heartbeat periods"),
    ("cookbot_robot: 1\nstove: {a: {interface: topic, name: /x}}\ncamera: {topic: /c, fps: 30}\n", "3:21:",
     "unknown field 'fps'"),
    ("cookbot_robot: 1\n", "1:1:", "stove: Field required"),
    ("cookbot_robot: 1\nstove: {a: {interface: topic, name: /stove/front right!}}\n", "2:31:",
     "stove.a.name: not a ROS 2 name"),
    ("cookbot_robot: 1\nstove: {a: {interface: topic, name: /x}}\nheartbeat: {topic: cookbot//beat}\n", "3:13:",
     "heartbeat.topic: not a ROS 2 name"),
    ("cookbot_robot: 1\nstove: {a: {interface: topic, name: /x}}\ncamera: {topic: ''}\n", "3:10:",
     "camera.topic: not a ROS 2 name"),
    ("cookbot_robot: 1\nstove: {a: {interface: service, name: '~/x{y}'}}\n", "2:33:", "stove.a.name: not a ROS 2 name"),
    ("cookbot_robot: 1\nstove: {a: {interface: topic, name: /x}}\nserver_timeout: 1.0e300\n", "3:1:",
     "server_timeout: Input should be less than or equal to 60"),
])
def test_bad_configs_name_the_line_and_field(tmp_path, body, where, message):
    path = tmp_path / "robot.yaml"
    path.write_text(body)
    with pytest.raises(SourceErrors) as raised:
        load_robot_config(path)
    assert any(str(p).startswith(f"{path}:{where}") and message in p.message for p in raised.value.problems), \
        str(raised.value)


#: A config with one burner, which each case below adds to.
BURNER = "cookbot_robot: 1\nstove: {a: {interface: topic, name: /x}}\n"
#: A robot with a right arm of one joint only.
RIGHT_ARM = "arms:\n  right: {joints: [j], trajectory_action: /t, gripper_action: /g"
OWN_NAME = "each topic, service and action needs a name of its own"
NOT_A_ROS_NAME = ("not a ROS 2 name: words of letters, digits and _ (not starting with a digit) between single "
                  "slashes, e.g. /stove/front_left")
NO_SAFE_POSE = ("has no 'safe' pose, where the safe stop moves it (every arm with a pose needs one, and every arm "
                "with an ik_service)")
ZEROS = "[0, 0, 0, 0, 0, 0, 0]"


@pytest.mark.parametrize("body, line", [
    # An object's topic under objects_topics (rclpy refused it only as the run started, with a traceback).
    (BURNER + "objects_topics: /kitchen/objects\nobjects: {1x: [0, 0, 0]}\n",
     f"4:11: objects.1x: '/kitchen/objects/1x', its topic under objects_topics, is {NOT_A_ROS_NAME}"),
    (BURNER + "objects_topics: /kitchen/objects\nobjects: {pan two: [0, 0, 0]}\n",
     f"4:11: objects.pan two: '/kitchen/objects/pan two', its topic under objects_topics, is {NOT_A_ROS_NAME}"),
    (BURNER + "objects_topics: /kitchen/objects\nobjects: {'': [0, 0, 0]}\n",
     f"4:11: objects.: '/kitchen/objects/', its topic under objects_topics, is {NOT_A_ROS_NAME}"),
    # The heartbeat's timer (an OverflowError in create_timer, or a core kept busy beating).
    (BURNER + "heartbeat: {period: 1.0e10}\n", "3:13: heartbeat.period: Input should be less than 30 (got '1.0e10')"),
    (BURNER + "heartbeat: {period: 1e300, dead_man: 60}\n",
     "3:13: heartbeat.period: Input should be less than 30 (got '1e300')"),
    (BURNER + "heartbeat: {period: 1e-9, dead_man: 1e-8}\n",
     "3:13: heartbeat.period: Input should be greater than or equal to 0.01 (got '1e-9')"),
    (BURNER + "heartbeat: {dead_man: 61}\n", "3:13: heartbeat.dead_man: Input should be less than or equal to 60 "
                                             "(got 61)"),
    # Burners: a name copied from another (topic or service), and 'all', which recipes take for every burner.
    ("cookbot_robot: 1\nstove:\n  front_left: {interface: topic, name: /stove/front_left/power}\n"
     "  front_right: {interface: topic, name: /stove/front_left/power}\n",
     f"4:35: stove.front_right.name: '/stove/front_left/power' is burner front_left's already: {OWN_NAME}"),
    ("cookbot_robot: 1\nstove:\n  a: {interface: topic, name: /stove/a}\n  b: {interface: service, name: /stove/a}\n",
     f"4:27: stove.b.name: '/stove/a' is burner a's already: {OWN_NAME}"),
    # ... as rclpy resolves the names (cookbot's node is /cookbot): relative, private, and clashing with the
    # heartbeat, the ground truth, an arm's controller or an object's topic.
    ("cookbot_robot: 1\nstove:\n  a: {interface: topic, name: /stove/a}\n  b: {interface: topic, name: stove/a}\n",
     f"4:25: stove.b.name: 'stove/a' ('/stove/a' as resolved) is burner a's already: {OWN_NAME}"),
    ("cookbot_robot: 1\nstove:\n  a: {interface: topic, name: ~/power}\n"
     "  b: {interface: topic, name: /cookbot/power}\n",
     f"4:25: stove.b.name: '/cookbot/power' is burner a's already: {OWN_NAME}"),
    ("cookbot_robot: 1\nstove:\n  a: {interface: topic, name: /cookbot/heartbeat}\n",
     f"3:25: stove.a.name: '/cookbot/heartbeat' is the heartbeat's already: {OWN_NAME}"),
    ("cookbot_robot: 1\nstove:\n  a: {interface: topic, name: /x}\nheartbeat: {topic: x}\n",
     f"3:25: stove.a.name: '/x' is the heartbeat's already: {OWN_NAME}"),
    ("cookbot_robot: 1\nstove:\n  a: {interface: service, name: /truth}\nground_truth_topic: /truth\n",
     f"3:27: stove.a.name: '/truth' is the ground truth's already: {OWN_NAME}"),
    (BURNER + RIGHT_ARM + "}\nik_service: /t\nposes: {safe: {right: [0]}}\n",
     f"5:1: ik_service: '/t' is the right arm's already: {OWN_NAME}"),
    ("cookbot_robot: 1\nstove: {a: {interface: topic, name: /kitchen/pot}}\nobjects_topics: /kitchen\n"
     "objects: {pot: [0, 0, 0]}\n", f"4:11: objects.pot: '/kitchen/pot' is burner a's already: {OWN_NAME}"),
    # A joint under two controllers.
    (BURNER + RIGHT_ARM + "}\n  left: {trajectory_action: /l, joints: [j], gripper_action: /lg}\n",
     "5:42: arms.left.joints.0: 'j' is the right arm's already: a joint is driven by one controller only"),
    (BURNER + "head: {pivot: [0, 0, 1], joints: [pan, r_shoulder_pan_joint]}\n",
     "3:40: head.joints.1: 'r_shoulder_pan_joint' is the right arm's already: a joint is driven by one "
     "controller only"),
    ("cookbot_robot: 1\nstove: {all: {interface: topic, name: /x}}\n",
     "2:9: stove.all: 'all' stands for every burner in a recipe's stove step: name this burner otherwise"),
    # An arm a recipe can move and the safe stop could not.
    (BURNER + f"poses:\n  tuck: {{right: {ZEROS}}}\n", f"3:1: poses: the right arm {NO_SAFE_POSE}"),
    (BURNER + f"poses:\n  tuck: {{right: {ZEROS}, left: {ZEROS}}}\n  safe: {{right: {ZEROS}}}\n",
     f"5:3: poses.safe: the left arm {NO_SAFE_POSE}"),
    (BURNER + RIGHT_ARM + "}\nik_service: /compute_ik\n", f"1:1: poses: the right arm {NO_SAFE_POSE}"),
    # True and false are no numbers; and numbers a controller would take, clearly wrong.
    (BURNER + "heartbeat: {period: true}\n", "3:13: heartbeat.period: true and false are not numbers (got true)"),
    (BURNER + "server_timeout: true\n", "3:1: server_timeout: true and false are not numbers (got true)"),
    (BURNER + "goal_timeout: true\n", "3:1: goal_timeout: true and false are not numbers (got true)"),
    (BURNER + "goal_timeout: 1e300\n", "3:1: goal_timeout: Input should be less than or equal to 86400 (got '1e300')"),
    (BURNER + RIGHT_ARM + ", gripper_effort: -50}\n",
     "4:67: arms.right.gripper_effort: Input should be greater than 0 (got -50)"),
    (BURNER + RIGHT_ARM + ", gripper_open: 1e300}\n",
     "4:67: arms.right.gripper_open: Input should be less than or equal to 1 (got '1e300')"),
    (BURNER + RIGHT_ARM + ", gripper_closed: 0.1}\n",
     "4:67: arms.right.gripper_closed: must be less than gripper_open, 0.08 m (got 0.1)"),
    (BURNER + RIGHT_ARM.replace("[j]", "[j, k, j]") + "}\n", "4:26: arms.right.joints.2: 'j' is named twice"),
    (BURNER + RIGHT_ARM.replace("[j]", "[j, '']") + "}\n",
     "4:23: arms.right.joints.1: String should have at least 1 character (got '')"),
    (BURNER + "head: {pivot: [0, 0, 1], joints: [pan, pan]}\n", "3:40: head.joints.1: 'pan' is named twice"),
])
def test_a_config_that_would_fail_only_once_running_is_one_line_naming_its_field(tmp_path, body, line):
    """Each of these passed the check and failed, or misbehaved, only as the backend started or the step came."""
    path = tmp_path / "robot.yaml"
    path.write_text(body)
    with pytest.raises(SourceErrors) as raised:
        load_robot_config(path)
    assert str(raised.value) == f"{path}:{line}"


def test_a_config_at_every_limit_loads(tmp_path):
    """The bounds are inclusive where documented: a period of 0.01 s beside a dead man of 60 s, a gripper that
    opens 1 m from 0 with 1000 N, a goal of 24 h; object names that make topics; a stove-only robot needs no
    'safe' pose, since no recipe can move its arms."""
    path = tmp_path / "robot.yaml"
    path.write_text(BURNER + "heartbeat: {period: 0.01, dead_man: 60}\ngoal_timeout: 86400\nserver_timeout: 60\n"
                    + RIGHT_ARM + ", gripper_open: 1, gripper_closed: 0, gripper_effort: 1000}\n"
                    "ik_service: /compute_ik\nposes: {safe: {right: [0]}}\n"
                    "objects_topics: /kitchen/objects\nobjects: {pan_2: [0, 0, 0]}\n")
    config = load_robot_config(path)
    assert (config.heartbeat.period, config.arms["right"].gripper_open, config.goal_timeout) == (0.01, 1, 86400)
    path.write_text(BURNER + "objects: {1x: [0, 0, 0]}\n")  # no topic is made of it
    assert load_robot_config(path).vocabulary().objects == ("1x",)
    for shipped in (EXAMPLE, Path(__file__).resolve().parents[1] / "sim" / "ros2_robot.yaml"):
        assert set(load_robot_config(shipped).poses["safe"]) == {"left", "right"}


@pytest.fixture(scope="module")
def typestore():
    pytest.importorskip("rosbags")
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_HUMBLE)


def test_a_recipe_is_checked_against_the_robot_config_s_names_before_a_ros2_run(tmp_path):
    """Burners, poses and objects the config lacks are refused at their lines by `validate --backend ros2`
    and by `run` before anything moves (which needs no ROS 2 to say so), not when the step is reached after
    the wait; `needs:` is the sim's and is not checked against a robot."""
    recipe = tmp_path / "typo.yaml"
    recipe.write_text("name: t\nneeds: [pot]\nsteps:\n  - stove: {burner: back_left, power: high}\n  - wait: 60s\n"
                      "  - robot: {do: move, pose: redy}\n  - robot: {do: pick, object: spoon}\n"
                      "  - wait_until: {recognizer: w, look_at: stove}\n")
    recipe.write_text(recipe.read_text().replace("name: t\n", f"name: t\nrecognizers: {{w: {WATER}}}\n"
                                                 f"encoder: openclip:cookbot-sim\n"))
    known = "(known: broccoli_sieve, spatula, pot, pan)"
    expected = [f"{recipe}:6:13: the ros2 backend has no burner 'back_left' (known: front_left, front_right)",
                f"{recipe}:8:23: the ros2 backend has no pose 'redy' (known: tuck, safe)",
                f"{recipe}:9:23: the ros2 backend has no object 'spoon' {known}",
                f"{recipe}:10:33: the ros2 backend has no look_at object 'stove' {known}"]
    cookbot = [sys.executable, "-m", "cookbot.cli"]
    commands = [["validate", str(recipe), "--backend", "ros2"]]
    if all(importlib.util.find_spec(module) for module in ("rclpy", "control_msgs")):  # run looks for ROS 2 first
        commands.append(["run", str(recipe), "--backend", "ros2"])
    for command in commands:
        result = subprocess.run([*cookbot, *command, "--config", str(EXAMPLE)], capture_output=True, text=True,
                                timeout=120)
        assert (result.returncode, result.stderr.splitlines()) == (2, expected), result.stderr
    missing = subprocess.run([*cookbot, "validate", str(recipe), "--backend", "ros2"], capture_output=True, text=True,
                             timeout=120)
    assert (missing.returncode, missing.stderr) == (2, "cookbot: error: --backend ros2 needs --config ROBOT.yaml "
                                                       "(see docs/ros2.md)\n")


def test_a_robot_step_the_config_s_arms_cannot_do_is_refused_at_its_line_before_a_ros2_run(tmp_path):
    """A pose the config gives for the other arm only, a pick without an ik_service and an arm the robot lacks
    failed only when the step was reached, after the wait before it; `validate --backend ros2` and `run` refuse
    them at their lines, and a pose the config gives for the step's arm passes."""
    recipe = tmp_path / "arms.yaml"
    recipe.write_text("name: t\nsteps:\n  - stove: {burner: a, power: high}\n  - wait: 10min\n"
                      "  - robot: {do: move, pose: tuck, arm: left}\n  - robot: {do: pick, object: pot}\n"
                      "  - robot: {do: move, pose: safe, arm: left}\n")
    both, right = tmp_path / "both.yaml", tmp_path / "right.yaml"
    both.write_text(BURNER + f"poses:\n  tuck: {{right: {ZEROS}}}\n  safe: {{right: {ZEROS}, left: {ZEROS}}}\n"
                             "objects: {pot: [0.6, 0.2, 0.9]}\n")
    right.write_text(BURNER + RIGHT_ARM + "}\nposes: {safe: {right: [0]}, tuck: {right: [0]}}\n"
                                          "ik_service: /compute_ik\nobjects: {pot: [0.6, 0.2, 0.9]}\n")
    on_both = [f"{recipe}:5:23: the ros2 backend has no pose 'tuck' for the left arm (known for it: safe)",
               f"{recipe}:6:13: the ros2 backend cannot pick without inverse kinematics: its robot config names no "
               f"ik_service"]
    on_right = [f"{recipe}:5:35: the ros2 backend has no left arm (known: right)",
                f"{recipe}:7:35: the ros2 backend has no left arm (known: right)"]
    cases = [("validate", both, on_both), ("validate", right, on_right)]
    if all(importlib.util.find_spec(module) for module in ("rclpy", "control_msgs")):  # run looks for ROS 2 first
        cases.append(("run", both, on_both))
    for command, config, expected in cases:
        result = subprocess.run([sys.executable, "-m", "cookbot.cli", command, str(recipe), "--backend", "ros2",
                                 "--config", str(config)], capture_output=True, text=True, timeout=120)
        assert (result.returncode, result.stderr.splitlines()) == (2, expected), result.stderr


def test_trajectory_is_smooth_within_velocity_and_survives_cdr(typestore):
    types = TrajectoryTypes(*(typestore.types[name] for name in (
        "trajectory_msgs/msg/JointTrajectory", "trajectory_msgs/msg/JointTrajectoryPoint", "std_msgs/msg/Header",
        "builtin_interfaces/msg/Time", "builtin_interfaces/msg/Duration")))
    start, goal = np.zeros(7), np.array([0.5, -0.3, 0.0, -1.2, 0.2, -0.4, 1.0])
    path = waypoints(start, goal, max_velocity=0.5)
    speeds = [np.max(np.abs(b - a)) / (tb - ta) for (ta, a), (tb, b) in zip([(0.0, start)] + path[:-1], path)]
    assert max(speeds) <= 0.5 + 1e-6 and np.allclose(path[-1][1], goal)
    joints = [f"r_{j}_joint" for j in ("a", "b", "c", "d", "e", "f", "g")]
    message = joint_trajectory(types, joints, path)
    kind = "trajectory_msgs/msg/JointTrajectory"
    decoded = typestore.deserialize_cdr(typestore.serialize_cdr(message, kind), kind)
    end, angles = trajectory_end(decoded)
    assert decoded.joint_names == joints and np.allclose(angles, goal)
    assert end == pytest.approx(path[-1][0], abs=1e-9)


def test_camera_messages_become_frames_with_their_stamps(typestore):
    import cv2

    Image, Compressed = typestore.types["sensor_msgs/msg/Image"], typestore.types["sensor_msgs/msg/CompressedImage"]
    Header, Time = typestore.types["std_msgs/msg/Header"], typestore.types["builtin_interfaces/msg/Time"]
    rgb = np.random.default_rng(0).integers(0, 255, (4, 5, 3), dtype=np.uint8)
    header = Header(stamp=Time(sec=12, nanosec=500_000_000), frame_id="wide_stereo_optical_frame")
    raw = Image(header=header, height=4, width=5, encoding="bgr8", is_bigendian=0, step=15,
                data=rgb[..., ::-1].copy().ravel())
    frame = frame_from_message(raw)
    assert frame.timestamp == 12.5 and np.array_equal(frame.image, rgb)
    ok, png = cv2.imencode(".png", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    assert np.array_equal(frame_from_message(Compressed(header=header, format="png", data=png.ravel())).image, rgb)
    with pytest.raises(HardwareFault, match="'yuv422'"):
        frame_from_message(Image(header=header, height=4, width=5, encoding="yuv422", is_bigendian=0, step=10,
                                 data=np.zeros(40, np.uint8)))


def test_ros2_backend_config_errors_and_missing_rclpy_are_one_clear_line(tmp_path):
    recipe = tmp_path / "r.yaml"
    recipe.write_text("name: r\nsteps:\n  - stove: {burner: front_left, power: high}\n")
    run = [sys.executable, "-m", "cookbot.cli", "run", str(recipe), "--backend", "ros2"]
    missing = subprocess.run(run, capture_output=True, text=True, timeout=120)
    assert missing.returncode == 2 and "needs --config" in missing.stderr
    bad = tmp_path / "robot.yaml"
    bad.write_text("cookbot_robot: 1\nstove: {a: {interface: pigeon, name: /x}}\n")
    invalid = subprocess.run(run + ["--config", str(bad)], capture_output=True, text=True, timeout=120)
    assert invalid.returncode == 2 and f"{bad}:2:" in invalid.stderr and "Traceback" not in invalid.stderr
    # The config is read before the recognizers' encoder loads: its error, not the checkpoint's, comes first.
    broccoli = Path(__file__).parents[1] / "recipes" / "broccoli.yaml"
    first = subprocess.run([*run[:4], str(broccoli), *run[5:], "--config", str(bad), "--encoder",
                            f"openclip:ViT-B-32/{tmp_path / 'none.pt'}"], capture_output=True, text=True, timeout=120)
    assert first.returncode == 2 and first.stderr.strip().splitlines() == invalid.stderr.strip().splitlines()
    # As on a machine without ROS 2: rclpy cannot be found.
    without_ros = [sys.executable, "-c", "import sys; sys.modules['rclpy'] = None; from cookbot.cli import main; "
                   "sys.exit(main(sys.argv[1:]))", *run[3:], "--config", str(EXAMPLE)]
    result = subprocess.run(without_ros, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert "needs rclpy from ROS 2 Jazzy" in result.stderr and len(result.stderr.strip().splitlines()) == 1


def test_the_node_beats_and_turns_camera_messages_into_frames():
    rclpy = pytest.importorskip("rclpy", reason="ROS 2 Jazzy's rclpy is not installed on this machine")
    import time

    from sensor_msgs.msg import CompressedImage
    from std_msgs.msg import Empty

    from cookbot.hal.ros2.backend import Ros2Backend

    config = load_robot_config(EXAMPLE)
    with Ros2Backend(config) as backend:
        beats = []
        listener = rclpy.create_node("cookbot_test_listener")
        listener.create_subscription(Empty, config.heartbeat.topic, beats.append, 10)
        camera = listener.create_publisher(CompressedImage, config.camera.topic, 10)
        import cv2

        ok, png = cv2.imencode(".png", np.zeros((4, 4, 3), np.uint8))
        frame = None
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and (not beats or frame is None):
            rclpy.spin_once(listener, timeout_sec=0.1)
            message = CompressedImage(format="png", data=png.ravel().tolist())
            message.header.stamp = backend.node.get_clock().now().to_msg()
            camera.publish(message)
            frame = frame or backend.camera.read()
        listener.destroy_node()
    assert beats and frame is not None and frame.image.shape == (4, 4, 3)


def test_a_stopped_spinner_has_no_thread_left_in_ros():
    """A spinning thread alive at interpreter exit aborts the process (exit -6) after a good run."""
    rclpy = pytest.importorskip("rclpy", reason="ROS 2 Jazzy's rclpy is not installed on this machine")
    import time

    from cookbot.hal.ros2.spinner import Spinner

    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node("cookbot_spinner_test", context=context)
        ticks = []
        node.create_timer(0.005, lambda: ticks.append(time.monotonic()))
        spinner = Spinner(node)
        time.sleep(0.2)
        spinner.stop()
        stopped, count = time.monotonic(), len(ticks)
        assert not spinner._thread.is_alive()
        time.sleep(0.1)
        assert count > 5 and len(ticks) == count and ticks[-1] <= stopped
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)


class Future:
    """Stands in for an rclpy Future (this machine has no ROS 2): done once it has a result."""

    def __init__(self, result=None):
        self._result = result

    def done(self):
        return self._result is not None

    def result(self):
        return self._result


class GoalHandle:
    """Stands in for rclpy's ClientGoalHandle: a result to come, and the cancel requests it got."""

    def __init__(self, accepted=True):
        self.accepted, self.result, self.cancels = accepted, Future(), 0

    def get_result_async(self):
        return self.result

    def cancel_goal_async(self):
        self.cancels += 1
        return Future(True)


class ActionClient:
    def __init__(self, handle, ready=True):
        self.handle, self.ready, self.sent = handle, ready, []

    def server_is_ready(self):
        return self.ready

    def send_goal_async(self, request):
        self.sent.append(request)
        return Future(self.handle)


def test_a_ros_motion_polls_its_goal_and_cancels_it_on_the_server():
    from cookbot.hal import MotionStatus
    from cookbot.hal.ros2.backend import RosMotion, goal

    first, second = GoalHandle(), GoalHandle()
    clients = ActionClient(first), ActionClient(second)

    def plan():
        yield from goal(clients[0], "/arm", "to the pot", 5.0, 60.0)
        yield from goal(clients[1], "/arm", "back", 5.0, 60.0)

    motion = RosMotion(plan())
    assert motion.status is MotionStatus.RUNNING and clients[0].sent == ["to the pot"] and not clients[1].sent
    first.result._result = "arrived"
    assert motion.status is MotionStatus.RUNNING and clients[1].sent == ["back"]
    motion.cancel()
    assert motion.status is MotionStatus.CANCELLED and (first.cancels, second.cancels) == (0, 1)

    done = GoalHandle()
    done.result._result = "arrived"
    finished = RosMotion(goal(ActionClient(done), "/arm", "g", 5.0, 60.0))
    assert finished.status is MotionStatus.SUCCEEDED and done.cancels == 0


@pytest.mark.parametrize("client, reason", [
    (ActionClient(GoalHandle(accepted=False)), "/arm rejected the goal"),
    (ActionClient(GoalHandle(), ready=False), "action server /arm is not available within 0.05 s"),
    (ActionClient(GoalHandle()), "/arm result: no answer within 0.05 s"),
])
def test_a_ros_motion_fails_with_the_reason_and_cancels_a_goal_out_of_time(client, reason):
    import time

    from cookbot.hal import MotionStatus
    from cookbot.hal.ros2.backend import RosMotion, goal

    motion = RosMotion(goal(client, "/arm", "g", 0.05, 0.05))
    deadline = time.monotonic() + 5
    while motion.status is MotionStatus.RUNNING and time.monotonic() < deadline:
        time.sleep(0.01)
    assert (motion.status, motion.reason) == (MotionStatus.FAILED, reason)
    assert client.handle.cancels == (1 if "result" in reason else 0)


class Publisher:
    """Stands in for an rclpy publisher: ``listeners`` subscriptions matched, and what it published."""

    def __init__(self, listeners=1):
        self.listeners, self.sent = listeners, []

    def get_subscription_count(self):
        return self.listeners

    def publish(self, message):
        self.sent.append(message)


class Answer:
    """An rclpy future that completes, with a success, at its ``polls``-th poll (None: once `finish`ed), and
    then runs its done callbacks, as rclpy's executor does."""

    def __init__(self, polls):
        self.polls, self.finished, self.callbacks = polls, False, []

    def done(self):
        if self.polls is not None:
            self.polls -= 1
            if self.polls <= 0:
                self.finish()
        return self.finished

    def finish(self):
        if not self.finished:
            self.finished = True
            for callback in self.callbacks:
                callback(self)

    def add_done_callback(self, callback):
        if self.finished:
            callback(self)
        else:
            self.callbacks.append(callback)

    def result(self):
        return SimpleNamespace(success=True, message="")


class Service:
    """Stands in for an rclpy client of a std_srvs/SetBool stove whose server is up and answers each call at
    its ``polls``-th poll (None: takes the call and answers only when the test `finish`es it)."""

    def __init__(self, polls=None):
        self.polls, self.sent, self.answers = polls, [], []

    def service_is_ready(self):
        return True

    def call_async(self, request):
        self.sent.append(request)
        self.answers.append(Answer(self.polls))
        return self.answers[-1]


def ros_stove(burners: dict, server_timeout: float) -> RosStove:
    """A real `RosStove` (its plans, deadlines and `RosMotion`s) on stand-ins: ``burners`` maps each name to
    a `Publisher` (a topic burner) or a `Service`."""
    config = RobotConfig(server_timeout=server_timeout, stove={
        name: {"interface": "topic" if isinstance(end, Publisher) else "service", "name": f"/stove/{name}"}
        for name, end in burners.items()})
    stove = object.__new__(RosStove)  # its __init__ makes rclpy publishers and clients
    stove.config, stove.burners = config, tuple(config.stove)
    stove._String, stove._Empty, stove._SetBool = dict, dict, SimpleNamespace(Request=dict)
    stove._beat = Publisher()
    stove._topics = {name: end for name, end in burners.items() if isinstance(end, Publisher)}
    stove._services = {name: end for name, end in burners.items() if isinstance(end, Service)}
    stove._confirmed_on, stove._cut_short, stove._offs_after, stove._calls = set(), {}, [], threading.Lock()
    stove._logger = SimpleNamespace(warning=print)
    return stove


def test_all_off_commands_every_burner_at_once_and_ends_within_one_server_timeout():
    """A driver that is missing or hangs holds up no other burner: each is sent its off at once, and the
    command ends when its shared deadline does, however many burners hang."""
    import time

    from cookbot.hal import MotionStatus

    dead, hung, other, answering, alive = Publisher(0), Service(), Service(), Service(polls=2), Publisher()
    stove = ros_stove({"a": dead, "b": hung, "c": other, "d": answering, "e": alive}, server_timeout=0.3)
    started = time.monotonic()
    command = stove.all_off()
    assert alive.sent == [{"data": "off"}] and [len(s.sent) for s in (hung, other, answering)] == [1, 1, 1]
    while command.status is MotionStatus.RUNNING:
        time.sleep(0.01)
    assert 0.3 <= time.monotonic() - started < 0.8  # one server_timeout for all, not one per hung service (0.9)
    assert command.status is MotionStatus.FAILED and "/stove/" in command.reason
    assert answering.sent == [{"data": False}] and dead.sent == []


def test_the_stove_s_own_deadline_ends_the_safe_stop_s_wait_before_the_safe_stop_gives_up():
    """The safe stop waits `SAFE_STOVE_SECONDS` for the burners' off, no less than any `server_timeout`: the
    stove ends its command with its driver's reason before the wait is cut (both scaled down 200 times)."""
    assert SAFE_STOVE_SECONDS >= MAX_SERVER_TIMEOUT
    stove = ros_stove({"a": Publisher(0), "b": Publisher()}, server_timeout=MAX_SERVER_TIMEOUT / 200)
    backend = SimpleNamespace(clock=VirtualClock())
    with pytest.raises(HardwareFault, match="^no stove driver listens on /stove/a$"):
        settle(backend, stove.all_off(), SAFE_STOVE_SECONDS / 200, on_clock=False, what="the stove's all off")
    assert stove._topics["b"].sent == [{"data": "off"}]


def test_a_service_call_to_switch_a_burner_on_that_is_cut_short_is_followed_by_off_once_answered():
    """A ROS 2 service call cannot be taken back: a burner's on that is cancelled (a stop signal, a time
    limit that continues) or unanswered may still be carried out, so off follows it, sent once the driver
    has answered the on (a driver serving calls side by side could carry out an earlier off first)."""
    import time

    from cookbot.hal import MotionStatus

    hung = Service()
    stove = ros_stove({"a": hung}, server_timeout=0.05)
    stove.set_power("a", "high").cancel()
    assert hung.sent == [{"data": True}]
    hung.answers[0].finish()
    assert hung.sent == [{"data": True}, {"data": False}]
    unanswered = stove.set_power("a", "low")
    time.sleep(0.1)
    assert unanswered.status is MotionStatus.FAILED and "no answer within 0.05 s" in unanswered.reason
    hung.answers[2].finish()
    assert hung.sent[2:] == [{"data": True}, {"data": False}]
    hung.sent.clear()
    stove.set_power("a", "off").cancel()
    assert hung.sent == [{"data": False}]  # an off cut short needs nothing after it


def test_the_off_due_after_an_on_cut_short_gives_way_to_a_later_on_but_not_to_a_later_off():
    """An on sent since decides the burner's state; an off sent since (the safe stop's) is sent at once,
    and the due off still follows the on's answer, in case the driver carried the off out first."""
    driver = Service()
    stove = ros_stove({"a": driver}, server_timeout=5.0)
    stove.set_power("a", "high").cancel()
    stove.set_power("a", "low")
    driver.answers[0].finish()
    assert driver.sent == [{"data": True}, {"data": True}]
    again = Service()
    stopped = ros_stove({"a": again}, server_timeout=5.0)
    stopped.set_power("a", "high").cancel()
    stopped.all_off()
    assert again.sent == [{"data": True}, {"data": False}]
    again.answers[0].finish()
    assert again.sent == [{"data": True}, {"data": False}, {"data": False}]


def test_a_run_that_ends_before_the_driver_answers_an_on_cut_short_still_sends_its_off():
    """The node goes when the run ends: `close` waits (at most ``server_timeout``) for the answer, after which
    the off follows, and for the off's answer; an on still unanswered then gets its off all the same."""
    import time

    slow = Service()
    stove = ros_stove({"a": slow}, server_timeout=5.0)
    stove.set_power("a", "high").cancel()
    threading.Timer(0.2, slow.answers[0].finish).start()  # the driver answers the on
    threading.Timer(0.4, lambda: slow.answers[1].finish()).start()  # and then the off
    started = time.monotonic()
    stove.close()
    assert 0.4 <= time.monotonic() - started < 2.0 and slow.sent == [{"data": True}, {"data": False}]
    silent = Service()
    warned = []
    dead = ros_stove({"a": silent}, server_timeout=0.1)
    dead._logger = SimpleNamespace(warning=warned.append)
    dead.set_power("a", "low").cancel()
    dead.close()
    assert silent.sent == [{"data": True}, {"data": False}] and warned == [
        "stove: no answer to a's on cut short within 0.1 s; sent off"]
    started = time.monotonic()
    ros_stove({"a": Service()}, server_timeout=60.0).close()
    assert time.monotonic() - started < 0.5  # nothing cut short: no wait


def test_an_on_cut_short_leaves_a_burner_the_driver_had_confirmed_on_as_it_is():
    """``low`` then ``high`` are both true to a SetBool: a burner confirmed on stays on when its next on is
    cut short; once an off has been sent it is no longer confirmed on, whatever became of that off."""
    from cookbot.hal import MotionStatus

    answering = Service(polls=1)
    stove = ros_stove({"a": answering}, server_timeout=5.0)
    assert stove.set_power("a", "low").status is MotionStatus.SUCCEEDED
    answering.polls = None
    stove.set_power("a", "high").cancel()
    answering.answers[1].finish()
    assert answering.sent == [{"data": True}, {"data": True}]  # it was on, and stays on
    stove.set_power("a", "off").cancel()
    stove.set_power("a", "high").cancel()
    answering.answers[3].finish()
    assert answering.sent[2:] == [{"data": False}, {"data": True}, {"data": False}]


def test_a_burner_goes_on_only_once_its_driver_hears_the_heartbeat_and_has_had_a_beat():
    import time

    from cookbot.hal import MotionStatus

    burner = Publisher()
    stove = ros_stove({"a": burner}, server_timeout=5.0)
    stove._beat.listeners = 0
    command = stove.set_power("a", "high")
    assert command.status is MotionStatus.RUNNING and burner.sent == [] and stove._beat.sent == []
    stove._beat.listeners = 1
    assert command.status is MotionStatus.SUCCEEDED
    assert stove._beat.sent == [{}] and burner.sent == [{"data": "high"}]
    unheard = ros_stove({"a": Publisher()}, server_timeout=0.05)
    unheard._beat.listeners = 0
    refused = unheard.set_power("a", "low")
    time.sleep(0.1)
    assert (refused.status, refused.reason) == (MotionStatus.FAILED, (
        "no stove driver listens to the heartbeat on /cookbot/heartbeat: its dead man's switch would not hold, "
        "so no burner is switched on"))
