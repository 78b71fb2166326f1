"""Interleaved timing for the benchmarks: both sides of a comparison in turn, round after round.

A shared machine drifts (another process, a CPU frequency change, the page
cache): timing one side and then the other lands that drift on one side
only. Each round here times the baseline and then the candidate, and the
verdict uses the median of the per-round ratios, printed with its spread.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass


def add_round_options(parser: argparse.ArgumentParser, rounds: int) -> None:
    """``--rounds`` (default ``rounds``) and ``--quick`` (a smoke check: two short rounds)."""
    parser.add_argument("--rounds", type=int, default=rounds,
                        help=f"timed rounds, each running both sides in turn (default: {rounds})")
    parser.add_argument("--quick", action="store_true",
                        help="a smoke check: two rounds of a smaller workload; its numbers are not the verdict")


@dataclass(frozen=True)
class Timings:
    """Seconds per round of the baseline and of the candidate, in the order they ran."""

    baseline: list[float]
    candidate: list[float]

    @property
    def ratios(self) -> list[float]:
        """Baseline over candidate, round by round: how many times faster the candidate is."""
        return [b / c for b, c in zip(self.baseline, self.candidate)]

    @property
    def ratio(self) -> float:
        """The median of the per-round ratios: the verdict."""
        return statistics.median(self.ratios)


def interleave(baseline: Callable[[], object], candidate: Callable[[], object], rounds: int) -> Timings:
    """Run ``baseline`` then ``candidate`` once per round; their wall times, round by round."""
    return interleave_steps(lambda: _once(baseline), lambda: _once(candidate), rounds)


def interleave_steps(baseline: Callable[[], Iterable], candidate: Callable[[], Iterable], rounds: int) -> Timings:
    """Per round, step a new iterable of each side in turn (one step of the baseline, one of the
    candidate, ...) until both are done; each side's wall time over its steps, round by round.

    For a side that takes minutes (the plain GA), stepping both sides in turn puts them in the
    same seconds of the machine, where timing one after the other would put them in different minutes.
    """
    timings = Timings([], [])
    for _ in range(rounds):
        sides, seconds = [iter(baseline()), iter(candidate())], [0.0, 0.0]
        running = [0, 1]
        while running:
            for k in list(running):
                started = time.perf_counter()
                if next(sides[k], _DONE) is _DONE:
                    running.remove(k)
                seconds[k] += time.perf_counter() - started
        timings.baseline.append(seconds[0])
        timings.candidate.append(seconds[1])
    return timings


_DONE = object()


def _once(side: Callable[[], object]) -> Iterable[None]:
    """``side`` as one step."""
    side()
    yield


def spread(values: list[float], unit: str = "s") -> str:
    """``median unit (min-max)`` of ``values``."""
    return f"{statistics.median(values):.3g} {unit} ({min(values):.3g}-{max(values):.3g})"


def report(timings: Timings, baseline: str, candidate: str, per: str = "round") -> None:
    """Print each side's seconds per ``per`` (median and spread) and the median ratio with its spread."""
    width = max(len(baseline), len(candidate))
    for name, times in ((baseline, timings.baseline), (candidate, timings.candidate)):
        print(f"  {name:{width}s}  {spread(times)} per {per}, median (min-max) of {len(times)} rounds")
    print(f"  ratio {baseline} / {candidate}: {spread(timings.ratios, 'x')}")
