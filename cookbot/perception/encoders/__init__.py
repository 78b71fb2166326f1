"""Vision-language encoders: images and texts to unit vectors in one space.

An encoder is named on the command line by a spec string (`load_encoder`):

    openclip:ViT-B-32/laion2b_s34b_b79k       a pretrained tag (open_clip downloads and caches it)
    openclip:ViT-B-32/path/to/checkpoint.pt   an architecture with a local checkpoint
    openclip:path/to/Tiny.json/tiny.pt        a custom model config with its checkpoint
    openclip:ViT-B-32                         random weights (timing only)
    imagebind:huge                            ImageBind, an optional extra

Each backend imports its heavy libraries only when loaded.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

import numpy as np

from cookbot.errors import CookbotError


@runtime_checkable
class Encoder(Protocol):
    """Maps images and texts to L2-normalised embeddings of one space.

    ``id`` names the model and its weights; recognizer files and the
    embedding cache record it, so a mismatch is refused rather than scored.
    """

    id: str

    def embed_images(self, images: Sequence[np.ndarray]) -> np.ndarray:
        """HxWx3 uint8 RGB images to a (len(images), D) float32 array of unit rows."""
        ...

    def embed_texts(self, texts: Sequence[str]) -> np.ndarray:
        """Texts to a (len(texts), D) float32 array of unit rows."""
        ...


def load_encoder(spec: str, device: str | None = None, batch_size: int = 16) -> Encoder:
    """The encoder a spec string names (see the module docstring)."""
    backend, _, rest = spec.partition(":")
    if backend == "openclip" and rest:
        from cookbot.perception.encoders.openclip import OpenClipEncoder

        return OpenClipEncoder.from_spec(rest, device=device, batch_size=batch_size)
    if backend == "imagebind":
        from cookbot.perception.encoders.imagebind import ImageBindEncoder

        return ImageBindEncoder.from_spec(rest or "huge", device=device, batch_size=batch_size)
    raise CookbotError(
        f"unknown encoder '{spec}': use openclip:ARCH/TAG, openclip:ARCH/CHECKPOINT.pt, "
        f"openclip:CONFIG.json/CHECKPOINT.pt or imagebind:huge")
