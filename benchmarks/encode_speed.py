"""Encoding throughput: cookbot's encode against the raw open_clip forward pass, in one process.

ViT-B-32 with random weights (timing only) on 224 x 224 frames on this CPU.
cookbot's time includes reading and decoding the frames, the model's own
preprocessing, hashing and caching, and the similarity product; the raw
time is `model.encode_image` alone on tensors preprocessed beforehand.
Each round runs cookbot's first encode (into a new cache) with the raw
pass over the same frames after each of its chunks of 64, so both sides
share the same seconds of the machine, and the verdict is the median of
the per-round ratios; a fully cached re-encode is timed after the rounds.
Targets (issue 3): overhead at most 25 %, a fully cached re-encode at
least 1000 frames per second.

    python benchmarks/encode_speed.py            # 8 rounds of 320 frames, about 5 minutes
    python benchmarks/encode_speed.py --quick    # a smoke check
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from rounds import Timings, add_round_options, report, spread  # noqa: E402


def frames(n: int, size: int = 224) -> list[tuple[np.ndarray, float]]:
    """A pot that brightens and bubbles, with camera noise, at 10 fps."""
    rng = np.random.default_rng(0)
    yy, xx = np.mgrid[:size, :size]
    pot = (yy - size / 2) ** 2 + (xx - size / 2) ** 2 < (size / 3) ** 2
    out = []
    for i in range(n):
        image = rng.integers(70, 110, (size, size, 3), dtype=np.uint8)
        image[pot] = np.clip(60 + 170 * i / n + rng.normal(0, 20, (pot.sum(), 3)), 0, 255).astype(np.uint8)
        out.append((image, i / 10.0))
    return out


def main() -> None:
    import torch
    from PIL import Image

    from cookbot.perception.encoders import load_encoder
    from cookbot.perception.encoding import EmbeddingCache, encode_recording
    from cookbot.perception.prompts import PromptSpec, generate_prompts
    from cookbot.media import open_recording, write_folder

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=320)
    parser.add_argument("--batch-size", type=int, default=16)
    add_round_options(parser, rounds=8)
    args = parser.parse_args()
    if args.quick:
        args.rounds, args.frames = 2, 48

    encoder = load_encoder("openclip:ViT-B-32", device="cpu", batch_size=args.batch_size)
    prompts = generate_prompts(PromptSpec(object="water", container="pot", changed=["boiled", "boiling"],
                                          unchanged=["unboiled", "not boiling"]))
    with tempfile.TemporaryDirectory() as tmp:
        folder = write_folder(frames(args.frames), Path(tmp) / "rec", fps=10.0)
        recording = open_recording(folder)
        images = [frame.image() for frame in recording.frames()]
        tensors = torch.stack([encoder.preprocess(Image.fromarray(image)) for image in images])
        print(f"ViT-B-32 (random weights), {args.frames} frames of 224 x 224, batch {args.batch_size}, "
              f"{torch.get_num_threads()} threads; {args.rounds} rounds")

        def raw(batch) -> None:
            with torch.inference_mode():
                for start in range(0, len(batch), args.batch_size):
                    encoder.model.encode_image(batch[start:start + args.batch_size])

        def one_round(k: int) -> tuple[float, float]:
            """cookbot's encode into a new cache, the raw pass over the same frames run after each of
            its chunks (its ``progress`` callback): both sides in the same seconds of the machine."""
            done, raw_seconds = 0, 0.0

            def raw_in_turn(frames: int) -> None:
                nonlocal done, raw_seconds
                started = time.perf_counter()
                raw(tensors[done:done + frames])
                raw_seconds += time.perf_counter() - started
                done += frames

            caches.append(EmbeddingCache(Path(tmp) / f"cache{k}.sqlite"))
            started = time.perf_counter()
            encode_recording(recording, prompts, encoder, cache=caches[-1], progress=raw_in_turn)
            return raw_seconds, time.perf_counter() - started - raw_seconds

        caches, cached = [], []
        raw(tensors)  # warm-up
        rounds = [one_round(k) for k in range(args.rounds)]
        timings = Timings([raw_side for raw_side, _ in rounds], [ours for _, ours in rounds])
        for cache in caches:
            started = time.perf_counter()
            encode_recording(recording, prompts, encoder, cache=cache)
            cached.append(time.perf_counter() - started)
            cache.close()

    n = args.frames
    report(timings, "raw open_clip forward", "cookbot encode")
    overhead = [1 / ratio for ratio in timings.ratios]
    print(f"  raw {n / statistics.median(timings.baseline):.1f} frames/s, cookbot "
          f"{n / statistics.median(timings.candidate):.1f} frames/s")
    print(f"overhead: {100 * (statistics.median(overhead) - 1):+.1f} % (median; cookbot/raw "
          f"{spread(overhead, 'x')}; target <= 1.25)")
    print(f"cached re-encode: {n / statistics.median(cached):.0f} frames/s (median of {len(cached)}; target >= 1000)")


if __name__ == "__main__":
    main()
