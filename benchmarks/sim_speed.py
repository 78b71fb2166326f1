"""Simulated seconds per wall second while recording at 10 frames per simulated second, 224 x 224.

Each round records the water-boiling scenario (the longest) for
``--seconds`` simulated seconds, and, as the baseline in the same seconds
of the machine, renders the same kitchen's head camera as many times with
nothing else (no food models, no PNG files): the renderer's floor. The
printed ratio, bare render / recording, is what holds still from run to
run, as the VM's drift lands on both; the target is on the recording's speed against
real time (one simulated second per wall second). Target (issue 5): at
least 4 times faster than real time.

    python benchmarks/sim_speed.py            # 15 rounds of 30 simulated s, about two minutes
    python benchmarks/sim_speed.py --quick    # a smoke check
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

from cookbot.hal.sim.world import Kitchen, Variation
from cookbot.lab.scenarios import SCENARIOS, record

sys.path.insert(0, str(Path(__file__).parent))
from rounds import add_round_options, interleave, report, spread  # noqa: E402

FPS, SIZE, SCENARIO = 10.0, 224, "water_boiling"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=30.0, help="simulated seconds per round (default: 30)")
    parser.add_argument("--seed", type=int, default=0)
    add_round_options(parser, rounds=15)
    args = parser.parse_args()
    if args.quick:
        args.rounds, args.seconds = 2, 5.0
    frames = round(args.seconds * FPS)
    kitchen = Kitchen(set(SCENARIOS[SCENARIO].items), Variation.from_seed(args.seed), args.seed)
    kitchen.aim_head(kitchen.position(SCENARIOS[SCENARIO].watch))
    with tempfile.TemporaryDirectory() as tmp:
        recorded = []

        def bare_render() -> None:
            for _ in range(frames):
                kitchen.render(SIZE)

        def recording() -> None:
            folder = record(SCENARIO, args.seed, f"{tmp}/rec{len(recorded)}", fps=FPS, size=SIZE,
                            limit=args.seconds)
            recorded.append(len(list(folder.glob("*.png"))))

        timings = interleave(bare_render, recording, args.rounds)
    kitchen.close()
    print(f"{SCENARIO}, seed {args.seed}: {args.seconds:g} simulated s and {recorded[0]} frames of {SIZE} x {SIZE} "
          f"per round, rendered and written; {args.rounds} rounds")
    report(timings, "bare render", "recording")
    speeds = [args.seconds / seconds for seconds in timings.candidate]
    print(f"  {1000 * statistics.median(timings.candidate) / frames:.1f} ms per frame recorded, "
          f"{1000 * statistics.median(timings.baseline) / frames:.1f} ms bare (medians)")
    print(f"speed: {spread(speeds, 'x')} real time, median (min-max); target >= 4")


if __name__ == "__main__":
    main()
