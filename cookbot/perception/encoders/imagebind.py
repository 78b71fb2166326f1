"""The ImageBind backend, an optional extra (``pip install imagebind``), imported only when asked for."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from cookbot.errors import CookbotError


class ImageBindEncoder:
    """ImageBind (huge) vision and text towers; embeddings L2-normalised."""

    def __init__(self, model, device: str, batch_size: int):
        self.model, self.device, self.batch_size = model, device, batch_size
        self.id, self.image_size = "imagebind:huge", 224

    @classmethod
    def from_spec(cls, variant: str, device: str | None = None, batch_size: int = 16) -> ImageBindEncoder:
        if variant != "huge":  # before the import: a typo is named whether or not the package is there
            raise CookbotError(f"unknown ImageBind variant '{variant}' (only 'huge' exists)")
        try:
            import torch
            from imagebind.models import imagebind_model
        except ImportError:
            raise CookbotError(
                "the ImageBind encoder needs the imagebind package: pip install "
                "'imagebind @ git+https://github.com/facebookresearch/ImageBind' (it downloads its weights "
                "on first use)") from None
        device = device or ("cuda" if torch.cuda.is_available() else "cpu")
        try:
            model = imagebind_model.imagebind_huge(pretrained=True).eval().to(device)
        except Exception as err:  # download failures come in many types
            raise CookbotError(f"cannot load ImageBind weights ({err}); run once with internet, "
                               f"they are cached in .checkpoints/") from None
        return cls(model, device, batch_size)

    def _embed(self, modality: str, inputs) -> np.ndarray:
        import torch

        with torch.inference_mode():
            features = self.model({modality: inputs.to(self.device)})[modality].float()
        return torch.nn.functional.normalize(features, dim=-1).cpu().numpy()

    def embed_images(self, images: Sequence[np.ndarray]) -> np.ndarray:
        import torch
        from PIL import Image
        from torchvision import transforms

        # ImageBind's own vision transform (imagebind.data.load_and_transform_vision_data), on arrays.
        transform = transforms.Compose([
            transforms.Resize(224, interpolation=transforms.InterpolationMode.BICUBIC),
            transforms.CenterCrop(224), transforms.ToTensor(),
            transforms.Normalize((0.48145466, 0.4578275, 0.40821073), (0.26862954, 0.26130258, 0.27577711))])
        from imagebind.models.imagebind_model import ModalityType

        parts = [self._embed(ModalityType.VISION, torch.stack([transform(Image.fromarray(i)) for i in
                                                               images[s:s + self.batch_size]]))
                 for s in range(0, len(images), self.batch_size)]
        return np.concatenate(parts)

    def embed_texts(self, texts: Sequence[str]) -> np.ndarray:
        from imagebind.data import load_and_transform_text
        from imagebind.models.imagebind_model import ModalityType

        return self._embed(ModalityType.TEXT, load_and_transform_text(list(texts), "cpu"))
