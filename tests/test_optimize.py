import numpy as np
import pytest
from deap import tools

from cookbot.perception.curves import SimilarityCurves
from cookbot.perception.optimize import GASettings, ga_toolbox, optimize_all, optimize_ga, optimize_one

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
