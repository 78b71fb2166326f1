"""Lumped thermal models of the food, stepped on the simulation clock.

Each model is a few state variables advanced by `step(dt, heat)` with the
heat flow (W) its vessel receives from the burner. The constants and their
sources are in docs/sim.md; they aim at the right shapes and time scales
(minutes to boil a litre and a half on a 2 kW burner), not at precision.
"""

from __future__ import annotations

from dataclasses import dataclass

WATER_HEAT_CAPACITY = 4186.0  # J/(kg K)
WATER_LATENT_HEAT = 2.257e6  # J/kg, vaporisation at 100 C
BOILING_POINT = 100.0  # C, at sea level
STEEL_HEAT_CAPACITY = 500.0  # J/(kg K), stainless pot
IRON_HEAT_CAPACITY = 460.0  # J/(kg K), cast-iron pan
BUTTER_HEAT_CAPACITY = 2000.0  # J/(kg K), solid butter
BUTTER_LATENT_HEAT = 90e3  # J/kg: milk fat ~110 J/g times ~0.8 fat content
BUTTER_MELTING_POINT = 34.0  # C, end of milk fat's melting range
EGG_WHITE_SETS = (60.0, 75.0)  # C: ovotransferrin gels first, ovalbumin by ~80 C
EGG_TIME_CONSTANT = 60.0  # s, egg white following the pan through a thin layer
ROLLING_BOIL_SECONDS = 8.0  # s at 100 C for the first bubbles to grow into a rolling boil
BROCCOLI_BLANCH_SECONDS = 40.0  # s time constant of the colour change in boiling water

#: Burner output (W) at each power level, before the per-seed factor.
BURNER_WATTS = {"off": 0.0, "low": 700.0, "medium": 1300.0, "high": 2000.0}
#: Share of a burner's output that reaches the vessel (electric coil, flat-bottomed vessel).
BURNER_EFFICIENCY = 0.65


def smoothstep(x: float) -> float:
    x = min(max(x, 0.0), 1.0)
    return x * x * (3 - 2 * x)


@dataclass
class Water:
    """Water in a steel pot: heats, plateaus at 100 C while boiling off, cools when the burner is off."""

    mass: float = 1.5  # kg
    temperature: float = 20.0  # C
    ambient: float = 20.0
    pot_mass: float = 1.0
    loss: float = 8.0  # W/K, convection and evaporation below the boil
    boiling_for: float = 0.0  # s at the boiling point
    boil_started_at: float | None = None

    def step(self, dt: float, heat: float, now: float) -> None:
        capacity = self.mass * WATER_HEAT_CAPACITY + self.pot_mass * STEEL_HEAT_CAPACITY
        net = heat - self.loss * (self.temperature - self.ambient)
        if self.temperature >= BOILING_POINT and net > 0:
            self.mass = max(self.mass - net * dt / WATER_LATENT_HEAT, 0.05)
            self.boiling_for += dt
            if self.boil_started_at is None:
                self.boil_started_at = now
        else:
            self.temperature = min(self.temperature + net * dt / capacity, BOILING_POINT)
            if self.temperature < BOILING_POINT - 0.5:
                self.boiling_for = max(self.boiling_for - 2 * dt, 0.0)

    @property
    def bubbles(self) -> float:
        """0 still; a few small bubbles (0.3) from 90 C; 1 at the rolling boil, soon after reaching 100 C."""
        rising = 0.3 * smoothstep((self.temperature - 90.0) / 10.0)
        return rising + 0.7 * min(self.boiling_for / ROLLING_BOIL_SECONDS, 1.0)


@dataclass
class Pan:
    """A cast-iron pan; its contents draw heat from it through ``coupling`` (W/K)."""

    temperature: float = 20.0
    ambient: float = 20.0
    mass: float = 1.2
    loss: float = 3.0

    def step(self, dt: float, heat: float, drawn: float) -> None:
        net = heat - drawn - self.loss * (self.temperature - self.ambient)
        self.temperature += net * dt / (self.mass * IRON_HEAT_CAPACITY)


@dataclass
class Butter:
    """A block of butter in a pan: warms to its melting point, then melts at that temperature."""

    mass: float = 0.04
    temperature: float = 8.0  # from the fridge
    melted: float = 0.0  # fraction
    coupling: float = 6.0  # W/K to the pan: ~24 cm2 of contact at ~2500 W/(m2 K)
    melted_at: float | None = None

    def step(self, dt: float, pan: Pan, now: float) -> float:
        """Advance; return the heat (W) drawn from the pan."""
        heat = self.coupling * (pan.temperature - self.temperature)
        if self.melted < 1.0 and self.temperature >= BUTTER_MELTING_POINT and heat > 0:
            self.melted = min(self.melted + heat * dt / (self.mass * BUTTER_LATENT_HEAT), 1.0)
            if self.melted >= 0.99 and self.melted_at is None:
                self.melted_at = now
        else:
            self.temperature += heat * dt / (self.mass * BUTTER_HEAT_CAPACITY)
        return heat


@dataclass
class Egg:
    """Egg white on a hot pan: sets early and all at once (transparent to opaque), then changes little."""

    temperature: float = 8.0
    set_at: float | None = None

    def step(self, dt: float, pan: Pan, now: float) -> float:
        change = (pan.temperature - self.temperature) * dt / EGG_TIME_CONSTANT
        self.temperature += change
        if self.opacity >= 0.95 and self.set_at is None:
            self.set_at = now
        return change * 60.0 / dt  # about 60 g of egg at ~3.6 kJ/(kg K): W drawn

    @property
    def opacity(self) -> float:
        low, high = EGG_WHITE_SETS
        return smoothstep((self.temperature - low) / (high - low))


@dataclass
class Onion:
    """Chopped onion stir-fried: sweats at ~100 C while it has moisture, browning gradually throughout."""

    temperature: float = 20.0
    moisture: float = 1.0
    browning: float = 0.0
    coupling: float = 4.0
    cooked_at: float | None = None

    def step(self, dt: float, pan: Pan, now: float, stirred: bool) -> float:
        heat = self.coupling * (pan.temperature - self.temperature) * (1.3 if stirred else 1.0)
        ceiling = 100.0 + 80.0 * (1.0 - self.moisture)
        self.temperature = min(self.temperature + heat * dt / 600.0, ceiling)
        if self.temperature >= 99.0:
            self.moisture = max(self.moisture - heat * dt / 250e3, 0.0)
        rate = 1.0 / 420.0 * smoothstep((self.temperature - 90.0) / 40.0) * (0.6 if not stirred else 1.0)
        self.browning = min(self.browning + rate * dt, 1.0)
        if self.browning >= 0.9 and self.cooked_at is None:
            self.cooked_at = now
        return heat


@dataclass
class Broccoli:
    """Broccoli florets: dull green, turning bright green when blanched in boiling water."""

    brightness: float = 0.0
    in_water: bool = False

    def step(self, dt: float, water_temperature: float) -> None:
        if self.in_water and water_temperature > 85.0:
            self.brightness += (1.0 - self.brightness) * dt / BROCCOLI_BLANCH_SECONDS
