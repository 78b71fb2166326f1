"""A recognizer joined to the encoder it was calibrated with: camera frames in, readings out."""

from __future__ import annotations

import math

import numpy as np

from cookbot.errors import CookbotError
from cookbot.perception.encoders import Encoder
from cookbot.perception.encoding import EmbeddingCache, RegionOfInterest, embed_texts
from cookbot.perception.recognizer import Reading, Recognizer, RecognizerSpec


#: Below this averaged value the change has not visibly begun, and no ETA is given.
ETA_FROM = 0.05


def sigmoid_eta(average: float, alpha_per_second: float, beta_seconds: float, threshold: float) -> float | None:
    """Seconds until the average should reach ``threshold``, read off the calibrated sigmoid.

    The current average is placed on the sigmoid (``t = beta + logit(a) / alpha``);
    the time left is the distance to where the sigmoid reaches the threshold.
    None when the fit has no slope, or while the average still sits on the
    flat start (below ``ETA_FROM``), where it says nothing about when the change will come.
    """
    if alpha_per_second <= 0 or average < ETA_FROM:
        return None
    clipped = min(average, 1 - 1e-3)
    now_on_curve = math.log(clipped / (1 - clipped)) / alpha_per_second
    target = math.log(threshold / (1 - threshold)) / alpha_per_second
    return max(target - now_on_curve, 0.0)


class Watcher:
    """Embeds each frame (after the recognizer's crop) and feeds the online recognizer.

    Refuses an encoder other than the one the recognizer file names: its
    weights and scaling mean nothing in another embedding space.
    """

    def __init__(self, spec: RecognizerSpec, encoder: Encoder, cache: EmbeddingCache | None = None):
        if spec.encoder and spec.encoder != encoder.id:
            raise CookbotError(f"recognizer '{spec.name}' was calibrated with encoder '{spec.encoder}', "
                               f"not '{encoder.id}'")
        self.encoder = encoder
        self.roi = RegionOfInterest(*spec.roi) if spec.roi else None
        texts = embed_texts(encoder, [p.text for p in spec.prompts], cache)
        self.recognizer = Recognizer(spec, prompt_embeddings=texts)

    def update(self, frame) -> Reading:
        image = self.roi.crop(frame.image) if self.roi else frame.image
        embedding = self.encoder.embed_images([np.ascontiguousarray(image)])[0]
        return self.recognizer.update(embedding, frame.timestamp)

    def eta(self, average: float) -> float | None:
        fit, spec = self.recognizer.spec.fit, self.recognizer.spec
        return sigmoid_eta(average, fit.alpha_per_second, fit.beta_seconds, spec.threshold)
