"""The run journal: every step, action, reading and the outcome, as JSON lines flushed as they happen.

A crash loses nothing already written. Each line has ``t`` (clock seconds)
and ``event``; the last one, ``run_finished``, has ``outcome``. The same
events go to any listener (the terminal view).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import IO

Listener = Callable[[dict], None]


class Journal:
    """Appends events to a JSON-lines file (if any) and passes them to listeners."""

    def __init__(self, clock, path: str | Path | None = None, listeners: list[Listener] | None = None):
        self.clock = clock
        self.listeners = list(listeners or [])
        self.path = Path(path) if path else None
        self._file: IO[str] | None = open(path, "a", encoding="utf-8") if path else None
        self.events: list[dict] = []

    def emit(self, event: str, **fields: object) -> dict:
        record = {"t": round(self.clock.now(), 6), "event": event, **fields}
        self.events.append(record)
        if self._file:
            self._file.write(json.dumps(record) + "\n")
            self._file.flush()
        for listener in list(self.listeners):
            try:
                listener(record)
            except Exception:  # a broken view (a closed pipe, say) must not stop the run or its safe stop
                self.listeners.remove(listener)
        return record

    def close(self) -> None:
        if self._file:
            self._file.close()
            self._file = None
