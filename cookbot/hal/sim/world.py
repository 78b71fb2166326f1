"""The PyBullet kitchen: the PR2 at a counter with a four-burner stove, vessels, food and its looks.

Everything is kinematic: the robot's joints are set, not simulated, and
objects are placed or carried (attached to the gripper), so a seed gives
the same scene and the same frames every time. `Kitchen.advance` steps the
food models; `Kitchen.render` draws the head camera (TinyRenderer, headless).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cookbot.assets import shipped
from cookbot.hal import ARM_JOINTS
from cookbot.hal.sim.food import BURNER_EFFICIENCY, BURNER_WATTS, Broccoli, Butter, Egg, Onion, Pan, Water

URDF = shipped("sim") / "pr2.urdf"
COUNTER_TOP = 0.85
#: Burner centres (x forward, y left), metres in the robot's base frame.
BURNERS = {"front_left": (0.62, 0.17), "front_right": (0.62, -0.17),
           "back_left": (0.86, 0.17), "back_right": (0.86, -0.17)}
#: The reference's tuck-like right-arm configuration (C5); the left mirrors it.
TUCKED = (-0.023593, 1.10728, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436)


def import_pybullet():
    """pybullet, imported without the build-time banner it prints on stderr."""
    import os
    import sys

    if "pybullet" not in sys.modules:
        saved, devnull = os.dup(2), os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(devnull, 2)
            import pybullet  # noqa: F401
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            os.close(devnull)
    return sys.modules["pybullet"]


def mirrored(q: tuple[float, ...]) -> tuple[float, ...]:
    """The left-arm configuration that mirrors a right-arm one (reference section 1)."""
    pan, lift, roll, elbow, forearm, wrist, wrist_roll = q
    return (-pan, lift, -roll, elbow, -forearm, wrist, -wrist_roll)


@dataclass
class Variation:
    """What a seed changes, so recordings with different seeds are a fair optimisation/evaluation pair."""

    power_factor: float = 1.0
    start_temperature: float = 20.0
    water_mass: float = 1.5
    butter_mass: float = 0.04
    light_direction: tuple[float, float, float] = (0.3, 0.2, 1.0)
    light_ambient: float = 0.6
    head_offset: tuple[float, float] = (0.0, 0.0)
    placement: tuple[float, float] = (0.0, 0.0)

    @classmethod
    def from_seed(cls, seed: int) -> Variation:
        rng = np.random.default_rng(seed)
        return cls(
            power_factor=float(rng.uniform(0.85, 1.15)),
            start_temperature=float(rng.uniform(15.0, 25.0)),
            water_mass=float(rng.uniform(1.2, 1.8)),
            butter_mass=float(rng.uniform(0.03, 0.05)),
            light_direction=tuple(float(v) for v in (rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), 1.0)),
            light_ambient=float(rng.uniform(0.45, 0.75)),
            head_offset=(float(rng.uniform(-0.03, 0.03)), float(rng.uniform(-0.03, 0.03))),
            placement=(float(rng.uniform(-0.015, 0.015)), float(rng.uniform(-0.015, 0.015))),
        )


@dataclass
class Contents:
    """What is in the kitchen's vessels (absent ones are None)."""

    water: Water | None = None
    pan: Pan | None = None
    butter: Butter | None = None
    egg: Egg | None = None
    onion: Onion | None = None
    broccoli: Broccoli | None = None
    stirred_until: float = -1.0


class Kitchen:
    """The scene in one PyBullet client. Args name what to put out: ``pot`` (with water),
    ``pan`` and what is in it (``butter``, ``egg``, ``onion``), ``broccoli`` (a sieve of it)."""

    def __init__(self, items: set[str], variation: Variation = Variation(), seed: int = 0, gui: bool = False):
        p = self.p = import_pybullet()
        self.client = p.connect(p.GUI if gui else p.DIRECT)
        self.variation, self.items, self.now = variation, items, 0.0
        self.rng = np.random.default_rng(seed)
        self.power = {name: "off" for name in BURNERS}
        self.robot = p.loadURDF(str(URDF), useFixedBase=True, physicsClientId=self.client)
        self.joints = {p.getJointInfo(self.robot, i, physicsClientId=self.client)[1].decode(): i
                       for i in range(p.getNumJoints(self.robot, physicsClientId=self.client))}
        self.links = {p.getJointInfo(self.robot, i, physicsClientId=self.client)[12].decode(): i
                      for i in range(p.getNumJoints(self.robot, physicsClientId=self.client))}
        self.set_joint("torso_lift_joint", 0.3)
        self.set_arm("r", TUCKED)
        self.set_arm("l", mirrored(TUCKED))
        self.bodies: dict[str, int] = {}
        self.contents = Contents()
        self.florets_in: str | None = None  # the florets lie in the sieve until poured into a vessel
        self.observer = None  # called after every step of time (the backend reports ground truth)
        self._colours: dict[int, tuple] = {}
        self._unseen: set[int] = set()  # bodies put away by `_put`, transparent
        self._build(items)

    # ----- scene -----
    def _body(self, shape: str, size, position, color, name: str | None = None) -> int:
        p = self.p
        if shape == "box":
            visual = p.createVisualShape(p.GEOM_BOX, halfExtents=[s / 2 for s in size], rgbaColor=color,
                                         physicsClientId=self.client)
        else:
            visual = p.createVisualShape(p.GEOM_CYLINDER, radius=size[0], length=size[1], rgbaColor=color,
                                         physicsClientId=self.client)
        body = p.createMultiBody(0, -1, visual, basePosition=position, physicsClientId=self.client)
        self._colours[body] = color
        if name:
            self.bodies[name] = body
        return body

    def _put(self, body: int, spot=None) -> None:
        """Place ``body`` at ``spot``, or put it away (None): out of sight and fully transparent.

        TinyRenderer skips a transparent body, while one that is merely out
        of the camera's view still costs it its triangles: the bubbles, steam
        and butter shapes waiting out of sight took a seventh of a frame.
        """
        away = spot is None
        if away and body in self._unseen:
            return
        if away != (body in self._unseen):
            colour = self._colours[body]
            self.p.changeVisualShape(body, -1, rgbaColor=(*colour[:3], 0.0 if away else colour[3]),
                                     physicsClientId=self.client)
            (self._unseen.add if away else self._unseen.discard)(body)
        self.p.resetBasePositionAndOrientation(body, self.hidden if away else spot, (0, 0, 0, 1),
                                               physicsClientId=self.client)

    def _build(self, items: set[str]) -> None:
        v, dx, dy = self.variation, *self.variation.placement
        self._body("box", (0.62, 1.4, COUNTER_TOP), (0.76, 0, COUNTER_TOP / 2), (0.82, 0.78, 0.7, 1), "counter")
        self._body("box", (0.5, 0.72, 0.02), (0.74, 0, COUNTER_TOP + 0.01), (0.08, 0.08, 0.09, 1), "stove")
        top = COUNTER_TOP + 0.02
        for name, (x, y) in BURNERS.items():
            self._body("cyl", (0.09, 0.004), (x, y, top + 0.002), (0.2, 0.2, 0.2, 1), f"burner_{name}")
        self.hidden = (3.0, 3.0, -2.0)
        if "pot" in items:
            x, y = BURNERS["front_left"][0] + dx, BURNERS["front_left"][1] + dy
            self._body("cyl", (0.11, 0.01), (x, y, top + 0.005), (0.72, 0.72, 0.75, 1), "pot")
            for i in range(20):  # the wall: a ring of thin plates, open at the top so the water shows
                a = i * 2 * math.pi / 20
                wall = self._body("box", (0.006, 0.036, 0.13), (x + 0.108 * math.cos(a), y + 0.108 * math.sin(a),
                                                                 top + 0.065), (0.72, 0.72, 0.75, 1))
                self.p.resetBasePositionAndOrientation(wall, (x + 0.108 * math.cos(a), y + 0.108 * math.sin(a),
                                                              top + 0.065), self.p.getQuaternionFromEuler((0, 0, a)),
                                                       physicsClientId=self.client)
            self.contents.water = Water(mass=v.water_mass, temperature=v.start_temperature,
                                        ambient=v.start_temperature)
            self._body("cyl", (0.105, 0.004), (x, y, top + 0.1), (0.55, 0.65, 0.78, 1), "water")
            self.bubbles = [self._body("box", (0.012, 0.012, 0.004), self.hidden, (0.97, 0.98, 1.0, 1))
                            for _ in range(60)]
            self.steam = [self._body("box", (0.03, 0.03, 0.03), self.hidden, (0.92, 0.93, 0.95, 1))
                          for _ in range(8)]
        if "pan" in items:
            x, y = BURNERS["front_right"][0] + dx, BURNERS["front_right"][1] + dy
            self._body("cyl", (0.12, 0.03), (x, y, top + 0.015), (0.18, 0.18, 0.19, 1), "pan")
            self._body("box", (0.2, 0.03, 0.02), (x, y - 0.21, top + 0.03), (0.1, 0.1, 0.1, 1), "pan_handle")
            self.contents.pan = Pan(temperature=v.start_temperature, ambient=v.start_temperature)
            self.pan_top = top + 0.031
        if "butter" in items:
            self.contents.butter = Butter(mass=v.butter_mass)
            self.butter_sizes = [self._body("box", (0.06 * s, 0.04 * s, 0.025 * s), self.hidden, (0.98, 0.9, 0.55, 1))
                                 for s in np.linspace(1.0, 0.1, 24) ** (1 / 3)]
            self.butter_pools = [self._body("cyl", (0.095 * math.sqrt(f), 0.002), self.hidden, (0.95, 0.8, 0.3, 1))
                                 for f in np.linspace(0.04, 1.0, 24)]
        if "egg" in items:
            self.contents.egg = Egg(temperature=8.0)
            x, y = BURNERS["front_right"][0] + dx, BURNERS["front_right"][1] + dy
            self._body("cyl", (0.065, 0.004), (x, y, self.pan_top + 0.002), (0.3, 0.3, 0.3, 1), "egg_white")
            self._body("cyl", (0.024, 0.012), (x + 0.01, y, self.pan_top + 0.008), (0.98, 0.65, 0.1, 1), "egg_yolk")
        if "onion" in items:
            self.contents.onion = Onion(temperature=self.variation.start_temperature)
            self.onion_pieces = [self._body("box", (0.014, 0.012, 0.008), self.hidden, (0.93, 0.92, 0.86, 1))
                                 for _ in range(36)]
            self.stir()
        if "broccoli" in items:
            self.contents.broccoli = Broccoli()
            self._body("cyl", (0.07, 0.06), (0.47, -0.42, top + 0.03), (0.35, 0.35, 0.37, 1), "broccoli_sieve")
            self.florets = [self._body("box", (0.035, 0.035, 0.03), self.hidden, (0.3, 0.45, 0.22, 1)) for _ in range(7)]
        if "spatula" in items:
            self._body("box", (0.24, 0.03, 0.01), (0.47, 0.42, top + 0.005), (0.4, 0.25, 0.12, 1), "spatula")

    def place(self, name: str, position) -> None:
        self.p.resetBasePositionAndOrientation(self.bodies[name], position, (0, 0, 0, 1), physicsClientId=self.client)

    def position(self, name: str) -> np.ndarray:
        return np.array(self.p.getBasePositionAndOrientation(self.bodies[name], physicsClientId=self.client)[0])

    def stir(self) -> None:
        """A spatula stroke through the onion: pieces move, browning evens out."""
        if self.contents.onion is None:
            return
        centre = self.position("pan")
        for body in self.onion_pieces:
            r, a = 0.09 * math.sqrt(self.rng.random()), self.rng.uniform(0, 2 * math.pi)
            self.p.resetBasePositionAndOrientation(
                body, (centre[0] + r * math.cos(a), centre[1] + r * math.sin(a), self.pan_top + 0.004),
                self.p.getQuaternionFromEuler((0, 0, self.rng.uniform(0, math.pi))), physicsClientId=self.client)
        self.contents.stirred_until = self.now + 2.0

    # ----- robot -----
    def set_joint(self, name: str, value: float) -> None:
        self.p.resetJointState(self.robot, self.joints[name], value, physicsClientId=self.client)

    def joint(self, name: str) -> float:
        return self.p.getJointState(self.robot, self.joints[name], physicsClientId=self.client)[0]

    def set_arm(self, side: str, q) -> None:
        for name, value in zip(ARM_JOINTS, q):
            self.set_joint(f"{side}_{name}_joint", value)

    def arm(self, side: str) -> tuple[float, ...]:
        return tuple(self.joint(f"{side}_{name}_joint") for name in ARM_JOINTS)

    def link_pose(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        state = self.p.getLinkState(self.robot, self.links[link], computeForwardKinematics=True,
                                    physicsClientId=self.client)
        return np.array(state[4]), np.array(state[5])

    def aim_head(self, target) -> None:
        """Point the head camera at ``target`` (plus the seed's small offset)."""
        pan_axis = np.array([-0.06707, 0.0, 1.121125 + self.joint("torso_lift_joint") + 0.051])
        d = np.asarray(target, float) - pan_axis
        pan = math.atan2(d[1], d[0]) + self.variation.head_offset[0]
        tilt = math.atan2(-d[2], math.hypot(d[0], d[1])) + self.variation.head_offset[1]
        self.set_joint("head_pan_joint", pan)
        self.set_joint("head_tilt_joint", tilt)

    # ----- time -----
    def heat(self, burner: str) -> float:
        return BURNER_WATTS[self.power[burner]] * self.variation.power_factor * BURNER_EFFICIENCY

    def advance(self, dt: float) -> None:
        """Step every food model by ``dt`` seconds."""
        c, self.now = self.contents, self.now + dt
        if c.water is not None:
            c.water.step(dt, self.heat("front_left"), self.now)
            if c.broccoli is not None:
                c.broccoli.step(dt, c.water.temperature)
        if c.pan is not None:
            drawn = 0.0
            if c.butter is not None:
                drawn += c.butter.step(dt, c.pan, self.now)
            if c.egg is not None:
                drawn += c.egg.step(dt, c.pan, self.now)
            if c.onion is not None:
                drawn += c.onion.step(dt, c.pan, self.now, self.now < c.stirred_until)
            c.pan.step(dt, self.heat("front_right"), drawn)
        if self.observer is not None:
            self.observer()

    # ----- looks -----
    def _update_visuals(self) -> None:
        p, c, cid = self.p, self.contents, self.client
        for name in BURNERS:
            glow = {"off": 0.0, "low": 0.35, "medium": 0.65, "high": 1.0}[self.power[name]]
            p.changeVisualShape(self.bodies[f"burner_{name}"], -1, rgbaColor=(0.2 + 0.7 * glow, 0.2, 0.2, 1),
                                physicsClientId=cid)
        if c.water is not None:
            pot = self.position("pot")
            level = pot[2] + 0.11 * min(c.water.mass / 1.8, 1.0)
            self.place("water", (pot[0], pot[1], level))
            intensity = c.water.bubbles
            shown = int(round(intensity * len(self.bubbles)))
            for i, body in enumerate(self.bubbles):
                if i < shown:
                    r, a = 0.09 * math.sqrt(self.rng.random()), self.rng.uniform(0, 2 * math.pi)
                    size = 1.0 + intensity
                    self._put(body, (pot[0] + r * math.cos(a), pot[1] + r * math.sin(a), level + 0.003 * size))
                else:
                    self._put(body)
            steam = int(round(max(intensity - 0.4, 0) / 0.6 * len(self.steam)))
            for i, body in enumerate(self.steam):
                height = level + 0.05 + ((self.now * 0.1 + i * 0.037) % 0.25)
                spot = (pot[0] + 0.05 * math.sin(i * 2.1 + self.now), pot[1] + 0.05 * math.cos(i * 1.7), height)
                self._put(body, spot if i < steam else None)
            whiteness = 0.25 * intensity
            p.changeVisualShape(self.bodies["water"], -1, rgbaColor=(0.55 + whiteness, 0.65 + whiteness * 0.8,
                                                                     0.78 + whiteness * 0.5, 1), physicsClientId=cid)
        if c.butter is not None:
            pan = self.position("pan")
            block = min(int(c.butter.melted * len(self.butter_sizes)), len(self.butter_sizes) - 1)
            for i, body in enumerate(self.butter_sizes):
                scale = (1.0 - c.butter.melted) ** (1 / 3)
                spot = (pan[0], pan[1], self.pan_top + 0.0125 * scale)
                visible = i == block and c.butter.melted < 0.97
                self._put(body, spot if visible else None)
            pool = int(c.butter.melted * len(self.butter_pools)) - 1
            for i, body in enumerate(self.butter_pools):
                self._put(body, (pan[0], pan[1], self.pan_top + 0.001) if i == pool else None)
            if pool >= 0:  # a thin film shows the dark pan through it; the pool turns yellow as it deepens
                depth = c.butter.melted ** 2
                p.changeVisualShape(self.butter_pools[pool], -1, rgbaColor=(0.2 + 0.75 * depth, 0.2 + 0.6 * depth,
                                                                            0.19 + 0.11 * depth, 1),
                                    physicsClientId=cid)
        if c.egg is not None:
            o = c.egg.opacity
            p.changeVisualShape(self.bodies["egg_white"], -1, rgbaColor=(0.3 + 0.66 * o, 0.3 + 0.66 * o,
                                                                         0.3 + 0.63 * o, 1), physicsClientId=cid)
        if c.onion is not None:
            b = c.onion.browning
            colour = np.array([0.93, 0.92, 0.86]) * (1 - b) + np.array([0.72, 0.45, 0.15]) * b
            for i, body in enumerate(self.onion_pieces):
                jitter = 0.04 * math.sin(i * 1.3)
                p.changeVisualShape(body, -1, rgbaColor=(*np.clip(colour + jitter * b, 0, 1), 1), physicsClientId=cid)
        if c.broccoli is not None:
            sieve = self.position(self.florets_in or "broccoli_sieve")
            g = c.broccoli.brightness
            for i, body in enumerate(self.florets):
                a = i * 2 * math.pi / len(self.florets)
                spot = (sieve[0] + 0.035 * math.cos(a) * (i > 0), sieve[1] + 0.035 * math.sin(a) * (i > 0),
                        sieve[2] + 0.03 + 0.01 * (i == 0))
                p.resetBasePositionAndOrientation(body, spot, (0, 0, 0, 1), physicsClientId=cid)
                p.changeVisualShape(body, -1, rgbaColor=(0.3 - 0.12 * g, 0.45 + 0.3 * g, 0.22 - 0.05 * g, 1),
                                    physicsClientId=cid)

    def render(self, size: int = 224) -> np.ndarray:
        """The head camera's image (HxWx3 uint8 RGB) of the current state."""
        p = self.p
        self._update_visuals()
        position, orientation = self.link_pose("wide_stereo_optical_frame")
        rotation = np.array(p.getMatrixFromQuaternion(orientation)).reshape(3, 3)
        view = p.computeViewMatrix(position, position + rotation[:, 2], -rotation[:, 1])
        projection = p.computeProjectionMatrixFOV(50, 1.0, 0.05, 5.0)
        v = self.variation
        image = p.getCameraImage(size, size, view, projection, renderer=p.ER_TINY_RENDERER,
                                 lightDirection=v.light_direction, lightAmbientCoeff=v.light_ambient,
                                 lightDiffuseCoeff=0.5, lightSpecularCoeff=0.2, shadow=0,
                                 physicsClientId=self.client)[2]
        return np.asarray(image, np.uint8).reshape(size, size, 4)[:, :, :3].copy()

    def close(self) -> None:
        if self.p.isConnected(self.client):
            self.p.disconnect(self.client)
