"""The shipped sim model: trained reproducibly by cookbot, loaded by name, and it sees the states it was trained on."""

import numpy as np
import pytest

pytest.importorskip("open_clip")
pytest.importorskip("pybullet")

from cookbot.lab.encoder_training import caption, render_dataset, train  # noqa: E402
from cookbot.hal.sim.world import Kitchen, Variation  # noqa: E402
from cookbot.perception.encoders import SHIPPED, encoder_id, load_encoder  # noqa: E402


def test_training_is_reproducible_from_its_seed(tmp_path):
    import torch

    first = train(tmp_path / "a", seed=3, seeds=1, states=4, steps=2, batch=8, log=lambda line: None)[1]
    second = train(tmp_path / "b", seed=3, seeds=1, states=4, steps=2, batch=8, log=lambda line: None)[1]
    a, b = torch.load(first), torch.load(second)
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    assert first.stat().st_size < 16e6


def test_captions_come_from_the_ground_truth_with_varied_phrasing():
    rng = np.random.default_rng(0)
    still = {caption("water", 0.05, rng) for _ in range(40)}
    boiling = {caption("water", 0.95, rng) for _ in range(40)}
    assert len(still) > 10 and len(boiling) > 10 and not still & boiling
    assert any("not boiling" in c for c in still) and any("pot" in c for c in boiling)
    images, captions = render_dataset(seeds=1, states=3, size=32)
    assert len(images) == len(captions) == 12 and images[0].shape == (32, 32, 3)


@pytest.mark.skipif(not SHIPPED["cookbot-sim"][1].exists(), reason="weights/cookbot-sim.pt not trained yet")
def test_shipped_model_loads_by_name_and_tells_boiling_from_still_water():
    encoder = load_encoder("openclip:cookbot-sim")
    assert encoder.id == encoder_id("openclip:cookbot-sim") and encoder.id.startswith("openclip:cookbot-sim/sha256-")
    kitchen = Kitchen({"pot", "pan", "butter", "broccoli", "spatula"}, Variation.from_seed(77), 77)
    try:
        kitchen.aim_head(kitchen.position("pot"))
        still = kitchen.render()
        kitchen.contents.water.temperature, kitchen.contents.water.boiling_for = 100.0, 30.0
        boiling = kitchen.render()
    finally:
        kitchen.close()
    images = encoder.embed_images([still, boiling])
    texts = encoder.embed_texts(["boiling water in the pot", "water that is not boiling in the pot"])
    score = images @ texts.T  # rows: still, boiling; columns: boiling text, still text
    assert score[1, 0] - score[1, 1] > score[0, 0] - score[0, 1]
    assert score[1, 0] > score[0, 0]
