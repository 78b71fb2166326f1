"""What the PR2's grippers do to the kitchen, from where the arms are: grasp, carry, release, pour, stir.

The rules read only the arms' joints and the tool frames, so the ``sim``
backend's verbs and the controllers of ``cookbot sim serve`` (which see
nothing but joint trajectories and gripper commands) have the same effects:
closing on a handle grasps it, opening over a vessel puts what is held in
it, rolling the wrist with the sieve over a vessel (the rest of the arm
still) tips the florets out, and each full turn of the held spatula around
the pan is a stir.
"""

from __future__ import annotations

import math

import numpy as np

from cookbot.hal.sim.world import COUNTER_TOP, Kitchen

#: Objects with a handle the gripper can close on.
GRASPABLE = ("broccoli_sieve", "spatula")
#: What a held object can be put, poured or stirred in.
VESSELS = ("pot", "pan")
GRASP_REACH = 0.06  # m: an object's grasp point this close to the tool frame is grasped
OVER = 0.15  # m: a tool this close to a vessel's axis, horizontally, is over it
POUR_TILT = 1.2  # rad of wrist roll, the rest of the arm still, that tips the sieve out
STROKE_SLACK = 0.3  # rad short of a full turn that still counts as one (the tool reaches its points to ~1 mm)
STILL = 0.02  # rad: the other joints of an arm that moves less than this are still
OPEN, HOLDING, CLOSED = 0.5, 0.1, 0.0  # finger joint angles (rad)


def grasp_point(kitchen: Kitchen, obj: str) -> np.ndarray:
    """Where the gripper closes on ``obj``: its handle, 5 cm above its base."""
    return kitchen.position(obj) + np.array([0.0, 0.0, 0.05])


class Hands:
    """Both grippers: what each holds, and what moving an arm does with it."""

    def __init__(self, kitchen: Kitchen):
        self.kitchen = kitchen
        self.held: dict[str, str | None] = {"left": None, "right": None}
        self._offset: dict[str, np.ndarray] = {}
        self._anchor: dict[str, np.ndarray] = {}
        self._turned: dict[str, float] = {}
        self._bearing: dict[str, float | None] = {}

    @staticmethod
    def side(arm: str) -> str:
        return "l" if arm == "left" else "r"

    def tool(self, arm: str) -> np.ndarray:
        return self.kitchen.link_pose(f"{self.side(arm)}_gripper_tool_frame")[0]

    def fingers(self, arm: str, opening: float) -> None:
        for finger in ("l", "r"):
            self.kitchen.set_joint(f"{self.side(arm)}_gripper_{finger}_finger_joint", opening)
            self.kitchen.set_joint(f"{self.side(arm)}_gripper_{finger}_finger_tip_joint", opening)

    def opening(self, arm: str) -> float:
        return self.kitchen.joint(f"{self.side(arm)}_gripper_l_finger_joint")

    def within_reach(self, arm: str) -> str | None:
        """The graspable object whose handle is between this gripper's fingers, if any."""
        tool, k = self.tool(arm), self.kitchen
        near = [(float(np.linalg.norm(tool - grasp_point(k, o))), o) for o in GRASPABLE if o in k.bodies
                and o not in self.held.values()]
        near = [(d, o) for d, o in near if d <= GRASP_REACH]
        return min(near)[1] if near else None

    def close(self, arm: str) -> str | None:
        """Close the gripper: on the handle between the fingers (held from now on), else on nothing."""
        obj = self.held[arm] or self.within_reach(arm)
        if obj is None:
            self.fingers(arm, CLOSED)
            return None
        self.fingers(arm, HOLDING)
        self.held[arm], self._offset[arm] = obj, self.kitchen.position(obj) - self.tool(arm)
        if obj == "broccoli_sieve" and self.kitchen.contents.broccoli is not None:
            self.kitchen.contents.broccoli.in_water = False  # lifted out of the pot
        self._anchor[arm] = np.array(self.kitchen.arm(self.side(arm)))
        self._turned[arm], self._bearing[arm] = 0.0, None
        return obj

    def open(self, arm: str) -> str | None:
        """Open the gripper; what it held lands in the vessel below the tool, or on the counter."""
        self.fingers(arm, OPEN)
        obj, self.held[arm] = self.held[arm], None
        if obj is None:
            return None
        k, vessel = self.kitchen, self._vessel_below(arm)
        below = k.position(vessel) if vessel else np.array([*self.tool(arm)[:2], COUNTER_TOP])
        k.place(obj, (below[0], below[1], below[2] + 0.04))
        if obj == "broccoli_sieve" and k.contents.broccoli is not None:
            k.contents.broccoli.in_water = vessel == "pot"
        return obj

    def follow(self, arm: str) -> None:
        """After the arm moved: what it holds moves with the tool, and may pour or stir."""
        obj = self.held[arm]
        if obj is None:
            return
        k = self.kitchen
        k.place(obj, self.tool(arm) + self._offset[arm])
        vessel = self._vessel_below(arm)
        if obj == "broccoli_sieve" and vessel and self._rolled(arm):
            if k.contents.broccoli is not None:
                k.contents.broccoli.in_water = False
            k.florets_in = vessel
        if obj == "spatula":
            self._count_strokes(arm, vessel)

    def _rolled(self, arm: str) -> bool:
        """Whether the wrist has rolled by `POUR_TILT` since the rest of the arm last moved."""
        q = np.array(self.kitchen.arm(self.side(arm)))
        if np.max(np.abs(q[:6] - self._anchor[arm][:6])) > STILL:
            self._anchor[arm] = q
            return False
        return abs(q[6] - self._anchor[arm][6]) > POUR_TILT

    def _count_strokes(self, arm: str, vessel: str | None) -> None:
        """A stir per full turn of the spatula around the pan's axis, in one direction."""
        if vessel != "pan":
            self._turned[arm], self._bearing[arm] = 0.0, None
            return
        d = self.tool(arm)[:2] - self.kitchen.position("pan")[:2]
        bearing, last = math.atan2(d[1], d[0]), self._bearing[arm]
        self._bearing[arm] = bearing
        if last is None:
            return
        step = (bearing - last + math.pi) % (2 * math.pi) - math.pi
        if step * self._turned[arm] < 0:  # turning the other way: a new stroke begins
            self._turned[arm] = 0.0
        self._turned[arm] += step
        if abs(self._turned[arm]) >= 2 * math.pi - STROKE_SLACK:
            self._turned[arm] -= math.copysign(2 * math.pi, self._turned[arm])
            self.kitchen.stir()

    def _vessel_below(self, arm: str) -> str | None:
        tool, k = self.tool(arm), self.kitchen
        near = [(float(np.linalg.norm(tool[:2] - k.position(v)[:2])), v) for v in VESSELS if v in k.bodies]
        near = [(d, v) for d, v in near if d <= OVER and tool[2] > k.position(v)[2]]
        return min(near)[1] if near else None
