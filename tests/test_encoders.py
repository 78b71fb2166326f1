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
    assert np.allclose(got_images, direct_images, atol=1e-5)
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
    ("openclip:ViT-B-32/no_such_tag", "no pretrained tag 'no_such_tag' for ViT-B-32"),
    ("openclip:ViT-B-32/missing/checkpoint.pt", "no such OpenCLIP checkpoint file"),
    ("openclip:NoSuchNet/openai", "unknown OpenCLIP architecture 'NoSuchNet'"),
    ("openclip:/nowhere/config.json/x.pt", "no such OpenCLIP model config"),
    ("clip:ViT-B-32", "unknown encoder 'clip:ViT-B-32'"),
])
def test_bad_specs_are_named(spec, message):
    with pytest.raises(CookbotError, match=message):
        load_encoder(spec)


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
