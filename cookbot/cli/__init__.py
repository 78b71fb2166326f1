"""The ``cookbot`` command.

Each subcommand is a small function taking parsed arguments, registered
with its parser in the module of its group (`perception`, `recipes`,
`sim`, `ros2`); heavy modules are imported inside them so ``cookbot --help``
answers at once. Bad input raises `CookbotError`, which `main` prints as
one line with exit status 2.
"""

from __future__ import annotations

import argparse
import os
import sys

from cookbot import __version__
from cookbot.cli import perception, recipes, ros2, sim
from cookbot.errors import CookbotError


class _Parser(argparse.ArgumentParser):
    """Bad options as one line, like every other bad input, instead of the usage block first."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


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
