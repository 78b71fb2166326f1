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


#: PIL's resampling filters (Resample.c): each one's kernel of |x| in input pixels at scale 1, zero outside
#: its support (2 and 1), where PIL's bounds on the input pixels of a sample lie.
_FILTERS = {
    "bicubic": lambda x: np.where(x < 1, (1.5 * x - 2.5) * x * x + 1,
                                  np.where(x < 2, ((-0.5 * x + 2.5) * x - 4) * x + 2, 0.0)),
    "bilinear": lambda x: np.maximum(1 - x, 0.0),
}


def resize_matrix(n_in: int, n_out: int, interpolation: str) -> np.ndarray:
    """The (n_out, n_in) float32 matrix that PIL's resize applies along one axis.

    As PIL does: the filter is stretched by the scale when shrinking (its
    antialiasing), and each output sample's weights are normalised to sum to one.
    """
    scale = n_in / n_out
    stretch = max(scale, 1.0)
    centres = (np.arange(n_out) + 0.5) * scale
    weights = _FILTERS[interpolation](np.abs(np.arange(n_in) - centres[:, None] + 0.5) / stretch)
    return (weights / weights.sum(axis=1, keepdims=True)).astype(np.float32)


class OpenClipEncoder:
    """A CLIP model from open_clip with its own preprocessing and tokenizer.

    Runs on CUDA in half precision when a GPU is there, on the CPU in float32
    otherwise; images and texts go through in batches of ``batch_size``.
    Images are preprocessed as open_clip's transform does (`pixels`), on
    arrays rather than through PIL, which costs more than a small model's
    forward pass.
    """

    def __init__(self, model, preprocess, tokenizer, id: str, device: str, batch_size: int = 16):
        import torch

        self.model, self.preprocess, self.tokenizer = model, preprocess, tokenizer
        self.id, self.device, self.batch_size = id, device, batch_size
        cfg = self._cfg = model.visual.preprocess_cfg
        size = (cfg["size"], cfg["size"]) if isinstance(cfg["size"], int) else tuple(cfg["size"])
        #: The side of the square camera frames that fill the model's input: its longer side.
        self.image_size: int = max(size)
        self._on_arrays = (size[0] == size[1] and cfg["resize_mode"] in ("shortest", "squash")
                           and cfg["interpolation"] in _FILTERS)
        # ToTensor's / 255 and Normalize in one multiply-add
        self._scale = 1 / (255 * torch.tensor(cfg["std"]).view(1, 3, 1, 1))
        self._shift = -torch.tensor(cfg["mean"]).view(1, 3, 1, 1) / torch.tensor(cfg["std"]).view(1, 3, 1, 1)
        self._matrices: dict[tuple[int, int], torch.Tensor] = {}

    @classmethod
    def from_spec(cls, rest: str, device: str | None = None, batch_size: int = 16,
                  base: Path | None = None) -> OpenClipEncoder:
        import open_clip
        import torch

        arch, weights = split_openclip_spec(rest, base)
        encoder = encoder_id(f"openclip:{rest}", base)  # first: it names a misspelt architecture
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
        except Exception as err:  # hub and network failures come in many types
            if pretrained is not None and not Path(pretrained).is_file():
                raise CookbotError(_offline_help(arch, weights)) from None
            raise CookbotError(f"cannot load OpenCLIP {arch} from {weights}: {_load_failure(err)}") from None
        model.eval()
        return cls(model, preprocess, open_clip.get_tokenizer(arch), encoder, device, batch_size)

    def _encode(self, batches, encode) -> np.ndarray:
        import torch

        outputs = []
        with torch.inference_mode():
            for batch in batches:
                features = encode(batch.to(self.device)).float()
                outputs.append(torch.nn.functional.normalize(features, dim=-1).cpu().numpy())
        return np.concatenate(outputs) if outputs else np.zeros((0, 0), np.float32)

    def _matrix(self, n_in: int, n_out: int):
        """`resize_matrix` as a tensor, kept for the next frame of that size."""
        import torch

        if (n_in, n_out) not in self._matrices:
            self._matrices[n_in, n_out] = torch.from_numpy(resize_matrix(n_in, n_out, self._cfg["interpolation"]))
        return self._matrices[n_in, n_out]

    def pixels(self, images: Sequence[np.ndarray]):
        """The model's input (N, 3, size, size) for HxWx3 uint8 RGB images: open_clip's preprocessing
        (resize with PIL's filter, centre crop, normalise), on arrays.

        Equal to open_clip's transform up to PIL's fixed-point rounding (a pixel
        off by 1/255 here and there). What it does not cover (a non-square
        input size, resizing to the longest side) goes through open_clip's
        transform on PIL images.
        """
        import torch

        if not self._on_arrays:
            from PIL import Image

            return torch.stack([self.preprocess(Image.fromarray(image)) for image in images])
        if len({image.shape for image in images}) > 1:
            return torch.cat([self.pixels([image]) for image in images])
        side = self.image_size
        x = torch.from_numpy(np.stack(images)).permute(0, 3, 1, 2).float()
        height, width = x.shape[2:]
        short = min(height, width)
        if self._cfg["resize_mode"] == "squash":
            rows, columns = side, side
        elif height == short:  # torchvision's Resize(side): the shorter side becomes side, the ratio is kept
            rows, columns = side, int(side * width / short)
        else:
            rows, columns = int(side * height / short), side
        if (rows, columns) != (height, width):
            across, down = self._matrix(width, columns).T, self._matrix(height, rows)
            # Two passes rounding to 8 bits after each, in Pillow's order: the vertical first when the height
            # shrinks by more than twice as many pixels as the width (the other order moves pixels by up to 8/255).
            if height - rows > max(2 * (width - columns), 0):
                x = _to_8_bits(_to_8_bits(down @ x) @ across)
            else:
                x = _to_8_bits(down @ _to_8_bits(x @ across))
        top, left = int(round((rows - side) / 2.0)), int(round((columns - side) / 2.0))
        return x[:, :, top:top + side, left:left + side].mul_(self._scale).add_(self._shift)

    def embed_images(self, images: Sequence[np.ndarray]) -> np.ndarray:
        dtype = next(self.model.parameters()).dtype
        batches = (self.pixels(images[start:start + self.batch_size]).to(dtype)
                   for start in range(0, len(images), self.batch_size))
        return self._encode(batches, self.model.encode_image)

    def embed_texts(self, texts: Sequence[str]) -> np.ndarray:
        batches = (self.tokenizer(list(texts[s:s + self.batch_size])) for s in range(0, len(texts), self.batch_size))
        return self._encode(batches, self.model.encode_text)


def _to_8_bits(pixels):
    """Round to the nearest of 0..255 in place, as PIL's resampler stores each pass."""
    return pixels.add_(0.5).floor_().clamp_(0, 255)


def _load_failure(err: Exception) -> str:
    """Why a checkpoint file did not load, in a line: PyTorch's advice to unpickle with
    ``weights_only=False`` is dropped, as cookbot never runs code from a checkpoint."""
    first = next((line.strip() for line in str(err).splitlines() if line.strip()), "")
    if "weights_only" in str(err):
        return "it holds more than tensors (pickled objects), which cookbot does not load"
    return first or f"{type(err).__name__} (an empty or truncated file?)"
