"""One run of a recipe, assembled in process: a loaded recipe, a backend and watchers -> a run you can
start, watch and cancel.

The CLI parses its options, builds the backend and calls this; tests do the
same without a subprocess, with stand-in watchers where a model is not the
point. A backend that knows the ground truth (`cookbot.hal.GroundTruth`)
has it journalled as ``sim_truth``.
"""

from __future__ import annotations

import threading
from pathlib import Path

from cookbot.errors import CookbotError
from cookbot.executive.behaviours import Watcher
from cookbot.executive.journal import Journal, JournalFile, Listener
from cookbot.executive.run import Ending, run
from cookbot.executive.state import Context
from cookbot.hal import Backend, GroundTruth, Operator, RunObserver
from cookbot.recipe.compiler import compile_recipe
from cookbot.recipe.loader import LoadedRecipe


def load_watchers(loaded: LoadedRecipe, encoder: str | None = None, cache: Path | None = None,
                  threads: int | None = None) -> dict[str, Watcher]:
    """A watcher for each recognizer the recipe names, on the encoder they were calibrated with
    (``encoder`` overrides the recipe's ``encoder:``; ``threads``: torch's, see `load_encoder`). Loads the
    model: heavy."""
    from cookbot.perception.encoders import load_encoder
    from cookbot.perception.encoding import EmbeddingCache, default_cache_path
    from cookbot.perception.watcher import Watcher as ModelWatcher

    if not loaded.recognizers:
        return {}
    spec = encoder or loaded.recipe.encoder
    if spec is None:
        raise CookbotError(f"{loaded.path}: name the encoder its recognizers need, with 'encoder:' in the "
                           f"recipe or --encoder SPEC")
    model = load_encoder(spec, base=None if encoder else loaded.path.parent, threads=threads)
    embeddings = EmbeddingCache(cache or default_cache_path())
    try:
        return {name: ModelWatcher(recognizer, model, embeddings) for name, recognizer in loaded.recognizers.items()}
    finally:
        embeddings.close()


class RecipeRun:
    """A recipe compiled for one backend, with its journal.

    Args:
        loaded: the checked recipe (`cookbot.recipe.loader.load_recipe`).
        backend: where it runs; entered and left by `start`.
        watchers: recognizer name -> watcher, for its ``wait_until`` steps.
        log: the journal file, opened (and so checked) beforehand; None for no file.
        camera_timeout: seconds without a frame that make the camera a fault.
        operator: whom its ``confirm`` steps ask; None: no one (a confirm step fails).
    """

    def __init__(self, loaded: LoadedRecipe, backend: Backend, watchers: dict[str, Watcher] | None = None,
                 log: JournalFile | None = None, camera_timeout: float = 5.0, operator: Operator | None = None):
        self.loaded, self.backend = loaded, backend
        self.root = compile_recipe(loaded, watchers)
        self.journal = Journal(backend.clock, log)
        self.ctx = Context(backend, self.journal, camera_timeout=camera_timeout, operator=operator)
        self._stop = threading.Event()
        if isinstance(backend, RunObserver):
            self.watch(backend.observe)

    def watch(self, listener: Listener) -> None:
        """Pass every journal event to ``listener`` as it happens (a view, a test)."""
        self.journal.listeners.append(listener)

    def cancel(self) -> None:
        """Stop the run at its next tick, as a signal would (from any thread): every running state is
        cancelled and the safe stop runs."""
        self._stop.set()

    def start(self) -> Ending:
        """Run to the end, in this thread (the main thread also catches the stop signals); the journal is
        closed afterwards."""
        backend, journal = self.backend, self.journal
        record_state = None
        if isinstance(backend, GroundTruth):
            backend.report_truth_to(lambda truth: journal.emit("sim_truth", **truth))

            def record_state() -> None:
                truth = backend.truth()
                if truth:  # a robot's backend with no simulator behind it knows none
                    journal.emit("sim_truth", **truth)
        try:
            with backend:
                return run(self.root, self.ctx, str(self.loaded.path), record_state, self._stop.is_set,
                           self.loaded.params)
        finally:
            journal.close()
