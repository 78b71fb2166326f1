"""The paper's GA with a plain fitness (one scipy curve_fit per individual) against cookbot's batched one.

Same matrix (T = 3000 at 10 fps, N = 50), same DEAP operators, population,
generations and seed; prints both times, their ratio and both best E.
Target (issue 2): at least 50x faster, best E no worse than 2 % below plain.

    python benchmarks/ga_speed.py                  # paper settings, about 3 minutes
    python benchmarks/ga_speed.py --generations 30 # a quick look
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from cookbot.perception.curves import SimilarityCurves
from cookbot.perception.optimize import GASettings, optimize_ga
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
    parser.add_argument("--generations", type=int, default=300)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    data = synthetic_similarities("late", args.frames, args.prompts, fps=10.0, seed=args.seed)
    curves = SimilarityCurves(data)
    settings = GASettings(population=args.population, generations=args.generations)
    print(f"T = {data.n_frames}, N = {data.n_prompts}, population {settings.population}, "
          f"generations {settings.generations}, seed {args.seed}")

    results = {}
    for name, fitness in (("cookbot", curves.score), ("plain", plain_fitness(curves))):
        started = time.perf_counter()
        best = optimize_ga(fitness, data.n_prompts, settings, seed=args.seed)
        seconds = time.perf_counter() - started
        # Judge both winners by the reference (scipy) fit, so E means the same thing.
        reference_e = float(plain_fitness(curves)(best[None])[0])
        results[name] = (seconds, reference_e)
        print(f"{name:8s} {seconds:8.1f} s   best E = {reference_e:.2f}")

    (fast_s, fast_e), (plain_s, plain_e) = results["cookbot"], results["plain"]
    print(f"speed-up: {plain_s / fast_s:.1f}x   best E: {100 * (fast_e / plain_e - 1):+.2f} % against plain")


if __name__ == "__main__":
    main()
