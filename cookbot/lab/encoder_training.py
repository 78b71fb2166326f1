"""Training ``cookbot-sim``: a small image-text model for the simulator, so the sim runs with no network.

Frames are rendered from every sim scene over its whole state range with
many seeds, each captioned from the simulator's ground truth with varied
phrasings (synonyms, articles, negations, containers) plus unrelated
distractor captions and scenes, and a small OpenCLIP model (a custom
config) is trained on them with the contrastive loss, on the CPU.

It is a model of simulator images for simulation and tests, not a
substitute for CLIP or ImageBind on a real robot.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from cookbot.files import atomic_output, write_atomically
from cookbot.hal.sim.food import BOILING_POINT
from cookbot.hal.sim.world import Kitchen, Variation

#: The architecture: 4.2 M parameters, 8 MB in half precision (docs/measured: 4 minutes for 600 steps).
CONFIG = {
    "embed_dim": 64,
    "vision_cfg": {"image_size": 96, "layers": 4, "width": 128, "head_width": 32, "patch_size": 12},
    "text_cfg": {"context_length": 24, "vocab_size": 49408, "width": 64, "heads": 4, "layers": 3},
}

ARTICLES = ("", "a ", "the ", "this ", "that ", "a photo of ")
#: Phrases for each state, from the simulator's ground truth: unchanged, changing, changed.
PHRASES = {
    "water": (("still water", "cold water", "unboiled water", "water that is not boiling", "calm water",
               "water that is not boiled"),
              ("water starting to boil", "almost boiling water", "simmering water", "water with a few bubbles"),
              ("boiling water", "boiled water", "bubbling water", "water at a rolling boil",
               "water that is boiling", "water that is boiled")),
    "butter": (("solid butter", "a block of butter", "unmelted butter", "butter that is not melted", "cold butter"),
               ("melting butter", "half melted butter", "butter that is melting", "softening butter"),
               ("melted butter", "butter that is melted", "liquid butter", "a pool of melted butter")),
    "egg": (("a raw egg", "an uncooked egg", "an egg that is not cooked", "raw egg white", "a runny raw egg"),
            ("a cooking egg", "an egg that is cooking", "a half cooked egg"),
            ("a fried egg", "a cooked egg", "an egg that is cooked", "set egg white", "a fried egg sunny side up")),
    "onion": (("raw onion", "chopped raw onion", "fresh onion", "uncooked onion", "onion that is not cooked"),
              ("softened onion", "onion that is cooking", "lightly cooked onion", "translucent onion"),
              ("cooked onion", "fried onion", "golden brown onion", "caramelized onion", "onion that is cooked")),
}
CONTAINERS = {"water": ("", " in a pot", " in the pot", " in this pot"),
              "butter": ("", " in a pan", " in the frying pan", " in this pan"),
              "egg": ("", " in a pan", " in the frying pan"),
              "onion": ("", " in a pan", " in the frying pan", " in this pan")}
DISTRACTORS = ("an empty stove", "a black stove top", "a kitchen counter", "a metal pot", "a frying pan",
               "a wooden spatula", "a sieve of broccoli", "a hot stove burner", "a white wall", "a robot")
#: The scenes rendered, and what their captions describe.
SCENES = (("broccoli kitchen", frozenset({"pot", "pan", "butter", "broccoli", "spatula"}), ("water", "butter")),
          ("egg", frozenset({"pan", "egg"}), ("egg",)),
          ("onion", frozenset({"pan", "onion"}), ("onion",)),
          ("empty", frozenset(), ()))


def _stage(progress: float) -> int:
    return 0 if progress < 0.25 else 1 if progress < 0.75 else 2


def caption(subject: str, progress: float, rng: np.random.Generator) -> str:
    """One phrasing of ``subject`` at ``progress`` (0 unchanged .. 1 changed)."""
    phrase = rng.choice(PHRASES[subject][_stage(progress)])
    article = "" if phrase.startswith(("a ", "an ")) else rng.choice(ARTICLES)
    return f"{article}{phrase}{rng.choice(CONTAINERS[subject])}".strip()


def _set_state(kitchen: Kitchen, rng: np.random.Generator) -> dict[str, float]:
    """Put every food of the scene at a random point of its change; return each subject's progress."""
    c, progress = kitchen.contents, {}
    if c.water is not None:
        bubbles = float(rng.uniform(0, 1))
        c.water.temperature = 20 + 80 * min(bubbles * 1.6, 1.0) if bubbles < 0.62 else BOILING_POINT
        c.water.boiling_for = max(bubbles - 0.5, 0) * 40.0
        c.water.mass = float(rng.uniform(1.1, 1.8))
        progress["water"] = c.water.bubbles
    if c.butter is not None:
        c.butter.melted = float(rng.uniform(0, 1))
        progress["butter"] = c.butter.melted
    if c.egg is not None:
        c.egg.temperature = float(rng.uniform(10, 90))
        progress["egg"] = c.egg.opacity
    if c.onion is not None:
        c.onion.browning = float(rng.uniform(0, 1))
        kitchen.stir()
        progress["onion"] = c.onion.browning
    if c.broccoli is not None:
        c.broccoli.brightness = float(rng.uniform(0, 1))
    for burner in kitchen.power:
        kitchen.power[burner] = str(rng.choice(("off", "low", "medium", "high")))
    return progress


def render_dataset(seeds: int, states: int, seed: int = 0, size: int = 224,
                   progress: Callable[[int, int], None] | None = None) -> tuple[list[np.ndarray], list[str]]:
    """Images and captions: every scene with ``seeds`` variations, ``states`` random states each."""
    rng = np.random.default_rng(seed)
    images, captions = [], []
    total = len(SCENES) * seeds * states
    for _, items, subjects in SCENES:
        for variation_seed in range(seeds):
            kitchen = Kitchen(set(items), Variation.from_seed(1000 * seed + variation_seed), variation_seed)
            try:
                for _ in range(states):
                    states_now = _set_state(kitchen, rng)
                    watched = rng.choice(subjects) if subjects else None
                    target = kitchen.position("pot" if watched == "water" else "pan") if watched else \
                        np.array([0.74, float(rng.uniform(-0.3, 0.3)), 0.87])
                    kitchen.aim_head(target + rng.normal(0, 0.02, 3))
                    images.append(kitchen.render(size))
                    distract = watched is None or rng.random() < 0.1
                    captions.append(str(rng.choice(DISTRACTORS)) if distract
                                    else caption(watched, states_now[watched], rng))
                    if progress:
                        progress(len(images), total)
            finally:
                kitchen.close()
    return images, captions


def train(out_dir: str | Path, seed: int = 0, seeds: int = 24, states: int = 60, steps: int = 700,
          batch: int = 128, learning_rate: float = 1e-3,
          log: Callable[[str], None] = print) -> tuple[Path, Path]:
    """Render, caption and train; write ``cookbot-sim.json`` and ``cookbot-sim.pt`` (half precision) to ``out_dir``."""
    import open_clip
    import torch
    from PIL import Image

    started = time.perf_counter()
    torch.manual_seed(seed)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    config_path = out / "cookbot-sim.json"
    write_atomically(config_path, json.dumps(CONFIG, indent=2) + "\n")
    open_clip.add_model_config(config_path)
    model, _, preprocess = open_clip.create_model_and_transforms("cookbot-sim")
    tokenizer = open_clip.get_tokenizer("cookbot-sim")

    images, captions = render_dataset(seeds, states, seed)
    log(f"rendered {len(images)} captioned frames in {time.perf_counter() - started:.0f} s")
    pixels = torch.stack([preprocess(Image.fromarray(image)) for image in images]).half()
    vocabulary = sorted(set(captions))
    tokens = tokenizer(vocabulary)
    caption_index = torch.tensor([vocabulary.index(c) for c in captions])

    optimizer = torch.optim.AdamW(model.parameters(), lr=learning_rate, weight_decay=0.1)
    schedule = torch.optim.lr_scheduler.OneCycleLR(optimizer, max_lr=learning_rate, total_steps=steps, pct_start=0.1)
    generator = torch.Generator().manual_seed(seed)
    model.train()
    for step in range(steps):
        chosen = torch.randperm(len(images), generator=generator)[:batch]
        picked = caption_index[chosen]
        image_features = torch.nn.functional.normalize(model.encode_image(pixels[chosen].float()), dim=-1)
        text_features = torch.nn.functional.normalize(model.encode_text(tokens[picked]), dim=-1)
        logits = model.logit_scale.exp() * image_features @ text_features.T
        # Frames that share a caption are all positives for it (soft targets), as captions repeat.
        same = (picked[:, None] == picked[None, :]).float()
        targets = same / same.sum(dim=1, keepdim=True)
        loss = 0.5 * (torch.nn.functional.cross_entropy(logits, targets)
                      + torch.nn.functional.cross_entropy(logits.T, targets))
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        schedule.step()
        with torch.no_grad():
            model.logit_scale.clamp_(0, np.log(100))
        if step % 50 == 0 or step == steps - 1:
            log(f"step {step + 1}/{steps}: loss {loss.item():.3f} ({time.perf_counter() - started:.0f} s)")
    checkpoint = out / "cookbot-sim.pt"
    with atomic_output(checkpoint) as partial:  # an interrupted save leaves the old model, not half a new one
        torch.save({k: v.half() if v.is_floating_point() else v for k, v in model.state_dict().items()}, partial)
    log(f"wrote {config_path} and {checkpoint} ({checkpoint.stat().st_size / 1e6:.1f} MB) "
        f"in {time.perf_counter() - started:.0f} s")
    return config_path, checkpoint
