"""Commands on recipes: run, validate, graph, schema, report."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cookbot.cli.options import (
    ENCODER_HELP, add_recording_options, figure_file, non_negative_int, positive, refusing_options_of_another,
)
from cookbot.errors import CookbotError
from cookbot.limits import hides_characters, printable


def _assignment(text: str) -> tuple[str, str]:
    """``NAME=VALUE`` for ``--set``; the value is read as the parameter's type when the recipe is loaded."""
    name, sep, value = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"{text!r} is not NAME=VALUE (e.g. --set burner=back_left)")
    if hides_characters(text):
        raise argparse.ArgumentTypeError(f"{text!r} holds a control or invisible character")
    return name, value


def _params(args: argparse.Namespace) -> dict[str, str]:
    """Each ``--set`` as name -> text; a name set twice is refused, not decided by its last value."""
    params: dict[str, str] = {}
    for name, value in args.set or []:
        if name in params:
            raise CookbotError(f"--set {name} is given twice ({params[name]!r}, then {value!r}): give it once")
        params[name] = value
    return params


def _vocabulary(args: argparse.Namespace):
    """The names the backend knows: the sim's kitchen, or the ros2 robot config's (None for a replay)."""
    if args.backend == "sim":
        from cookbot.hal.sim.backend import VOCABULARY

        return VOCABULARY
    if args.backend == "ros2":
        from cookbot.hal.ros2.config import load_robot_config

        return load_robot_config(_config_path(args)).vocabulary()
    return None


#: The run options that one backend alone reads, by their dest: given with another they would be ignored.
_BACKEND_OF_OPTION = {"frames": "replay", "fps": "replay", "topic": "replay", "ros_distro": "replay",
                      "speed": "replay", "seed": "sim", "gui": "sim", "config": "ros2"}


def _config_path(args: argparse.Namespace) -> Path:
    if args.config is None:
        raise CookbotError("--backend ros2 needs --config ROBOT.yaml (see docs/ros2.md)")
    return args.config


def _validate(args: argparse.Namespace) -> int:
    from cookbot.recipe.loader import load_recipe, walk_steps
    from cookbot.yamlsource import SourceErrors

    failed, vocabulary = False, _vocabulary(args)
    for path in args.recipes:
        try:
            loaded = load_recipe(path, vocabulary, args.backend or "", _params(args))
        except SourceErrors as err:
            print(err, file=sys.stderr)
            failed = True
            continue
        except CookbotError as err:
            print(f"cookbot: error: {err}", file=sys.stderr)
            failed = True
            continue
        steps, recognizers = sum(1 for _ in walk_steps(loaded.recipe.steps, ())), len(loaded.recipe.recognizers)
        print(f"{path}: valid ({steps} step{'s' * (steps != 1)}, {recognizers} recognizer{'s' * (recognizers != 1)})")
    return 2 if failed else 0


def _graph(args: argparse.Namespace) -> int:
    from cookbot.executive.graph import graph
    from cookbot.recipe.compiler import compile_recipe
    from cookbot.recipe.loader import load_recipe

    print(graph(compile_recipe(load_recipe(args.recipe, params=_params(args))), args.format))
    return 0


def _report(args: argparse.Namespace) -> int:
    from cookbot.executive.report import draw, read_journal, summarize

    summary = summarize(read_journal(args.journal))
    draw(summary, args.out)
    print(f"wrote {args.out}: {printable(summary.recipe) or 'a run'} ({printable(summary.outcome)}), "
          f"{len(summary.series)} recognizers, {len(summary.bars)} steps and burner settings on "
          f"{len(summary.lanes)} lanes")
    return 0


def _schema(args: argparse.Namespace) -> int:
    from cookbot.recipe.schema import recipe_json_schema

    print(json.dumps(recipe_json_schema(), indent=2))
    return 0


def _replay_backend(args: argparse.Namespace, loaded):
    from cookbot.hal.replay import ReplayBackend
    from cookbot.media import open_recording

    def opened(path: str):
        """The recording, refused now if it holds no frames: not when its wait_until starts, with a burner on."""
        recording = open_recording(path, fps=args.fps, topic=args.topic, ros_distro=args.ros_distro)
        if recording.length == 0:
            raise CookbotError(f"{path}: the recording holds no frames")
        return recording

    default, recordings, given = None, {}, {}
    for entry in args.frames or []:
        name, sep, path = entry.partition("=")
        named = bool(sep) and name in loaded.recipe.recognizers
        if sep and not named and not Path(entry).exists():
            raise CookbotError(f"--frames {entry}: '{name}' is not a recognizer of this recipe "
                               f"({', '.join(loaded.recipe.recognizers) or 'it has none'})")
        key = name if named else None
        if key in given:  # the last would win unsaid
            which = f"recognizer '{key}'" if named else "every wait_until"
            raise CookbotError(f"--frames {given[key]} and --frames {entry} are both for {which}: give one")
        given[key] = entry
        if named:
            recordings[name] = opened(path)
        else:
            default = opened(entry)
    return ReplayBackend(recordings, default, speed=args.speed)


def _robot_config(args: argparse.Namespace):
    """The ros2 backend's robot config, read, and ROS 2 found, before anything loads: every config error at
    once, not after the encoder's model has loaded."""
    import importlib.util

    from cookbot.hal.ros2.config import load_robot_config

    config = load_robot_config(_config_path(args))
    if importlib.util.find_spec("rclpy") is None:
        raise CookbotError("--backend ros2 needs rclpy from ROS 2 Jazzy: pip install -e '.[ros2]' and run "
                           "'cookbot ros2 setup', or 'source /opt/ros/jazzy/setup.bash' (docs/ros2.md)")
    if importlib.util.find_spec("control_msgs") is None:
        raise CookbotError("--backend ros2 needs the control_msgs interfaces: run 'cookbot ros2 setup' "
                           "(docs/ros2.md)")
    return config


def _backend(args: argparse.Namespace, loaded, watchers: dict, config):
    if args.backend == "replay":
        return _replay_backend(args, loaded)
    if args.backend == "ros2":
        from cookbot.hal.ros2.backend import Ros2Backend

        return Ros2Backend(config)
    from cookbot.hal.sim.backend import SimBackend

    needs = loaded.recipe.needs
    frame_size = max((watcher.frame_size for watcher in watchers.values()), default=None)  # the camera renders for it
    return SimBackend(seed=args.seed, gui=args.gui, frame_size=frame_size,
                      **({"items": frozenset(needs)} if needs else {}))


def _operator(args: argparse.Namespace, backend):
    """Whom a confirm step asks: no one with --yes (every answer yes), else the backend's own operator
    (a robot's, over ROS 2) if it has one, else the person at this terminal."""
    from cookbot.hal.operators import AutoOperator, TerminalOperator

    if args.yes:
        return AutoOperator()
    return getattr(backend, "operator", None) or TerminalOperator()


def _run(args: argparse.Namespace) -> int:
    from cookbot.executive.journal import JournalFile
    from cookbot.executive.run import signal_exit_status
    from cookbot.executive.state import Outcome
    from cookbot.executive.view import LiveView, PlainView
    from cookbot.recipe.loader import load_recipe
    from cookbot.runner import RecipeRun, load_watchers

    config = _robot_config(args) if args.backend == "ros2" else None
    loaded = load_recipe(args.recipe, config.vocabulary() if config else _vocabulary(args), args.backend,
                         _params(args))
    log = JournalFile(args.log) if args.log else None  # a bad or busy --log fails before anything loads
    try:
        # Before the backend: the sim renders at their encoder's size. A run encodes one frame at a time, for
        # which one torch thread is fastest, and leaves the other cores to the renderer (docs/sim.md) or to
        # ROS 2's threads: torch's spinning workers beside them made each frame 80 times slower over DDS.
        watchers = load_watchers(loaded, args.encoder, args.cache, threads=1)
        backend = _backend(args, loaded, watchers, config)
        recipe_run = RecipeRun(loaded, backend, watchers, log, args.camera_timeout, _operator(args, backend))
    except BaseException:
        if log:
            log.discard()
        raise
    live = not args.plain and sys.stdout.isatty()
    view = LiveView(recipe_run.root, recipe_run.ctx) if live else PlainView()
    recipe_run.watch(view)
    if live:
        with view:
            ending = recipe_run.start()
    else:
        ending = recipe_run.start()
    journal = recipe_run.journal
    lines = [f"{e['recognizer']} fired at t = {e['t']:.1f} s" for e in journal.events if e["event"] == "recognized"]
    lines.append(f"{loaded.recipe.name}: {ending.outcome.value} at t = {backend.clock.now():.1f} s"
                 + (f" ({ending.reason})" if ending.reason else ""))
    print("\n".join(lines))  # a reader that has gone is no failure of the run (`cookbot.cli.main`)
    if ending.outcome is Outcome.SUCCEEDED:
        return 1 if journal.failure else 0  # the cooking went well, its record did not
    return signal_exit_status(ending.signum) if ending.signum is not None else 1


def add_commands(commands: argparse._SubParsersAction) -> None:
    """Register run, validate, graph and schema."""
    run_ = commands.add_parser(
        "run", help="run a recipe on a backend (replay: a dry run on recorded frames)",
        description="Compile a recipe into a state machine and run it. Any end other than success "
                    "(a fault, a timeout with on_timeout: abort, a journal that cannot be written, or "
                    "SIGINT, SIGTERM, SIGHUP, SIGQUIT) switches every burner off and then moves the arms to a "
                    "safe pose. Exit status: 0 succeeded, 1 aborted or failed (or its journal could not be "
                    "written), 2 bad input, 128 + the signal's number when stopped by one (130 for Ctrl-C, "
                    "143 for SIGTERM, 129 for SIGHUP, 131 for SIGQUIT).")
    run_.add_argument("recipe", type=Path, metavar="RECIPE.yaml")
    run_.add_argument("--backend", choices=("replay", "sim", "ros2"), default="replay",
                      help="replay: recorded frames, nothing performed (default: replay)")
    run_.add_argument("--frames", action="append", metavar="[NAME=]PATH",
                      help="replay: a recording for every wait_until, or NAME=PATH for one recognizer; repeatable")
    add_recording_options(run_.add_argument_group("replay: reading the --frames recordings"))
    run_.add_argument("--config", type=Path, metavar="ROBOT.yaml", help="ros2: the robot config (docs/ros2.md)")
    run_.add_argument("--seed", type=non_negative_int, default=0, help="sim: the kitchen's variation (default: 0)")
    run_.add_argument("--gui", action="store_true", help="sim: show PyBullet's window")
    run_.add_argument("--speed", type=positive, metavar="FACTOR",
                      help="replay: virtual seconds per real second, 1 for real time (default: as fast as possible)")
    run_.add_argument("--encoder", metavar="SPEC", help="override the recipe's encoder (" + ENCODER_HELP + ")")
    run_.add_argument("--log", type=Path, metavar="FILE.jsonl",
                      help="append the run journal (JSON lines) here: a new file, or one that holds journals; "
                           "checked, and locked against a second run, before anything loads")
    run_.add_argument("--camera-timeout", type=positive, default=5.0, metavar="SECONDS",
                      help="a camera with no frame for this long is a fault, in seconds of the run's clock "
                           "(the sim's time, the recording's in a replay, /clock over ROS 2 with use_sim_time; "
                           "default: 5)")
    run_.add_argument("--cache", type=Path, metavar="FILE", help="embedding cache for prompt texts")
    run_.add_argument("--plain", action="store_true", help="one line per event even on a terminal")
    run_.add_argument("--yes", action="store_true",
                      help="answer yes to every confirm step at once (for the sim and CI); otherwise the "
                           "operator confirms each with Enter on this terminal or, with --backend ros2, through "
                           "the /cookbot/operator/answer service")
    _add_set(run_)
    run_.set_defaults(run=refusing_options_of_another(run_, _run, "backend", _BACKEND_OF_OPTION))

    val = commands.add_parser("validate", help="check recipes and report every error as file:line:column",
                              description="Check recipes without running them: every error is reported, "
                                          "each as file:line:column: message; exit 2 if any.")
    val.add_argument("recipes", nargs="+", type=Path, metavar="RECIPE.yaml")
    val.add_argument("--backend", choices=("sim", "ros2"),
                     help="also check burner, object and pose names against this backend's (sim: its kitchen; "
                          "ros2: the robot config's); 'cookbot run' checks them too, before anything moves")
    val.add_argument("--config", type=Path, metavar="ROBOT.yaml", help="ros2: the robot config (docs/ros2.md)")
    _add_set(val)
    val.set_defaults(run=refusing_options_of_another(val, _validate, "backend", {"config": "ros2"}))

    gr = commands.add_parser("graph", help="draw a recipe's compiled state machine",
                             description="Print the compiled state machine as Mermaid or Graphviz dot.")
    gr.add_argument("recipe", type=Path, metavar="RECIPE.yaml")
    gr.add_argument("--format", choices=("mermaid", "dot"), default="mermaid", help="(default: mermaid)")
    _add_set(gr)
    gr.set_defaults(run=_graph)

    sch = commands.add_parser("schema", help="print the recipe language as JSON Schema (for editors)")
    sch.set_defaults(run=_schema)

    rep = commands.add_parser(
        "report", help="draw a run from its journal: recognizers over time, and the steps on a timeline",
        description="Draw the last run in a journal (run --log FILE): each recognizer's value and average "
                    "over time with its threshold, the moment it fired and, in the sim, the ground truth's "
                    "moments; below, a timeline of the steps on each arm and burner, the camera, the timer "
                    "and the operator.")
    rep.add_argument("journal", type=Path, metavar="RUN.jsonl")
    rep.add_argument("--out", required=True, type=figure_file, metavar="REPORT.png",
                     help="the picture to write: .png, .svg or .pdf (replaced if it exists)")
    rep.set_defaults(run=_report)


def _add_set(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--set", action="append", type=_assignment, metavar="NAME=VALUE",
                        help="give the recipe's parameter NAME this value instead of its default; repeatable")
