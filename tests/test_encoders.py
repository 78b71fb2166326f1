import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import cooking_frames
from cookbot.errors import CookbotError
from cookbot.perception.encoders import Encoder, load_encoder

open_clip = pytest.importorskip("open_clip")
torch = pytest.importorskip("torch")


def test_checkpoint_loads_through_the_users_path_and_matches_open_clip(tiny_clip):
    from PIL import Image

    encoder = load_encoder(tiny_clip, batch_size=3)
    assert isinstance(encoder, Encoder)
    config, checkpoint = tiny_clip.removeprefix("openclip:").split(".json/")
    model, _, preprocess = open_clip.create_model_and_transforms("cookbot-test-tiny", pretrained=checkpoint)
    model.eval()
    images = [image for image, _ in cooking_frames(7)]
    texts = ["boiling water in the pot", "a pot of cold water"]
    with torch.no_grad():
        direct_images = model.encode_image(torch.stack([preprocess(Image.fromarray(i)) for i in images]))
        direct_texts = model.encode_text(open_clip.get_tokenizer("cookbot-test-tiny")(texts))
    direct_images = torch.nn.functional.normalize(direct_images, dim=-1).numpy()
    direct_texts = torch.nn.functional.normalize(direct_texts, dim=-1).numpy()
    got_images, got_texts = encoder.embed_images(images), encoder.embed_texts(texts)
    assert got_images.shape == (7, 32) and got_images.dtype == np.float32
    assert np.allclose(got_images, direct_images, atol=1e-3)  # preprocessed on arrays: a pixel 1/255 off at times
    assert np.allclose(got_texts, direct_texts, atol=1e-5)
    assert np.allclose(np.linalg.norm(got_images, axis=1), 1.0, atol=1e-5)


def test_id_names_architecture_and_checkpoint_content(tiny_clip, tmp_path):
    encoder = load_encoder(tiny_clip)
    assert encoder.id.startswith("openclip:cookbot-test-tiny/sha256-")
    config, checkpoint = tiny_clip.removeprefix("openclip:").split(".json/")
    state = torch.load(checkpoint)
    state["logit_scale"] = state["logit_scale"] + 1
    other = tmp_path / "other.pt"
    torch.save(state, other)
    assert load_encoder(f"openclip:{config}.json/{other}").id != encoder.id


def test_offline_pretrained_tag_is_one_clear_line(tmp_path):
    from cookbot.perception.prompts import Prompt, save_prompt_set
    from cookbot.media import write_folder

    write_folder(cooking_frames(3), tmp_path / "rec", fps=10.0)
    save_prompt_set(tmp_path / "p.yaml", [Prompt(text="boiling water", polarity=1)])
    env = {**os.environ, "HF_HUB_OFFLINE": "1", "HF_HOME": str(tmp_path / "empty-cache")}
    result = subprocess.run(
        [sys.executable, "-m", "cookbot.cli", "encode", "rec", "--prompts", "p.yaml", "--no-cache",
         "--encoder", "openclip:ViT-B-32/laion2b_s34b_b79k", "--out", "s.npz"],
        cwd=tmp_path, capture_output=True, text=True, env=env, timeout=300)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    line = result.stderr.strip().splitlines()[-1]
    assert "cannot load OpenCLIP weights 'ViT-B-32/laion2b_s34b_b79k'" in line and "HF_HOME" in line
    assert not (tmp_path / "s.npz").exists()


@pytest.mark.parametrize("spec, message", [
    ("openclip:ViT-B-32/no_such_tag", r"no pretrained tag 'no_such_tag' for ViT-B-32 \(known: [^)]*\bopenai\b"),
    ("openclip:ViT-B-32/missing/checkpoint.pt", "no such OpenCLIP checkpoint file"),
    ("openclip:NoSuchNet/openai", "unknown OpenCLIP architecture 'NoSuchNet'"),
    ("openclip:/nowhere/config.json/x.pt", "no such OpenCLIP model config"),
    ("clip:ViT-B-32", "unknown encoder 'clip:ViT-B-32'"),
    ("zzz:ViT-B-32", "unknown encoder 'zzz:ViT-B-32'"),  # a backend name sorting after both
])
def test_bad_specs_are_named(spec, message):
    with pytest.raises(CookbotError, match=message):
        load_encoder(spec)


@pytest.mark.parametrize("spec, expected", [
    ("imagebind", "imagebind:huge"), ("imagebind:huge", "imagebind:huge"),
    ("openclip:ViT-B-32/openai", "openclip:ViT-B-32/openai"), ("openclip:ViT-B-32", "openclip:ViT-B-32/random"),
])
def test_an_encoder_id_is_read_off_its_spec_without_loading_it(spec, expected):
    from cookbot.perception.encoders import encoder_id

    assert encoder_id(spec) == expected


def test_an_encoder_id_gives_back_a_spec_only_where_no_file_of_the_user_s_is_named():
    """What `evaluate --recording` takes as a recognizer's own encoder: the shipped model by its name, a
    pretrained tag or ImageBind as they are; a checkpoint (another cookbot-sim's too) or random weights not."""
    from cookbot.perception.encoders import encoder_id, spec_of

    shipped = encoder_id("openclip:cookbot-sim")
    assert spec_of(shipped) == "openclip:cookbot-sim" and encoder_id(spec_of(shipped)) == shipped
    assert spec_of("openclip:ViT-B-32/openai") == "openclip:ViT-B-32/openai"
    assert spec_of("imagebind:huge") == "imagebind:huge"
    assert spec_of("openclip:cookbot-sim/sha256-0123456789abcdef") is None  # ids sorting before the shipped one
    assert spec_of("openclip:cookbot-sim/sha256-fedcba9876543210") is None  # and after it
    assert spec_of("openclip:ViT-B-32/sha256-0123456789abcdef") is None
    assert spec_of("openclip:ViT-B-32/random") is None


@pytest.mark.parametrize("spec", ["openclip:", "openclip", "clip:ViT-B-32/openai", "zzz:ViT-B-32/openai", "huge"])
def test_an_encoder_id_of_an_unknown_spec_is_refused(spec):
    from cookbot.perception.encoders import encoder_id

    with pytest.raises(CookbotError, match=f"unknown encoder '{spec}'"):
        encoder_id(spec)


@pytest.mark.parametrize("spec, message", [
    ("openclip:ViT-B-23/openai", "unknown OpenCLIP architecture 'ViT-B-23' in 'openclip:ViT-B-23/openai': did you "
                                 "mean ViT-B-32 or "),
    ("openclip:nonsense", "unknown OpenCLIP architecture 'nonsense' in 'openclip:nonsense' (see "
                          "open_clip.list_models())"),
])
def test_a_misspelt_open_clip_architecture_is_named_without_loading_open_clip(spec, message):
    """A recipe's `encoder: openclip:nonsense` was reported as a mismatch with each recognizer's encoder; the names
    come from open_clip's model configs, read without importing it (validate imports no torch)."""
    pytest.importorskip("open_clip")
    from cookbot.perception.encoders import encoder_id

    for read in (encoder_id, load_encoder):
        with pytest.raises(CookbotError) as raised:
            read(spec)
        assert str(raised.value).startswith(message), raised.value
    code = ("import sys, cookbot.perception.encoders as e; e.encoder_id('openclip:ViT-B-32'); "
            "print('torch' in sys.modules)")
    imported = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert imported.stdout == "False\n", imported.stderr


def test_a_checkpoint_is_found_beside_the_recipe_and_named_by_its_content(tmp_path):
    import hashlib

    from cookbot.perception.encoders import encoder_id, split_openclip_spec

    (tmp_path / "net.json").write_text("{}")
    (tmp_path / "net.pt").write_bytes(b"weights" * 300_000)  # 2.1 MB: more than one block of the digest
    digest = hashlib.sha256((tmp_path / "net.pt").read_bytes()).hexdigest()[:16]
    assert split_openclip_spec("net.json/net.pt", tmp_path) == (str(tmp_path / "net.json"), str(tmp_path / "net.pt"))
    assert split_openclip_spec("net.json/other.pt", tmp_path) == (str(tmp_path / "net.json"), "other.pt")
    assert split_openclip_spec("ViT-B-32/openai", tmp_path) == ("ViT-B-32", "openai")
    assert encoder_id("openclip:net.json/net.pt", tmp_path) == f"openclip:net/sha256-{digest}"


@pytest.mark.parametrize("variant", ["xl", "base"])  # sorting after "huge" and before it
def test_an_unknown_imagebind_variant_is_named_before_the_package_is_needed(variant):
    with pytest.raises(CookbotError, match=f"unknown ImageBind variant '{variant}' \\(only 'huge' exists\\)"):
        load_encoder(f"imagebind:{variant}")


def test_the_imagebind_encoder_reports_the_id_its_spec_gives():
    # The id a calibration records must be the one the loaded encoder reports (its model is not needed).
    from cookbot.perception.encoders import encoder_id
    from cookbot.perception.encoders.imagebind import ImageBindEncoder

    encoder = ImageBindEncoder(model=None, device="cpu", batch_size=4)
    assert (encoder.id, encoder.image_size, encoder.batch_size) == (encoder_id("imagebind"), 224, 4)


def test_imagebind_absent_says_how_to_install():
    try:
        import imagebind  # noqa: F401
    except ImportError:
        with pytest.raises(CookbotError, match="pip install"):
            load_encoder("imagebind:huge")
    else:
        pytest.skip("imagebind is installed here; its weights need a download")


class _Marker:
    """A pickled object whose loading would run code (F-30: the hint to re-run with weights_only=False)."""

    def __reduce__(self):
        return (os.system, ("true",))


@pytest.mark.parametrize("content, reason", [
    (b"", "an empty or truncated file?"),
    ("pickle", "holds more than tensors (pickled objects), which cookbot does not load"),
])
def test_a_checkpoint_that_does_not_load_says_why_in_one_line(tiny_clip, tmp_path, content, reason):
    config = tiny_clip.removeprefix("openclip:").split(".json/")[0] + ".json"
    checkpoint = tmp_path / "bad.pt"
    if content == "pickle":
        torch.save({"state_dict": _Marker()}, checkpoint)
    else:
        checkpoint.write_bytes(content)
    with pytest.raises(CookbotError) as err:
        load_encoder(f"openclip:{config}/{checkpoint}")
    assert reason in str(err.value) and "\n" not in str(err.value) and "weights_only=False" not in str(err.value)


@pytest.mark.parametrize("interpolation, pil", [("bicubic", 3), ("bilinear", 2)])
def test_resize_matrix_is_pils_resize_along_one_axis(interpolation, pil):
    from PIL import Image

    from cookbot.perception.encoders.openclip import resize_matrix

    image = np.random.default_rng(0).integers(0, 256, (37, 61, 3), dtype=np.uint8)
    for columns in (96, 61, 30, 7):  # enlarge, keep, shrink (PIL then widens its filter), shrink a lot
        expected = np.asarray(Image.fromarray(image).resize((columns, 37), pil)).astype(int)
        got = np.einsum("ow,hwc->hoc", resize_matrix(61, columns, interpolation), image.astype(np.float32))
        got = np.clip(np.floor(got + 0.5), 0, 255)  # PIL's rounding to 8 bits
        assert np.abs(got - expected).max() <= 1 and np.mean(got != expected) < 0.01
    matrix = resize_matrix(37, 20, interpolation)
    expected = np.asarray(Image.fromarray(image).resize((61, 20), pil)).astype(int)
    got = np.clip(np.floor(np.einsum("oh,hwc->owc", matrix, image.astype(np.float32)) + 0.5), 0, 255)
    assert np.abs(got - expected).max() <= 1 and np.allclose(matrix.sum(axis=1), 1.0)


def test_preprocessing_on_arrays_is_open_clips_transform_on_sim_frames():
    """The head camera's frames at the sizes the sim renders (224 for recordings, 144 for cookbot-sim's
    runs, 96), smaller ones and crops (shrunk, enlarged, both): the model's input equals open_clip's
    transform on PIL images to within PIL's fixed-point rounding (1/255 now and then), and so do the
    embeddings."""
    pytest.importorskip("pybullet")
    from PIL import Image

    from cookbot.hal.sim.backend import SimBackend

    encoder = load_encoder("openclip:cookbot-sim")
    backend = SimBackend(seed=3)
    try:
        kitchen = backend.kitchen
        kitchen.power["front_left"] = "high"
        kitchen.aim_head(kitchen.position("pot"))
        frames = {size: [] for size in (224, 144, 96, 64)}
        for _ in range(3):  # cold, warm, boiling
            for _ in range(2500):
                kitchen.advance(0.1)
            for size, shots in frames.items():
                shots.append(kitchen.render(size))
    finally:
        backend.kitchen.close()
    for name, (rows, columns) in {"crop": (slice(20, 200), slice(10, 150)), "strip": (slice(100, 164), slice(20, 130)),
                                  "small crop": (slice(10, 119), slice(30, 121))}.items():
        frames[name] = [np.ascontiguousarray(image[rows, columns]) for image in frames[224]]
    std = torch.tensor(encoder.model.visual.preprocess_cfg["std"]).view(1, 3, 1, 1)
    for images in frames.values():
        expected = torch.stack([encoder.preprocess(Image.fromarray(image)) for image in images])
        got = encoder.pixels(images)
        assert got.shape == expected.shape == (3, 3, 96, 96)
        off = ((got - expected) * std * 255).abs()
        assert off.max() < 1.001 and (off > 0.5).float().mean() < 0.02
        with torch.inference_mode():
            cosine = torch.nn.functional.cosine_similarity(encoder.model.encode_image(got),
                                                           encoder.model.encode_image(expected))
        assert cosine.min() > 0.9999
    assert np.allclose(encoder.embed_images([frames[224][0], frames[96][1]]),  # any mix of sizes in a batch
                       np.concatenate([encoder.embed_images([frames[224][0]]), encoder.embed_images([frames[96][1]])]),
                       atol=1e-6)


def _tiny_model_preprocessing(tiny_clip, **change):
    """The tiny model with ``change`` made to its preprocessing settings, the settings, and open_clip's
    own transform for them."""
    from open_clip.transform import PreprocessCfg, image_transform_v2

    model = load_encoder(tiny_clip).model
    cfg = {**model.visual.preprocess_cfg, **change}
    open_clip.set_model_preprocess_cfg(model, cfg)
    return model, cfg, image_transform_v2(PreprocessCfg(**cfg), is_train=False)


def _levels_off(got, expected, cfg):
    """How far the model's input ``got`` is from ``expected``, in 8-bit levels of the image."""
    return ((got - expected) * torch.tensor(cfg["std"]).view(-1, 1, 1) * 255).abs()


def _binary_images() -> list[np.ndarray]:
    """Black and white pixels at random, shrunk, enlarged and in a tall strip (cropped 40 rows from the
    top): the resampling overshoots 0 and 255 most."""
    rng = np.random.default_rng(1)
    return [rng.choice(np.array([0, 255], np.uint8), (rows, columns, 3))
            for rows, columns in ((37, 53), (20, 26), (70, 20))]


@pytest.mark.parametrize("change", [
    {}, {"size": 32}, {"resize_mode": "squash"}, {"interpolation": "bilinear"},
    {"interpolation": "bilinear", "resize_mode": "squash"},
])
def test_every_square_model_with_pils_filters_is_preprocessed_on_arrays(tiny_clip, change):
    """Without a PIL transform to fall back on, the arrays give open_clip's input to within PIL's rounding
    (a value 1/255 off at times: up to 1 % of them on black and white noise)."""
    from PIL import Image

    from cookbot.perception.encoders.openclip import OpenClipEncoder

    model, cfg, transform = _tiny_model_preprocessing(tiny_clip, **change)
    encoder = OpenClipEncoder(model, None, None, "test:arrays", "cpu")
    assert encoder.image_size == 32
    frames = [image for image, _ in cooking_frames(2)]
    crops = [np.ascontiguousarray(image[:, 5:40]) for image in frames]
    for images in (frames, crops, *([noise] for noise in _binary_images())):
        expected = torch.stack([transform(Image.fromarray(image)) for image in images])
        got = encoder.pixels(images)
        assert got.shape == expected.shape == (len(images), 3, 32, 32)
        off = _levels_off(got, expected, cfg)
        assert off.max() < 1.001 and (off > 0.5).float().mean() < 0.02


@pytest.mark.parametrize("shape", [(48, 40), (49, 40), (33, 30), (34, 31)])
def test_the_arrays_are_resampled_in_pillows_order(tiny_clip, shape):
    """Pillow shrinks the height first when it loses more than twice as many pixels as the width (here
    squashed to 32 x 32: 16 and 2 x 8 rows, then 17); in the other order black and white noise comes out
    up to 29/255 off."""
    from PIL import Image

    from cookbot.perception.encoders.openclip import OpenClipEncoder

    model, cfg, transform = _tiny_model_preprocessing(tiny_clip, resize_mode="squash")
    image = np.random.default_rng(1).choice(np.array([0, 255], np.uint8), (*shape, 3))
    got = OpenClipEncoder(model, None, None, "test:squash", "cpu").pixels([image])[0]
    assert _levels_off(got, transform(Image.fromarray(image)), cfg).max() < 1.001


@pytest.mark.parametrize("change", [
    {"resize_mode": "longest"}, {"size": (32, 40)}, {"size": (40, 32)}, {"interpolation": "random"},
])
def test_a_model_the_arrays_do_not_cover_keeps_open_clips_own_transform(tiny_clip, change):
    from PIL import Image

    from cookbot.perception.encoders.openclip import OpenClipEncoder

    model, cfg, preprocess = _tiny_model_preprocessing(tiny_clip, **change)
    encoder = OpenClipEncoder(model, preprocess, None, "test:pil", "cpu")
    images = [np.ascontiguousarray(image[:, :40]) for image, _ in cooking_frames(2)]  # 48 x 40: longest pads it
    got = encoder.pixels(images)
    assert tuple(got.shape[2:]) == tuple(cfg["size"]) and encoder.image_size == max(cfg["size"])
    assert torch.equal(got, torch.stack([preprocess(Image.fromarray(i)) for i in images]))


def test_on_the_cpu_a_model_runs_in_float32_and_in_eval_mode(tiny_clip):
    encoder = load_encoder(tiny_clip)
    assert encoder.device == "cpu" and not encoder.model.training
    assert {parameter.dtype for parameter in encoder.model.parameters()} == {torch.float32}


def test_nothing_to_embed_gives_no_rows(tiny_clip):
    encoder = load_encoder(tiny_clip)
    for embeddings in (encoder.embed_images([]), encoder.embed_texts([])):
        assert len(embeddings) == 0 and embeddings.dtype == np.float32


@pytest.mark.parametrize("name", ["missing.pt", "missing.pth", "missing.bin", "missing.safetensors"])
def test_a_checkpoint_file_name_that_is_not_there_is_named_as_a_file(name):
    with pytest.raises(CookbotError, match=f"{name}: no such OpenCLIP checkpoint file"):
        load_encoder(f"openclip:ViT-B-32/{name}")


def test_a_config_without_a_checkpoint_is_a_model_of_random_weights(tiny_clip):
    config = tiny_clip.removeprefix("openclip:").split(".json/")[0] + ".json"
    encoder = load_encoder(f"openclip:{config}")
    embeddings = encoder.embed_texts(["boiling water", "cold water"])
    assert embeddings.shape == (2, 32) and np.allclose(np.linalg.norm(embeddings, axis=1), 1.0, atol=1e-5)
    assert not np.allclose(embeddings, load_encoder(tiny_clip).embed_texts(["boiling water", "cold water"]))


def test_a_model_without_pretrained_tags_says_it_knows_none(tiny_clip):
    with pytest.raises(CookbotError, match=r"no pretrained tag 'openai' for cookbot-test-tiny \(known: none\)"):
        load_encoder("openclip:cookbot-test-tiny/openai")


def test_texts_go_through_in_batches_and_come_back_in_order(tiny_clip):
    texts = [f"a pot of water, {minutes} minutes on the stove" for minutes in range(7)]
    one_by_one = np.concatenate([load_encoder(tiny_clip).embed_texts([text]) for text in texts])
    assert np.allclose(load_encoder(tiny_clip, batch_size=3).embed_texts(texts), one_by_one, atol=1e-6)
