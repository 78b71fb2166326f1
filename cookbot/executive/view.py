"""What a person watching a run sees: a live rich view on a terminal, one line per event otherwise."""

from __future__ import annotations

import sys
import time

from cookbot.executive.state import Context, State


def _running_leaves(state: State) -> list[State]:
    if not state.running:
        return []
    children = state.children()
    leaves = [leaf for child in children for leaf in _running_leaves(child)]
    return leaves or [state]


#: Steps that only group others: the view shows what they hold, not them.
_GROUPS = ("sequence", "time_limit", "on_failure")


def _line(event: dict) -> str | None:
    name = event["event"]
    if name == "step_started" and event.get("kind") not in _GROUPS:
        return f"{'start':<10}{event['step']}"
    if name == "step_finished" and (event.get("kind") not in _GROUPS or event["outcome"] != "succeeded"):
        reason = f" ({event['reason']})" if event.get("reason") else ""
        return f"{event['outcome']:<10}{event['step']}{reason}"
    if name == "recognized":
        return f"{'fired':<10}{event['recognizer']} (average {event['average']:.2f})"
    if name == "operator_asked":
        return f"{'ask':<10}{event['message']}"
    if name == "unlike_calibration":
        return f"{'warning':<10}{event['recognizer']} starts at {event['value']:.2f}, far outside its 0 to 1"
    if name in ("timeout", "step_cancelled", "safe_stop", "run_finished", "run_started", "retry", "on_failure",
                "operator_answered"):
        details = ", ".join(f"{k}={v}" for k, v in event.items() if k not in ("t", "wall", "run", "event"))
        return f"{name}  {details}"
    return None


class PlainView:
    """One line per notable event, with clock time; a recognizer reading every ``reading_every`` seconds."""

    def __init__(self, stream=None, reading_every: float = 10.0):
        self.stream = stream or sys.stdout
        self.reading_every = reading_every
        self._last_reading = -float("inf")

    def __call__(self, event: dict) -> None:
        text = _line(event)
        if event["event"] == "reading" and event["t"] - self._last_reading >= self.reading_every:
            self._last_reading = event["t"]
            eta = "" if event.get("eta") is None else f", ETA {event['eta']:.0f} s"
            text = f"{'':<10}{event['recognizer']}: {event['average']:.2f}{eta}"
        if text:
            print(f"[{event['t']:9.1f} s] {text}", file=self.stream, flush=True)


class LiveView:
    """A rich live panel: the steps running now, a bar for each wait, recognizer value and ETA."""

    def __init__(self, root: State, ctx: Context):
        from rich.console import Console
        from rich.live import Live

        self.root, self.ctx = root, ctx
        self.console = Console(stderr=False)
        self.live = Live(console=self.console, refresh_per_second=8, transient=True,
                         get_renderable=self._render)
        self._last_refresh = 0.0

    def _render(self):
        from rich.progress_bar import ProgressBar
        from rich.table import Table

        table = Table(box=None, show_header=False, title=f"{self.root.label}  t = {self.ctx.now():.1f} s")
        for state in _running_leaves(self.root):
            info = state.progress(self.ctx)
            bar = ProgressBar(total=1.0, completed=info["fraction"], width=30) if "fraction" in info else ""
            value = f"{info['value']:.2f}" if "value" in info else ""
            eta = f"ETA {info['eta']:.0f} s" if info.get("eta") is not None else ""
            table.add_row(state.label, bar, value, eta)
        return table

    def __call__(self, event: dict) -> None:
        text = _line(event)
        if text:
            self.live.console.print(f"[dim][{event['t']:9.1f} s][/dim] {text}", highlight=False)
        if time.monotonic() - self._last_refresh > 0.1:
            self._last_refresh = time.monotonic()
            self.live.refresh()

    def __enter__(self) -> LiveView:
        self.live.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.live.stop()
