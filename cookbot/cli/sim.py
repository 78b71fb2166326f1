"""Commands on the simulated PR2 kitchen: sim record, sim serve, train-encoder."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from cookbot.cli.options import frame_rate, non_negative_int, positive, positive_int, stderr_console
from cookbot.errors import CookbotError


class _Stopped(BaseException):
    """A stop signal (SIGINT, SIGTERM, SIGHUP, SIGQUIT) that arrived while recording."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _raise_stopped(signum: int, frame: object) -> None:
    raise _Stopped(signum)


def _sim_record(args: argparse.Namespace) -> int:
    import shutil
    import signal

    from rich.progress import BarColumn, Progress, TextColumn

    from cookbot.executive.run import handling_stop_signals, signal_exit_status
    from cookbot.lab.scenarios import record

    if args.out.exists() and not args.out.is_dir():
        raise CookbotError(f"{args.out}: is a file, not a folder; choose another --out")
    if args.out.exists() and any(args.out.iterdir()):
        raise CookbotError(f"{args.out}: already exists and is not empty; choose another --out")
    try:
        args.out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise CookbotError(f"{args.out}: cannot create the recording folder ({err.strerror})") from None
    columns = [TextColumn("recording {task.description}"), BarColumn(), TextColumn("t = {task.completed:.0f} s")]
    try:
        with handling_stop_signals(_raise_stopped), \
                Progress(*columns, transient=True, console=stderr_console()) as progress:
            task = progress.add_task(args.scenario, total=None)
            folder = record(args.scenario, args.seed, args.out, fps=args.fps, size=args.size,
                            progress=lambda t: progress.update(task, completed=t))
    except BaseException as err:
        shutil.rmtree(args.out, ignore_errors=True)  # nothing half-done is left behind
        if isinstance(err, _Stopped):
            print(f"cookbot: stopped by {signal.Signals(err.signum).name}; removed the partial recording "
                  f"{args.out}", file=sys.stderr)
            return signal_exit_status(err.signum)
        raise
    from cookbot.media import open_recording

    recording = open_recording(folder)
    print(f"wrote {folder}: {recording.length} frames, t_data = {recording.t_data:.1f} s")
    return 0


def _fault(text: str):
    """``reject-arm-goals``, ``abort-arm-goals-after=SECONDS`` or ``camera-silent-after=SECONDS``."""
    name, _, value = text.partition("=")
    if name == "reject-arm-goals" and not value:
        return "reject_arm_goals", True
    if name in ("abort-arm-goals-after", "camera-silent-after") and value:
        return name.replace("-", "_"), positive(value)
    raise argparse.ArgumentTypeError(f"'{text}' is not reject-arm-goals, abort-arm-goals-after=SECONDS or "
                                     f"camera-silent-after=SECONDS")


def _sim_serve(args: argparse.Namespace) -> int:
    import importlib.util
    import signal

    from cookbot.executive.run import handling_stop_signals, signal_exit_status

    missing = [m for m in ("rclpy", "control_msgs", "moveit_msgs") if importlib.util.find_spec(m) is None]
    if missing:
        raise CookbotError(f"sim serve needs ROS 2 Jazzy with {', '.join(missing)}: pip install -e '.[ros2]' "
                           f"and run 'cookbot ros2 setup' (docs/ros2.md)")
    from cookbot.lab.kitchen_server import Faults, KitchenServer

    # A simulated PR2 must not publish joint states and a clock to a real one on the lab's network.
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

    server = KitchenServer(seed=args.seed, rate=args.rate, camera_size=args.camera_size,
                           faults=Faults(**dict(args.fault)), dead_man=args.dead_man)
    stopped_by: list[int] = []

    def stop(signum: int, frame: object) -> None:
        stopped_by.append(signum)
        server.stop()

    print(f"cookbot sim serve: the PR2 kitchen (seed {args.seed}) at {args.rate:g}x real time; "
          f"Ctrl-C stops it", flush=True)
    try:
        with handling_stop_signals(stop):
            server.run(until=args.duration)
    finally:
        server.close()
    if stopped_by:
        print(f"cookbot sim serve: stopped by {signal.Signals(stopped_by[0]).name}; every burner off", file=sys.stderr)
        return signal_exit_status(stopped_by[0])
    return 0


def _train_encoder(args: argparse.Namespace) -> int:
    from cookbot.lab.encoder_training import train

    existing = [path for path in (args.out / "cookbot-sim.json", args.out / "cookbot-sim.pt") if path.exists()]
    if existing and not args.force:  # the default --out holds the shipped model the shipped recognizers need
        raise CookbotError(f"{existing[-1]} already exists: pass --force to overwrite it, or choose another --out "
                           f"(weights/ holds the shipped model, which the shipped recognizers were calibrated with)")
    train(args.out, seed=args.seed, seeds=args.scene_seeds, states=args.states, steps=args.steps,
          batch=args.batch_size, log=lambda line: print(line, flush=True))
    return 0


def add_commands(commands: argparse._SubParsersAction) -> None:
    """Register sim (record, serve) and train-encoder."""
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
    rec.add_argument("--seed", type=non_negative_int, default=0, help="(default: 0)")
    rec.add_argument("--out", required=True, type=Path, metavar="DIR", help="recording folder to write")
    rec.add_argument("--fps", type=frame_rate, default=10.0, help="frames per simulated second (default: 10)")
    rec.add_argument("--size", type=positive_int, default=224, help="image width and height (default: 224)")
    rec.set_defaults(run=_sim_record)

    serve = sim_commands.add_parser(
        "serve", help="serve the kitchen over ROS 2, as the controllers and drivers of a PR2 would",
        description="Run the PyBullet kitchen as ROS 2 nodes: FollowJointTrajectory servers for both arms and "
                    "the head, GripperCommand servers, /compute_ik (moveit_msgs GetPositionIK), /joint_states, "
                    "/clock, the head camera on /head_camera/image_raw and camera_info at 10 Hz of simulated "
                    "time, a stove driver on /stove/<burner>/power with the dead man's switch on "
                    "/cookbot/heartbeat, and the ground truth on /kitchen/truth. Then run a recipe against it: "
                    "cookbot run recipes/broccoli.yaml --backend ros2 --config sim/ros2_robot.yaml "
                    "(docs/ros2.md). Needs 'cookbot ros2 setup' once.")
    serve.add_argument("--seed", type=non_negative_int, default=0, help="the kitchen's variation (default: 0)")
    serve.add_argument("--rate", type=positive, default=1.0,
                       help="simulated seconds per wall second; clients follow /clock (default: 1)")
    serve.add_argument("--camera-size", type=positive_int, default=224, help="image width and height (default: 224)")
    serve.add_argument("--dead-man", type=positive, default=2.0,
                       help="wall seconds without a heartbeat after which every burner goes off (default: 2)")
    serve.add_argument("--duration", type=positive, metavar="SECONDS",
                       help="stop after this much simulated time (default: run until stopped)")
    serve.add_argument("--fault", type=_fault, action="append", default=[], metavar="FAULT",
                       help="show a fault, for testing an executive: reject-arm-goals, "
                            "abort-arm-goals-after=SECONDS (of each goal), camera-silent-after=SECONDS "
                            "(of simulated time); may be repeated")
    serve.set_defaults(run=_sim_serve)

    tr = commands.add_parser(
        "train-encoder", help="train the small sim image-text model (openclip:cookbot-sim) on the CPU",
        description="Render every sim scene over its whole state range with many seeds, caption each frame "
                    "from the simulator's ground truth (synonyms, articles, negations, containers, distractors), "
                    "and train a small OpenCLIP model with the contrastive loss. A model of simulator images, "
                    "for the sim and tests: not a substitute for CLIP or ImageBind on a real robot.")
    tr.add_argument("--out", type=Path, default=Path("weights"), help="folder for cookbot-sim.json/.pt "
                                                                      "(default: weights)")
    tr.add_argument("--force", action="store_true", help="overwrite a model already in --out")
    tr.add_argument("--seed", type=int, default=0, help="(default: 0)")
    tr.add_argument("--scene-seeds", type=positive_int, default=24, help="variations per scene (default: 24)")
    tr.add_argument("--states", type=positive_int, default=60, help="random states per variation (default: 60)")
    tr.add_argument("--steps", type=positive_int, default=700, help="training steps (default: 700)")
    tr.add_argument("--batch-size", type=positive_int, default=128, help="(default: 128)")
    tr.set_defaults(run=_train_encoder)
