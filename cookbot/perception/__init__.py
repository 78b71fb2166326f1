"""Continuous state recognition: similarities, sigmoid fitting, prompt weighting.

Pure numpy/scipy (DEAP for the genetic algorithm); knows nothing of recipes or robots.
"""
