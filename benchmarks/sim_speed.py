"""Simulated seconds per wall second while recording at 10 frames per simulated second, 224 x 224.

Records the water-boiling scenario (the longest) and reports its speed
against real time, measured in the same process, with the render and the
PNG-writing shares. Target (issue 5): at least 4 times faster than real time.

    python benchmarks/sim_speed.py [--seconds 120]
"""

from __future__ import annotations

import argparse
import tempfile
import time

from cookbot.hal.sim.scenarios import record


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=120.0, help="simulated seconds to record")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        started = time.perf_counter()
        folder = record("water_boiling", args.seed, f"{tmp}/rec", fps=10.0, size=224, limit=args.seconds)
        wall = time.perf_counter() - started
        frames = len(list(folder.glob("*.png")))
    print(f"water_boiling, seed {args.seed}: {args.seconds:.0f} simulated s, {frames} frames of 224 x 224 "
          f"in {wall:.1f} wall s ({1000 * wall / frames:.1f} ms per frame, rendering and writing)")
    print(f"speed: {args.seconds / wall:.1f} x real time (target >= 4)")


if __name__ == "__main__":
    main()
