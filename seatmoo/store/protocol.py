"""One run template for every kind computed into a store: :func:`run_or_reuse`.

Every run a :class:`~seatmoo.store.result_store.ResultStore` computes (grid, NSGA-II,
robust grid, robust NSGA-II, the verification runs of :mod:`seatmoo.robust.verification`,
the stored Sobol analyses of :func:`seatmoo.sensitivity.analysis.sobol`, and any kind added
later) goes through :func:`run_or_reuse`, which owns the whole protocol, so that each
kind brings only its configuration and a function computing its result:

1. the run id and identity of the configuration (:mod:`seatmoo.store.identity`);
2. a complete run of that identity is **reused** without writing anything, announced;
3. otherwise the store must be writable, and the run's **lock** is taken
   (:func:`seatmoo.store.access.run_lock`): a second process computing the same run
   waits, then reuses the first one's run, so concurrent writers leave one run;
4. under the lock the folder is chosen again (:func:`~seatmoo.store.lifecycle.folder_for`):
   a run completed meanwhile is reused, a **partial** run of the same package versions is
   resumed in its own folder (same id), else a new folder is started with its
   ``config.json`` (:func:`~seatmoo.store.lifecycle.start_run`);
5. the kind's ``compute(run)`` computes the result, keeping its work in the run folder
   (chunks written by :meth:`Run.chunks`, a checkpoint at :attr:`Run.checkpoint`) and
   announcing how far a resumed run had got; a new run whose compute raises an error
   before it kept any work (a refusal of its inputs) leaves no folder
   (:func:`~seatmoo.store.lifecycle.discard_unstarted`), one that kept work stays partial;
6. the tables and, last, the checksummed manifest are written
   (:func:`~seatmoo.store.lifecycle.finish_run`); the work files go only after the
   manifest, so a process killed while saving leaves a partial run that the next call
   resumes under the same id (it only saves again);
7. the run is loaded back through the manifest's sizes and checksums and returned with
   its id in ``result.run_id``.

A new kind plugs in with a configuration (a dict with ``"kind"``, its result class
registered with :func:`seatmoo.results.register_result_kind`) and a compute function::

    def compute(run):
        parts = run.chunks(X, chunks_of)            # resumable, with progress
        return MyResult(pd.concat(parts), run.config)

    result = run_or_reuse(store, config, compute, extra={"chunking": ...})
"""

from __future__ import annotations

import pickle
from collections.abc import Callable
from pathlib import Path

from seatmoo.parallel import parallel_backend
from seatmoo.progress import announce
from seatmoo.store.access import check_writable, run_lock, writing
from seatmoo.store.chunks import read_chunks, write_missing_chunks
from seatmoo.store.files import atomic_write, json_bytes, read_json
from seatmoo.store.identity import canonical_json, identity, run_id
from seatmoo.store.lifecycle import (
    CHECKPOINT,
    CONFIG,
    discard_unstarted,
    finish_run,
    folder_for,
    reuse,
    start_run,
)

__all__ = ["Run", "run_or_reuse"]


class Run:
    """A run being computed into its folder: what :func:`run_or_reuse` hands ``compute``.

    Parameters
    ----------
    folder : pathlib.Path
        The run folder.
    state : {"new", "partial"}
        A new run, or an interrupted one being resumed.
    record : dict
        The run's ``config.json`` record.
    quiet : bool
        No announcements.
    progress : bool
        Show progress.

    Attributes
    ----------
    folder : pathlib.Path
        The run folder (holding ``config.json``); work files go here.
    state : {"new", "partial"}
        A new run, or an interrupted one being resumed.
    record : dict
        The run's ``config.json`` record (``config``, ``created``, ``versions``, and the
        ``extra`` entries of its first start, e.g. ``chunking``).
    quiet : bool
        No announcements.
    progress : bool
        Show progress (:func:`seatmoo.progress.progress`).
    """

    def __init__(self, folder: Path, state: str, record: dict, *, quiet: bool, progress: bool):
        self.folder = Path(folder)
        self.state = state
        self.record = record
        self.quiet = bool(quiet)
        self.progress = bool(progress)

    @property
    def id(self) -> str:
        """The run id (the folder's name)."""
        return self.folder.name

    @property
    def resumed(self) -> bool:
        """True when the run was started before and is being resumed."""
        return self.state == "partial"

    @property
    def config(self) -> dict:
        """The run's configuration, as recorded at its first start."""
        return self.record["config"]

    @property
    def checkpoint(self) -> Path:
        """Path of the run's checkpoint file (removed once the run is complete)."""
        return self.folder / CHECKPOINT

    def announce(self, message: str) -> None:
        """One line on stderr unless quiet (:func:`seatmoo.progress.announce`).

        Parameters
        ----------
        message : str
            The message, without the ``seatmoo:`` prefix.
        """
        announce(message, quiet=self.quiet)

    def chunks(self, X, chunks_of, *, valid=None):
        """Compute the missing chunks of the run, then return every chunk's table.

        The chunk size is the one recorded at the first start
        (``record["chunking"]["chunk_size"]``). Finished chunks are kept, the others
        computed and written as they finish, with progress over the chunks; a resumed
        run announces how many were done.

        Parameters
        ----------
        X : numpy.ndarray, shape (n, 4)
            Every design of the run, in order.
        chunks_of : callable
            ``chunks_of(skip, size)`` yields ``(k, table)`` for each chunk ``k`` not in
            ``skip``.
        valid : callable, optional
            As in :func:`seatmoo.store.chunks.write_missing_chunks`.

        Returns
        -------
        pandas.DataFrame
            The chunks' tables concatenated in order.
        """
        size = int(self.record["chunking"]["chunk_size"])
        write_missing_chunks(
            self.folder,
            X,
            size,
            chunks_of,
            resumed=self.resumed,
            show=self.progress,
            quiet=self.quiet,
            valid=valid,
        )
        return read_chunks(self.folder)

    def load_checkpoint(self):
        """The object of the last :meth:`save_checkpoint`, or None if there is none."""
        if not self.checkpoint.is_file():
            return None
        return pickle.loads(self.checkpoint.read_bytes())

    def save_checkpoint(self, data: bytes) -> None:
        """Write the checkpoint atomically (pickled bytes of the state).

        Parameters
        ----------
        data : bytes
            The pickled state.
        """
        atomic_write(self.checkpoint, data)


def run_or_reuse(
    store,
    config: dict,
    compute: Callable[[Run], object],
    *,
    sha: str | None = None,
    extra: dict | None = None,
    recompute: bool = False,
    wait: bool = True,
    progress: bool | None = True,
    backend: str | None = None,
    scheduler=None,
    stacklevel: int = 2,
):
    """Reuse the complete run of a configuration, or resume or compute and store it.

    See the module docstring for the protocol.

    Parameters
    ----------
    store : ResultStore
        The store (its ``path`` and ``quiet``).
    config : dict
        The run's configuration; ``config["kind"]`` names a registered result kind.
    compute : callable
        ``compute(run)`` with a :class:`Run`: returns the result (a
        :class:`seatmoo.results.RunResult` of the kind), or None to stop with the run
        left partial (resumed by the next call).
    sha : str, optional
        SHA-256 of a measured excitation record, part of the identity.
    extra : dict, optional
        Further entries of ``config.json`` written at the first start (a chunked
        run's ``chunking``: ``{"chunk_size", "n_designs"}``); a resumed run keeps its
        own.
    recompute : bool, default False
        Never reuse a complete run: compute a new one under the next id suffix.
    wait : bool, default True
        Wait for another process computing the same run (then reuse it), or raise
        :class:`~seatmoo.store.errors.RunLockedError`.
    progress : bool, default True
        Passed to the :class:`Run` (progress bars of the compute).
    backend, scheduler
        Parallel backend entered before anything is written
        (:func:`seatmoo.parallel.parallel_backend`).
    stacklevel : int, default 2
        Frames from this function to the user's call, for warnings.

    Returns
    -------
    seatmoo.results.RunResult or None
        The stored run loaded back (``result.run_id`` its id), or None if ``compute``
        stopped early.

    Raises
    ------
    ConfigMismatchError
        If the run folder of this configuration holds another configuration.
    StoreNotWritableError
        If the run must be computed and the store folder is not writable.
    RunLockedError
        With ``wait=False``, if another process is computing the same run.
    """
    base, expected = run_id(config, sha), identity(config, sha)
    folder, state = folder_for(store.path, base, expected, recompute, warn=False)
    if state == "complete":
        return reuse(store, folder)
    check_writable(store.path, folder if state == "partial" else None)
    with (
        parallel_backend(backend, scheduler),  # connect before anything is written
        run_lock(store.path, base, wait=wait, quiet=store.quiet),
    ):
        # the state again, under the lock: another process may have finished it
        folder, state = folder_for(
            store.path, base, expected, recompute, stacklevel=stacklevel + 2
        )
        if state == "complete":
            return reuse(store, folder, meanwhile=True)
        with writing(store.path):
            if state == "new":
                record = start_run(store.path, folder, config, sha, dict(extra or {}))
            else:
                record = read_json(folder / CONFIG, "run configuration")
            run = Run(folder, state, record, quiet=store.quiet, progress=progress)
            try:
                result = compute(run)
            except Exception:
                if state == "new":  # refused before it kept any work: no partial run
                    discard_unstarted(store.path, folder)
                raise
            if result is None:  # stopped early: the run stays partial
                store.last_run_id = folder.name
                return None
            if canonical_json(result.config) != canonical_json(record["config"]):
                if canonical_json(identity(result.config, sha)) != canonical_json(expected):
                    raise RuntimeError(  # a bug of the kind's compute, never stored
                        f"the {config.get('kind')} result's configuration is not the one "
                        f"of its run {folder.name}"
                    )
                record = {**record, "config": result.config}  # e.g. a newer version's
                atomic_write(folder / CONFIG, json_bytes(record))
            finish_run(folder, result)
    store.last_run_id = folder.name
    return store.load(folder.name)
