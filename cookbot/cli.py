"""The ``cookbot`` command.

Each subcommand is a small function taking parsed arguments; heavy modules
are imported inside them so ``cookbot --help`` answers at once. Bad input
raises `CookbotError`, which `main` prints as one line with exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cookbot import __version__
from cookbot.errors import CookbotError


def _probability(text: str) -> float:
    value = float(text)
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be between 0 and 1, got {text}")
    return value


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {text}")
    return value


def _non_negative(text: str) -> float:
    value = float(text)
    if not value >= 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return value


def _calibrate(args: argparse.Namespace) -> int:
    from cookbot.perception.calibration import calibrate
    from cookbot.perception.optimize import GASettings
    from cookbot.perception.similarity import load_similarities

    data = load_similarities(args.similarities)
    settings = GASettings(
        population=args.population, generations=args.generations,
        crossover_probability=args.crossover_probability, blend_alpha=args.blend_alpha,
        mutation_probability=args.mutation_probability, mutation_sigma=args.mutation_sigma,
        gene_mutation_probability=args.gene_mutation_probability, tournament_size=args.tournament_size)
    spec = calibrate(
        data, args.method, name=args.name or Path(args.out).stem, source=str(args.similarities),
        encoder=args.encoder, window_seconds=args.window, threshold=args.threshold,
        settings=settings, seed=args.seed)
    spec.save(args.out)
    fit = spec.fit
    if args.json:
        print(json.dumps({
            "E": fit.E, "alpha": fit.alpha, "beta": fit.beta, "sigma": fit.sigma,
            "alpha_per_second": fit.alpha_per_second, "beta_seconds": fit.beta_seconds,
            "weights": [p.weight for p in spec.prompts], "method": spec.calibration.method,
            "seconds": spec.calibration.seconds, "out": str(args.out)}))
    else:
        print(f"{spec.name}: {spec.calibration.method} on {data.n_frames} frames x {data.n_prompts} prompts "
              f"in {spec.calibration.seconds:.1f} s")
        print(f"  E = {fit.E:.2f}  (alpha = {fit.alpha_per_second:.4g}/s, beta = {fit.beta_seconds:.1f} s, "
              f"sigma = {fit.sigma:.4f})")
        for prompt in sorted(spec.prompts, key=lambda p: -p.weight)[:5]:
            print(f"  {prompt.weight:6.3f}  {prompt.polarity:+d}  {prompt.text}")
        print(f"wrote {args.out}")
    return 0


def _evaluate(args: argparse.Namespace) -> int:
    from cookbot.perception.calibration import evaluate
    from cookbot.perception.recognizer import load_recognizer
    from cookbot.perception.similarity import load_similarities

    spec = load_recognizer(args.recognizer)
    data = load_similarities(args.similarities)
    judgement = evaluate(spec, data, args.t_data, source=str(args.similarities))
    if args.plot:
        from cookbot.perception.plot import plot_judgement

        plot_judgement(judgement, args.plot, title=f"{spec.name} ({spec.calibration.method})")
    if args.json:
        print(json.dumps({"t_detected": judgement.t_detected, "t_data": judgement.t_data,
                          "t_diff": judgement.t_diff, "E": judgement.score}))
    else:
        detected = "never" if judgement.t_detected is None else f"{judgement.t_detected:.1f} s"
        line = f"{spec.name}: t_detected = {detected}"
        if judgement.t_data is not None:
            diff = "n/a (not detected)" if judgement.t_diff is None else f"{judgement.t_diff:.1f} s"
            line += f", t_data = {judgement.t_data:.1f} s, t_diff = {diff}"
        print(line + f", E = {judgement.score:.2f}")
    return 0


def _synthesize(args: argparse.Namespace) -> int:
    from cookbot.perception.similarity import save_similarities
    from cookbot.perception.synthetic import synthetic_similarities

    data = synthetic_similarities(args.shape, args.frames, args.prompts, args.fps, args.seed)
    save_similarities(args.out, data)
    print(f"wrote {args.out}: {data.n_frames} frames x {data.n_prompts} prompts, "
          f"'{args.shape}' change ending at t_data = {data.t_data:.1f} s")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cookbot",
        description="Run cooking recipes on a robot, and calibrate the vision-language state "
                    "recognizers their wait_until steps use.")
    parser.add_argument("--version", action="version", version=f"cookbot {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    cal = commands.add_parser(
        "calibrate", help="find prompt weights on one recording's similarities (no labels needed)",
        description="Find the prompt weights that make the weighted similarity follow the state "
                    "change like a sigmoid (the paper's E = alpha*beta/sigma), and write a recognizer file.")
    cal.add_argument("--similarities", required=True, type=Path, metavar="S.npz",
                     help="similarity file (T x N), as written by 'cookbot encode' or 'cookbot synthesize'")
    cal.add_argument("--method", choices=("ga", "one", "all"), default="ga",
                     help="ga: the paper's genetic algorithm (OPT); one: best single prompt; all: equal weights "
                          "(default: ga)")
    cal.add_argument("--out", required=True, type=Path, metavar="R.yaml", help="recognizer file to write")
    cal.add_argument("--name", help="recognizer name (default: the output file's stem)")
    cal.add_argument("--encoder", help="id of the encoder the similarities came from, recorded in the file")
    cal.add_argument("--window", type=_non_negative, default=3.0, metavar="SECONDS",
                     help="trailing moving-average window; 0 averages nothing, as for one frame per stir "
                          "(default: 3)")
    cal.add_argument("--threshold", type=_probability, default=0.8,
                     help="averaged scaled similarity at which the state counts as reached (default: 0.8)")
    cal.add_argument("--json", action="store_true", help="print one JSON object instead of a summary")
    ga = cal.add_argument_group("genetic algorithm (defaults: the paper's)")
    ga.add_argument("--seed", type=int, default=0, help="random seed; same seed, same weights (default: 0)")
    ga.add_argument("--population", type=_positive_int, default=300, help="individuals (default: 300)")
    ga.add_argument("--generations", type=int, default=300, help="generations (default: 300)")
    ga.add_argument("--crossover-probability", type=_probability, default=0.5, help="cxBlend rate (default: 0.5)")
    ga.add_argument("--blend-alpha", type=_non_negative, default=0.5, help="cxBlend alpha (default: 0.5)")
    ga.add_argument("--mutation-probability", type=_probability, default=0.2,
                    help="mutGaussian rate per individual (default: 0.2)")
    ga.add_argument("--mutation-sigma", type=_non_negative, default=0.1, help="mutGaussian sigma (default: 0.1)")
    ga.add_argument("--gene-mutation-probability", type=_probability, default=0.2,
                    help="mutGaussian indpb, per gene (default: 0.2)")
    ga.add_argument("--tournament-size", type=_positive_int, default=5, help="selTournament size (default: 5)")
    cal.set_defaults(run=_calibrate)

    ev = commands.add_parser(
        "evaluate", help="run a recognizer over a recording and report when it fires",
        description="Replay a recognizer on another recording's similarities, as it would run online: "
                    "print t_detected, t_diff against the annotated t_data, and E (for reference).")
    ev.add_argument("recognizer", type=Path, metavar="R.yaml", help="recognizer file from 'cookbot calibrate'")
    ev.add_argument("--similarities", required=True, type=Path, metavar="S.npz", help="similarity file to replay")
    ev.add_argument("--t-data", type=float, metavar="SECONDS",
                    help="annotated end of the state change (default: the file's t_data, if any)")
    ev.add_argument("--plot", type=Path, metavar="OUT.png",
                    help="draw raw value, average, sigmoid, detection and t_data, as the paper's figures")
    ev.add_argument("--json", action="store_true", help="print one JSON object instead of a line")
    ev.set_defaults(run=_evaluate)

    syn = commands.add_parser(
        "synthesize", help="write a synthetic similarity file with a known state change",
        description="Write a similarity file whose state follows one of the paper's four shapes, with "
                    "informative, weak and drifting prompts: for trying calibrate/evaluate without a camera.")
    syn.add_argument("--shape", choices=("gradual", "late", "early", "middle"), default="late",
                     help="(i) gradual, (ii) late as water boiling, (iii) early as egg frying, "
                          "(iv) middle as butter melting (default: late)")
    syn.add_argument("--frames", type=_positive_int, default=3000, help="T (default: 3000)")
    syn.add_argument("--prompts", type=_positive_int, default=50, help="N (default: 50)")
    syn.add_argument("--fps", type=float, default=10.0, help="frame rate (default: 10)")
    syn.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    syn.add_argument("--out", required=True, type=Path, metavar="S.npz", help="file to write")
    syn.set_defaults(run=_synthesize)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except CookbotError as err:
        print(f"cookbot: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("cookbot: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
