"""The paper's four state changes, recorded in the sim with the ground truth of when each ends."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cookbot.hal.sim.backend import BROCCOLI_KITCHEN  # its recognizers are calibrated on the scene they watch
from cookbot.hal.sim.food import ROLLING_BOIL_SECONDS
from cookbot.hal.sim.world import Kitchen, Variation
from cookbot.media import FolderWriter


@dataclass(frozen=True)
class Scenario:
    """What is on the stove, which burner heats it, what the camera watches, and when the change ends."""

    items: frozenset[str]
    burner: str
    power: str
    watch: str
    ended: Callable[[Kitchen], float | None]
    pan_preheated: float | None = None
    stirred: bool = False



SCENARIOS = {
    "water_boiling": Scenario(
        frozenset(BROCCOLI_KITCHEN), "front_left", "high", "pot",
        lambda k: None if k.contents.water.boil_started_at is None
        else k.contents.water.boil_started_at + ROLLING_BOIL_SECONDS),
    "butter_melting": Scenario(frozenset(BROCCOLI_KITCHEN), "front_right", "medium", "pan",
                               lambda k: k.contents.butter.melted_at),
    "egg_frying": Scenario(frozenset({"pan", "egg"}), "front_right", "medium", "pan",
                           lambda k: k.contents.egg.set_at, pan_preheated=150.0),
    "onion_stir_frying": Scenario(frozenset({"pan", "onion"}), "front_right", "high", "pan",
                                  lambda k: k.contents.onion.cooked_at, pan_preheated=140.0, stirred=True),
}


def record(name: str, seed: int, out: str | Path, fps: float = 10.0, size: int = 224,
           after: float = 0.2, limit: float = 1800.0, progress: Callable[[float], None] | None = None) -> Path:
    """Record ``SCENARIOS[name]`` with seed ``seed`` into a recording folder with ``t_data`` in meta.yaml.

    Frames come at ``fps`` (one per stir, every 3 to 5 s, for onion) until
    ``after`` x the change's duration past its end, or ``limit`` seconds.
    """
    scenario = SCENARIOS[name]
    variation = Variation.from_seed(seed)
    kitchen = Kitchen(set(scenario.items), variation, seed)
    writer = FolderWriter(out)
    rng = np.random.default_rng([seed, 7])
    try:
        if scenario.pan_preheated is not None:
            kitchen.contents.pan.temperature = scenario.pan_preheated
        kitchen.power[scenario.burner] = scenario.power
        kitchen.aim_head(kitchen.position(scenario.watch))
        dt, next_frame, ended = 1.0 / fps, 0.0, None
        while kitchen.now < limit:
            if ended is None:
                ended = scenario.ended(kitchen)
            elif kitchen.now >= ended * (1 + after) + 5.0:
                break
            if kitchen.now >= next_frame - 1e-9:
                if scenario.stirred:
                    kitchen.stir()
                writer.add(kitchen.render(size), kitchen.now)
                next_frame += rng.uniform(3.0, 5.0) if scenario.stirred else dt
                if progress:
                    progress(kitchen.now)
            kitchen.advance(dt)
    finally:
        kitchen.close()
    return writer.close(fps=None if scenario.stirred else fps, t_data=ended, scenario=name, seed=seed,
                        frames=writer.count)
