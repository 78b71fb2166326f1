"""A recognizer joined to the encoder it was calibrated with: camera frames in, readings out."""

from __future__ import annotations

import copy
import math

import numpy as np

from cookbot.errors import CookbotError
from cookbot.perception.encoders import Encoder
from cookbot.perception.encoding import EmbeddingCache, RegionOfInterest, embed_texts
from cookbot.perception.recognizer import Reading, Recognizer, RecognizerSpec


#: Below this averaged value the change has not visibly begun, and no ETA is given.
ETA_FROM = 0.05


def sigmoid_eta(average: float, alpha_per_second: float, threshold: float) -> float | None:
    """Seconds until the average should reach ``threshold``, read off the calibrated sigmoid.

    The current average is placed on the sigmoid (``t = beta + logit(a) / alpha``);
    the time left is the distance to where the sigmoid reaches the threshold,
    in which ``beta`` cancels out.
    None when the fit has no slope, for a threshold of 1 (which the sigmoid
    never reaches), or while the average still sits on the flat start (below
    ``ETA_FROM``), where it says nothing about when the change will come.
    """
    if alpha_per_second <= 0 or average < ETA_FROM or threshold >= 1:
        return None
    clipped = min(average, 1 - 1e-3)
    now_on_curve = math.log(clipped / (1 - clipped)) / alpha_per_second
    target = math.log(threshold / (1 - threshold)) / alpha_per_second
    return max(target - now_on_curve, 0.0)


class Watcher:
    """Embeds each frame (after the recognizer's crop) and feeds the online recognizer.

    Refuses an encoder other than the one the recognizer file names: its
    weights and scaling mean nothing in another embedding space. It fires at
    the recognizer file's threshold; `with_threshold` gives one for a step
    that sets its own.
    """

    def __init__(self, spec: RecognizerSpec, encoder: Encoder, cache: EmbeddingCache | None = None):
        if spec.encoder and spec.encoder != encoder.id:
            raise CookbotError(f"recognizer '{spec.name}' was calibrated with encoder '{spec.encoder}', "
                               f"not '{encoder.id}'")
        self.encoder = encoder
        self.roi = RegionOfInterest(*spec.roi) if spec.roi else None
        texts = embed_texts(encoder, [p.text for p in spec.prompts], cache)
        self.recognizer = Recognizer(spec, prompt_embeddings=texts)
        self.look_at = spec.look_at

    @property
    def frame_size(self) -> int:
        """The side of the square camera frames whose crop gives the encoder images of its full size."""
        if self.roi is None:
            return self.encoder.image_size
        shortest = min(self.roi.right - self.roi.left, self.roi.bottom - self.roi.top)
        return math.ceil(self.encoder.image_size / shortest)

    @property
    def threshold(self) -> float:
        return self.recognizer.threshold

    def with_threshold(self, threshold: float | None) -> Watcher:
        """A fresh watcher on the same encoder and prompt embeddings that fires at ``threshold``
        (None: the recognizer file's); its readings, ETA and firing all use it."""
        twin = copy.copy(self)
        twin.recognizer = Recognizer(self.recognizer.spec, self.recognizer.prompt_embeddings, threshold)
        return twin

    def reset(self) -> None:
        """Forget every frame seen (a new ``wait_until`` begins)."""
        self.recognizer.reset()

    def update(self, frame) -> Reading:
        image = self.roi.crop(frame.image) if self.roi else frame.image
        embedding = self.encoder.embed_images([np.ascontiguousarray(image)])[0]
        return self.recognizer.update(embedding, frame.timestamp)

    def eta(self, average: float) -> float | None:
        """Seconds until ``average`` should reach this watcher's threshold (None: no estimate yet)."""
        return sigmoid_eta(average, self.recognizer.spec.fit.alpha_per_second, self.threshold)
