"""Commands for ROS 2: ros2 setup (the interfaces the ros2 backend and the served kitchen use)."""

from __future__ import annotations

import argparse
import os
from pathlib import Path


def _default_work() -> Path:
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "cookbot" / "ros2-build"


def _setup(args: argparse.Namespace) -> int:
    from cookbot.hal.ros2.install import setup

    setup(args.work, lambda line: print(f"cookbot ros2 setup: {line}", flush=True))
    return 0


def add_commands(commands: argparse._SubParsersAction) -> None:
    group = commands.add_parser("ros2", help="set up ROS 2 Jazzy for --backend ros2 and 'cookbot sim serve'",
                                description="ROS 2 Jazzy for the ros2 backend (docs/ros2.md).")
    sub = group.add_subparsers(dest="ros2_command", required=True, metavar="COMMAND")
    setup = sub.add_parser(
        "setup", help="build the control_msgs and moveit_msgs interfaces into this environment",
        description="After `pip install -e '.[ros2]'`: build the interfaces a PR2 speaks (control_msgs' "
                    "FollowJointTrajectory and GripperCommand, moveit_msgs' GetPositionIK) from their upstream "
                    "interface files into this Python environment, with cmake, make and g++ (about a minute and "
                    "a half the first time; nothing is rebuilt when nothing changed). Where a system ROS 2 Jazzy is "
                    "sourced, it is used and nothing is built.")
    setup.add_argument("--work", type=Path, default=_default_work(), metavar="DIR",
                       help="where sources, build files and logs go (default: %(default)s)")
    setup.set_defaults(run=_setup)
