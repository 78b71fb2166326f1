"""Clocks beside the `cookbot.hal.Clock` protocol they implement: wall time for a real robot, virtual time
for replays (the sim has its own, `SimClock`).

Each ``sleep_until`` returns within `SLEEP_SLICE` of wall time, so the run
loop sees a cancellation however long the wait (the `Clock` protocol).
"""

from __future__ import annotations

import time

from cookbot.hal import SLEEP_SLICE


class WallClock:
    """Real time (monotonic), for a real robot; sleeps at most `SLEEP_SLICE` at a time."""

    def __init__(self) -> None:
        self._origin = time.monotonic()

    def now(self) -> float:
        return time.monotonic() - self._origin

    def sleep_until(self, t: float) -> None:
        remaining = t - self.now()
        if remaining > 0:
            time.sleep(min(remaining, SLEEP_SLICE))


class VirtualClock:
    """Time that jumps: ``sleep_until`` returns at once with the clock at ``t``.

    The replay backend's waits take recording time as fast as the CPU
    allows -- or, with ``speed``, paced at that many virtual seconds per
    real second (1 plays a recipe in real time), in slices of `SLEEP_SLICE`
    of wall time.
    """

    def __init__(self, start: float = 0.0, speed: float | None = None) -> None:
        self._now = start
        self.speed = speed

    def now(self) -> float:
        return self._now

    def sleep_until(self, t: float) -> None:
        if self.speed is None:
            self._now = max(self._now, t)
            return
        remaining = t - self._now
        if remaining > 0:
            step = min(remaining, SLEEP_SLICE * self.speed)
            time.sleep(step / self.speed)
            self._now = t if step == remaining else self._now + step
