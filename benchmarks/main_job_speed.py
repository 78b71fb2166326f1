"""The main job's wall time, issue 17's starting point against cookbot's path, with the time of each stage.

Each round runs ``cookbot run recipes/broccoli.yaml --backend sim`` twice,
each in a fresh process as the command runs (imports and model loading
included): first as it ran before issue 17, then as it runs now.

    before: the head camera at 224 x 224 drawing every body (those put away too), open_clip's preprocessing
            on PIL images, torch's default threads
    now:    cookbot's defaults (the camera at 1.5 times the encoder's side, bodies put away transparent,
            preprocessing on arrays, one thread)

The verdict is the median of the per-round ratios (`rounds.py`). Each stage
is timed inside the run, exclusive of the stages it calls: render
(`Kitchen.render`), preprocess (`OpenClipEncoder.pixels`), encode (the model's
forward pass), recognizer (`Recognizer.update`), physics (the sim clock's
steps: arm motions, food models, ground truth); the rest is starting
Python, imports, loading the model and the run loop with its journal. The
firing time of each wait_until is printed for both sides. Target (issue 17):
the main job in at most 50 s on 2 cores.

    python benchmarks/main_job_speed.py            # 3 rounds, about 8 minutes
    python benchmarks/main_job_speed.py --quick    # a smoke check: the butter step alone
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from rounds import add_round_options, interleave, report, spread  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
STAGES = ("render", "preprocess", "encode", "recognizer", "physics")
QUICK_RECIPE = f"""name: butter only
encoder: openclip:cookbot-sim
recognizers:
  butter_melted: {ROOT / "weights" / "butter_melted.yaml"}
steps:
  - stove: {{burner: front_right, power: medium}}
  - wait_until: {{recognizer: butter_melted, timeout: 10min}}
  - stove: {{burner: all, power: off}}
"""


class Stages:
    """Seconds spent in each stage, each call's time less that of the timed calls it makes."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)
        self._inner = [0.0]

    def time(self, owner: type, name: str, stage: str) -> None:
        original = getattr(owner, name)

        def timed(*args, **kwargs):
            self._inner.append(0.0)
            started = time.perf_counter()
            try:
                return original(*args, **kwargs)
            finally:
                elapsed = time.perf_counter() - started
                self.seconds[stage] += elapsed - self._inner.pop()
                self._inner[-1] += elapsed

        setattr(owner, name, timed)


def run_side(side: str, recipe: str, journal: str, stages_file: str) -> int:
    """One run of the recipe in this process, as ``side`` ran it; the stage times go to ``stages_file``."""
    started = time.perf_counter()
    import cookbot.hal.sim.backend as sim
    from cookbot.cli import main
    from cookbot.hal.sim.world import Kitchen
    from cookbot.perception.encoders.openclip import OpenClipEncoder
    from cookbot.perception.recognizer import Recognizer

    if side == "before":
        import cookbot.runner

        def pil_pixels(self, images):
            import torch
            from PIL import Image

            return torch.stack([self.preprocess(Image.fromarray(image)) for image in images])

        def put_in_sight(self, body, spot=None):
            self.p.resetBasePositionAndOrientation(body, self.hidden if spot is None else spot, (0, 0, 0, 1),
                                                   physicsClientId=self.client)

        load_watchers = cookbot.runner.load_watchers
        sim.camera_size = lambda frame_size: 224
        Kitchen._put = put_in_sight
        OpenClipEncoder.pixels = pil_pixels
        cookbot.runner.load_watchers = lambda loaded, encoder, cache, threads: load_watchers(loaded, encoder, cache)
    stages = Stages()
    stages.time(Kitchen, "render", "render")
    stages.time(OpenClipEncoder, "pixels", "preprocess")
    stages.time(OpenClipEncoder, "_encode", "encode")
    stages.time(Recognizer, "update", "recognizer")
    stages.time(sim.SimClock, "sleep_until", "physics")
    status = main(["run", recipe, "--backend", "sim", "--log", journal, "--plain"])
    Path(stages_file).write_text(json.dumps({**stages.seconds, "in_process": time.perf_counter() - started}))
    return status


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_round_options(parser, rounds=3)
    parser.add_argument("--side", choices=("before", "now"), help=argparse.SUPPRESS)
    parser.add_argument("--recipe", help=argparse.SUPPRESS)
    parser.add_argument("--journal", help=argparse.SUPPRESS)
    parser.add_argument("--stages", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.side:
        sys.exit(run_side(args.side, args.recipe, args.journal, args.stages))
    with tempfile.TemporaryDirectory() as tmp:
        recipe = ROOT / "recipes" / "broccoli.yaml"
        if args.quick:
            args.rounds = 2
            recipe = Path(tmp) / "butter.yaml"
            recipe.write_text(QUICK_RECIPE)
        results: dict[str, list[dict]] = {"before": [], "now": []}

        def run(side: str):
            k = len(results[side])
            journal, stages = Path(tmp) / f"{side}{k}.jsonl", Path(tmp) / f"{side}{k}.json"
            done = subprocess.run([sys.executable, __file__, "--side", side, "--recipe", str(recipe),
                                   "--journal", str(journal), "--stages", str(stages)],
                                  capture_output=True, text=True, cwd=ROOT)
            if done.returncode != 0:
                sys.exit(f"the {side} run failed ({done.returncode}):\n{done.stderr[-3000:]}")
            events = [json.loads(line) for line in journal.read_text().splitlines()]
            results[side].append({**json.loads(stages.read_text()),
                                  "fired": {e["recognizer"]: e["t"] for e in events if e["event"] == "recognized"},
                                  "frames": sum(e["event"] == "reading" for e in events),
                                  "end": events[-1]["t"], "outcome": events[-1]["outcome"]})

        print(f"{recipe.name} on the sim, {args.rounds} rounds, each side in a fresh process")
        timings = interleave(lambda: run("before"), lambda: run("now"), args.rounds)
    report(timings, "before", "now", per="run")
    for side, walls in (("before", timings.baseline), ("now", timings.candidate)):
        runs = results[side]
        split = ", ".join(f"{stage} {statistics.median(r.get(stage, 0.0) for r in runs):.1f}"
                          for stage in STAGES)
        rest = statistics.median(w - sum(r.get(stage, 0.0) for stage in STAGES) for w, r in zip(walls, runs))
        print(f"  {side}: {split}, the rest {rest:.1f} s (medians); {runs[0]['frames']} frames, "
              f"{runs[0]['outcome']} at t = {runs[0]['end']:.1f} s")
    for name, before in results["before"][0]["fired"].items():
        now = [r["fired"].get(name) for r in results["now"]]
        print(f"  {name} fired at t = {before:.1f} s before, {', '.join(str(t) for t in now)} s now")
    print(f"now: {spread(timings.candidate)} per run; target <= 50 s")


if __name__ == "__main__":
    main()
