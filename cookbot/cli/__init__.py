"""The ``cookbot`` command.

Each subcommand is a small function taking parsed arguments, registered
with its parser in the module of its group (`perception`, `recipes`,
`sim`, `ros2`); heavy modules are imported inside them so ``cookbot --help``
answers at once. Bad input raises `CookbotError`, which `main` prints as
one line with exit status 2. A reader of stdout that has gone (``| head``,
a terminal that hung up) is no failure of any command, nor is a stderr
that cannot be written: the work alone sets the exit status. Output lost
otherwise (``> /dev/full``) is one line too, and exit status 1 where the
work had succeeded.
"""

from __future__ import annotations

import argparse
import errno
import os
import sys
from typing import TextIO

from cookbot import __version__
from cookbot.cli import perception, recipes, ros2, sim
from cookbot.cli.options import resolve_defaults
from cookbot.errors import CookbotError


class _Parser(argparse.ArgumentParser):
    """Bad options as one line, like every other bad input, instead of the usage block first."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")

    def parse_known_args(self, args=None, namespace=None):
        """Parsed, with the defaults of the options whose being given matters in place (`options.Default`)."""
        parsed, extras = super().parse_known_args(args, namespace)
        return resolve_defaults(parsed), extras


class _Guarded:
    """stdout or stderr while a command runs: once a write fails, what follows goes to /dev/null, so the
    command finishes its work (a run is never cut short by its printout). A reader that has gone (a closed
    pipe or socket, a terminal that hung up) wanted no more, so the work alone sets the exit status, as
    `run`'s does (F-27); any other failure (a full disk) lost output someone wanted, and `lost` keeps it
    for `main`."""

    def __init__(self, stream: TextIO):
        self.stream = stream
        self.lost: OSError | None = None
        self._terminal = stream.isatty()  # asked now: a terminal that has hung up is no longer one

    def write(self, text: str) -> int:
        try:
            return self.stream.write(text)
        except OSError as err:
            self._failed(err)
            return len(text)

    def flush(self) -> None:
        try:
            self.stream.flush()
        except OSError as err:
            self._failed(err)

    def _failed(self, err: OSError) -> None:
        reader_gone = isinstance(err, ConnectionError) or (err.errno == errno.EIO and self._terminal)
        if not reader_gone:
            self.lost = self.lost or err
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, self.stream.fileno())
        os.close(devnull)

    def __getattr__(self, name: str) -> object:
        return getattr(self.stream, name)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="cookbot",
        description="Run cooking recipes on a robot, and calibrate the vision-language state "
                    "recognizers their wait_until steps use.")
    parser.add_argument("--version", action="version", version=f"cookbot {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for group in (perception, recipes, sim, ros2):
        group.add_commands(commands)
    return parser


def main(argv: list[str] | None = None) -> int:
    _reopen_closed_streams()
    saved = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = out, err = _Guarded(sys.stdout), _Guarded(sys.stderr)
    try:
        status = _run(argv)
        if out.lost is not None:
            print(f"cookbot: error: the output to stdout was lost ({out.lost.strerror or out.lost})", file=err)
            status = status or 1
        return status
    finally:
        err.flush()
        sys.stdout, sys.stderr = saved


def _reopen_closed_streams() -> None:
    """A command started with stdin, stdout or stderr closed (``>&-``) gets /dev/null there: the next file
    opened (the journal) would otherwise take that descriptor, and a library's output to it (PyBullet's
    banner on stdout) would land inside it."""
    for fd, name in enumerate(("stdin", "stdout", "stderr")):
        if getattr(sys, name) is None:  # Python's stream for a descriptor closed at its start
            devnull = os.open(os.devnull, os.O_RDONLY if fd == 0 else os.O_WRONLY)  # the lowest free: fd itself
            setattr(sys, name, open(devnull, "r" if fd == 0 else "w"))


def _run(argv: list[str] | None) -> int:
    try:
        try:
            args = build_parser().parse_args(argv)
            return args.run(args)
        finally:
            sys.stdout.flush()  # what is still buffered meets a closed pipe here, where it is quiet, not at exit
    except SystemExit as done:  # argparse's --help and --version, and bad options
        return done.code
    except CookbotError as err:
        from cookbot.yamlsource import SourceErrors

        print(err if isinstance(err, SourceErrors) else f"cookbot: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("cookbot: interrupted", file=sys.stderr)
        return 130
