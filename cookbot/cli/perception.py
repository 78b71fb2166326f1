"""Commands that turn recordings into recognizers: calibrate, evaluate, encode, prompts, synthesize."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cookbot.cli.options import (
    ENCODER_HELP, MAX_SYNTHETIC_FRAMES, RECORDING_HELP, RECORDING_OPTIONS, add_encoding_options, add_input_options,
    figure_file, frame_count, frame_rate, non_negative, non_negative_int, output_file, positive, positive_int,
    printable_name, probability, refusing_options_of_another, stderr_console, threshold,
)
from cookbot.errors import CookbotError


def _encoded(args: argparse.Namespace, prompts=None, roi=None):
    """The similarities to work on: a similarity file, or a recording encoded now (with a progress bar)."""
    from cookbot.perception.similarity import load_similarities

    if args.similarities is not None:
        if args.recording is not None:
            raise CookbotError("give --similarities or --recording, not both")
        return load_similarities(args.similarities), str(args.similarities)
    if args.recording is None:
        raise CookbotError("give --similarities S.npz, or --recording PATH with --encoder SPEC")
    if args.encoder is None:
        raise CookbotError(f"{args.recording}: encoding a recording needs --encoder SPEC (e.g. openclip:ViT-B-32/PATH)")
    if prompts is None:
        if args.prompts is None:
            raise CookbotError(f"{args.recording}: encoding a recording needs --prompts P.yaml")
        from cookbot.perception.prompts import load_prompt_set

        prompts = load_prompt_set(args.prompts)
    return _encode_recording(args, prompts, roi), str(args.recording)


def _encode_recording(args: argparse.Namespace, prompts, roi):
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from cookbot.perception.encoders import load_encoder
    from cookbot.perception.encoding import EmbeddingCache, RegionOfInterest, default_cache_path, encode_recording
    from cookbot.media import open_recording

    recording = open_recording(args.recording, fps=args.fps, topic=args.topic, ros_distro=args.ros_distro)
    if roi is None and getattr(args, "roi", None):
        roi = RegionOfInterest.parse(args.roi)
    encoder = load_encoder(args.encoder, batch_size=args.batch_size)
    cache = None if args.no_cache else EmbeddingCache(args.cache or default_cache_path())
    columns = [TextColumn("encoding {task.description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn()]
    try:
        with Progress(*columns, transient=True, console=stderr_console()) as progress:
            task = progress.add_task(recording.name, total=recording.length)
            return encode_recording(recording, prompts, encoder, roi, cache, args.on_corrupt,
                                    lambda done: progress.advance(task, done))
    finally:
        if cache:
            cache.close()


def _calibration_inputs(args: argparse.Namespace) -> tuple[list, list[str]]:
    """Each --similarities and --recording given, encoded: the recordings to calibrate on, and their names."""
    given = [(path, None) for path in args.similarities or []] + [(None, path) for path in args.recording or []]
    encoded = [_encoded(argparse.Namespace(**{**vars(args), "similarities": similarities, "recording": recording}))
               for similarities, recording in given or [(None, None)]]
    return [data for data, _ in encoded], [source for _, source in encoded]


def _calibrate(args: argparse.Namespace) -> int:
    from cookbot.perception.calibration import calibrate, fit_caution
    from cookbot.perception.optimize import GASettings

    recordings, sources = _calibration_inputs(args)
    settings = GASettings(
        population=args.population, generations=args.generations,
        crossover_probability=args.crossover_probability, blend_alpha=args.blend_alpha,
        mutation_probability=args.mutation_probability, mutation_sigma=args.mutation_sigma,
        gene_mutation_probability=args.gene_mutation_probability, tournament_size=args.tournament_size)
    spec = calibrate(
        recordings, args.method, name=args.name or Path(args.out).stem, source=sources, window_seconds=args.window,
        threshold=args.threshold, settings=settings, seed=args.seed, look_at=args.look_at, baseline_seconds=args.baseline)
    caution = fit_caution(spec)
    # Weights chosen for their E that score 0 follow no change of this recording: they fire at once or never.
    # ALL takes its weights without E, which is often 0 for it (docs/recognition.md): a warning is enough.
    if spec.fit.E == 0 and args.method != "all":
        raise CookbotError(f"{spec.calibration.source}: {caution or 'E = 0'}; record from well before the change "
                           f"to well after it, with the changed and unchanged states the right way round; nothing "
                           f"written")
    spec.save(args.out)
    if caution:
        print(f"warning: {caution}", file=sys.stderr)
    fit = spec.fit
    if args.json:
        print(json.dumps({
            "E": fit.E, "alpha": fit.alpha, "beta": fit.beta, "sigma": fit.sigma,
            "alpha_per_second": fit.alpha_per_second, "beta_seconds": fit.beta_seconds,
            "weights": [p.weight for p in spec.prompts], "method": spec.calibration.method,
            "E_per_recording": [r.E for r in spec.calibration.recordings or []] or [fit.E],
            "baseline": spec.baseline.model_dump() if spec.baseline else None,
            "seconds": spec.calibration.seconds, "out": str(args.out)}))
    else:
        frames = " + ".join(str(data.n_frames) for data in recordings)
        print(f"{spec.name}: {spec.calibration.method} on {frames} frames x {len(spec.prompts)} prompts "
              f"in {spec.calibration.seconds:.1f} s")
        worst = f" (the worst of {len(recordings)}: {spec.calibration.source})" if len(recordings) > 1 else ""
        print(f"  E = {fit.E:.2f}{worst}  (alpha = {fit.alpha_per_second:.4g}/s, beta = {fit.beta_seconds:.1f} s, "
              f"sigma = {fit.sigma:.4f})")
        if spec.baseline:
            print(f"  baseline: the first {spec.baseline.seconds:g} s of each run; a_max follows it by "
                  f"{spec.baseline.follow:.2f}")
        for prompt in sorted(spec.prompts, key=lambda p: -p.weight)[:5]:
            print(f"  {prompt.weight:6.3f}  {prompt.polarity:+d}  {prompt.text}")
        print(f"wrote {args.out}")
    return 0


def _evaluate(args: argparse.Namespace) -> int:
    from cookbot.perception.calibration import evaluate
    from cookbot.perception.encoders import spec_of
    from cookbot.perception.encoding import RegionOfInterest
    from cookbot.perception.prompts import Prompt
    from cookbot.perception.recognizer import load_recognizer

    spec = load_recognizer(args.recognizer)
    if args.recording is not None and args.encoder is None and spec.encoder is not None:
        args.encoder = spec_of(spec.encoder)  # the recognizer's own, where no file of the user's names it
        if args.encoder is None:
            raise CookbotError(f"{args.recording}: {args.recognizer} was calibrated with '{spec.encoder}', "
                               f"which names no model to load by itself: give it with --encoder SPEC")
    prompts = [Prompt(text=p.text, polarity=p.polarity) for p in spec.prompts]
    data, source = _encoded(args, prompts, RegionOfInterest(*spec.roi) if spec.roi else None)
    judgement = evaluate(spec, data, args.t_data, source=source)
    if args.plot:
        from cookbot.perception.plot import plot_judgement

        plot_judgement(judgement, args.plot, title=f"{spec.name} ({spec.calibration.method})")
    if args.json:
        print(json.dumps({"t_detected": judgement.t_detected, "t_data": judgement.t_data,
                          "t_diff": judgement.t_diff, "E": judgement.score, "fit_inside": judgement.inside}))
    else:
        detected = "never" if judgement.t_detected is None else f"{judgement.t_detected:.1f} s"
        line = f"{spec.name}: t_detected = {detected}"
        if judgement.t_data is not None:
            diff = "n/a (not detected)" if judgement.t_diff is None else (
                f"{judgement.t_diff:.1f} s ({'early' if judgement.t_detected < judgement.t_data else 'late'})")
            line += f", t_data = {judgement.t_data:.1f} s, t_diff = {diff}"
        print(line + f", E = {judgement.score:.2f}"
              + ("" if judgement.inside else " (the fitted change lies outside this recording)"))
    return 0


def _encode(args: argparse.Namespace) -> int:
    from cookbot.perception.prompts import load_prompt_set
    from cookbot.perception.similarity import save_similarities

    data = _encode_recording(args, load_prompt_set(args.prompts), None)
    save_similarities(args.out, data)
    print(f"wrote {args.out}: {data.n_frames} frames x {data.n_prompts} prompts, encoder {data.encoder}")
    return 0


def _prompts_generate(args: argparse.Namespace) -> int:
    from pydantic import ValidationError

    from cookbot.perception.prompts import PromptSpec, generate_prompts, save_prompt_set

    fields = dict(object=args.object, container=args.container, changed=_words(args.changed),
                  unchanged=_words(args.unchanged), max_prompts=args.max)
    if args.articles is not None:
        fields["articles"] = [a.strip() for a in args.articles.split(",")]
    if args.form:
        fields["forms"] = args.form
    try:
        spec = PromptSpec(**fields)
    except ValidationError as err:
        first = err.errors()[0]
        raise CookbotError(f"prompt spec: field '{'.'.join(map(str, first['loc']))}': "
                           f"{first['msg'].removeprefix('Value error, ')}") from None
    prompts = generate_prompts(spec)
    save_prompt_set(args.out, prompts, spec)
    print(f"wrote {args.out}: {len(prompts)} prompts ({sum(p.polarity > 0 for p in prompts)} changed, "
          f"{sum(p.polarity < 0 for p in prompts)} unchanged)")
    return 0


def _words(text: str) -> list[str]:
    return [word.strip() for word in text.split(",") if word.strip()]


def _prompts_show(args: argparse.Namespace) -> int:
    from cookbot.perception.prompts import load_prompt_set

    for prompt in load_prompt_set(args.prompt_set):
        print(f"{prompt.polarity:+d}  {prompt.text}")
    return 0


def _synthesize(args: argparse.Namespace) -> int:
    from cookbot.perception.similarity import save_similarities
    from cookbot.perception.synthetic import synthetic_similarities

    data = synthetic_similarities(args.shape, args.frames, args.prompts, args.fps, args.seed)
    save_similarities(args.out, data)
    print(f"wrote {args.out}: {data.n_frames} frames x {data.n_prompts} prompts, "
          f"'{args.shape}' change ending at t_data = {data.t_data:.1f} s")
    return 0


def add_commands(commands: argparse._SubParsersAction) -> None:
    """Register calibrate, evaluate, encode, prompts and synthesize."""
    cal = commands.add_parser(
        "calibrate", help="find prompt weights on recordings of the state change (no labels needed)",
        description="Find the prompt weights that make the weighted similarity follow the state "
                    "change like a sigmoid (the paper's E = alpha*beta/sigma), and write a recognizer file. "
                    "On several recordings (repeat --recording or --similarities), one scaling is shared and "
                    "the weights are those whose worst recording fits best: they transfer to other kitchens.")
    add_input_options(cal, with_prompts=True, several=True)
    cal.add_argument("--method", choices=("ga", "one", "all"), default="ga",
                     help="ga: the paper's genetic algorithm (OPT); one: best single prompt; all: equal weights "
                          "(default: ga)")
    cal.add_argument("--out", required=True, type=output_file, metavar="R.yaml",
                     help="recognizer file to write (replaced if it exists)")
    cal.add_argument("--name", type=printable_name, help="recognizer name (default: the output file's stem)")
    cal.add_argument("--look-at", type=printable_name, metavar="OBJECT",
                     help="what the camera watches for this recognizer, e.g. pot; a backend that can aim its "
                          "camera aims it there (default: none, the camera stays as it is)")
    cal.add_argument("--window", type=non_negative, default=3.0, metavar="SECONDS",
                     help="trailing moving-average window; 0 averages nothing, as for one frame per stir "
                          "(default: 3)")
    cal.add_argument("--baseline", type=positive, metavar="SECONDS",
                     help="re-anchor the scaling on the first SECONDS of each run, while the state is known not "
                          "to have changed (dimmer light, more butter); the recognizer does not fire before "
                          "they are over. Use only where each wait starts well before the change (default: "
                          "off, the paper's fixed scaling)")
    cal.add_argument("--threshold", type=threshold, default=0.8,
                     help="averaged scaled similarity at which the state counts as reached (default: 0.8)")
    cal.add_argument("--json", action="store_true", help="print one JSON object instead of a summary")
    ga = cal.add_argument_group("genetic algorithm, --method ga only (defaults: the paper's)")
    ga_options = [
        ga.add_argument("--seed", type=non_negative_int, default=0,
                        help="random seed; same seed, same weights (default: 0)"),
        ga.add_argument("--population", type=positive_int, default=300, help="individuals (default: 300)"),
        ga.add_argument("--generations", type=non_negative_int, default=300, help="generations (default: 300)"),
        ga.add_argument("--crossover-probability", type=probability, default=0.5, help="cxBlend rate (default: 0.5)"),
        ga.add_argument("--blend-alpha", type=non_negative, default=0.5, help="cxBlend alpha (default: 0.5)"),
        ga.add_argument("--mutation-probability", type=probability, default=0.2,
                        help="mutGaussian rate per individual (default: 0.2)"),
        ga.add_argument("--mutation-sigma", type=non_negative, default=0.1, help="mutGaussian sigma (default: 0.1)"),
        ga.add_argument("--gene-mutation-probability", type=probability, default=0.2,
                        help="mutGaussian indpb, per gene (default: 0.2)"),
        ga.add_argument("--tournament-size", type=positive_int, default=5, help="selTournament size (default: 5)"),
    ]
    genetic = refusing_options_of_another(cal, _calibrate, "method", {option.dest: "ga" for option in ga_options})
    cal.set_defaults(run=refusing_options_of_another(cal, genetic, "recording", dict.fromkeys(RECORDING_OPTIONS)))

    ev = commands.add_parser(
        "evaluate", help="run a recognizer over a recording and report when it fires",
        description="Replay a recognizer on another recording's similarities, as it would run online: "
                    "print t_detected, t_diff against the annotated t_data, and E (for reference). A "
                    "--recording is encoded with the recognizer's own encoder unless --encoder names "
                    "another (or the checkpoint file of one of your own).")
    ev.add_argument("recognizer", type=Path, metavar="R.yaml", help="recognizer file from 'cookbot calibrate'")
    add_input_options(ev, with_prompts=False)
    ev.add_argument("--t-data", type=non_negative, metavar="SECONDS",
                    help="annotated end of the state change (default: the file's t_data, if any)")
    ev.add_argument("--plot", type=figure_file, metavar="OUT.png",
                    help="draw raw value, average, sigmoid, detection and t_data, as the paper's figures "
                         "(.png, .svg or .pdf)")
    ev.add_argument("--json", action="store_true", help="print one JSON object instead of a line")
    encoding = [option for option in RECORDING_OPTIONS if option not in ("prompts", "roi")]  # evaluate has neither
    ev.set_defaults(run=refusing_options_of_another(ev, _evaluate, "recording", dict.fromkeys(encoding)))

    enc = commands.add_parser(
        "encode", help="encode a recording against a prompt set into a similarity file",
        description="Score every frame of a recording against every prompt with a vision-language model. "
                    "Image embeddings are cached, so encoding again (with other prompts, too) is fast.")
    enc.add_argument("recording", type=Path, metavar="RECORDING", help=RECORDING_HELP)
    enc.add_argument("--prompts", required=True, type=Path, metavar="P.yaml", help="prompt set ('cookbot prompts generate')")
    enc.add_argument("--encoder", required=True, metavar="SPEC", help=ENCODER_HELP)
    enc.add_argument("--out", required=True, type=output_file, metavar="S.npz",
                     help="similarity file to write (replaced if it exists)")
    enc.add_argument("--roi", metavar="L,T,R,B", help="crop box in normalised coordinates, applied before encoding")
    add_encoding_options(enc)
    enc.set_defaults(run=_encode, similarities=None)

    prompts = commands.add_parser("prompts", help="build and list prompt sets",
                                  description="Build prompt sets the way the paper did, and list them.")
    prompt_commands = prompts.add_subparsers(dest="prompts_command", required=True, metavar="COMMAND")
    gen = prompt_commands.add_parser(
        "generate", help="expand object, container and state words into up to 50 prompts",
        description="Every combination of article, state word and form becomes a prompt: "
                    "'the boiled water in the pot' (+1), 'water that is not boiling in the pot' (-1).")
    gen.add_argument("--object", required=True, help="what changes, e.g. water")
    gen.add_argument("--container", help="where it is, e.g. pot")
    gen.add_argument("--changed", required=True, metavar="WORDS", help="comma-separated words once changed: boiled,boiling")
    gen.add_argument("--unchanged", required=True, metavar="WORDS",
                     help="comma-separated words before the change: 'unboiled,not boiling'")
    gen.add_argument("--articles", metavar="LIST", help="comma-separated articles, empty for none (default: a,the,this,that,)")
    gen.add_argument("--form", action="append", metavar="TEMPLATE",
                     help="a form with {article} {state} {object} {container}; repeat for several "
                          "(default: the paper's three)")
    gen.add_argument("--max", type=positive_int, default=50, help="at most this many prompts (default: 50)")
    gen.add_argument("--out", required=True, type=output_file, metavar="P.yaml",
                     help="prompt-set file to write (replaced if it exists)")
    gen.set_defaults(run=_prompts_generate)
    show = prompt_commands.add_parser("show", help="list a prompt set with polarities")
    show.add_argument("prompt_set", type=Path, metavar="P.yaml")
    show.set_defaults(run=_prompts_show)

    syn = commands.add_parser(
        "synthesize", help="write a synthetic similarity file with a known state change",
        description="Write a similarity file whose state follows one of the paper's four shapes, with "
                    "informative, weak and drifting prompts: for trying calibrate/evaluate without a camera.")
    syn.add_argument("--shape", choices=("gradual", "late", "early", "middle"), default="late",
                     help="(i) gradual, (ii) late as water boiling, (iii) early as egg frying, "
                          "(iv) middle as butter melting (default: late)")
    syn.add_argument("--frames", type=frame_count, default=3000, help=f"T, 2 to {MAX_SYNTHETIC_FRAMES:,} (default: 3000)")
    syn.add_argument("--prompts", type=positive_int, default=50, help="N (default: 50)")
    syn.add_argument("--fps", type=frame_rate, default=10.0, help="frame rate (default: 10)")
    syn.add_argument("--seed", type=non_negative_int, default=0, help="random seed (default: 0)")
    syn.add_argument("--out", required=True, type=output_file, metavar="S.npz",
                     help="file to write (replaced if it exists)")
    syn.set_defaults(run=_synthesize)
