"""The paper's result figure for one recognizer on one recording."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cookbot.files import atomic_output, pyplot
from cookbot.perception.calibration import Judgement
from cookbot.perception.sigmoid import frame_index, sigmoid


def draw_judgement(ax, judgement: Judgement, title: str = "") -> None:
    """Raw scaled similarity, its trailing average, the fitted sigmoid, the detection step and an
    arrow at ``t_data`` (the paper's Figs. 5-8) on one matplotlib axes."""
    t = judgement.timestamps
    fit = judgement.fit
    detected = np.zeros_like(t) if judgement.t_detected is None else (t >= judgement.t_detected).astype(float)
    ax.plot(t, judgement.values, color="0.75", lw=0.8, label="raw")
    ax.plot(t, judgement.averages, color="tab:blue", lw=1.5, label="average")
    ax.plot(t, sigmoid(frame_index(t.size), fit.alpha[0], fit.beta[0]), color="tab:orange", lw=1.5, label="sigmoid")
    ax.plot(t, detected, color="tab:green", lw=1.5, label="detected")
    if judgement.t_data is not None:
        ax.annotate("", xy=(judgement.t_data, 0.0), xytext=(judgement.t_data, -0.35),
                    arrowprops=dict(color="red", arrowstyle="-|>", lw=2))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("scaled similarity")
    diff = "none" if judgement.t_diff is None else f"{judgement.t_diff:.1f} s"
    ax.set_title(f"{title}  E = {judgement.score:.1f}, t_diff = {diff}".strip(), fontsize=9)
    ax.set_ylim(min(-0.4, float(np.min(judgement.values))), max(1.2, float(np.max(judgement.values))))


def plot_judgement(judgement: Judgement, path: str | Path, title: str = "") -> None:
    """One recognizer on one recording, as the paper's result figures, to a PNG."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 3.2), dpi=120)
    draw_judgement(ax, judgement, title)
    ax.legend(loc="upper left", fontsize=8, ncol=4)
    fig.tight_layout()
    try:
        with atomic_output(path) as partial:  # a full disk leaves no half a picture
            fig.savefig(partial, format=Path(path).suffix[1:].lower())
    finally:
        plt.close(fig)
