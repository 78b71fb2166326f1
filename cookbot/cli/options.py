"""Argument types, help texts and option groups that several commands share."""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Callable, Mapping
from pathlib import Path

from cookbot.errors import CookbotError
from cookbot.files import output_target
from cookbot.limits import MAX_FPS, MIN_FPS, hides_characters


def probability(text: str) -> float:
    value = float(text)
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be between 0 and 1, got {text}")
    return value


def threshold(text: str) -> float:
    """A detection threshold: 0 < t <= 1 (at 0 every frame fires; above 1 none ever can)."""
    value = float(text)
    if not 0.0 < value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be above 0 and at most 1, got {text}")
    return value


class Default:
    """The default of an option whose being given matters (`refusing_options_of_another`), as the parser holds it
    until a parse puts ``value`` in its place and notes the option in ``args.defaulted``: an option given at its
    default value (``--seed 0`` with replay) is still given, and ignoring it would be as silent."""

    def __init__(self, value: object):
        self.value = value

    def __repr__(self) -> str:  # as help's %(default)s would show it
        return repr(self.value)


def resolve_defaults(args: argparse.Namespace) -> argparse.Namespace:
    """``args`` with every `Default` replaced by its value, each such option's dest added to ``args.defaulted``."""
    defaulted = {dest for dest, value in vars(args).items() if isinstance(value, Default)}
    for dest in defaulted:
        setattr(args, dest, getattr(args, dest).value)
    args.defaulted = getattr(args, "defaulted", set()) | defaulted
    return args


def refusing_options_of_another(parser: argparse.ArgumentParser, command: Callable[[argparse.Namespace], int],
                                choice: str, readers: Mapping[str, str | None]) -> Callable[[argparse.Namespace], int]:
    """``command``, run only once no option is given that only another value of ``--{choice}`` reads (``readers``:
    each such option's dest -> that value, or None for any value, ``--{choice}`` given): a ``--seed`` a replay
    ignores, GA settings for ``--method one``, or an ``--fps`` with no recording to read is a user's mistake (a
    forgotten ``--backend sim``), not something to ignore without a word. The parser must put the defaults in
    place (`resolve_defaults`)."""
    defaults = {dest: parser.get_default(dest) for dest in readers}
    # None needs no marking (no option gives it), and --frames appends to its default.
    parser.set_defaults(**{dest: Default(default) for dest, default in defaults.items() if default is not None})

    def checked(args: argparse.Namespace) -> int:
        chosen = getattr(args, choice)
        for dest, reader in readers.items():
            given = dest not in args.defaulted and getattr(args, dest) is not None
            if given and (chosen != reader if reader is not None else chosen is None):
                which = f"this one is {chosen}" if chosen else "none is given"
                parser.error(f"--{dest.replace('_', '-')} is read with --{choice}{f' {reader}' if reader else ''} "
                             f"only, and {which}")
        return command(args)

    return checked


def printable_name(text: str) -> str:
    """A name that goes into a file and onto terminals: not empty, nothing hidden (`hides_characters`)."""
    if not text.strip() or hides_characters(text):
        raise argparse.ArgumentTypeError(f"must be a name of printable characters, got {text!r}")
    return text


def output_file(text: str) -> Path:
    """A file a command will write: checked before any work starts, so a typo or a read-only disk
    does not throw away a model load, a recording or a GA run."""
    path = Path(text)
    try:
        target = output_target(path)  # what is written: the file a link points at
    except CookbotError as err:
        raise argparse.ArgumentTypeError(str(err)) from None
    if target.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a folder, not a file")
    if target.exists() and not target.is_file():  # written by renaming a new file onto it, which would replace it
        raise argparse.ArgumentTypeError(f"{text} is a device, pipe or socket, not a file")
    folder = target.parent
    if not folder.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: folder {folder if path.is_symlink() else path.parent} does not "
                                         f"exist")
    if not os.access(folder, os.W_OK) or (target.exists() and not os.access(target, os.W_OK)):
        raise argparse.ArgumentTypeError(f"{text}: cannot write there (read-only or no permission)")
    return path


def figure_file(text: str) -> Path:
    """A picture a command will draw: an `output_file` named for one of the formats it draws in."""
    from cookbot.executive.report import FORMATS

    path = output_file(text)
    if path.suffix.lower() not in FORMATS:
        raise argparse.ArgumentTypeError(f"{text}: a picture is {', '.join(FORMATS)}; name the file with one of these")
    return path


def positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {text}")
    return value


#: The most frames `synthesize` writes: 5.5 hours at 10 fps, a few hundred MB while it is built.
MAX_SYNTHETIC_FRAMES = 200_000


def frame_count(text: str) -> int:
    """Frames of a synthetic recording: at least the two a fit needs, at most `MAX_SYNTHETIC_FRAMES`."""
    value = int(text)
    if not 2 <= value <= MAX_SYNTHETIC_FRAMES:
        raise argparse.ArgumentTypeError(f"must be 2 to {MAX_SYNTHETIC_FRAMES:,}, got {text}")
    return value


def non_negative_int(text: str) -> int:
    """A seed and the like: numpy's generators refuse negative ones."""
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, got {text}")
    return value


def positive(text: str) -> float:
    """A finite number above 0 (a speed, a rate, a time limit): 0, a negative, inf or NaN would divide by
    zero, run the clock backwards, or silently turn a limit off."""
    value = float(text)
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number above 0, got {text}")
    return value


def frame_rate(text: str) -> float:
    """Frames per second from `MIN_FPS` to `MAX_FPS`, as every file that names a rate is held to:
    checked as the option is read, not after a recording has been encoded at it."""
    value = positive(text)
    if not MIN_FPS <= value <= MAX_FPS:
        raise argparse.ArgumentTypeError(f"must be {MIN_FPS:g} to {MAX_FPS:g} frames per second, got {text}")
    return value


def non_negative(text: str) -> float:
    """A finite number of 0 or more (a window, a moment in a recording): NaN compares as nothing, inf as no limit."""
    value = float(text)
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text}")
    return value


RECORDING_HELP = ("image folder (frames.csv timestamps or --fps), video file, or rosbag2 "
                  "(folder, .mcap or .db3; --topic)")
ENCODER_HELP = ("openclip:ARCH/TAG (downloads once), openclip:ARCH/CHECKPOINT.pt, "
                "openclip:CONFIG.json/CHECKPOINT.pt, or imagebind:huge")


def add_recording_options(group: argparse._ActionsContainer) -> None:
    """How to read a recording that does not say everything itself: a folder's rate, a bag's camera topic
    and, for a bag that stores no message definitions, whose to use."""
    group.add_argument("--fps", type=frame_rate, help="frame rate of an image folder without frames.csv")
    group.add_argument("--topic", help="camera topic of a rosbag2 (needed when it has several)")
    group.add_argument("--ros-distro", default="humble", metavar="NAME",
                       help="ROS 2 distribution whose message definitions read a rosbag2 that stores none "
                            "(bags recorded before Iron); bags that store theirs are read with them "
                            "(default: humble)")


#: The dests of the options only a recording to encode reads (`add_input_options`'s, `add_encoding_options`').
RECORDING_OPTIONS = ("fps", "topic", "ros_distro", "batch_size", "cache", "no_cache", "on_corrupt", "encoder",
                     "prompts", "roi")


def add_encoding_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("reading and encoding recordings")
    add_recording_options(group)
    group.add_argument("--batch-size", type=positive_int, default=16, help="frames per model call (default: 16)")
    group.add_argument("--cache", type=Path, metavar="FILE",
                       help="embedding cache (default: $COOKBOT_CACHE/embeddings.sqlite or ~/.cache/cookbot)")
    group.add_argument("--no-cache", action="store_true", help="neither read nor write the embedding cache")
    group.add_argument("--on-corrupt", choices=("skip", "fail"), default="skip",
                       help="a frame that does not decode: report and skip it, or stop (default: skip)")


def add_input_options(parser: argparse.ArgumentParser, with_prompts: bool, several: bool = False) -> None:
    """--similarities or --recording (with what encoding needs); ``several``: each may be repeated."""
    group = parser.add_argument_group("input: a similarity file, or a recording encoded on the fly"
                                      + ("; repeat either for several recordings" if several else ""))
    repeat = {"action": "append"} if several else {}
    group.add_argument("--similarities", type=Path, metavar="S.npz", **repeat,
                       help="similarity file (T x N) from 'cookbot encode' or 'cookbot synthesize'")
    group.add_argument("--recording", type=Path, metavar="PATH", help=RECORDING_HELP, **repeat)
    if with_prompts:
        group.add_argument("--prompts", type=Path, metavar="P.yaml", help="prompt set to encode the recording against")
        group.add_argument("--roi", metavar="L,T,R,B", help="crop box in normalised coordinates, kept in the recognizer")
    group.add_argument("--encoder", metavar="SPEC", help=ENCODER_HELP)
    add_encoding_options(parser)


def stderr_console():
    """Progress bars go to stderr, so that stdout stays one parseable result."""
    from rich.console import Console

    return Console(stderr=True)
