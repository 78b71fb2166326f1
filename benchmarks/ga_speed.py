"""The paper's GA with a plain fitness (one scipy curve_fit per individual) against cookbot's batched one.

Same matrix (T = 3000 at 10 fps, N = 50), same DEAP operators, population
and seed. Each round runs the plain GA and cookbot's for ``--generations``
generations, a generation of each side in turn (`evolve`): the plain
GA takes minutes, and stepping both sides together keeps a slower minute
of this shared machine from landing on one side only. Prints both sides'
time per GA, the median ratio over the rounds with its spread, and both
best E (judged by scipy's fit).
Target (issue 2): at least 50x faster, best E no worse than 2 % below plain.

    python benchmarks/ga_speed.py                   # the paper's 300 generations, 3 rounds: about 13 minutes
    python benchmarks/ga_speed.py --generations 30  # the early, costlier generations only: about 3 minutes
    python benchmarks/ga_speed.py --quick           # a smoke check
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from rounds import add_round_options, interleave_steps, report  # noqa: E402

from cookbot.perception.curves import SimilarityCurves
from cookbot.perception.optimize import GASettings, evolve
from cookbot.perception.sigmoid import fit_sigmoid_scipy
from cookbot.perception.synthetic import synthetic_similarities


def plain_fitness(curves: SimilarityCurves):
    """E of each individual, one at a time, as a straightforward implementation computes it."""

    def fitness(weights: np.ndarray) -> np.ndarray:
        scores = []
        for w in weights:
            if w.sum() <= 0:
                scores.append(0.0)
                continue
            averaged = curves.averaged(w[None])[0]
            low, high = averaged.min(), averaged.max()
            if high <= low:
                scores.append(0.0)
                continue
            scores.append(float(fit_sigmoid_scipy((averaged - low) / (high - low)).score(curves.threshold)[()]))
        return np.array(scores)

    return fitness


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=3000)
    parser.add_argument("--prompts", type=int, default=50)
    parser.add_argument("--population", type=int, default=300)
    parser.add_argument("--generations", type=int, default=300, help="generations per GA (default: 300)")
    parser.add_argument("--seed", type=int, default=0)
    add_round_options(parser, rounds=3)
    args = parser.parse_args()
    if args.quick:
        args.rounds, args.generations = 2, 5

    data = synthetic_similarities("late", args.frames, args.prompts, fps=10.0, seed=args.seed)
    curves = SimilarityCurves(data)
    settings = GASettings(population=args.population, generations=args.generations)
    print(f"T = {data.n_frames}, N = {data.n_prompts}, population {settings.population}, "
          f"generations {settings.generations}, seed {args.seed}; {args.rounds} rounds")
    plain = plain_fitness(curves)
    best = {}

    def ga(name, fitness):
        """A new GA on ``fitness`` as steps of one generation, its best weights so far in ``best[name]``."""
        def generations():
            for weights in evolve(fitness, data.n_prompts, settings, seed=args.seed):
                best[name] = weights
                yield
        return generations

    timings = interleave_steps(ga("plain", plain), ga("cookbot", curves.score), args.rounds)
    report(timings, "plain", "cookbot", per="GA")
    # Judge both winners by the reference (scipy) fit, so E means the same thing.
    plain_e, fast_e = (float(plain(best[name][None])[0]) for name in ("plain", "cookbot"))
    print(f"  best E: plain {plain_e:.2f}, cookbot {fast_e:.2f} ({100 * (fast_e / plain_e - 1):+.2f} %)")
    print(f"speed-up: {timings.ratio:.1f}x (median; target >= 50)")


if __name__ == "__main__":
    main()
