"""Motions built from plans: a robot action written as a generator that yields wherever it waits.

A plan runs to its first ``yield`` when the motion starts (so a refusal --
nothing held, no such object -- fails the motion at once), and on from
there each time it is advanced: sent the simulated seconds that passed (the
sim) or nothing (a robot, which polls its controllers' futures). Cancelling
closes the plan, so its ``finally`` blocks run: that is where a ROS 2 goal
still running is cancelled.
"""

from __future__ import annotations

from collections.abc import Generator

from cookbot.hal import HardwareFault, MotionStatus

#: A robot action's steps; each ``yield`` waits for time (the sim sends seconds) or for an answer.
Plan = Generator[None, object, None]


class Finished:
    """A motion that ended as soon as it began: a dry run's, or one refused before it moved."""

    def __init__(self, reason: str | None = None):
        self.reason = reason
        self.status = MotionStatus.SUCCEEDED if reason is None else MotionStatus.FAILED

    def cancel(self) -> None:
        """Nothing to stop."""


class PlannedMotion:
    """A `cookbot.hal.Motion` driven by a `Plan`: a `HardwareFault` in the plan fails it with that reason."""

    def __init__(self, plan: Plan):
        self._plan = plan
        self._status = MotionStatus.RUNNING
        self.reason: str | None = None
        self.advance(None)

    @property
    def status(self) -> MotionStatus:
        return self._status

    def advance(self, sent: object = None) -> None:
        """Run the plan to its next wait, sending it ``sent`` (the sim: the seconds that passed)."""
        if self._status is not MotionStatus.RUNNING:
            return
        try:
            self._plan.send(sent)
        except StopIteration:
            self._status = MotionStatus.SUCCEEDED
        except HardwareFault as fault:
            self._status, self.reason = MotionStatus.FAILED, str(fault)

    def cancel(self) -> None:
        if self._status is MotionStatus.RUNNING:
            self._plan.close()
            self._status = MotionStatus.CANCELLED


def together(*plans: Plan) -> Plan:
    """Plans run side by side (both arms at once), each sent what this one is sent; closing it closes them all."""
    waiting = []
    try:
        for plan in plans:
            try:
                next(plan)
                waiting.append(plan)
            except StopIteration:
                pass
        while waiting:
            sent = yield
            for plan in list(waiting):
                try:
                    plan.send(sent)
                except StopIteration:
                    waiting.remove(plan)
    finally:
        for plan in waiting:
            plan.close()
