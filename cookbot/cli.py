"""The ``cookbot`` command.

Each subcommand is a small function taking parsed arguments; heavy modules
are imported inside them so ``cookbot --help`` answers at once. Bad input
raises `CookbotError`, which `main` prints as one line with exit status 2.
"""

from __future__ import annotations

import argparse
import json
import os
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
    from cookbot.perception.recordings import open_recording

    recording = open_recording(args.recording, fps=args.fps, topic=args.topic)
    if roi is None and getattr(args, "roi", None):
        roi = RegionOfInterest.parse(args.roi)
    encoder = load_encoder(args.encoder, batch_size=args.batch_size)
    cache = None if args.no_cache else EmbeddingCache(args.cache or default_cache_path())
    columns = [TextColumn("encoding {task.description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn()]
    try:
        with Progress(*columns, transient=True, console=_stderr_console()) as progress:
            task = progress.add_task(recording.name, total=recording.length)
            return encode_recording(recording, prompts, encoder, roi, cache, args.on_corrupt,
                                    lambda done: progress.advance(task, done))
    finally:
        if cache:
            cache.close()


def _stderr_console():
    from rich.console import Console

    return Console(stderr=True)


def _calibrate(args: argparse.Namespace) -> int:
    from cookbot.perception.calibration import calibrate
    from cookbot.perception.optimize import GASettings

    data, source = _encoded(args)
    settings = GASettings(
        population=args.population, generations=args.generations,
        crossover_probability=args.crossover_probability, blend_alpha=args.blend_alpha,
        mutation_probability=args.mutation_probability, mutation_sigma=args.mutation_sigma,
        gene_mutation_probability=args.gene_mutation_probability, tournament_size=args.tournament_size)
    spec = calibrate(
        data, args.method, name=args.name or Path(args.out).stem, source=source, window_seconds=args.window, threshold=args.threshold,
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
    from cookbot.perception.encoding import RegionOfInterest
    from cookbot.perception.prompts import Prompt
    from cookbot.perception.recognizer import load_recognizer

    spec = load_recognizer(args.recognizer)
    prompts = [Prompt(text=p.text, polarity=p.polarity) for p in spec.prompts]
    data, source = _encoded(args, prompts, RegionOfInterest(*spec.roi) if spec.roi else None)
    judgement = evaluate(spec, data, args.t_data, source=source)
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
        raise CookbotError(f"prompt spec: field '{'.'.join(map(str, first['loc']))}': {first['msg']}") from None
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


def _validate(args: argparse.Namespace) -> int:
    from cookbot.recipe.loader import load_recipe, walk_steps
    from cookbot.yamlsource import SourceErrors

    failed = False
    for path in args.recipes:
        try:
            loaded = load_recipe(path)
        except SourceErrors as err:
            print(err, file=sys.stderr)
            failed = True
            continue
        except CookbotError as err:
            print(f"cookbot: error: {err}", file=sys.stderr)
            failed = True
            continue
        steps = sum(1 for _ in walk_steps(loaded.recipe.steps, ()))
        print(f"{path}: valid ({steps} steps, {len(loaded.recipe.recognizers)} recognizers)")
    return 2 if failed else 0


def _graph(args: argparse.Namespace) -> int:
    from cookbot.recipe.compiler import compile_recipe, graph
    from cookbot.recipe.loader import load_recipe

    print(graph(compile_recipe(load_recipe(args.recipe)), args.format))
    return 0


def _schema(args: argparse.Namespace) -> int:
    from cookbot.recipe.schema import recipe_json_schema

    print(json.dumps(recipe_json_schema(), indent=2))
    return 0


def _replay_backend(args: argparse.Namespace, loaded):
    from cookbot.hal.replay import ReplayBackend
    from cookbot.perception.recordings import open_recording

    default, recordings = None, {}
    for entry in args.frames or []:
        name, sep, path = entry.partition("=")
        if sep and name in loaded.recipe.recognizers:
            recordings[name] = open_recording(path)
        elif sep and not Path(entry).exists():
            raise CookbotError(f"--frames {entry}: '{name}' is not a recognizer of this recipe "
                               f"({', '.join(loaded.recipe.recognizers) or 'it has none'})")
        else:
            default = open_recording(entry)
    return ReplayBackend(recordings, default, speed=args.speed)


def _backend(args: argparse.Namespace, loaded):
    if args.backend == "replay":
        return _replay_backend(args, loaded)
    if args.backend == "ros2":
        import importlib.util

        from cookbot.hal.ros2.config import load_robot_config

        if args.config is None:
            raise CookbotError("--backend ros2 needs --config ROBOT.yaml (see docs/ros2.md)")
        config = load_robot_config(args.config)
        if importlib.util.find_spec("rclpy") is None:
            raise CookbotError("--backend ros2 needs rclpy from ROS 2 Jazzy: install ROS 2 Jazzy and "
                               "'source /opt/ros/jazzy/setup.bash' before running cookbot")
        from cookbot.hal.ros2.backend import Ros2Backend

        return Ros2Backend(config)
    from cookbot.hal.sim.backend import SimBackend

    return SimBackend(seed=args.seed, gui=args.gui)


def _run(args: argparse.Namespace) -> int:
    from cookbot.executive.journal import Journal
    from cookbot.executive.run import run
    from cookbot.executive.state import Context, Outcome
    from cookbot.executive.view import LiveView, PlainView
    from cookbot.perception.encoders import load_encoder
    from cookbot.perception.encoding import EmbeddingCache, default_cache_path
    from cookbot.perception.recognizer import load_recognizer
    from cookbot.perception.watcher import Watcher
    from cookbot.recipe.compiler import compile_recipe
    from cookbot.recipe.loader import load_recipe

    loaded = load_recipe(args.recipe)
    backend = _backend(args, loaded)
    watchers = {}
    if loaded.recognizer_files:
        spec = args.encoder or loaded.recipe.encoder
        if spec is None:
            raise CookbotError(f"{args.recipe}: name the encoder its recognizers need, with 'encoder:' in the "
                               f"recipe or --encoder SPEC")
        base = None if args.encoder else loaded.path.parent
        encoder = load_encoder(spec, base=base)
        cache = EmbeddingCache(args.cache or default_cache_path())
        try:
            watchers = {name: Watcher(load_recognizer(file), encoder, cache)
                        for name, file in loaded.recognizer_files.items()}
        finally:
            cache.close()
    root = compile_recipe(loaded, watchers)
    journal = Journal(backend.clock, args.log)
    if hasattr(backend, "report_truth"):  # the sim writes its ground truth into the journal
        backend.journal = journal
    ctx = Context(backend, journal, camera_timeout=args.camera_timeout)
    live = not args.plain and sys.stdout.isatty()
    view = LiveView(root, ctx) if live else PlainView()
    journal.listeners.append(view)
    try:
        with backend:
            if live:
                with view:
                    outcome, reason = run(root, ctx, str(args.recipe))
            else:
                outcome, reason = run(root, ctx, str(args.recipe))
    finally:
        journal.close()
    fired = [e for e in journal.events if e["event"] == "recognized"]
    for event in fired:
        print(f"{event['recognizer']} fired at t = {event['t']:.1f} s")
    line = f"{loaded.recipe.name}: {outcome.value} at t = {backend.clock.now():.1f} s"
    print(line + (f" ({reason})" if reason else ""))
    return {Outcome.SUCCEEDED: 0, Outcome.PREEMPTED: 130}.get(outcome, 1)


def _sim_record(args: argparse.Namespace) -> int:
    from rich.progress import BarColumn, Progress, TextColumn

    from cookbot.hal.sim.scenarios import record

    if args.out.exists() and any(args.out.iterdir()):
        raise CookbotError(f"{args.out}: already exists and is not empty; choose another --out")
    columns = [TextColumn("recording {task.description}"), BarColumn(), TextColumn("t = {task.completed:.0f} s")]
    try:
        with Progress(*columns, transient=True, console=_stderr_console()) as progress:
            task = progress.add_task(args.scenario, total=None)
            folder = record(args.scenario, args.seed, args.out, fps=args.fps, size=args.size,
                            progress=lambda t: progress.update(task, completed=t))
    except BaseException:
        import shutil

        shutil.rmtree(args.out, ignore_errors=True)  # nothing half-done is left behind
        raise
    from cookbot.perception.recordings import open_recording

    recording = open_recording(folder)
    print(f"wrote {folder}: {recording.length} frames, t_data = {recording.t_data:.1f} s")
    return 0


def _train_encoder(args: argparse.Namespace) -> int:
    from cookbot.hal.sim.encoder_training import train

    train(args.out, seed=args.seed, seeds=args.scene_seeds, states=args.states, steps=args.steps,
          batch=args.batch_size, log=lambda line: print(line, flush=True))
    return 0


def _synthesize(args: argparse.Namespace) -> int:
    from cookbot.perception.similarity import save_similarities
    from cookbot.perception.synthetic import synthetic_similarities

    data = synthetic_similarities(args.shape, args.frames, args.prompts, args.fps, args.seed)
    save_similarities(args.out, data)
    print(f"wrote {args.out}: {data.n_frames} frames x {data.n_prompts} prompts, "
          f"'{args.shape}' change ending at t_data = {data.t_data:.1f} s")
    return 0


RECORDING_HELP = ("image folder (frames.csv timestamps or --fps), video file, or rosbag2 "
                  "(folder, .mcap or .db3; --topic)")
ENCODER_HELP = ("openclip:ARCH/TAG (downloads once), openclip:ARCH/CHECKPOINT.pt, "
                "openclip:CONFIG.json/CHECKPOINT.pt, or imagebind:huge")


def _add_encoding_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("reading and encoding recordings")
    group.add_argument("--fps", type=float, help="frame rate of an image folder without frames.csv")
    group.add_argument("--topic", help="camera topic of a rosbag2 (needed when it has several)")
    group.add_argument("--batch-size", type=_positive_int, default=16, help="frames per model call (default: 16)")
    group.add_argument("--cache", type=Path, metavar="FILE",
                       help="embedding cache (default: $COOKBOT_CACHE/embeddings.sqlite or ~/.cache/cookbot)")
    group.add_argument("--no-cache", action="store_true", help="neither read nor write the embedding cache")
    group.add_argument("--on-corrupt", choices=("skip", "fail"), default="skip",
                       help="a frame that does not decode: report and skip it, or stop (default: skip)")


def _add_input_options(parser: argparse.ArgumentParser, with_prompts: bool) -> None:
    group = parser.add_argument_group("input: a similarity file, or a recording encoded on the fly")
    group.add_argument("--similarities", type=Path, metavar="S.npz",
                       help="similarity file (T x N) from 'cookbot encode' or 'cookbot synthesize'")
    group.add_argument("--recording", type=Path, metavar="PATH", help=RECORDING_HELP)
    if with_prompts:
        group.add_argument("--prompts", type=Path, metavar="P.yaml", help="prompt set to encode the recording against")
        group.add_argument("--roi", metavar="L,T,R,B", help="crop box in normalised coordinates, kept in the recognizer")
    group.add_argument("--encoder", metavar="SPEC", help=ENCODER_HELP)
    _add_encoding_options(parser)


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
    _add_input_options(cal, with_prompts=True)
    cal.add_argument("--method", choices=("ga", "one", "all"), default="ga",
                     help="ga: the paper's genetic algorithm (OPT); one: best single prompt; all: equal weights "
                          "(default: ga)")
    cal.add_argument("--out", required=True, type=Path, metavar="R.yaml", help="recognizer file to write")
    cal.add_argument("--name", help="recognizer name (default: the output file's stem)")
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
    _add_input_options(ev, with_prompts=False)
    ev.add_argument("--t-data", type=float, metavar="SECONDS",
                    help="annotated end of the state change (default: the file's t_data, if any)")
    ev.add_argument("--plot", type=Path, metavar="OUT.png",
                    help="draw raw value, average, sigmoid, detection and t_data, as the paper's figures")
    ev.add_argument("--json", action="store_true", help="print one JSON object instead of a line")
    ev.set_defaults(run=_evaluate)

    enc = commands.add_parser(
        "encode", help="encode a recording against a prompt set into a similarity file",
        description="Score every frame of a recording against every prompt with a vision-language model. "
                    "Image embeddings are cached, so encoding again (with other prompts, too) is fast.")
    enc.add_argument("recording", type=Path, metavar="RECORDING", help=RECORDING_HELP)
    enc.add_argument("--prompts", required=True, type=Path, metavar="P.yaml", help="prompt set ('cookbot prompts generate')")
    enc.add_argument("--encoder", required=True, metavar="SPEC", help=ENCODER_HELP)
    enc.add_argument("--out", required=True, type=Path, metavar="S.npz", help="similarity file to write")
    enc.add_argument("--roi", metavar="L,T,R,B", help="crop box in normalised coordinates, applied before encoding")
    _add_encoding_options(enc)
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
    gen.add_argument("--max", type=_positive_int, default=50, help="at most this many prompts (default: 50)")
    gen.add_argument("--out", required=True, type=Path, metavar="P.yaml", help="prompt-set file to write")
    gen.set_defaults(run=_prompts_generate)
    show = prompt_commands.add_parser("show", help="list a prompt set with polarities")
    show.add_argument("prompt_set", type=Path, metavar="P.yaml")
    show.set_defaults(run=_prompts_show)

    run_ = commands.add_parser(
        "run", help="run a recipe on a backend (replay: a dry run on recorded frames)",
        description="Compile a recipe into a state machine and run it. Any end other than success "
                    "(a fault, a timeout with on_timeout: abort, Ctrl-C, SIGTERM) switches every burner off and "
                    "moves the arms to a safe pose first. Exit status: 0 succeeded, 1 aborted or failed, "
                    "130 stopped by a signal, 2 bad input.")
    run_.add_argument("recipe", type=Path, metavar="RECIPE.yaml")
    run_.add_argument("--backend", choices=("replay", "sim", "ros2"), default="replay",
                      help="replay: recorded frames, nothing performed (default: replay)")
    run_.add_argument("--frames", action="append", metavar="[NAME=]PATH",
                      help="replay: a recording for every wait_until, or NAME=PATH for one recognizer; repeatable")
    run_.add_argument("--config", type=Path, metavar="ROBOT.yaml", help="ros2: the robot config (docs/ros2.md)")
    run_.add_argument("--seed", type=int, default=0, help="sim: the kitchen's variation (default: 0)")
    run_.add_argument("--gui", action="store_true", help="sim: show PyBullet's window")
    run_.add_argument("--speed", type=float, metavar="FACTOR",
                      help="replay: virtual seconds per real second, 1 for real time (default: as fast as possible)")
    run_.add_argument("--encoder", metavar="SPEC", help="override the recipe's encoder (" + ENCODER_HELP + ")")
    run_.add_argument("--log", type=Path, metavar="FILE.jsonl", help="append the run journal (JSON lines) here")
    run_.add_argument("--camera-timeout", type=float, default=5.0, metavar="SECONDS",
                      help="a camera with no frame for this long is a fault (default: 5)")
    run_.add_argument("--cache", type=Path, metavar="FILE", help="embedding cache for prompt texts")
    run_.add_argument("--plain", action="store_true", help="one line per event even on a terminal")
    run_.set_defaults(run=_run)

    val = commands.add_parser("validate", help="check recipes and report every error as file:line:column",
                              description="Check recipes without running them: every error is reported, "
                                          "each as file:line:column: message; exit 2 if any.")
    val.add_argument("recipes", nargs="+", type=Path, metavar="RECIPE.yaml")
    val.set_defaults(run=_validate)

    gr = commands.add_parser("graph", help="draw a recipe's compiled state machine",
                             description="Print the compiled state machine as Mermaid or Graphviz dot.")
    gr.add_argument("recipe", type=Path, metavar="RECIPE.yaml")
    gr.add_argument("--format", choices=("mermaid", "dot"), default="mermaid", help="(default: mermaid)")
    gr.set_defaults(run=_graph)

    sch = commands.add_parser("schema", help="print the recipe language as JSON Schema (for editors)")
    sch.set_defaults(run=_schema)

    sim = commands.add_parser("sim", help="the PyBullet PR2 kitchen: record the paper's state changes",
                              description="The simulated PR2 kitchen.")
    sim_commands = sim.add_subparsers(dest="sim_command", required=True, metavar="COMMAND")
    rec = sim_commands.add_parser(
        "record", help="record one of the paper's four state changes, with its t_data",
        description="Heat, watch and record one state change with the head camera. The seed varies burner "
                    "power, starting temperature, amounts, lighting, camera pose and placement, so two seeds "
                    "make a fair optimisation/evaluation pair. Onion frames come one per stir.")
    rec.add_argument("--scenario", required=True,
                     choices=("water_boiling", "butter_melting", "egg_frying", "onion_stir_frying"))
    rec.add_argument("--seed", type=int, default=0, help="(default: 0)")
    rec.add_argument("--out", required=True, type=Path, metavar="DIR", help="recording folder to write")
    rec.add_argument("--fps", type=float, default=10.0, help="frames per simulated second (default: 10)")
    rec.add_argument("--size", type=_positive_int, default=224, help="image width and height (default: 224)")
    rec.set_defaults(run=_sim_record)

    tr = commands.add_parser(
        "train-encoder", help="train the small sim image-text model (openclip:cookbot-sim) on the CPU",
        description="Render every sim scene over its whole state range with many seeds, caption each frame "
                    "from the simulator's ground truth (synonyms, articles, negations, containers, distractors), "
                    "and train a small OpenCLIP model with the contrastive loss. A model of simulator images, "
                    "for the sim and tests: not a substitute for CLIP or ImageBind on a real robot.")
    tr.add_argument("--out", type=Path, default=Path("weights"), help="folder for cookbot-sim.json/.pt "
                                                                      "(default: weights)")
    tr.add_argument("--seed", type=int, default=0, help="(default: 0)")
    tr.add_argument("--scene-seeds", type=_positive_int, default=24, help="variations per scene (default: 24)")
    tr.add_argument("--states", type=_positive_int, default=60, help="random states per variation (default: 60)")
    tr.add_argument("--steps", type=_positive_int, default=700, help="training steps (default: 700)")
    tr.add_argument("--batch-size", type=_positive_int, default=128, help="(default: 128)")
    tr.set_defaults(run=_train_encoder)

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
        from cookbot.yamlsource import SourceErrors

        print(err if isinstance(err, SourceErrors) else f"cookbot: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("cookbot: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into `head` and the like: not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    sys.exit(main())
