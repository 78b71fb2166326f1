r"""Search for curves on which `fit_sigmoids` misses the least-squares optimum, for the tests.

The property test `test_fit_is_never_worse_than_the_reference` compares each fit with scipy's,
which is itself a local method from a poor start: where both miss the optimum that test cannot
tell. This tool draws curves as that test draws them (`tests/test_sigmoid.py`'s `scaled_curve`),
finds each one's optimum by a global search (`best_known`: the squared error on a dense grid of
slopes and centres, then scipy polishing from the grid's best points, the fit and scipy's own
result) and writes, as JSON, every curve whose fit ends above that optimum, and a few of every
kind whose first Levenberg-Marquardt pass does (each kind a shape and the refits without which
the fit would miss too). `test_every_hard_curve_is_fitted_at_its_optimum` reads the file; a
curve the fit misses fails it until the fitter is mended.

    .venv/bin/python tools/hard_curves.py --curves 3000 --seed 2 --jobs 2 --keep tests/data/hard_curves.json \
        > /tmp/hard_curves.json && mv /tmp/hard_curves.json tests/data/

A curve once in the corpus stays (``--keep``): it is a case the fit once missed or needed a
refit for, and its optimum can only be lowered by a later search.
"""

from __future__ import annotations

import argparse
import functools
import importlib.util
import inspect
import json
import math
import multiprocessing
import sys
import warnings
from pathlib import Path

import numpy as np
from scipy.optimize import OptimizeWarning, curve_fit

from cookbot.perception import sigmoid as module
from cookbot.perception.sigmoid import fit_sigmoid_scipy, fit_sigmoids, frame_index, logit, sigmoid

ROOT = Path(__file__).resolve().parents[1]


@functools.cache
def _test_module():
    spec = importlib.util.spec_from_file_location("test_sigmoid", ROOT / "tests" / "test_sigmoid.py")
    test = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(test)
    return test


def sse(y: np.ndarray, alpha: float, beta: float) -> float:
    return float(np.sum((y - sigmoid(frame_index(y.size), alpha, beta)) ** 2))


def _grid(n_frames: int) -> tuple[np.ndarray, np.ndarray]:
    """Slopes from a hundredth of a rise per recording to 30 per frame, each with centres across
    the recording and with the centres that put its level at mid-recording from 0.02 to 0.98."""
    alphas = np.geomspace(1e-2 / n_frames, 30.0, 60)
    centres = np.linspace(0.0, 1.5 * n_frames, 101)
    levels = np.array([logit(p) for p in np.linspace(0.02, 0.98, 19)])
    placed = np.maximum((n_frames + 1) / 2 - levels[None, :] / alphas[:, None], 0.0)
    a = np.concatenate([np.repeat(alphas, centres.size), np.repeat(alphas, levels.size)])
    b = np.concatenate([np.tile(centres, alphas.size), placed.ravel()])
    return a, b


def _polish(y: np.ndarray, alpha: float, beta: float) -> tuple[float, float]:
    t = frame_index(y.size)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", OptimizeWarning)
            warnings.simplefilter("ignore", RuntimeWarning)  # the covariance of a flat valley, unused
            (a, b), _ = curve_fit(sigmoid, t, y, p0=(max(alpha, 1e-12), max(beta, 0.0)),
                                  bounds=([0.0, 0.0], [np.inf, np.inf]), max_nfev=2000,
                                  ftol=1e-14, xtol=1e-14, gtol=1e-14)
    except (RuntimeError, ValueError):
        return alpha, beta
    return float(a), float(b)


def best_known(y: np.ndarray, starts: list[tuple[float, float]], polished: int = 5) -> tuple[float, float, float]:
    """The lowest squared error found: scipy polishing the grid's `polished` best points and `starts`."""
    t = frame_index(y.size)
    a, b = _grid(y.size)
    errors = np.concatenate([((y - sigmoid(t, a[i:i + 512, None], b[i:i + 512, None])) ** 2).sum(axis=1)
                             for i in range(0, a.size, 512)])
    candidates = [(a[i], b[i]) for i in np.argsort(errors)[:polished]] + starts
    best = min((_polish(y, *start) for start in candidates), key=lambda fit: sse(y, *fit))
    return sse(y, *best), *best


def first_pass(y: np.ndarray) -> float:
    """The squared error of the fit before its refits (the coarse fit, then one Levenberg-Marquardt pass)."""
    curves, t = y[None], frame_index(y.size)
    options = {name: p.default for name, p in inspect.signature(fit_sigmoids).parameters.items() if name != "curves"}
    alpha, beta = module._coarse_fit(curves, t)
    _, _, error = module._levenberg_marquardt(curves, t, alpha, beta, **options)
    return float(error[0])


#: Each refit of `fit_sigmoids` turned off, as a replacement of the module's functions.
WITHOUT = {
    "other valley": {"_other_valley": lambda curves, t, alpha, beta: (alpha, beta, np.zeros(alpha.size, bool))},
    "grid restart": {"_restarts": lambda curves, t, real=module._restarts: real(curves, t)[1:]},
    "trend restart": {"_restarts": lambda curves, t, real=module._restarts: real(curves, t)[:1]},
}


def needs(y: np.ndarray, optimum: float, margin: float) -> list[str]:
    """The refits without which the fit of ``y`` ends above ``optimum``."""
    needed = []
    for name, replacements in WITHOUT.items():
        real = {attribute: getattr(module, attribute) for attribute in replacements}
        vars(module).update(replacements)
        try:
            fit = fit_sigmoids(y)
        finally:
            vars(module).update(real)
        if _above(sse(y, float(fit.alpha[0]), float(fit.beta[0])), optimum, y.size, margin):
            needed.append(name)
    return needed


def _above(error: float, optimum: float, n_frames: int, margin: float) -> bool:
    """Above the optimum by more than ``margin`` of it, and not both within 1e-5 rms
    (a step between two frames fits ever better as alpha grows: where a fit stops means nothing)."""
    return error > optimum * (1 + margin) + 1e-10 * n_frames


def draw(seed: int, n: int, shapes: list[str]) -> tuple:
    """Curve ``n``'s parameters as `scaled_curves` draws them, edges included as often as hypothesis tries them."""
    rng = np.random.default_rng([seed, n])
    shape = shapes[rng.integers(len(shapes))]
    edge = rng.random() < 0.15
    parameter = float(rng.choice([0.0, 1.0, 1e-10, 1 - 1e-10])) if edge else float(rng.random())
    noise = 1.0 if shape == "noise" else (0.0 if rng.random() < 0.1 else float(rng.uniform(0, 0.5)))
    return shape, int(rng.integers(20, 3001)), parameter, noise, int(rng.integers(1, 41)), int(rng.integers(2 ** 32))


def examine(parameters: tuple, margin: float, known: dict | None = None) -> dict | None:
    """The curve's record where its fit, or its first pass, ends above its optimum, else None;
    always a record for a curve ``known`` from an earlier corpus, whose optimum it may lower."""
    y = _test_module().scaled_curve(*parameters)
    fit, reference = fit_sigmoids(y), fit_sigmoid_scipy(y)
    ours = sse(y, float(fit.alpha[0]), float(fit.beta[0]))
    starts = [(float(fit.alpha[0]), float(fit.beta[0]))]
    if reference.ok:
        starts.append((float(reference.alpha), float(reference.beta)))
    optimum, alpha, beta = best_known(y, starts)
    if known is not None and known["optimum"] < optimum:
        optimum, alpha, beta = known["optimum"], known["alpha"], known["beta"]
    first = first_pass(y)
    if known is None and not _above(max(ours, first), optimum, y.size, margin):
        return None
    return {"curve": list(parameters), "optimum": optimum, "alpha": alpha, "beta": beta, "fit": ours,
            "first_pass": first, "scipy": sse(y, float(reference.alpha), float(reference.beta)) if reference.ok else None,
            "missed": _above(ours, optimum, y.size, margin), "needs": needs(y, optimum, margin)}


def corpus(found: list[dict], per_class: int) -> list[dict]:
    """Every curve the fit misses, and of those its refits rescue, for each shape and set of
    refits needed, the `per_class` whose first pass misses most (the shorter first among equals)."""
    classes: dict[tuple, list[dict]] = {}
    for record in found:
        if not record["missed"]:
            classes.setdefault((record["curve"][0], tuple(record["needs"])), []).append(record)
    chosen = [record for record in found if record["missed"]]
    for members in classes.values():
        members.sort(key=lambda r: (-math.floor(math.log10(r["first_pass"] / r["optimum"] - 1)), r["curve"][1]))
        chosen += members[:per_class]
    return chosen


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--curves", type=int, default=1000, help="how many curves to draw (default 1000)")
    parser.add_argument("--seed", type=int, default=0, help="the draw's seed (default 0)")
    parser.add_argument("--margin", type=float, default=1e-6,
                        help="relative excess over the optimum that counts as a miss (default 1e-6)")
    parser.add_argument("--jobs", type=int, default=1, help="processes to search with (default 1)")
    parser.add_argument("--per-class", type=int, default=3,
                        help="rescued curves kept per shape and refits needed (default 3)")
    parser.add_argument("--keep", type=Path, metavar="CORPUS",
                        help="an earlier corpus whose curves all stay, examined again (its searches are listed too)")
    args = parser.parse_args(argv)
    earlier = json.loads(args.keep.read_text()) if args.keep else {"searches": [], "curves": []}
    shapes = sorted(_test_module().CURVE_SHAPES)
    draws = [draw(args.seed, n, shapes) for n in range(args.curves)]
    with multiprocessing.Pool(args.jobs) as pool:
        kept = pool.starmap(examine, [(tuple(r["curve"]), args.margin, r) for r in earlier["curves"]], chunksize=4)
        found = [record for record in pool.starmap(examine, [(d, args.margin) for d in draws], chunksize=8) if record]
    missed = sum(record["missed"] for record in kept + found)
    print(f"{args.curves} curves: {len(found)} whose first pass misses the optimum; {len(kept)} kept; "
          f"{missed} whose fit misses it", file=sys.stderr)
    searches = earlier["searches"] + [{"seed": args.seed, "drawn": args.curves, "margin": args.margin}]
    new = [record for record in corpus(found, args.per_class) if record["curve"] not in [r["curve"] for r in kept]]
    records = ",\n".join(json.dumps(record) for record in sorted(kept + new, key=lambda r: r["curve"][:2]))
    print(f'{{"searches": {json.dumps(searches)}, "curves": [\n{records}\n]}}')
    return 0

if __name__ == "__main__":
    sys.exit(main())
