import math

import pytest

from cookbot.perception.watcher import ETA_FROM, sigmoid_eta


def test_eta_is_the_distance_along_the_sigmoid_to_the_threshold():
    alpha = 0.1  # per second
    # at a = 0.5 the curve is at beta; it reaches 0.8 logit(0.8) / alpha seconds later
    assert sigmoid_eta(0.5, alpha, 0.8) == pytest.approx(math.log(4) / alpha)
    assert sigmoid_eta(0.8, alpha, 0.8) == pytest.approx(0.0, abs=1e-12)
    assert sigmoid_eta(0.95, alpha, 0.8) == 0.0


def test_no_eta_before_the_change_begins_or_without_a_slope():
    assert sigmoid_eta(ETA_FROM / 2, 0.1, 0.8) is None
    assert sigmoid_eta(0.5, 0.0, 0.8) is None


def test_no_eta_for_a_threshold_the_sigmoid_never_reaches():
    assert sigmoid_eta(0.5, 0.1, 1.0) is None
