"""Choosing prompt weights: the paper's genetic algorithm (OPT) and its baselines ONE and ALL.

Each method maps a fitness -- ``E`` for every row of a P x N weight matrix,
`SimilarityCurves.score` -- to one weight vector. The GA keeps DEAP's toolbox
with the paper's operators registered by name; only the evaluation differs
from DEAP's ``eaSimple``: each generation's new individuals have their genes
clipped into [0, 1] and are scored in a single batch, rather than one
``map`` call apiece.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass

import numpy as np
from deap import base, creator, tools
from deap.algorithms import varAnd

#: ``E`` for each row of a (P x N) weight matrix.
Fitness = Callable[[np.ndarray], np.ndarray]

@dataclass(frozen=True)
class GASettings:
    """The genetic algorithm's settings; the defaults are the paper's (``method.md``)."""

    population: int = 300
    generations: int = 300
    crossover_probability: float = 0.5
    blend_alpha: float = 0.5
    mutation_probability: float = 0.2
    mutation_sigma: float = 0.1
    gene_mutation_probability: float = 0.2
    tournament_size: int = 5

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


if not hasattr(creator, "PromptFitness"):
    creator.create("PromptFitness", base.Fitness, weights=(1.0,))
    creator.create("PromptWeights", list, fitness=creator.PromptFitness)


def _clone(individual: list) -> list:
    """A cheaper `copy.deepcopy` for a flat list of floats and its fitness."""
    twin = creator.PromptWeights(individual)
    twin.fitness.wvalues = individual.fitness.wvalues  # the stored form; `values` would re-weight it
    return twin


def ga_toolbox(n_prompts: int, settings: GASettings) -> base.Toolbox:
    """The paper's GA as a DEAP toolbox: uniform init, cxBlend, mutGaussian, selTournament."""
    toolbox = base.Toolbox()
    toolbox.register("gene", random.random)
    toolbox.register("individual", tools.initRepeat, creator.PromptWeights, toolbox.gene, n_prompts)
    toolbox.register("population", tools.initRepeat, list, toolbox.individual)
    toolbox.register("clone", _clone)
    toolbox.register("mate", tools.cxBlend, alpha=settings.blend_alpha)
    toolbox.register("mutate", tools.mutGaussian, mu=0.0, sigma=settings.mutation_sigma,
                     indpb=settings.gene_mutation_probability)
    toolbox.register("select", tools.selTournament, tournsize=settings.tournament_size)
    return toolbox


def _clip_and_score(fitness: Fitness, individuals: list) -> None:
    """Clip the genes of new individuals back into [0, 1] (``method.md``: after
    variation) and score them all in one call of ``fitness``."""
    if individuals:
        genes = np.clip(np.asarray(individuals, dtype=np.float64), 0.0, 1.0)
        for individual, clipped, value in zip(individuals, genes.tolist(), fitness(genes)):
            individual[:] = clipped
            individual.fitness.values = (float(value),)


def evolve(fitness: Fitness, n_prompts: int, settings: GASettings = GASettings(),
           seed: int = 0) -> Iterator[np.ndarray]:
    """The paper's GA (``eaSimple`` with a hall of fame) one generation at a time: yields the best
    weight vector ever seen once the first population is scored and after each generation.

    DEAP's operators draw from Python's `random`; the GA keeps its own stream of it, seeded with
    ``seed`` and set aside between generations, so the same seed and data give the same weights
    whatever runs between the generations (another GA, the fitness itself).
    """
    toolbox = ga_toolbox(n_prompts, settings)
    best = tools.HallOfFame(1)
    stream = random.Random(seed).getstate()
    population: list = []
    for generation in range(settings.generations + 1):
        caller = random.getstate()
        random.setstate(stream)
        if generation == 0:
            population = toolbox.population(n=settings.population)
        else:
            offspring = toolbox.select(population, len(population))
            population = varAnd(offspring, toolbox, settings.crossover_probability, settings.mutation_probability)
        stream = random.getstate()
        random.setstate(caller)
        _clip_and_score(fitness, [individual for individual in population if not individual.fitness.valid])
        best.update(population)
        yield np.asarray(best[0], dtype=np.float64)


def optimize_ga(fitness: Fitness, n_prompts: int, settings: GASettings = GASettings(), seed: int = 0) -> np.ndarray:
    """The best weight vector ever seen by the paper's GA: `evolve` to its last generation."""
    *_, best = evolve(fitness, n_prompts, settings, seed)
    return best


def optimize_one(fitness: Fitness, n_prompts: int) -> np.ndarray:
    """ONE: the single prompt with the highest ``E`` (a one-hot weight vector)."""
    candidates = np.eye(n_prompts)
    return candidates[int(np.argmax(fitness(candidates)))]


def optimize_all(fitness: Fitness, n_prompts: int) -> np.ndarray:
    """ALL: every prompt weighted equally, no optimisation."""
    return np.ones(n_prompts)


def normalised(weights: np.ndarray) -> np.ndarray:
    """``weights`` summing to 1, as a recognizer file stores them; equal weights where all are 0 (the
    GA's best of a population that all scored 0 may be the zero vector)."""
    weights = np.asarray(weights, dtype=np.float64)
    total = weights.sum()
    return weights / total if total > 0 else np.full(len(weights), 1.0 / len(weights))
