"""`cookbot ros2 setup`: builds the interfaces once, is idempotent, and says in one line what is missing."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("rclpy", reason="needs pip install -e '.[ros2]'")

COOKBOT = [sys.executable, "-m", "cookbot.cli", "ros2", "setup"]
#: RIHS01 type hashes of the real control_msgs (jazzy), from an independent from-source build.
CONTROL_MSGS = {
    "FollowJointTrajectory": "RIHS01_738ebcb7a2d7cfa42f9f1001cc99ce3a4383d1cfe508015d9be8485e4b1c66f6",
    "GripperCommand": "RIHS01_e17c0e644eccf14bea84a0a93e0977182872c2eb7873ca6694900059b46dbc84",
}


def test_setup_is_idempotent_and_builds_the_real_types(tmp_path):
    first = subprocess.run([*COOKBOT, "--work", str(tmp_path)], capture_output=True, text=True, timeout=900)
    assert first.returncode == 0, first.stdout + first.stderr
    again = subprocess.run([*COOKBOT, "--work", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert again.returncode == 0 and "building" not in again.stdout
    assert all(f"{name}: up to date" in again.stdout
               for name in ("control_msgs", "object_recognition_msgs", "moveit_msgs"))
    share = Path(sys.prefix, "share", "control_msgs", "action")
    for name, expected in CONTROL_MSGS.items():
        hashes = json.loads((share / f"{name}.json").read_text())["type_hashes"]
        assert hashes[0] == {"type_name": f"control_msgs/action/{name}", "hash_string": expected}


def test_a_missing_compiler_is_one_line(tmp_path):
    empty = tmp_path / "bin"
    empty.mkdir()
    env = {**os.environ, "PATH": str(empty)}
    done = subprocess.run([*COOKBOT, "--work", str(tmp_path)], capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode == 2 and done.stderr.strip() == (
        "cookbot: error: cmake not found on PATH: it builds the interfaces (e.g. apt-get install cmake make g++)")


def test_a_sourced_system_ros_is_used_and_nothing_is_built(tmp_path):
    system = tmp_path / "opt" / "ros" / "jazzy"
    (system / "share" / "rclpy").mkdir(parents=True)
    env = {**os.environ, "ROS_DISTRO": "jazzy", "AMENT_PREFIX_PATH": str(system)}
    done = subprocess.run([*COOKBOT, "--work", str(tmp_path / "work")], capture_output=True, text=True, timeout=120,
                          env=env)
    assert done.returncode == 0 and f"using the sourced ROS 2 Jazzy at {system}; nothing to build" in done.stdout
    assert not (tmp_path / "work").exists()
