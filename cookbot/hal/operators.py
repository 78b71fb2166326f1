"""Operators a ``confirm`` step can ask: a person at the terminal, or an automatic yes (``--yes``, for
the sim and CI). A robot's backend may bring its own (`cookbot.hal.Operator`), answered over ROS 2."""

from __future__ import annotations

import os
import select
import sys
from typing import TextIO

from cookbot.hal import HardwareFault


class Answered:
    """A request answered the moment it was asked."""

    def __init__(self, answer: bool):
        self._answer = answer

    @property
    def answer(self) -> bool:
        return self._answer

    def withdraw(self) -> None:
        pass


class AutoOperator:
    """Says yes to everything at once: for the sim and CI, where no one is there to press Enter."""

    name = "auto"

    def ask(self, message: str) -> Answered:
        return Answered(True)


class TerminalOperator:
    """A person at the terminal: the question goes to ``prompt`` (stderr), Enter on ``stdin`` confirms it and
    ``no`` then Enter declines. Input is read without blocking, so the run goes on being ticked (a signal is
    seen, a time limit ends the question); what was typed before the question is not taken as its answer."""

    name = "terminal"

    def __init__(self, stdin: TextIO | None = None, prompt: TextIO | None = None):
        self._fd = (stdin or sys.stdin).fileno()
        self._prompt = prompt or sys.stderr
        self._buffer = b""
        self._closed = False

    def ask(self, message: str) -> TerminalRequest:
        self._read_available()
        self._buffer = b""
        try:
            print(f"cookbot: {message}\ncookbot: press Enter when it is done, or type 'no' and Enter to decline",
                  file=self._prompt, flush=True)
        except OSError:  # a closed stderr: the question can still be answered
            pass
        return TerminalRequest(self)

    def _read_available(self) -> None:
        while not self._closed and select.select([self._fd], [], [], 0)[0]:
            chunk = os.read(self._fd, 4096)
            if not chunk:
                self._closed = True
            self._buffer += chunk

    def line(self) -> str | None:
        """The next whole line typed, or None; `HardwareFault` once the input has closed with none left."""
        self._read_available()
        if b"\n" in self._buffer:
            line, self._buffer = self._buffer.split(b"\n", 1)
            return line.decode("utf-8", "replace")
        if self._closed:
            raise HardwareFault("the terminal's input has closed, so no one can answer; run with --yes to "
                                "confirm every step automatically")
        return None


class TerminalRequest:
    """A question on the terminal, answered by the next line typed."""

    def __init__(self, operator: TerminalOperator):
        self._operator = operator
        self._answer: bool | None = None
        self._withdrawn = False

    @property
    def answer(self) -> bool | None:
        if self._answer is None and not self._withdrawn:
            line = self._operator.line()
            if line is not None:
                self._answer = line.strip().lower() not in ("n", "no")
        return self._answer

    def withdraw(self) -> None:
        self._withdrawn = True
