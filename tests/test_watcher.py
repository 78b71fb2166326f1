import math

import numpy as np
import pytest

from conftest import exact_spec
from cookbot.errors import CookbotError
from cookbot.perception.watcher import ETA_FROM, Watcher, sigmoid_eta


class Flat:
    """An encoder of 96 x 96 images whose embeddings say nothing."""

    id, image_size = "test:flat", 96

    def embed_images(self, images):
        return np.tile(np.array([1.0, 0.0], np.float32), (len(images), 1))

    def embed_texts(self, texts):
        return np.tile(np.array([1.0, 0.0], np.float32), (len(texts), 1))


def test_frame_size_is_what_the_crop_needs_to_fill_the_encoders_input():
    assert Watcher(exact_spec(), Flat()).frame_size == 96
    cropped = exact_spec().model_copy(update={"roi": (0.25, 0.0, 0.75, 0.8)})  # half the width, 0.8 of the height
    assert Watcher(cropped, Flat()).frame_size == 192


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


def test_a_crop_of_part_of_the_height_needs_a_taller_frame():
    lower_quarter = exact_spec().model_copy(update={"roi": (0.0, 0.5, 1.0, 0.75)})  # the full width, 0.25 of the height
    assert Watcher(lower_quarter, Flat()).frame_size == 384


@pytest.mark.parametrize("average", [0.999, 1.0, 1.2])
def test_an_average_at_or_past_the_top_of_the_sigmoid_is_due_now(average):
    """A scaled average may reach 1 or pass it (the scaling's a_max is a calibration recording's); the curve's
    logit is taken of it clipped to 0.999, so it is due at once instead of a math error."""
    assert sigmoid_eta(average, 0.1, 0.8) == 0.0
    assert sigmoid_eta(average, 0.1, 0.9999) == pytest.approx((math.log(9999) - math.log(999)) / 0.1)


def test_an_eta_from_exactly_eta_from_and_none_for_a_falling_fit_or_a_threshold_above_1():
    assert sigmoid_eta(ETA_FROM, 0.1, 0.8) == pytest.approx((math.log(4) - math.log(ETA_FROM / (1 - ETA_FROM))) / 0.1)
    assert sigmoid_eta(0.5, -0.1, 0.8) is None
    assert sigmoid_eta(0.5, 0.1, 1.5) is None


@pytest.mark.parametrize("other", ["test:aaa", "test:zzz"])
def test_a_watcher_refuses_an_encoder_other_than_its_recognizers(other):
    with pytest.raises(CookbotError, match=f"recognizer 'exact' was calibrated with encoder '{other}', not 'test:flat'"):
        Watcher(exact_spec().model_copy(update={"encoder": other}), Flat())
    same = "".join(["test:", "flat"])  # equal to Flat.id, not the same object
    assert Watcher(exact_spec().model_copy(update={"encoder": same}), Flat()).encoder.id == "test:flat"
