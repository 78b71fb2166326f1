import re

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


GOOD = dict(similarities=np.ones((5, 2)), polarity=[1, -1], fps=10.0)


@pytest.mark.parametrize("field, value, message", [
    ("roi", np.float64(0.5), "field 'roi' must be a list of real numbers, got shape () of float64"),
    ("roi", np.array([0.1, 0.2]), "field 'roi': must be 4 numbers (left, top, right, bottom), got 2"),
    ("roi", np.array([0.9, 0.9, 0.1, 0.1]), "field 'roi': [0.9, 0.9, 0.1, 0.1] must satisfy 0 <= left < right"),
    ("prompts", np.array("one"), "field 'prompts' must be a list of strings, got shape () of <U3"),
    ("encoder", np.array(["a", "b"]), "field 'encoder' must be one string, got shape (2,) of <U1"),
    ("fps", np.complex128(1 + 2j), "field 'fps' must be one real number, got shape () of complex128"),
    ("fps", 1e300, "field 'fps' must be a positive number of at most 1000, got 1e+300"),
    ("t_data", np.nan, "field 't_data' must be a finite number of seconds, got nan"),
    ("similarities", np.array([["a", "b"]] * 5), "field 'similarities' must be a T x N matrix of real numbers"),
])
def test_malformed_fields_are_named(tmp_path, field, value, message):
    """F-19: each of these crashed (TypeError, a pydantic traceback after the GA) or was silently kept."""
    path = tmp_path / "bad.npz"
    np.savez(path, **{**GOOD, field: value})
    with pytest.raises(CookbotError) as raised:
        load_similarities(path)
    assert str(raised.value).startswith(f"{path}: {message}") and "\n" not in str(raised.value)


@pytest.mark.parametrize("content, message", [
    (b"", "not a readable .npz similarity file (No data left in file)"),
    (b"\x80\x04K\x01.", "it holds pickled objects, which cookbot never loads"),
])
def test_empty_and_pickled_files(tmp_path, content, message):
    (tmp_path / "bad.npz").write_bytes(content)
    with pytest.raises(CookbotError, match=re.escape(message)):
        load_similarities(tmp_path / "bad.npz")


def test_calibrate_names_the_bad_field_before_any_work(cookbot, tmp_path):
    np.savez(tmp_path / "roi.npz", **{**GOOD, "roi": np.float64(0.5)})
    result = cookbot("calibrate", "--similarities", "roi.npz", "--out", "r.yaml")
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr == "cookbot: error: roi.npz: field 'roi' must be a list of real numbers, got shape () of float64\n"
    assert not (tmp_path / "r.yaml").exists()


def test_unreadable_and_missing_files(tmp_path):
    (tmp_path / "junk.npz").write_text("not a zip")
    with pytest.raises(CookbotError, match="not a readable .npz"):
        load_similarities(tmp_path / "junk.npz")
    with pytest.raises(CookbotError, match="no such similarity file"):
        load_similarities(tmp_path / "absent.npz")


def test_validate_rejects_timestamps_of_the_wrong_length():
    with pytest.raises(CookbotError, match="one entry per frame"):
        SimilarityData(np.ones((4, 2)), np.array([1.0, -1.0]), np.arange(3.0)).validate()
