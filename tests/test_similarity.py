import numpy as np
import pytest

from cookbot.errors import CookbotError
from cookbot.perception.similarity import SimilarityData, load_similarities, save_similarities


def test_round_trip_keeps_every_field(boiling, tmp_path):
    path = tmp_path / "s.npz"
    save_similarities(path, boiling)
    loaded = load_similarities(path)
    assert np.array_equal(loaded.similarities, boiling.similarities)
    assert np.array_equal(loaded.timestamps, boiling.timestamps)
    assert (loaded.fps, loaded.prompts, loaded.t_data) == (boiling.fps, boiling.prompts, boiling.t_data)


def test_fps_alone_gives_timestamps(tmp_path):
    path = tmp_path / "s.npz"
    np.savez(path, similarities=np.ones((5, 2)), polarity=[1, -1], fps=2.0)
    assert load_similarities(path).timestamps.tolist() == [0.0, 0.5, 1.0, 1.5, 2.0]


@pytest.mark.parametrize("fields, message", [
    (dict(similarities=np.ones(5), polarity=[1], fps=10.0), "T x N matrix"),
    (dict(similarities=np.ones((5, 2)), polarity=[1, -1, 1], fps=10.0), "one entry per prompt"),
    (dict(similarities=np.ones((5, 2)), polarity=[1, 0], fps=10.0), "must be \\+1 or -1"),
    (dict(similarities=np.full((5, 2), np.nan), polarity=[1, -1], fps=10.0), "NaN"),
    (dict(similarities=np.ones((5, 2)), polarity=[1, -1]), "needs field 'fps' or field 'timestamps'"),
    (dict(similarities=np.ones((3, 2)), polarity=[1, -1], timestamps=[0, 2, 1]), "strictly increasing"),
    (dict(polarity=[1, -1], fps=10.0), "missing field 'similarities'"),
    (dict(similarities=np.ones((5, 2)), polarity=[1, -1], fps=-1.0), "'fps' must be a positive"),
])
def test_bad_files_name_the_field(tmp_path, fields, message):
    path = tmp_path / "bad.npz"
    np.savez(path, **fields)
    with pytest.raises(CookbotError, match=message):
        load_similarities(path)


def test_unreadable_and_missing_files(tmp_path):
    (tmp_path / "junk.npz").write_text("not a zip")
    with pytest.raises(CookbotError, match="not a readable .npz"):
        load_similarities(tmp_path / "junk.npz")
    with pytest.raises(CookbotError, match="no such similarity file"):
        load_similarities(tmp_path / "absent.npz")


def test_validate_rejects_timestamps_of_the_wrong_length():
    with pytest.raises(CookbotError, match="one entry per frame"):
        SimilarityData(np.ones((4, 2)), np.array([1.0, -1.0]), np.arange(3.0)).validate()
