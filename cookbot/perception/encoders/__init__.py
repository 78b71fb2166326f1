"""Vision-language encoders: images and texts to unit vectors in one space.

An encoder is named on the command line by a spec string (`load_encoder`):

    openclip:ViT-B-32/laion2b_s34b_b79k       a pretrained tag (open_clip downloads and caches it)
    openclip:ViT-B-32/path/to/checkpoint.pt   an architecture with a local checkpoint
    openclip:path/to/Tiny.json/tiny.pt        a custom model config with its checkpoint
    openclip:ViT-B-32                         random weights (timing only)
    openclip:cookbot-sim                      the small model shipped in weights/, trained on sim images
    imagebind:huge                            ImageBind, an optional extra

Each backend imports its heavy libraries only when loaded.
"""

from __future__ import annotations

import difflib
import functools
import hashlib
import importlib.util
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np

from cookbot.assets import shipped
from cookbot.errors import CookbotError


@runtime_checkable
class Encoder(Protocol):
    """Maps images and texts to L2-normalised embeddings of one space.

    ``id`` names the model and its weights; recognizer files and the
    embedding cache record it, so a mismatch is refused rather than scored.
    """

    id: str
    #: The side of the square images the model takes (a camera that can choose renders at about this).
    image_size: int

    def embed_images(self, images: Sequence[np.ndarray]) -> np.ndarray:
        """HxWx3 uint8 RGB images to a (len(images), D) float32 array of unit rows."""
        ...

    def embed_texts(self, texts: Sequence[str]) -> np.ndarray:
        """Texts to a (len(texts), D) float32 array of unit rows."""
        ...


def encoder_id(spec: str, base: Path | None = None) -> str:
    """The id an encoder spec loads as, computed without loading the model.

    Recognizer files record this id, so a recipe can be checked against its
    recognizers before any model is loaded. Checkpoint and config paths are
    taken relative to ``base`` when given and found there.
    """
    backend, _, rest = spec.partition(":")
    if backend == "imagebind":
        return f"imagebind:{rest or 'huge'}"
    if backend != "openclip" or not rest:
        raise CookbotError(f"unknown encoder '{spec}': use openclip:ARCH/TAG, openclip:ARCH/CHECKPOINT.pt, "
                           f"openclip:CONFIG.json/CHECKPOINT.pt or imagebind:huge")
    arch, weights = split_openclip_spec(rest, base)
    known = _openclip_architectures()
    if known is not None and not arch.endswith(".json") and ":" not in arch and arch not in known:  # not hf-hub:
        close = difflib.get_close_matches(arch, known, n=3)
        raise CookbotError(f"unknown OpenCLIP architecture '{arch}' in '{spec}'" + (
            f": did you mean {' or '.join(close)}?" if close else " (see open_clip.list_models())"))
    name = Path(arch).stem if arch.endswith(".json") else arch
    if weights is None:
        return f"openclip:{name}/random"
    if Path(weights).is_file():
        return f"openclip:{name}/sha256-{file_digest(Path(weights))}"
    return f"openclip:{name}/{weights}"


def _openclip_architectures() -> frozenset[str] | None:
    """The model names open_clip knows: its own list once imported (configs added at run time count), else those
    of the configs it ships, read off its package without importing it (or torch), so that `validate` names a
    misspelt architecture; None where open_clip is not installed (loading says so)."""
    if "open_clip" in sys.modules:
        return frozenset(sys.modules["open_clip"].list_models())
    return _shipped_openclip_configs()


@functools.cache
def _shipped_openclip_configs() -> frozenset[str] | None:
    found = importlib.util.find_spec("open_clip")
    if found is None or not found.submodule_search_locations:
        return None
    folder = Path(next(iter(found.submodule_search_locations))) / "model_configs"
    return frozenset(config.stem for config in folder.glob("*.json")) or None


#: Models that ship with cookbot: name -> (config, checkpoint) in weights/.
WEIGHTS = shipped("weights")
SHIPPED = {"cookbot-sim": (WEIGHTS / "cookbot-sim.json", WEIGHTS / "cookbot-sim.pt")}


def spec_of(encoder: str) -> str | None:
    """A spec that loads as the encoder id ``encoder`` without naming a file (a model cookbot ships, a
    pretrained tag, ImageBind), so a recognizer's own encoder can be the default; None for a checkpoint
    file of the user's, which only its path names."""
    name = encoder.removeprefix("openclip:").partition("/")[0]
    if name in SHIPPED and encoder_id(f"openclip:{name}") == encoder:
        return f"openclip:{name}"
    if encoder.startswith("openclip:") and ("/sha256-" in encoder or encoder.endswith("/random")):
        return None
    return encoder


def split_openclip_spec(rest: str, base: Path | None = None) -> tuple[str, str | None]:
    """``ARCH[/WEIGHTS]`` where ARCH is a model name or a ``.json`` config path, or a shipped model's name."""
    if rest in SHIPPED:
        config, checkpoint = SHIPPED[rest]
        return str(config), str(checkpoint)
    if ".json" in rest:
        arch, _, weights = rest.partition(".json")
        arch, weights = arch + ".json", weights.removeprefix("/") or None
    else:
        arch, _, weights = rest.partition("/")
        weights = weights or None

    def resolve(part: str | None) -> str | None:
        if part and base is not None and not Path(part).is_absolute() and (base / part).exists():
            return str(base / part)
        return part

    return resolve(arch), resolve(weights)


def file_digest(path: Path) -> str:
    """A short content hash naming a checkpoint file in encoder ids."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()[:16]


def load_encoder(spec: str, device: str | None = None, batch_size: int = 16, base: Path | None = None,
                 threads: int | None = None) -> Encoder:
    """The encoder a spec string names (see the module docstring); paths relative to ``base`` if found there.

    ``threads`` sets torch's intra-op threads for the whole process (None:
    torch's default, one per core).
    """
    if threads is not None:
        import torch

        torch.set_num_threads(threads)
    backend, _, rest = spec.partition(":")
    if backend == "openclip" and rest:
        from cookbot.perception.encoders.openclip import OpenClipEncoder

        return OpenClipEncoder.from_spec(rest, device=device, batch_size=batch_size, base=base)
    if backend == "imagebind":
        from cookbot.perception.encoders.imagebind import ImageBindEncoder

        return ImageBindEncoder.from_spec(rest or "huge", device=device, batch_size=batch_size)
    raise CookbotError(
        f"unknown encoder '{spec}': use openclip:ARCH/TAG, openclip:ARCH/CHECKPOINT.pt, "
        f"openclip:CONFIG.json/CHECKPOINT.pt or imagebind:huge")
