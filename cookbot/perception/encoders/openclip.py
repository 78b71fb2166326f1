"""The OpenCLIP backend (``open-clip-torch``): CLIP models by pretrained tag, checkpoint or config."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from cookbot.errors import CookbotError
from cookbot.perception.encoders import encoder_id, split_openclip_spec


def _offline_help(arch: str, tag: str) -> str:
    cache = os.environ.get("HF_HOME", "~/.cache/huggingface")
    return (f"cannot load OpenCLIP weights '{arch}/{tag}': they are not in the cache ({cache}) and could not be "
            f"downloaded. Run the same command once on a machine with internet (open_clip caches them), copy that "
            f"cache here and set HF_HOME to it, or name a local file: openclip:{arch}/path/to/checkpoint.pt")


class OpenClipEncoder:
    """A CLIP model from open_clip with its own preprocessing and tokenizer.

    Runs on CUDA in half precision when a GPU is there, on the CPU in float32
    otherwise; images and texts go through in batches of ``batch_size``.
    """

    def __init__(self, model, preprocess, tokenizer, id: str, device: str, batch_size: int = 16):
        self.model, self.preprocess, self.tokenizer = model, preprocess, tokenizer
        self.id, self.device, self.batch_size = id, device, batch_size

    @classmethod
    def from_spec(cls, rest: str, device: str | None = None, batch_size: int = 16,
                  base: Path | None = None) -> OpenClipEncoder:
        import open_clip
        import torch

        arch, weights = split_openclip_spec(rest, base)
        if arch.endswith(".json"):
            config = Path(arch)
            if not config.is_file():
                raise CookbotError(f"{config}: no such OpenCLIP model config")
            open_clip.add_model_config(config)
            arch = config.stem
        if arch not in open_clip.list_models():
            raise CookbotError(f"unknown OpenCLIP architecture '{arch}' (see open_clip.list_models())")
        device = device or ("cuda" if torch.cuda.is_available() else "cpu")
        precision = "fp16" if device.startswith("cuda") else "fp32"
        if weights is None or Path(weights).is_file():
            pretrained = weights
        elif weights.endswith((".pt", ".pth", ".bin", ".safetensors")) or "/" in weights:
            raise CookbotError(f"{weights}: no such OpenCLIP checkpoint file")
        elif weights not in open_clip.list_pretrained_tags_by_model(arch):
            known = ", ".join(open_clip.list_pretrained_tags_by_model(arch)) or "none"
            raise CookbotError(f"OpenCLIP has no pretrained tag '{weights}' for {arch} (known: {known})")
        else:
            pretrained = weights
        try:
            model, _, preprocess = open_clip.create_model_and_transforms(
                arch, pretrained=pretrained, precision=precision, device=device)
        except CookbotError:
            raise
        except Exception as err:  # hub and network failures come in many types
            if pretrained is not None and not Path(pretrained).is_file():
                raise CookbotError(_offline_help(arch, weights)) from None
            raise CookbotError(f"cannot load OpenCLIP {arch} from {weights}: {_load_failure(err)}") from None
        model.eval()
        return cls(model, preprocess, open_clip.get_tokenizer(arch), encoder_id(f"openclip:{rest}", base), device,
                   batch_size)

    def _encode(self, batches, encode) -> np.ndarray:
        import torch

        outputs = []
        with torch.inference_mode():
            for batch in batches:
                features = encode(batch.to(self.device)).float()
                outputs.append(torch.nn.functional.normalize(features, dim=-1).cpu().numpy())
        return np.concatenate(outputs) if outputs else np.zeros((0, 0), np.float32)

    def embed_images(self, images: Sequence[np.ndarray]) -> np.ndarray:
        import torch
        from PIL import Image

        dtype = next(self.model.parameters()).dtype

        def batches():
            for start in range(0, len(images), self.batch_size):
                chunk = images[start:start + self.batch_size]
                yield torch.stack([self.preprocess(Image.fromarray(image)) for image in chunk]).to(dtype)

        return self._encode(batches(), self.model.encode_image)

    def embed_texts(self, texts: Sequence[str]) -> np.ndarray:
        batches = (self.tokenizer(list(texts[s:s + self.batch_size])) for s in range(0, len(texts), self.batch_size))
        return self._encode(batches, self.model.encode_text)


def _load_failure(err: Exception) -> str:
    """Why a checkpoint file did not load, in a line: PyTorch's advice to unpickle with
    ``weights_only=False`` is dropped, as cookbot never runs code from a checkpoint."""
    first = next((line.strip() for line in str(err).splitlines() if line.strip()), "")
    if "weights_only" in str(err):
        return "it holds more than tensors (pickled objects), which cookbot does not load"
    return first or f"{type(err).__name__} (an empty or truncated file?)"
