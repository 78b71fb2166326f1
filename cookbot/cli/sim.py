"""Commands on the simulated PR2 kitchen: sim record, train-encoder."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cookbot.cli.options import non_negative_int, positive, positive_int, stderr_console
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
    """Register sim (record) and train-encoder."""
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
    rec.add_argument("--fps", type=positive, default=10.0, help="frames per simulated second (default: 10)")
    rec.add_argument("--size", type=positive_int, default=224, help="image width and height (default: 224)")
    rec.set_defaults(run=_sim_record)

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
