"""The kitchen served over ROS 2 against the in-process sim: the executive's CPU per frame, frames read per
second, and camera-to-reading latency.

Each round runs the same recipe (the burner on, then ``--seconds`` of
simulated time watching the water with its recognizer) twice, through the
CLI: ``--backend sim`` in one process (the baseline), then ``--backend
ros2`` against ``cookbot sim serve --rate 1000`` (as fast as the kitchen
can go, the executive following its ``/clock``). From the journal (its
``t`` and ``wall``), between the wait's first and last reading: the camera
frames the recognizer read per wall second and the real-time factor. Over
DDS the kitchen does not wait for the executive, which may read only some
of the frames (the camera's QoS is best effort), so its real-time factor
says which of the two was slower on the day; the frames read per wall
second are the executive's throughput either way. Both render the head
camera at the size the in-process sim picks for the recognizer's encoder
(``--camera-size`` of the server).

The verdict is the executive's CPU seconds (user + system, all its
threads, from ``/proc``) per frame read, sampled while the wait reads:
in process that is rendering, encoding and recognizing a frame, over DDS
receiving, encoding and recognizing it. Wall throughput over DDS depends
on how the OS shares the two cores between two busy processes, which
varies from round to round; CPU per frame read depends on it less
(docs/benchmarks.md).

After the rounds, at ``--rate 1`` for 60 s, this script subscribes to
the camera topic itself and the latency of each frame is the wall time of
its reading in the journal minus the wall time the frame reached this
script (the journal's wall times are to the millisecond). Needs the
``ros2`` extra and ``cookbot ros2 setup``.

    python benchmarks/ros2_speed.py            # 8 rounds of 60 simulated s, about 5 minutes
    python benchmarks/ros2_speed.py --quick    # a smoke check
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from rounds import add_round_options, spread  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
COOKBOT = [sys.executable, "-m", "cookbot.cli"]
LATENCY_SECONDS = 60.0  # of real time at --rate 1, for the latency
CAMERA_SIZE = 144  # what the in-process sim renders for openclip:cookbot-sim (1.5 x its 96 px)
ENV = {**os.environ, "ROS_DOMAIN_ID": str(random.randrange(101, 200)), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}


def write_recipe(recipe: Path, seconds: float) -> Path:
    recipe.write_text("name: watch\nencoder: openclip:cookbot-sim\n"
                      f"recognizers: {{water_boiling: {ROOT / 'weights' / 'water_boiling.yaml'}}}\n"
                      "steps:\n  - stove: {burner: front_left, power: high}\n"
                      f"  - wait_until: {{recognizer: water_boiling, timeout: {seconds}s, on_timeout: continue}}\n"
                      "  - stove: {burner: front_left, power: 'off'}\n")
    return recipe


def readings(log: Path) -> list[dict]:
    return [e for e in map(json.loads, log.read_text().splitlines()) if e["event"] == "reading"]


def wall_seconds(events: list[dict]) -> float:
    """Wall time from the first reading to the last (the journal's wall clock, to the millisecond)."""
    first, last = (datetime.fromisoformat(e["wall"].replace("Z", "+00:00")).timestamp() for e in (events[0], events[-1]))
    return last - first


def speed(events: list[dict]) -> float:
    """Simulated seconds per wall second while the recognizer read."""
    return (events[-1]["t"] - events[0]["t"]) / wall_seconds(events)


def throughput(events: list[dict]) -> float:
    """Camera frames the recognizer read per wall second."""
    return (len(events) - 1) / wall_seconds(events)


@dataclass(frozen=True)
class Side:
    """One run of the recipe: its readings and the executive's CPU seconds per frame read."""

    readings: list[dict]
    cpu_per_frame: float


def cpu_seconds(pid: int) -> float:
    """User + system CPU seconds of a live process, all its threads (``/proc/PID/stat``, fields 14 and 15)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def run(recipe: Path, log: Path, *backend: str) -> Side:
    """Run the recipe, noting every 50 ms how many readings its journal holds and the CPU the run has used."""
    samples = []  # (readings so far, CPU seconds), while the run is alive
    with tempfile.TemporaryFile("w+") as errors:
        process = subprocess.Popen([*COOKBOT, "run", str(recipe), "--log", str(log), *backend],
                                   stdout=subprocess.DEVNULL, stderr=errors, text=True, env=ENV)
        deadline = time.monotonic() + 900
        while process.poll() is None:
            if time.monotonic() > deadline:
                process.kill()
                sys.exit(f"{' '.join(backend)}: still running after 900 s")
            count = log.read_bytes().count(b'"event": "reading"') if log.exists() else 0
            try:
                samples.append((count, cpu_seconds(process.pid)))
            except (FileNotFoundError, ProcessLookupError):  # it has just ended
                break
            time.sleep(0.05)
        if process.wait() != 0:
            errors.seek(0)
            sys.exit(f"{' '.join(backend)}: exit {process.returncode}: {errors.read()[-500:]}")
    events = readings(log)
    within = [(n, cpu) for n, cpu in samples if 0 < n < len(events)]  # after the first reading, before the last
    if len(within) < 2 or within[0][0] == within[-1][0]:
        sys.exit(f"{' '.join(backend)}: the wait read {len(events)} frames, too fast to sample; watch longer (--seconds)")
    (n0, cpu0), (n1, cpu1) = within[0], within[-1]
    return Side(events, (cpu1 - cpu0) / (n1 - n0))


def served(recipe: Path, log: Path, rate: float) -> Side:
    server = subprocess.Popen([*COOKBOT, "sim", "serve", "--rate", str(rate), "--camera-size", str(CAMERA_SIZE)],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, env=ENV)
    try:
        server.stdout.readline()  # "... Ctrl-C stops it": its nodes are up
        return run(recipe, log, "--backend", "ros2", "--config", str(ROOT / "sim" / "ros2_robot.yaml"))
    finally:
        server.send_signal(signal.SIGINT)
        server.wait(30)


def arrivals_while(work):
    """Run ``work()`` while a node of this process notes when each camera frame arrives (stamp -> wall time)."""
    import rclpy
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import Image

    from cookbot.hal.ros2.spinner import Spinner

    os.environ.update(ROS_DOMAIN_ID=ENV["ROS_DOMAIN_ID"], ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    rclpy.init()
    node, arrived = rclpy.create_node("latency_probe"), {}
    node.create_subscription(Image, "/head_camera/image_raw", lambda m: arrived.setdefault(
        round(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, 3), time.time()), qos_profile_sensor_data)
    spinner = Spinner(node)
    try:
        return work(), arrived
    finally:
        spinner.stop()
        node.destroy_node()
        rclpy.shutdown()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated seconds watched per run (default: 60)")
    add_round_options(parser, rounds=8)
    args = parser.parse_args()
    if args.quick:
        args.rounds, args.seconds = 1, 10.0
    sides: dict[str, list[Side]] = {"sim": [], "ros2": []}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        recipe = write_recipe(folder / "watch.yaml", args.seconds)
        live = write_recipe(folder / "live.yaml", min(args.seconds, LATENCY_SECONDS))
        for k in range(args.rounds):
            sides["sim"].append(run(recipe, folder / f"sim{k}.jsonl", "--backend", "sim"))
            sides["ros2"].append(served(recipe, folder / f"ros{k}.jsonl", rate=1000.0))
        latency, arrived = arrivals_while(lambda: served(live, folder / "latency.jsonl", rate=1.0))
    events = latency.readings
    wall = lambda e: datetime.fromisoformat(e["wall"].replace("Z", "+00:00")).timestamp()  # noqa: E731
    ages = [wall(e) - arrived[round(e["frame_time"], 3)] for e in events if round(e["frame_time"], 3) in arrived]
    print(f"watching water_boiling for {args.seconds:.0f} simulated s, {CAMERA_SIZE} x {CAMERA_SIZE} frames, "
          f"{args.rounds} rounds, {os.cpu_count()} cores, no GPU")
    for name, label in (("sim", "--backend sim (in process):     "), ("ros2", "--backend ros2 (sim serve, DDS):")):
        rounds = [side.readings for side in sides[name]]
        print(f"  {label} {spread([1000 * side.cpu_per_frame for side in sides[name]], 'CPU ms')} per frame read, "
              f"{spread([throughput(r) for r in rounds], 'frames/s')} read, "
              f"{spread([speed(r) for r in rounds], 'x')} real time, "
              f"{statistics.median(len(r) / args.seconds for r in rounds):.1f} of 10 frames per simulated s")
    pairs = list(zip(sides["sim"], sides["ros2"]))
    print(f"  ratio of CPU per frame read, in process / over DDS: "
          f"{spread([a.cpu_per_frame / b.cpu_per_frame for a, b in pairs], 'x')}")
    print(f"  ratio of frames read per wall s, in process / over DDS: "
          f"{spread([throughput(a.readings) / throughput(b.readings) for a, b in pairs], 'x')}")
    print(f"camera to reading over DDS at --rate 1: median {1000 * statistics.median(ages):.0f} ms, 90th percentile "
          f"{1000 * statistics.quantiles(ages, n=10)[-1]:.0f} ms ({len(ages)} of {len(events)} frames matched)")


if __name__ == "__main__":
    started = time.perf_counter()
    main()
    print(f"({time.perf_counter() - started:.0f} s)")
