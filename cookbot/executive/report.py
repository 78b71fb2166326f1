"""A picture of a run, drawn from its journal (``cookbot report``): each recognizer's value and average over
time against its threshold, the moment it fired and, in the sim, the ground truth's moments; below them, a
timeline of the steps on each arm, burner, the camera, the timer and the operator.

`summarize` reads the events into plain data (what the tests check), `draw` makes the figure with
matplotlib; every artist carries a ``gid`` (``average:water_boiling``, ``lane:arm right``...), so an SVG
can be read back element by element.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from cookbot.errors import CookbotError
from cookbot.files import atomic_output, pyplot
from cookbot.limits import printable

#: How a step's kind maps to its timeline lane: a robot step's is its arm's (named by its action), a step that
#: watches a recognizer is on the camera's from its ``watching`` event (a repeat without one is on none).
_LANES = {"robot": "arm right", "wait_until": "", "repeat": "", "wait": "timer", "confirm": "operator"}
#: The colour of a step's bar by how it ended.
_COLOURS = {"succeeded": "#4c9a5b", "failed": "#c0392b", "aborted": "#e67e22", "preempted": "#7f8c8d",
            "cancelled": "#95a5a6", "running": "#95a5a6"}
#: What `draw` writes, by the file's suffix.
FORMATS = (".png", ".svg", ".pdf")
#: The tallest picture `draw` makes, in pixels (matplotlib's own limit is far beyond what memory holds).
_MOST_PIXELS = 2 ** 16
#: Burner levels as shades of red on the timeline.
_HEAT = {"low": "#f5b7b1", "medium": "#ec7063", "high": "#b03a2e"}
#: The longest name drawn (the recipe's in the title, a recognizer's, a lane's): a longer one is cut short, as
#: laying out a megabyte of text takes matplotlib minutes.
_LONGEST_NAME = 120
#: The largest clock time a journal line may have, either side of 0, in seconds: a ROS clock counts from 1970
#: (about 1.7e9 s now), and anything far beyond is corrupt (a 400-digit integer overflows a float).
MOST_SECONDS = 1e12
#: The largest recognizer value, average or threshold, either side of 0: scores are near 0..1, so 1e6 leaves
#: room for any scale, while a value near the float limit (1e308) overflows matplotlib's axis transforms.
MOST_SCORE = 1e6


def _number(what: str, most: float, null: bool = False) -> tuple[str, Callable[[object], bool]]:
    """A field rule: a number (not a boolean) from -``most`` to ``most`` or, with ``null``, None. Comparing
    refuses NaN and infinity, and cannot overflow on a 400-digit integer as ``float()`` does."""
    bound = f"{most:.0e}".replace("e+0", "e").replace("e+", "e")  # 1e6, 1e12
    return (f"{what} from -{bound} to {bound}" + (", or null" if null else ""),
            lambda value: (null and value is None) or (isinstance(value, (int, float)) and not isinstance(value, bool)
                                                        and -most <= value <= most))


_TEXT = ("a string", lambda value: isinstance(value, str))
_SCORE = _number("a number", MOST_SCORE, null=True)
#: The fields `summarize` reads, by event (those of every event first): field -> (what it must be, its check).
#: A field is checked where a line has it: `summarize` reads most with a default, so they may be left out (those
#: it cannot do without are `_NEEDED`); a field not named here is not read, so it may hold anything.
_FIELDS: dict[str, dict[str, tuple[str, Callable[[object], bool]]]] = {
    "every": {"t": _number("a clock time in seconds", MOST_SECONDS), "run": _TEXT},
    "run_started": {"recipe": _TEXT},
    "run_finished": {"outcome": _TEXT},
    "watching": {"recognizer": _TEXT, "threshold": _SCORE},
    "reading": {"recognizer": _TEXT, "value": _SCORE, "average": _SCORE},
    "recognized": {"recognizer": _TEXT, "threshold": _SCORE, "average": _SCORE},
    "step_started": {"step": _TEXT, "kind": _TEXT},
    "step_finished": {"step": _TEXT, "outcome": _TEXT},
    "step_cancelled": {"step": _TEXT},
    "action": {"device": _TEXT, "burner": _TEXT, "power": _TEXT, "arm": _TEXT},
    "safe_stop": {"device": _TEXT},
}
#: The fields `summarize` cannot do without, by event: every journal has them.
_NEEDED = {"watching": "recognizer", "reading": "recognizer", "recognized": "recognizer", "step_started": "step"}
#: A ground truth's moment (``boiling_since``, ``egg_set_at``...): a clock time, or null before it happens.
_MOMENT = _number("a clock time in seconds", MOST_SECONDS, null=True)


def _field_problem(event: dict) -> str | None:
    """Why ``event`` (an object with ``event`` and ``t``) is not a journal line `summarize` can read, or None."""
    kind = event["event"]
    rules = {**_FIELDS["every"], **_FIELDS.get(kind, {})}
    if kind == "sim_truth":
        rules.update({key: _MOMENT for key in event if key.endswith(("_at", "_since"))})
    if kind in _NEEDED and _NEEDED[kind] not in event:
        return f"a '{kind}' event needs '{_NEEDED[kind]}', {rules[_NEEDED[kind]][0]}"
    for name, (what, ok) in rules.items():
        if name in event and not ok(event[name]):
            return f"'{printable(_short(name))}' must be {what}"
    return None


def _short(name: str) -> str:
    """``name`` as drawn: cut short after `_LONGEST_NAME` characters."""
    return name if len(name) <= _LONGEST_NAME else name[:_LONGEST_NAME - 1] + "\u2026"


@dataclass
class Series:
    """One recognizer's readings in a run."""

    times: list[float] = field(default_factory=list)
    values: list[float | None] = field(default_factory=list)
    averages: list[float | None] = field(default_factory=list)
    threshold: float | None = None
    fired: list[float] = field(default_factory=list)


@dataclass
class Bar:
    """Something on the timeline: a step on a lane, or a burner's setting, from ``start`` to ``end``."""

    lane: str
    start: float
    end: float
    label: str
    outcome: str


@dataclass
class RunSummary:
    """What `draw` shows of one run."""

    recipe: str
    outcome: str
    end: float
    series: dict[str, Series]
    bars: list[Bar]
    #: The ground truth's moments (sim only): ``boiling_since``, ``butter_melted_at``... -> clock time.
    truth: dict[str, float]

    @property
    def lanes(self) -> list[str]:
        """The lanes in the order drawn: arms, burners, then camera, timer, operator."""
        order = {"arm": 0, "burner": 1, "camera": 2, "timer": 3, "operator": 4}
        return sorted({bar.lane for bar in self.bars}, key=lambda lane: (order[lane.split()[0]], lane))


def read_journal(path: str | Path) -> list[dict]:
    """The events of the last run in a journal file (a file may hold several runs, appended), each field that
    `summarize` reads checked (`_FIELDS`): a line that is not a journal's is a `CookbotError` naming it, but for
    one just before a run's start, which is the end of an earlier run cut off mid-line."""
    path = Path(path)
    try:
        # Without O_NONBLOCK, opening a named pipe that nobody writes to would wait for ever.
        with open(os.open(path, os.O_RDONLY | os.O_NONBLOCK), encoding="utf-8") as file:
            os.set_blocking(file.fileno(), True)
            text = file.read()
    except FileNotFoundError:
        raise CookbotError(f"{path}: no such journal file") from None
    except (OSError, UnicodeDecodeError) as err:
        raise CookbotError(f"{path}: cannot read the journal ({getattr(err, 'strerror', None) or err})") from None
    parsed: list[dict | CookbotError] = []
    for number, line in enumerate(text.splitlines(), 1):
        if line.strip():
            try:
                parsed.append(_event(path, number, line))
            except CookbotError as err:
                parsed.append(err)
    cut_short = [isinstance(item, CookbotError) and isinstance(after, dict) and after["event"] == "run_started"
                 for item, after in zip(parsed, parsed[1:] + [None])]  # an earlier run's last line
    problem = next((item for item, cut in zip(parsed, cut_short) if isinstance(item, CookbotError) and not cut), None)
    if problem is not None:
        raise problem
    events = [event for event in parsed if isinstance(event, dict)]
    if not events:
        raise CookbotError(f"{path}: the journal is empty")
    last = events[-1].get("run")
    return [event for event in events if event.get("run") == last]


def _event(path: Path, number: int, line: str) -> dict:
    """Line ``number`` of a journal as its event, or a `CookbotError` saying why it is none."""
    try:
        event = json.loads(line)
    except json.JSONDecodeError as err:
        raise CookbotError(f"{path}:{number}:{err.colno}: not a journal line ({err.msg})") from None
    except ValueError:  # Python's limit on an integer's digits (4300), which JSON has none of
        raise CookbotError(f"{path}:{number}:1: not a journal line (an integer with too many digits)") from None
    except RecursionError:
        raise CookbotError(f"{path}:{number}:1: not a journal line (arrays or objects nested too deep)") from None
    if not isinstance(event, dict) or not isinstance(event.get("event"), str) \
            or not isinstance(event.get("t"), (int, float)):
        raise CookbotError(f"{path}:{number}:1: not a journal line (an object with 'event' and 't')")
    problem = _field_problem(event)
    if problem:
        raise CookbotError(f"{path}:{number}:1: not a journal line ({problem})")
    return event


def summarize(events: list[dict]) -> RunSummary:
    """A run's journal events as what its picture shows."""
    series: dict[str, Series] = {}
    bars: list[Bar] = []
    open_steps: dict[str, Bar] = {}  # label -> its bar, while the step runs
    burners: dict[str, tuple[float, str]] = {}  # burner -> (since, power), while on
    known_burners: set[str] = set()
    truth: dict[str, float] = {}
    recipe, outcome, end = "", "running", 0.0

    def burner_to(burner: str, power: str, t: float) -> None:
        if burner in burners:
            since, was = burners.pop(burner)
            bars.append(Bar(f"burner {burner}", since, t, was, was))
        if power != "off":
            burners[burner] = (t, power)

    for event in events:
        kind, t = event["event"], float(event["t"])
        end = max(end, t)
        if kind == "run_started":
            recipe = str(event.get("recipe", ""))
        elif kind == "run_finished":
            outcome = str(event.get("outcome", ""))
        elif kind == "watching":
            series.setdefault(event["recognizer"], Series()).threshold = event.get("threshold")
            if open_steps:
                list(open_steps.values())[-1].lane = "camera"
        elif kind == "reading":
            s = series.setdefault(event["recognizer"], Series())
            s.times.append(t)
            s.values.append(event.get("value"))
            s.averages.append(event.get("average"))
        elif kind == "recognized":
            s = series.setdefault(event["recognizer"], Series())
            s.fired.append(t)
            s.threshold = event.get("threshold", s.threshold)
        elif kind == "step_started" and event.get("kind") in _LANES:
            open_steps[event["step"]] = Bar(_LANES[event["kind"]], t, t, event["step"], "running")
        elif kind == "action" and event.get("device") == "robot" and open_steps:
            last = list(open_steps.values())[-1]
            if last.lane.startswith("arm"):
                last.lane = f"arm {event.get('arm', 'right')}"
        elif kind == "action" and event.get("device") == "stove":
            burner, power = str(event.get("burner")), str(event.get("power"))
            if burner != "all":
                known_burners.add(burner)
            for name in sorted(known_burners | set(burners)) if burner == "all" else [burner]:
                burner_to(name, power, t)
        elif kind == "safe_stop" and event.get("device") == "stove" and event.get("done"):
            for name in list(burners):
                burner_to(name, "off", t)
        elif kind in ("step_finished", "step_cancelled") and event.get("step") in open_steps:
            bar = open_steps.pop(event["step"])
            bar.end, bar.outcome = t, event.get("outcome", "cancelled")
            bars.append(bar)
        elif kind == "sim_truth":
            truth.update({key: float(value) for key, value in event.items()
                          if key.endswith(("_at", "_since")) and isinstance(value, (int, float))})
    bars += [Bar(bar.lane, bar.start, end, bar.label, "running") for bar in open_steps.values()]
    bars = [bar for bar in bars if bar.lane]
    for name in list(burners):
        burner_to(name, "off", end)
    return RunSummary(recipe, outcome, end, series, sorted(bars, key=lambda b: b.start), truth)


def truth_while_watched(summary: RunSummary, s: Series) -> dict[str, float]:
    """The ground truth's moments while ``s``'s recognizer was watched (with a margin after): those it
    should have fired near."""
    if not s.times:
        return {}
    start, stop = s.times[0], s.times[-1]
    margin = 0.1 * (stop - start) + 30.0
    return {key: t for key, t in summary.truth.items() if start - margin <= t <= stop + margin}


def _gaps(values: list[float | None]) -> list[float]:
    """A reading without a value (a dropped frame) as NaN, which matplotlib draws as a gap."""
    return [math.nan if v is None else v for v in values]


def draw(summary: RunSummary, out: str | Path, dpi: int = 100) -> Path:
    """Draw ``summary`` into ``out`` (PNG, SVG or PDF, by its suffix), written whole or not at all, and
    return it."""
    out = Path(out)
    if out.suffix.lower() not in FORMATS:
        raise CookbotError(f"{out}: a report is {', '.join(FORMATS)}; name the file with one of these")
    lanes = summary.lanes
    heights = [2.2] * len(summary.series) + [max(0.45 * len(lanes), 1.0)]
    height = sum(heights) + 0.8  # in; the title's 0.8
    if height * dpi > _MOST_PIXELS:  # a hostile journal's million lanes would exhaust memory
        raise CookbotError(f"{out}: {len(summary.series)} recognizers and {len(lanes)} lanes are too many to draw "
                           f"in one picture")
    plt = pyplot()
    figure, axes = plt.subplots(len(heights), 1, figsize=(12, height), sharex=True, squeeze=False,
                                gridspec_kw={"height_ratios": heights})
    axes = [row[0] for row in axes]
    figure.suptitle(f"{_short(summary.recipe)}: {_short(summary.outcome)} at t = {summary.end:.1f} s", fontsize=11)
    for ax, (name, s) in zip(axes, summary.series.items()):
        ax.plot(s.times, _gaps(s.values), ".", markersize=2, color="#85c1e9", label="value", gid=f"value:{name}")
        ax.plot(s.times, _gaps(s.averages), "-", color="#1f618d", linewidth=1.4, label="average",
                gid=f"average:{name}")
        if s.threshold is not None:
            ax.axhline(s.threshold, color="#7d3c98", linestyle="--", linewidth=1, label=f"threshold {s.threshold:g}",
                       gid=f"threshold:{name}")
        for t in s.fired:
            ax.axvline(t, color="#1e8449", linewidth=1.6, label=f"fired {t:.1f} s", gid=f"fired:{name}")
        for key, t in truth_while_watched(summary, s).items():
            ax.axvline(t, color="#d35400", linestyle=":", linewidth=1.6, label=f"sim {_short(key)} {t:.1f} s",
                       gid=f"truth:{name}:{key}")
        ax.set_ylabel(_short(name), fontsize=9)
        ax.legend(loc="upper left", fontsize=7, ncol=3, framealpha=0.8)
        ax.grid(alpha=0.3)
    timeline = axes[-1]
    for row, lane in enumerate(lanes):
        for bar in (b for b in summary.bars if b.lane == lane):
            colour = _HEAT.get(bar.outcome) if lane.startswith("burner") else _COLOURS.get(bar.outcome, "#95a5a6")
            timeline.barh(row, max(bar.end - bar.start, summary.end / 2000), left=bar.start, height=0.7,
                          color=colour, edgecolor="white", linewidth=0.5, gid=f"lane:{lane}")
    timeline.set_yticks(range(len(lanes)), [_short(lane) for lane in lanes], fontsize=8)
    timeline.set_ylim(len(lanes) - 0.5, -0.5)
    timeline.set_xlabel("clock time (s)")
    timeline.grid(axis="x", alpha=0.3)
    figure.tight_layout()
    try:
        with atomic_output(out) as partial:  # a failure mid-write (a full disk) is one line, and no half a picture
            figure.savefig(partial, dpi=dpi, format=out.suffix[1:].lower())
    finally:
        plt.close(figure)
    return out
