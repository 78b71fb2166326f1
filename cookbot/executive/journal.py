"""The run journal: every step, action, reading and the outcome, as JSON lines written as they happen.

A crash loses nothing already written. Each line has ``t`` (clock
seconds), ``wall`` (UTC, ISO 8601), ``run`` (an id shared by every line of
one run) and ``event``; the last one, ``run_finished``, has ``outcome``.
Every line is valid JSON: an infinite or NaN number is written as null.
The same events go to any listener (the terminal view).

The file (`JournalFile`) is locked for the whole run, so a second run on
the same file is refused instead of interleaving with the first. A write
that fails -- a full disk, the file or its folder deleted -- never raises:
the journal says so once on stderr, writes the rest of its lines there, and
sets `Journal.failure`, which the run loop treats as a reason to stop safely.
"""

from __future__ import annotations

import errno
import fcntl
import json
import math
import os
import re
import stat
import sys
import threading
import uuid
from collections.abc import Callable
from datetime import datetime, timezone
from pathlib import Path

from cookbot.errors import CookbotError
from cookbot.hal import Clock

Listener = Callable[[dict], None]


#: How every journal line starts, as `Journal` writes it (``t`` first, ``event`` among the fields after it; older
#: journals had no ``wall`` or ``run``), whatever the length of the line.
_JOURNAL_LINE = re.compile(rb'\{"t": [^,]*, ("[a-z_]+": ("[^"]*"|[^,"]*), ){0,3}"event": "[a-z_]+"')


def _holds_a_journal(path: Path, fd: int) -> bool:
    """Whether the file open on ``fd`` may take a journal's lines: empty, not a regular file (``/dev/null``), or a
    journal already, whose first line starts as a journal's does. A recipe or a recognizer file named as the
    ``--log`` by mistake does not, and appending would spoil it."""
    status = os.fstat(fd)
    if not stat.S_ISREG(status.st_mode) or status.st_size == 0:
        return True
    try:
        with open(path, "rb") as file:
            start = file.read(4096).removeprefix(b"\xef\xbb\xbf")
    except OSError:
        return True  # unreadable, though writable: nothing to spoil that cookbot can tell
    return _JOURNAL_LINE.match(start) is not None


def _ends_a_line(path: Path, fd: int) -> bool:
    """Whether the file open on ``fd`` (for writing only) is empty, not a regular file, or ends with a line feed."""
    status = os.fstat(fd)
    if not stat.S_ISREG(status.st_mode) or status.st_size == 0:
        return True
    try:
        with open(path, "rb") as file:
            file.seek(status.st_size - 1)
            return file.read(1) == b"\n"
    except OSError:
        return True  # unreadable, though writable: as `_holds_a_journal`


class JournalFile:
    """A journal file opened for appending and locked against other runs.

    Opening it is the check that it can be written: a missing folder, a
    directory, a read-only place or a file another run holds is a one-line
    `CookbotError`, raised before anything slow has started.
    """

    def __init__(self, path: str | Path):
        self.path = Path(path)
        # O_NONBLOCK: a named pipe that nobody reads is refused at once instead of waiting for a reader for ever.
        flags = os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_CLOEXEC | os.O_NONBLOCK
        try:
            try:
                self._fd: int | None = os.open(self.path, flags | os.O_EXCL, 0o644)
                #: Whether this open made the file, so that `discard` may take it away again.
                self.created = True
            except FileExistsError:
                self._fd, self.created = os.open(self.path, flags, 0o644), False
        except IsADirectoryError:
            raise CookbotError(f"journal {self.path}: is a directory; name a file in it") from None
        except FileNotFoundError:
            raise CookbotError(f"journal {self.path}: there is no folder {self.path.parent}") from None
        except OSError as err:
            if err.errno == errno.ENXIO and self.path.is_fifo():
                raise CookbotError(f"journal {self.path}: a named pipe that nobody reads; start its reader "
                                   f"first") from None
            raise CookbotError(f"journal {self.path}: cannot be written ({err.strerror})") from None
        os.set_blocking(self._fd, True)  # a reader that is slow for a moment must not fail the run
        try:
            fcntl.flock(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self.close()
            raise CookbotError(f"journal {self.path}: another cookbot run is writing it; "
                               f"wait for that run to end or choose another file") from None
        if not self.created and not _holds_a_journal(self.path, self._fd):
            self.close()
            raise CookbotError(f"journal {self.path}: this file holds something else (its first line is no journal "
                               f"event), which the run would append to; name a new file or an earlier journal")
        if not self.created and not _ends_a_line(self.path, self._fd):
            try:
                self.write("\n")  # an earlier run cut off mid-line: this run's lines start on a line of their own
            except OSError as err:
                self.close()
                raise CookbotError(f"journal {self.path}: cannot be written ({err.strerror})") from None

    def write(self, line: str) -> None:
        """Append one whole line, or raise `OSError` leaving the file as it was (no half line at its end)."""
        data, written = line.encode("utf-8"), 0
        try:
            while written < len(data):
                written += os.write(self._fd, data[written:])
        except OSError:
            if written:  # a disk that filled up mid-line: take the fragment back
                try:
                    os.ftruncate(self._fd, os.fstat(self._fd).st_size - written)
                except OSError:
                    pass
            raise
        self.check()

    def check(self) -> None:
        """Raise `OSError` if the file (or its folder) has been deleted: what is written now is lost with it."""
        if os.fstat(self._fd).st_nlink == 0:
            raise OSError(errno.ENOENT, "the file was deleted during the run")

    def close(self) -> None:
        """Close the file, which releases the lock; never raises."""
        if self._fd is not None:
            try:
                os.close(self._fd)
            except OSError:
                pass
            self._fd = None

    def discard(self) -> None:
        """Close the file, removing it if this open made it and nothing was written: a run that fails before it
        starts (a model that does not load) leaves no empty journal behind. Never raises."""
        if self._fd is not None and self.created:
            try:
                held, named = os.fstat(self._fd), os.stat(self.path)
                if held.st_size == 0 and (held.st_dev, held.st_ino) == (named.st_dev, named.st_ino):
                    os.unlink(self.path)  # still locked: no other cookbot run is writing it
            except OSError:
                pass
        self.close()


def _json_safe(value: object) -> object:
    """``value`` with every infinite or NaN float replaced by None, which JSON can hold."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {key: _json_safe(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(item) for item in value]
    return value


def _to_stderr(text: str) -> None:
    """Write to stderr if it is still there (a closed terminal is no reason to stop a safe stop)."""
    try:
        print(text, file=sys.stderr, flush=True)
    except OSError:
        pass


class Journal:
    """Writes events to a `JournalFile` (if any) and passes them to listeners.

    ``file`` may be a path, opened here, or a `JournalFile` opened earlier
    (the CLI opens it before loading anything, so a bad path fails fast).
    """

    def __init__(self, clock: Clock, file: JournalFile | str | Path | None = None,
                 listeners: list[Listener] | None = None):
        self.clock = clock
        self.listeners = list(listeners or [])
        self._file = file if isinstance(file, JournalFile) or file is None else JournalFile(file)
        self.path = self._file.path if self._file else None
        self.run_id = uuid.uuid4().hex[:12]
        self.events: list[dict] = []
        #: Why the file could not be written, once that has happened; None while all is well.
        self.failure: str | None = None
        self._emitting = threading.RLock()  # a backend may report (ground truth) from its own thread

    def emit(self, event: str, *, t: float | None = None, **fields: object) -> dict:
        """Record ``event`` at clock time ``t`` (default: now). Never raises for a failing file or listener."""
        with self._emitting:
            return self._emit(event, t, fields)

    def _emit(self, event: str, t: float | None, fields: dict) -> dict:
        record = {"t": round(self.clock.now() if t is None else t, 6),
                  "wall": datetime.now(timezone.utc).isoformat(timespec="milliseconds").replace("+00:00", "Z"),
                  "run": self.run_id, "event": event, **fields}
        self.events.append(record)
        if self._file or self.failure:
            self._write(json.dumps(_json_safe(record), allow_nan=False) + "\n")
        for listener in list(self.listeners):
            try:
                listener(record)
            except Exception:  # a broken view (a closed pipe, say) must not stop the run or its safe stop
                self.listeners.remove(listener)
        return record

    def writable(self) -> bool:
        """Whether the journal still reaches its file: checked between writes too, so that a folder
        deleted during a long quiet wait stops the run at once, not at the next event."""
        if self._file is not None:
            try:
                self._file.check()
            except OSError as err:
                self._fail(err)
        return self.failure is None

    def _write(self, line: str) -> None:
        if self._file is None:
            _to_stderr(line.rstrip("\n"))
            return
        try:
            self._file.write(line)
        except OSError as err:
            self._fail(err)
            _to_stderr(line.rstrip("\n"))

    def _fail(self, err: OSError) -> None:
        """Say once why the file failed, and send every later line to stderr."""
        self.failure = f"{self.path}: {err.strerror or err}"
        self.close()
        _to_stderr(f"cookbot: error: cannot write the journal ({self.failure}); stopping the run safely, "
                   f"the rest of its journal follows on stderr")

    def close(self) -> None:
        """Close the file (releasing its lock); never raises."""
        if self._file:
            self._file.close()
            self._file = None
