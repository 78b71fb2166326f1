"""The kitchen served over ROS 2 against the in-process sim: real-time factor and camera-to-reading latency.

Each round runs the same recipe (the burner on, then ``--seconds`` of
simulated time watching the water with its recognizer) twice, through the
CLI: ``--backend sim`` in one process (the baseline), then ``--backend
ros2`` against ``cookbot sim serve --rate 1000`` (as fast as the kitchen
can go, the executive following its ``/clock``). The real-time factor is
simulated over wall seconds between the wait's first and last reading, from
the journal (its ``t`` and ``wall``); the frames' age when read over DDS is
the reading's clock time minus the frame's stamp, and is measured at
``--rate 1`` after the rounds (there simulated and wall seconds agree; the
clock moves in 0.1 s steps, so single ages are coarse, their median less).
Needs the ``ros2`` extra and ``cookbot ros2 setup``.

    python benchmarks/ros2_speed.py            # 3 rounds of 60 simulated s, about 5 minutes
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
from datetime import datetime
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from rounds import add_round_options, spread  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
COOKBOT = [sys.executable, "-m", "cookbot.cli"]
ENV = {**os.environ, "ROS_DOMAIN_ID": str(random.randrange(101, 200)), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}


def write_recipe(folder: Path, seconds: float) -> Path:
    recipe = folder / "watch.yaml"
    recipe.write_text("name: watch\nencoder: openclip:cookbot-sim\n"
                      f"recognizers: {{water_boiling: {ROOT / 'weights' / 'water_boiling.yaml'}}}\n"
                      "steps:\n  - stove: {burner: front_left, power: high}\n"
                      f"  - wait_until: {{recognizer: water_boiling, timeout: {seconds}s, on_timeout: continue}}\n"
                      "  - stove: {burner: front_left, power: 'off'}\n")
    return recipe


def readings(log: Path) -> list[dict]:
    return [e for e in map(json.loads, log.read_text().splitlines()) if e["event"] == "reading"]


def speed(events: list[dict]) -> float:
    wall = [datetime.fromisoformat(e["wall"].replace("Z", "+00:00")).timestamp() for e in (events[0], events[-1])]
    return (events[-1]["t"] - events[0]["t"]) / (wall[1] - wall[0])


def run(recipe: Path, log: Path, *backend: str) -> list[dict]:
    done = subprocess.run([*COOKBOT, "run", str(recipe), "--log", str(log), *backend], capture_output=True,
                          text=True, env=ENV, timeout=900)
    if done.returncode != 0:
        sys.exit(f"{' '.join(backend)}: exit {done.returncode}: {done.stderr[-500:]}")
    return readings(log)


def served(recipe: Path, log: Path, rate: float) -> list[dict]:
    server = subprocess.Popen([*COOKBOT, "sim", "serve", "--rate", str(rate)], stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True, env=ENV)
    try:
        server.stdout.readline()  # "... Ctrl-C stops it": its nodes are up
        return run(recipe, log, "--backend", "ros2", "--config", str(ROOT / "sim" / "ros2_robot.yaml"))
    finally:
        server.send_signal(signal.SIGINT)
        server.wait(30)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated seconds watched per run (default: 60)")
    add_round_options(parser, rounds=3)
    args = parser.parse_args()
    if args.quick:
        args.rounds, args.seconds = 1, 10.0
    in_process, over_dds, frames = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        recipe = write_recipe(folder, args.seconds)
        for k in range(args.rounds):
            in_process.append(speed(run(recipe, folder / f"sim{k}.jsonl", "--backend", "sim")))
            events = served(recipe, folder / f"ros{k}.jsonl", rate=1000.0)
            over_dds.append(speed(events))
            frames.append(len(events) / args.seconds)
        ages = [e["t"] - e["frame_time"] for e in served(recipe, folder / "latency.jsonl", rate=1.0)]
    print(f"watching water_boiling for {args.seconds:.0f} simulated s, 224 x 224 frames, {args.rounds} rounds, "
          f"{os.cpu_count()} cores, no GPU")
    print(f"  --backend sim (in process):       {spread(in_process, 'x')} real time")
    print(f"  --backend ros2 (sim serve, DDS):  {spread(over_dds, 'x')} real time, "
          f"{statistics.median(frames):.1f} of 10 frames per simulated s read")
    print(f"  ratio in process / over DDS: {spread([a / b for a, b in zip(in_process, over_dds)], 'x')}")
    print(f"camera to reading over DDS at --rate 1: median {1000 * statistics.median(ages):.0f} ms, 90th percentile "
          f"{1000 * statistics.quantiles(ages, n=10)[-1]:.0f} ms ({len(ages)} frames; the clock steps 0.1 s)")


if __name__ == "__main__":
    started = time.perf_counter()
    main()
    print(f"({time.perf_counter() - started:.0f} s)")
