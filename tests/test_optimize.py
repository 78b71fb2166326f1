import dataclasses
import random

import numpy as np
import pytest
from deap import tools

from cookbot.perception.curves import SimilarityCurves
from cookbot.perception.optimize import (
    GASettings, evolve, ga_toolbox, normalised, optimize_all, optimize_ga, optimize_one,
)

SMALL = GASettings(population=40, generations=15)


def test_same_seed_same_weights_other_seed_other_weights(boiling):
    curves = SimilarityCurves(boiling)
    first = optimize_ga(curves.score, boiling.n_prompts, SMALL, seed=3)
    again = optimize_ga(curves.score, boiling.n_prompts, SMALL, seed=3)
    other = optimize_ga(curves.score, boiling.n_prompts, SMALL, seed=4)
    assert first.tolist() == again.tolist()
    assert first.tolist() != other.tolist()


def test_ga_finds_better_weights_than_one_and_all(boiling):
    curves = SimilarityCurves(boiling)
    ga = optimize_ga(curves.score, boiling.n_prompts, GASettings(population=60, generations=30), seed=0)
    one = optimize_one(curves.score, boiling.n_prompts)
    everything = optimize_all(curves.score, boiling.n_prompts)
    e_ga, e_one, e_all = curves.score(np.stack([ga, one, everything]))
    assert e_ga > e_one and e_ga > e_all
    assert np.all((ga >= 0) & (ga <= 1))


def test_one_is_the_best_single_prompt(boiling):
    curves = SimilarityCurves(boiling)
    one = optimize_one(curves.score, boiling.n_prompts)
    singles = [curves.score(np.eye(boiling.n_prompts)[i][None])[0] for i in range(boiling.n_prompts)]
    assert one.sum() == 1 and one[int(np.argmax(singles))] == 1


def test_all_weights_every_prompt_equally():
    assert optimize_all(lambda w: w.sum(axis=1), 7).tolist() == [1.0] * 7


def test_weights_are_normalised_to_sum_1_and_all_zeros_become_equal_weights():
    assert normalised(np.array([0.0, 2.0, 6.0])).tolist() == [0.0, 0.25, 0.75]
    assert normalised(np.array([0.1, 0.3])) == pytest.approx([0.25, 0.75])  # a sum below 1 is scaled up
    assert normalised(np.zeros(4)).tolist() == [0.25] * 4


def test_evolve_and_optimize_ga_start_from_the_same_seed_by_default():
    def fitness(weights):
        return weights[:, 0] - weights[:, 1]

    *_, last = evolve(fitness, 3, SMALL)
    assert last.tolist() == optimize_ga(fitness, 3, SMALL).tolist() == optimize_ga(fitness, 3, SMALL, seed=0).tolist()


def test_toolbox_registers_the_papers_operators():
    toolbox = ga_toolbox(5, GASettings())
    assert toolbox.mate.func is tools.cxBlend and toolbox.mate.keywords == {"alpha": 0.5}
    assert toolbox.mutate.func is tools.mutGaussian
    assert toolbox.mutate.keywords == {"mu": 0.0, "sigma": 0.1, "indpb": 0.2}
    assert toolbox.select.func is tools.selTournament
    assert toolbox.select.keywords == {"tournsize": 5}


def test_every_scored_gene_lies_in_unit_range():
    # Favours weight on prompt 0 without bound, so blends and mutations push genes out of [0, 1].
    batches = []

    def fitness(weights):
        batches.append(weights.copy())
        return weights[:, 0] - weights[:, 1:].sum(axis=1)

    best = optimize_ga(fitness, 4, GASettings(population=30, generations=20), seed=1)
    genes = np.concatenate(batches)
    assert genes.min() == 0.0 and genes.max() == 1.0
    assert best.tolist() == [1.0, 0.0, 0.0, 0.0]


def test_paper_defaults():
    s = GASettings()
    assert (s.population, s.generations, s.crossover_probability, s.mutation_probability, s.tournament_size) == (
        300, 300, 0.5, 0.2, 5)
    assert s.as_dict()["mutation_sigma"] == pytest.approx(0.1)


# The tests below watch `optimize_ga` through the batches it scores: the first
# batch is the initial population, each later one a generation's new individuals.


def _run(settings: GASettings, n_prompts: int, first_scores=None, seed: int = 0):
    """Run the GA, scoring the initial population by ``first_scores(population)`` (default: its row
    index, so the last row is best) and every later individual 0; the batches scored, and the result."""
    batches = []

    def fitness(weights):
        batches.append(weights.copy())
        if len(batches) > 1:
            return np.zeros(len(weights))
        return np.arange(len(weights), dtype=float) if first_scores is None else first_scores(weights)

    return batches, optimize_ga(fitness, n_prompts, settings, seed)


def _parents(children: np.ndarray, initial: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For children made by mutation alone, the initial individual each came from (the one it
    shares most genes with, exactly) and how many genes it shares."""
    shared = (children[:, None, :] == initial[None, :, :]).sum(axis=2)
    return shared.argmax(axis=1), shared.max(axis=1)


def test_population_and_generations_set_the_number_of_evaluations():
    # With crossover certain, every pair of each generation is blended, so every offspring is new.
    batches, _ = _run(GASettings(population=12, generations=7, crossover_probability=1.0,
                                 mutation_probability=0.0), 3)
    assert [len(batch) for batch in batches] == [12] * 8


def test_without_variation_nothing_new_is_ever_scored():
    batches, best = _run(GASettings(population=12, generations=7, crossover_probability=0.0,
                                    mutation_probability=0.0), 3)
    assert [len(batch) for batch in batches] == [12]
    assert best.tolist() == batches[0][-1].tolist()


def test_the_best_individual_ever_seen_is_returned_not_the_last_generations():
    batches, best = _run(GASettings(population=12, generations=5, crossover_probability=1.0,
                                    mutation_probability=0.0), 3)
    assert best.tolist() == batches[0][-1].tolist()  # the last generation scores 0 throughout
    assert not any((batch == best).all(axis=1).any() for batch in batches[1:])


def test_the_papers_probabilities_renew_sixty_percent_of_each_generation():
    # varAnd keeps an individual unchanged with probability (1 - 0.5) * (1 - 0.2) = 0.4.
    settings = GASettings(population=100, generations=20)
    batches, _ = _run(settings, 4)
    renewed = sum(len(batch) for batch in batches[1:]) / (settings.population * settings.generations)
    assert 0.55 <= renewed <= 0.65, renewed


@pytest.mark.parametrize("probability", [0.25, 0.75])
def test_the_crossover_probability_is_the_share_of_pairs_blended(probability):
    settings = GASettings(population=100, generations=20, crossover_probability=probability,
                          mutation_probability=0.0)
    batches, _ = _run(settings, 4)
    renewed = sum(len(batch) for batch in batches[1:]) / (settings.population * settings.generations)
    assert abs(renewed - probability) <= 0.05, renewed


@pytest.mark.parametrize("alpha, outside", [(0.0, (0.0, 0.0)), (0.5, (0.15, 0.35)), (1.0, (0.25, 0.45))])
def test_blend_alpha_sets_how_far_children_reach_beyond_their_parents(alpha, outside):
    """Only initial rows 0 and 1 score, and tournaments of 1000 pick one of them every time, so
    each generation-1 child is a blend of those two. cxBlend draws gamma from [-alpha, 1 + alpha]:
    at alpha 0 every gene lies between its parents' genes; at 0.5 a child of both (half the pairs)
    reaches outside them in half its genes, at 1.0 in two thirds."""
    settings = GASettings(population=20, generations=1, crossover_probability=1.0, mutation_probability=0.0,
                          blend_alpha=alpha, tournament_size=1000)
    top_two = lambda weights: (np.arange(len(weights)) < 2).astype(float)  # noqa: E731
    batches, _ = _run(settings, 50, top_two)
    a, b = batches[0][0], batches[0][1]
    low, high = np.minimum(a, b), np.maximum(a, b)
    children = batches[1]
    beyond = (children < low - 1e-12) | (children > high + 1e-12)
    assert outside[0] <= beyond.mean() <= outside[1], beyond.mean()
    if alpha > 0:  # a blend, not a swap of genes: children of both parents hold new values
        assert not np.isin(children, np.concatenate([a, b])).all()


@pytest.mark.parametrize("probability, sigma", [(0.5, 0.02), (0.2, 0.05)])
def test_mutation_changes_the_share_of_genes_and_by_the_spread_the_settings_say(probability, sigma):
    settings = GASettings(population=40, generations=1, crossover_probability=0.0, mutation_probability=1.0,
                          gene_mutation_probability=probability, mutation_sigma=sigma)
    batches, _ = _run(settings, 50)
    initial, children = batches[0], batches[1]
    assert len(children) == 40  # every individual mutated
    parent, shared = _parents(children, initial)
    changes = children - initial[parent]
    changed = changes != 0
    assert abs(changed.mean() - probability) <= 0.05, changed.mean()
    # The median absolute change of a Gaussian is 0.674 sigma (clipping at 0 and 1 trims a few).
    assert 0.55 * sigma <= np.median(np.abs(changes[changed])) <= 0.8 * sigma


def test_tournament_size_sets_the_selection_pressure():
    """Mutation alone leaves each child most of its parent's genes, so its parent is known."""
    def parents_with(size):
        settings = GASettings(population=40, generations=1, crossover_probability=0.0,
                              mutation_probability=1.0, tournament_size=size)
        batches, _ = _run(settings, 50)
        return _parents(batches[1], batches[0])[0]

    assert set(parents_with(1000).tolist()) == {39}  # every tournament holds the best, row 39
    random_pick = parents_with(1)  # a tournament of one is a random pick
    assert len(set(random_pick.tolist())) >= 15 and 10 <= random_pick.mean() <= 30
    five = parents_with(5)  # the paper's: the best of five, mostly from the top rows
    assert five.mean() >= 27 and len(set(five.tolist())) >= 8


def test_settings_are_frozen():
    """One GASettings() is every caller's default: none may change it for the others."""
    with pytest.raises(dataclasses.FrozenInstanceError):
        GASettings().population = 10


def test_the_default_seed_is_zero():
    """optimize_ga's own default, as calibrate's and ``cookbot calibrate --seed``'s: a run that
    names no seed is the run the docs' numbers came from."""
    def fitness(weights):
        return weights[:, 0]

    assert optimize_ga(fitness, 3, SMALL).tolist() == optimize_ga(fitness, 3, SMALL, seed=0).tolist()
    assert optimize_ga(fitness, 3, SMALL).tolist() != optimize_ga(fitness, 3, SMALL, seed=1).tolist()


def test_gas_stepped_in_turn_keep_their_own_random_streams():
    """`evolve` sets its stream of `random` aside between generations: two GAs stepped in turn (as
    benchmarks/ga_speed.py steps its two sides), each with a fitness that draws from `random` too,
    end on the weights each finds alone; one step per generation, after the first population's."""
    def quiet(weights):
        return weights[:, 0] - weights[:, 1] * weights[:, 2]

    def noisy(weights):
        random.random()
        return quiet(weights)

    steps = list(zip(evolve(noisy, 4, SMALL, seed=2), evolve(noisy, 4, SMALL, seed=5)))
    assert len(steps) == SMALL.generations + 1
    assert steps[-1][0].tolist() == optimize_ga(quiet, 4, SMALL, seed=2).tolist()
    assert steps[-1][1].tolist() == optimize_ga(quiet, 4, SMALL, seed=5).tolist()
    assert optimize_ga(quiet, 4, SMALL, seed=2).tolist() != optimize_ga(quiet, 4, SMALL, seed=5).tolist()
