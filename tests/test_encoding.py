import json
from pathlib import Path

import numpy as np
import pytest

from conftest import cooking_frames
from cookbot.errors import CookbotError
from cookbot.perception.encoding import EmbeddingCache, RegionOfInterest, embed_recording, encode_recording
from cookbot.perception.prompts import Prompt
from cookbot.media import open_recording, write_folder

pytest.importorskip("open_clip")

PROMPTS = [Prompt(text="boiling water in the pot", polarity=1), Prompt(text="cold still water", polarity=-1)]


class CountingEncoder:
    """A real encoder that also counts how many images reach its image model."""

    def __init__(self, encoder):
        self.encoder, self.id, self.images_seen = encoder, encoder.id, 0

    def embed_images(self, images):
        self.images_seen += len(images)
        return self.encoder.embed_images(images)

    def embed_texts(self, texts):
        return self.encoder.embed_texts(texts)


@pytest.fixture
def encoder(tiny_clip):
    from cookbot.perception.encoders import load_encoder

    return CountingEncoder(load_encoder(tiny_clip))


@pytest.fixture
def recording(tmp_path):
    write_folder(cooking_frames(20), tmp_path / "rec", fps=10.0, t_data=1.5)
    return open_recording(tmp_path / "rec")


def test_similarities_are_image_text_cosines(encoder, recording):
    data = encode_recording(recording, PROMPTS, encoder)
    images = [f.image() for f in recording.frames()]
    expected = encoder.embed_images(images) @ encoder.embed_texts([p.text for p in PROMPTS]).T
    assert np.allclose(data.similarities, expected, atol=1e-6)
    assert data.polarity.tolist() == [1, -1] and data.fps == 10.0 and data.t_data == 1.5
    assert data.encoder == encoder.id and data.prompts == tuple(p.text for p in PROMPTS)


def test_cache_hit_miss_and_invalidation(encoder, recording, tmp_path, tiny_clip):
    cache = EmbeddingCache(tmp_path / "cache.sqlite")
    first = encode_recording(recording, PROMPTS, encoder, cache=cache)
    assert encoder.images_seen == 20
    other_prompts = [Prompt(text="a pot", polarity=1)]
    again = encode_recording(recording, PROMPTS, encoder, cache=cache)
    encode_recording(recording, other_prompts, encoder, cache=cache)
    assert encoder.images_seen == 20  # hits: the image model did not run again
    assert np.array_equal(first.similarities, again.similarities)
    encode_recording(recording, PROMPTS, encoder, RegionOfInterest(0.2, 0.2, 0.8, 0.8), cache)
    assert encoder.images_seen == 40  # another crop is another entry
    encoder.id = encoder.id + "-retrained"
    encode_recording(recording, PROMPTS, encoder, cache=cache)
    assert encoder.images_seen == 60  # another encoder never reads the old entries


def test_a_corrupt_cache_is_one_error_that_says_it_can_be_deleted(tmp_path):
    path = tmp_path / "embeddings.sqlite"
    path.write_bytes(np.random.default_rng(0).bytes(10000))
    with pytest.raises(CookbotError, match="cannot use this embedding cache .*delete it") as err:
        EmbeddingCache(path).get("ns", ["a"])
    assert str(path) in str(err.value) and "\n" not in str(err.value)


def test_a_cached_vector_of_another_size_is_one_error(encoder, recording, tmp_path):
    cache = EmbeddingCache(tmp_path / "cache.sqlite")
    cache.put(f"{encoder.id}|text", {p.text: np.ones(3, np.float32) for p in PROMPTS[:1]})
    with pytest.raises(CookbotError, match="differ in size"):
        encode_recording(recording, PROMPTS, encoder, cache=cache)


def test_region_of_interest_crops_before_encoding(encoder, recording):
    roi = RegionOfInterest.parse("0.25,0.5,0.75,1")
    _, embeddings = embed_recording(recording, encoder, roi)
    images = [f.image() for f in recording.frames()]
    assert roi.crop(images[0]).shape == (24, 24, 3)
    assert np.allclose(embeddings, encoder.embed_images([roi.crop(i) for i in images]), atol=1e-6)
    with pytest.raises(CookbotError, match="must be four numbers"):
        RegionOfInterest.parse("0,0,1")
    with pytest.raises(CookbotError, match="0 <= left < right <= 1"):
        RegionOfInterest(0.5, 0, 0.4, 1)


@pytest.mark.parametrize("text", ["0,0,1,1,1", "left,top,1,1", ""])
def test_a_region_of_interest_not_of_four_numbers_is_one_error(text):
    with pytest.raises(CookbotError, match=f"'{text}' must be four numbers"):
        RegionOfInterest.parse(text)


def test_the_cache_makes_its_folders(tmp_path):
    cache = EmbeddingCache(tmp_path / "a" / "b" / "embeddings.sqlite")
    cache.put("ns", {"k": np.ones(2, np.float32)})
    assert list(cache.get("ns", ["k"])) == ["k"] and (tmp_path / "a" / "b" / "embeddings.sqlite").is_file()


@pytest.mark.parametrize("box, shape", [
    ((0.5, 0.5, 0.501, 0.501), (1, 1)),  # thinner than a pixel: still one row and one column
    ((0.505, 0.51, 0.5051, 0.5101), (1, 1)),  # the same from an odd row and column (51, 101)
    ((0.0, 0.0, 0.004, 1.0), (100, 1)),
    ((0.0, 0.996, 1.0, 1.0), (1, 200)),  # at the bottom edge (the first row was past the last)
    ((0.998, 0.0, 1.0, 1.0), (100, 1)),  # at the right edge
    ((0.25, 0.1, 0.75, 0.2), (10, 100)),
])
def test_a_region_of_interest_keeps_at_least_one_pixel_each_way(box, shape):
    image = np.arange(100 * 200 * 3, dtype=np.uint32).reshape(100, 200, 3)
    crop = RegionOfInterest(*box).crop(image)
    top, left = min(round(box[1] * 100), 99), min(round(box[0] * 200), 199)
    assert crop.shape[:2] == shape and np.array_equal(crop[0, 0], image[top, left])


def test_the_cache_returns_every_key_of_a_long_lookup(tmp_path):
    # Lookups go to SQLite in chunks (its limit on a statement's variables); none may be dropped.
    cache = EmbeddingCache(tmp_path / "cache.sqlite")
    vectors = {f"frame-{i}": np.full(2, i, np.float32) for i in range(1201)}
    cache.put("ns", vectors)
    found = cache.get("ns", list(vectors))
    assert found.keys() == vectors.keys() and all(np.array_equal(found[k], v) for k, v in vectors.items())


def test_the_default_cache_is_under_the_home_directory_or_cookbot_cache(tmp_path, monkeypatch):
    from cookbot.perception.encoding import default_cache_path

    monkeypatch.delenv("COOKBOT_CACHE", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))
    assert default_cache_path() == tmp_path / ".cache" / "cookbot" / "embeddings.sqlite"
    monkeypatch.setenv("COOKBOT_CACHE", str(tmp_path / "elsewhere"))
    assert default_cache_path() == tmp_path / "elsewhere" / "embeddings.sqlite"


def test_frames_are_encoded_in_chunks_of_64_and_progress_counts_them(encoder, tmp_path):
    write_folder(cooking_frames(150, size=16), tmp_path / "long", fps=10.0)
    done = []
    timestamps, _ = embed_recording(open_recording(tmp_path / "long"), encoder, progress=done.append)
    assert done == [64, 64, 22] and len(timestamps) == 150 and encoder.images_seen == 150


def test_two_usable_frames_are_enough_and_one_is_not(encoder, tmp_path):
    write_folder(cooking_frames(2), tmp_path / "two", fps=10.0)
    assert encode_recording(open_recording(tmp_path / "two"), PROMPTS, encoder).n_frames == 2
    (tmp_path / "two" / "frame_000001.png").write_bytes(b"junk")
    with pytest.raises(CookbotError, match="needs at least two usable frames, found 1"):
        encode_recording(open_recording(tmp_path / "two"), PROMPTS, encoder)


def test_skipped_frames_leave_timestamps_to_the_window(encoder, recording, capsys):
    (recording.path / "frame_000004.png").write_bytes(b"junk")
    data = encode_recording(recording, PROMPTS, encoder)
    assert data.n_frames == 19 and data.fps is None and 0.4 not in data.timestamps.tolist()
    assert "frame 4" in capsys.readouterr().err
    with pytest.raises(CookbotError, match="frame 4"):
        encode_recording(recording, PROMPTS, encoder, on_corrupt="fail")


def test_calibrate_and_evaluate_from_recordings_through_the_cli(cookbot, tmp_path, tiny_clip):
    write_folder(cooking_frames(60, seed=0), tmp_path / "opt", fps=10.0, t_data=5.0)
    write_folder(cooking_frames(60, seed=1), tmp_path / "eval", fps=10.0, t_data=5.0)
    made = cookbot("prompts", "generate", "--object", "water", "--container", "pot", "--changed", "boiled,boiling",
                   "--unchanged", "unboiled,not boiling", "--max", "12", "--out", "p.yaml")
    assert made.returncode == 0, made.stderr
    listed = cookbot("prompts", "show", "p.yaml").stdout.splitlines()
    assert len(listed) == 12 and listed[0].startswith("+1  ")
    cache = ["--cache", "cache.sqlite"]
    encoded = cookbot("encode", "opt", "--prompts", "p.yaml", "--encoder", tiny_clip, "--out", "opt.npz", *cache)
    assert encoded.returncode == 0, encoded.stderr
    calibrated = cookbot("calibrate", "--recording", "opt", "--prompts", "p.yaml", "--encoder", tiny_clip,
                         "--window", "1", "--population", "20", "--generations", "5", "--out", "r.yaml",
                         "--json", *cache)
    assert calibrated.returncode == 0, calibrated.stderr
    assert len(json.loads(calibrated.stdout)["weights"]) == 12
    from cookbot.perception.recognizer import load_recognizer

    spec = load_recognizer(tmp_path / "r.yaml")
    assert spec.encoder.startswith("openclip:cookbot-test-tiny/sha256-") and spec.calibration.source == "opt"
    judged = cookbot("evaluate", "r.yaml", "--recording", "eval", "--encoder", tiny_clip, "--json", *cache)
    assert judged.returncode == 0, judged.stderr
    assert json.loads(judged.stdout)["t_data"] == 5.0
    unnamed = cookbot("evaluate", "r.yaml", "--recording", "eval")  # a checkpoint file only its path names
    assert unnamed.returncode == 2 and unnamed.stderr == (
        f"cookbot: error: eval: r.yaml was calibrated with '{spec.encoder}', which names no model to load by "
        f"itself: give it with --encoder SPEC\n")
    cookbot("synthesize", "--frames", "600", "--prompts", "4", "--out", "s.npz")
    cookbot("calibrate", "--similarities", "s.npz", "--method", "one", "--out", "none.yaml")
    unknown = cookbot("evaluate", "none.yaml", "--recording", "eval")  # calibrated on similarities of no encoder
    assert unknown.returncode == 2 and "needs --encoder SPEC" in unknown.stderr, unknown.stderr
    shipped = Path(__file__).parents[1] / "weights" / "water_boiling.yaml"  # the model cookbot ships: its own
    by_default = cookbot("evaluate", shipped, "--recording", "eval", "--json", *cache)
    named = cookbot("evaluate", shipped, "--recording", "eval", "--encoder", "openclip:cookbot-sim", "--json", *cache)
    assert by_default.returncode == 0 and by_default.stdout == named.stdout, by_default.stderr
    # a recognizer refuses similarities from another encoder
    from cookbot.perception.similarity import load_similarities, save_similarities

    data = load_similarities(tmp_path / "opt.npz")
    save_similarities(tmp_path / "other.npz", type(data)(**{**data.__dict__, "encoder": "openclip:ViT-B-32/openai"}))
    refused = cookbot("evaluate", "r.yaml", "--similarities", "other.npz")
    assert refused.returncode == 2 and "calibrated with" in refused.stderr


def test_prompt_spec_errors_are_one_line(cookbot):
    result = cookbot("prompts", "generate", "--object", "water", "--changed", "", "--unchanged", "raw",
                     "--out", "p.yaml")
    assert result.returncode == 2 and "field 'changed'" in result.stderr and "Traceback" not in result.stderr


def test_encode_reads_a_bag_from_before_iron(cookbot, tmp_path, tiny_clip):
    pytest.importorskip("rosbags")
    from test_recordings import _make_pre_iron, _write_bag

    _write_bag(tmp_path / "bag", cooking_frames(6), ("/cam/image",))
    _make_pre_iron(tmp_path / "bag")
    cookbot("prompts", "generate", "--object", "water", "--changed", "boiled", "--unchanged", "cold",
            "--max", "4", "--out", "p.yaml")
    encoded = cookbot("encode", "bag", "--prompts", "p.yaml", "--encoder", tiny_clip, "--out", "bag.npz",
                      "--no-cache", "--ros-distro", "foxy")
    assert encoded.returncode == 0, encoded.stderr
    from cookbot.perception.similarity import load_similarities

    assert load_similarities(tmp_path / "bag.npz").n_frames == 6
