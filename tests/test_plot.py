"""The paper's result figure (`cookbot evaluate --plot`): what each line on the axes shows."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from cookbot.perception.calibration import Judgement
from cookbot.perception.plot import draw_judgement
from cookbot.perception.sigmoid import SigmoidFit, frame_index, sigmoid


def judgement(t_detected: float | None, t_data: float | None) -> Judgement:
    """A 100-frame recording at 2 fps whose scaled values dip to -0.6 and peak at 1.5."""
    timestamps = np.arange(100) / 2.0
    values = np.clip(sigmoid(frame_index(100), 0.2, 60.0) + 0.1 * np.sin(timestamps), -0.6, 1.5)
    values[10], values[80] = -0.6, 1.5
    fit = SigmoidFit(np.array([0.2]), np.array([60.0]), np.array([0.05]), np.array([True]), 100)
    return Judgement(timestamps, values, values * 0.9, t_detected, t_data, fit, 0.8)


def drawn(shown: Judgement, title: str = "") -> plt.Axes:
    figure, ax = plt.subplots()
    draw_judgement(ax, shown, title)
    plt.close(figure)
    return ax


def test_the_figure_draws_the_values_their_average_the_sigmoid_and_the_detection_step():
    shown = judgement(t_detected=31.5, t_data=30.0)
    ax = drawn(shown, "water")
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert list(lines) == ["raw", "average", "sigmoid", "detected"]
    for label, expected in (("raw", shown.values), ("average", shown.averages),
                            ("sigmoid", sigmoid(frame_index(100), 0.2, 60.0)),
                            ("detected", (shown.timestamps >= 31.5).astype(float))):
        assert np.array_equal(lines[label].get_xdata(), shown.timestamps), label
        assert np.allclose(lines[label].get_ydata(), expected, rtol=0, atol=1e-15), label
    assert lines["detected"].get_ydata()[63] == 1.0 and lines["detected"].get_ydata()[62] == 0.0  # fires at 31.5 s
    (arrow,) = ax.texts
    assert arrow.xy == (30.0, 0.0) and arrow.xyann == (30.0, -0.35)  # up to the axis at t_data
    assert ax.get_title() == f"water  E = {shown.score:.1f}, t_diff = 1.5 s"
    assert ax.get_ylim() == pytest.approx((-0.6, 1.5))  # wide enough for the values beyond [-0.4, 1.2]


def test_a_recognizer_that_never_fires_draws_no_step_and_says_so():
    shown = judgement(t_detected=None, t_data=None)
    shown.values[10], shown.values[80] = 0.0, 1.0
    ax = drawn(shown)
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert not lines["detected"].get_ydata().any() and not ax.texts
    assert ax.get_title() == f"E = {shown.score:.1f}, t_diff = none"
    assert ax.get_ylim() == pytest.approx((-0.4, 1.2))
