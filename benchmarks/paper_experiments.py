"""The paper's protocol in the sim: four tasks, OPT / ONE / ALL fitted on D_opt, judged on D_opt and D_eval.

For each task: record D_opt and D_eval with different seeds (and further
evaluation seeds for robustness), encode them with the shipped
`openclip:cookbot-sim` model against a paper-style prompt set, calibrate
OPT (the GA, the paper's settings), ONE and ALL on D_opt, and report E,
t_detected and t_diff on both, then the spread of t_diff over the further
seeds. Draws one figure per task, as the paper does, and prints the table
docs/experiments.md holds.

    python benchmarks/paper_experiments.py [--work DIR] [--figures docs/images] [--robustness 3]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

TASKS = {
    # task: (scenario, prompt spec, averaging window in seconds; onion: one frame per stir, no averaging)
    "water boiling": ("water_boiling", dict(object="water", container="pot", changed=["boiled", "boiling"],
                                            unchanged=["unboiled", "not boiling"]), 3.0),
    "butter melting": ("butter_melting", dict(object="butter", container="pan", changed=["melted"],
                                              unchanged=["not melted", "solid"]), 3.0),
    "egg frying": ("egg_frying", dict(object="egg", container="pan", changed=["cooked", "fried"],
                                      unchanged=["raw", "uncooked"]), 3.0),
    "onion stir-frying": ("onion_stir_frying", dict(object="onion", container="pan", changed=["cooked", "fried"],
                                                    unchanged=["raw", "fresh"]), 0.0),
}
OPT_SEED, EVAL_SEED = 100, 101


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from cookbot.lab.scenarios import record
    from cookbot.perception.calibration import calibrate, evaluate
    from cookbot.perception.encoders import load_encoder
    from cookbot.perception.encoding import EmbeddingCache, encode_recording
    from cookbot.perception.plot import draw_judgement
    from cookbot.perception.prompts import PromptSpec, generate_prompts
    from cookbot.media import open_recording

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--work", type=Path, help="keep recordings and the embedding cache here (default: a temp dir)")
    parser.add_argument("--figures", type=Path, default=Path("docs/images"))
    parser.add_argument("--robustness", type=int, default=3, help="further evaluation seeds (default: 3)")
    parser.add_argument("--generations", type=int, default=300)
    args = parser.parse_args()
    work = args.work or Path(tempfile.mkdtemp(prefix="cookbot-experiments-"))
    work.mkdir(parents=True, exist_ok=True)
    args.figures.mkdir(parents=True, exist_ok=True)
    encoder = load_encoder("openclip:cookbot-sim")
    cache = EmbeddingCache(work / "embeddings.sqlite")
    started = time.perf_counter()

    def similarities(scenario: str, seed: int, prompts):
        folder = work / f"{scenario}_{seed}"
        if not (folder / "meta.yaml").exists():
            record(scenario, seed, folder)
        return encode_recording(open_recording(folder), prompts, encoder, cache=cache)

    from cookbot.perception.optimize import GASettings

    rows, spread = [], []
    for task, (scenario, spec, window) in TASKS.items():
        prompts = generate_prompts(PromptSpec(**spec))
        d_opt = similarities(scenario, OPT_SEED, prompts)
        d_eval = similarities(scenario, EVAL_SEED, prompts)
        further = [similarities(scenario, EVAL_SEED + 1 + k, prompts) for k in range(args.robustness)]
        fig, axes = plt.subplots(2, 3, figsize=(13, 5.6), dpi=100, sharex="row")
        for column, method in enumerate(("ga", "one", "all")):
            recognizer = calibrate(d_opt, method, name=task, window_seconds=window,
                                   settings=GASettings(generations=args.generations), seed=0)
            label = {"ga": "OPT", "one": "ONE", "all": "ALL"}[method]
            for row, (name, data) in enumerate((("D_opt", d_opt), ("D_eval", d_eval))):
                judgement = evaluate(recognizer, data)
                draw_judgement(axes[row, column], judgement, f"{label} on {name}")
                rows.append((task, label, name, judgement.score, judgement.t_detected, judgement.t_data,
                             judgement.t_diff))
            diffs = [evaluate(recognizer, data).t_diff for data in further]
            found = [d for d in diffs if d is not None]
            spread.append((task, label, found, len(diffs) - len(found)))
        axes[0, 0].legend(loc="upper left", fontsize=7, ncol=2)
        fig.suptitle(f"{task} (sim, openclip:cookbot-sim)")
        fig.tight_layout()
        fig.savefig(args.figures / f"experiment_{scenario}.png")
        plt.close(fig)
        print(f"{task}: done ({time.perf_counter() - started:.0f} s)", flush=True)
    cache.close()

    def seconds(value):
        return "never" if value is None else f"{value:.1f}"

    print("\n| task | method | data | E | t_detected [s] | t_data [s] | t_diff [s] |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for task, label, name, score, detected, t_data, diff in rows:
        print(f"| {task} | {label} | {name} | {score:.1f} | {seconds(detected)} | {t_data:.1f} | {seconds(diff)} |")
    print(f"\nRobustness: t_diff on {args.robustness} further evaluation seeds")
    print("\n| task | method | mean [s] | min [s] | max [s] | missed |")
    print("| --- | --- | --- | --- | --- | --- |")
    for task, label, found, missed in spread:
        if found:
            print(f"| {task} | {label} | {statistics.mean(found):.1f} | {min(found):.1f} | {max(found):.1f} | "
                  f"{missed} |")
        else:
            print(f"| {task} | {label} | - | - | - | {missed} |")
    print(f"\n{time.perf_counter() - started:.0f} s in all; recordings in {work}")


if __name__ == "__main__":
    main()
