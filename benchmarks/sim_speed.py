"""Simulated seconds per wall second while recording at 10 frames per simulated second, 224 x 224.

Records the water-boiling scenario (the longest) ``--rounds`` times for
``--seconds`` simulated seconds each, and reports its speed against real
time (the baseline: one simulated second per wall second), median and
spread over the rounds. Target (issue 5): at least 4 times faster than
real time.

    python benchmarks/sim_speed.py            # 25 rounds of 30 simulated s, about two minutes
    python benchmarks/sim_speed.py --quick    # a smoke check
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

from cookbot.lab.scenarios import record

sys.path.insert(0, str(Path(__file__).parent))
from rounds import add_round_options, spread  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=30.0, help="simulated seconds per round (default: 30)")
    parser.add_argument("--seed", type=int, default=0)
    add_round_options(parser, rounds=25)
    args = parser.parse_args()
    if args.quick:
        args.rounds, args.seconds = 2, 5.0
    speeds, frames = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.rounds):
            started = time.perf_counter()
            folder = record("water_boiling", args.seed, f"{tmp}/rec{k}", fps=10.0, size=224, limit=args.seconds)
            speeds.append(args.seconds / (time.perf_counter() - started))
            frames = len(list(folder.glob("*.png")))
    print(f"water_boiling, seed {args.seed}: {args.seconds:.0f} simulated s and {frames} frames of 224 x 224 "
          f"per round, rendered and written; {args.rounds} rounds")
    print(f"  {1000 / (10 * statistics.median(speeds)):.1f} ms per frame (median)")
    print(f"speed: {spread(speeds, 'x')} real time, median (min-max); target >= 4")


if __name__ == "__main__":
    main()
