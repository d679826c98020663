"""The :class:`ResultStore`: a folder of runs, reused, resumed and checked on reading.

See :mod:`seatmoo.store` for the layout of a store and its guarantees. The class is the
store's public face; its work is done by the modules of the package:
:mod:`seatmoo.store.listing` (the table of runs), :mod:`seatmoo.store.lifecycle` (run
folders chosen, started, finished, loaded, reused), :mod:`seatmoo.store.protocol` (the one
run template of every kind) and :mod:`seatmoo.store.compute` (the grid and NSGA-II runs;
the robust kinds are computed by :mod:`seatmoo.robust.runs` and
:mod:`seatmoo.robust.verification`).
"""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

from seatmoo.design import DesignSpace
from seatmoo.excitation.records import Excitation
from seatmoo.metrics import DEFAULT_AGGREGATES
from seatmoo.parameters import SeatParameters
from seatmoo.store.access import STORE_ENV
from seatmoo.store.compute import compute_grid, compute_nsga2
from seatmoo.store.files import read_json
from seatmoo.store.lifecycle import CONFIG, WORK, load_run, resolve, save_result
from seatmoo.store.listing import list_runs

__all__ = ["ResultStore", "DEFAULT_STORE", "STORE_ENV", "WORK"]

#: Folder of the store when none is given and ``SEATMOO_STORE`` is unset.
DEFAULT_STORE = "seatmoo-store"


class ResultStore:
    """A folder of stored runs: grids, NSGA-II, robust grids, robust NSGA-II, verifications.

    Parameters
    ----------
    path : str or pathlib.Path, optional
        Folder of the store, created when first written. Default: the environment
        variable ``SEATMOO_STORE`` if set, else ``./seatmoo-store``.
    quiet : bool, default False
        No announcements. By default the store says on stderr, one line each
        (:func:`seatmoo.progress.announce`), when it reuses a stored run, resumes an
        interrupted one or waits for another process computing the same run; this does
        not depend on the ``progress`` bars.

    Raises
    ------
    ValueError
        If ``path`` exists and is not a folder.
    TypeError
        If ``path`` is not a path.

    Attributes
    ----------
    path : pathlib.Path
        The store folder.
    quiet : bool
        No announcements on stderr.
    last_run_id : str or None
        Deprecated, kept for compatibility: the id of the run the last run method or
        :meth:`save` of this object made or reused; None until then. Read the id from
        the result instead, ``result.run_id`` (set by every run method and by
        :meth:`load`), which does not depend on which call ran last.

    Notes
    -----
    Two processes (or threads) computing the same run are coordinated by a lock file
    per run identity, ``.locks/<id>.lock`` in the store folder (:func:`fcntl.flock`; it
    names the holder's pid and host). The second waits for the first, with a message,
    and then reuses its run (or, with ``wait=False``, raises :class:`RunLockedError`). The
    operating system releases the lock of a process that ends in any way, even
    ``kill -9``, so a lock is never stale. Locking needs :mod:`fcntl` (Linux, macOS and
    other POSIX systems); on a network file system it holds as far as the system's
    ``flock`` does across machines (Linux NFS clients map it to NFS byte-range locks).
    Reading and reusing complete runs takes no lock and writes nothing, so a read-only
    store serves its runs.

    Examples
    --------
    >>> store = ResultStore("seatmoo-store")                        # doctest: +SKIP
    >>> grid = store.grid(levels=15, n_jobs=-1)                     # computed, or reused
    >>> store.runs()[["id", "kind", "status", "n_designs"]]
    >>> same = store.load(store.runs()["id"].iloc[0])
    """

    def __init__(self, path=None, *, quiet: bool = False):
        if path is None:
            path = os.environ.get(STORE_ENV) or DEFAULT_STORE
        if not isinstance(path, (str, os.PathLike)):
            raise TypeError(f"path must be a folder's path (str or pathlib.Path), got {path!r}")
        self.path = Path(path)
        if self.path.exists() and not self.path.is_dir():
            raise ValueError(
                f"path {str(self.path)!r} is a file, not a folder: a store is a folder of "
                "runs; pass the folder of a store (or a new folder's name, created when "
                "first written)"
            )
        self.quiet = bool(quiet)
        self.last_run_id: str | None = None

    def __repr__(self):
        return f"ResultStore({str(self.path)!r})"

    # ---- listing and loading

    def runs(self) -> pd.DataFrame:
        """Table of the stored runs, oldest first.

        Returns
        -------
        pandas.DataFrame
            Columns ``id``, ``kind``, ``created`` (UTC, ISO 8601), ``status``
            (``"complete"``, ``"partial"``, ``"corrupt"`` or ``"unreadable"``: no read
            permission), ``n_designs`` (evaluated designs so far), ``levels``,
            ``pop_size``, ``n_gen``, ``seed`` (of NSGA-II), ``weighting``, ``excitation``
            (the record's name), ``duration`` [s], ``fs`` [Hz], ``rms`` [m/s^2] and
            ``excitation_seed`` of the record; then one column per other identity key
            whose value differs between the listed runs that have it (dotted path, e.g.
            ``params.m`` or ``max_stroke``; a key absent from a kind counts as its value
            in :data:`~seatmoo.store.identity.ABSENT_MEANS`, and a key left out of the
            identity at its neutral default, :data:`~seatmoo.store.identity.NEUTRAL_DEFAULTS`,
            as that default), so that every difference between two runs shows: e.g.
            ``objectives`` (the list of names) when a run has more than SEAT and RS, or
            ``body`` (``"rigid"`` or the body model's fields) when a run has a body model.
            A robust run lists the base record of its scenario set as ``excitation``,
            ``duration``, ``fs`` and ``rms`` (``excitation_seed`` is empty when the set
            draws several seeds). Robust runs that an earlier version left in progress in
            the store's :data:`WORK` folder are listed as ``"partial"``, ``created`` being
            when their work folder's configuration was written and ``n_designs`` the
            designs of the finished grid chunks (unknown, ``<NA>``, for NSGA-II); the next
            call of the run's method takes them over.
        """
        return list_runs(self.path)

    def load(self, run_id: str):
        """Load a complete run as the result object of a fresh run.

        Parameters
        ----------
        run_id : str
            Run id, as listed by :meth:`runs`.

        Returns
        -------
        seatmoo.results.RunResult
            An instance of the class registered for the run's kind
            (:func:`seatmoo.results.result_kind`), e.g. a ``GridResult``.

        Raises
        ------
        RunNotFoundError
            If no such run is stored (the message lists the known ones).
        CorruptRunError
            If the run is partial, or a file is missing, unreadable or does not match the
            manifest; the message names the file.
        StoreError
            If the run's kind is unknown to this version; the message says how to compute
            it again.
        """
        return load_run(self.path, run_id)

    def run_record(self, run_id: str) -> dict:
        """The record of a stored run, as in its ``config.json``.

        Parameters
        ----------
        run_id : str
            Run id, as listed by :meth:`runs`.

        Returns
        -------
        dict
            ``config`` (the run's configuration), ``created``, ``versions``,
            ``excitation_sha256`` (fingerprint of the record) and, for grids,
            ``chunking``.

        Raises
        ------
        RunNotFoundError
            If no such run is stored.
        CorruptRunError, UnreadableFileError
            If ``config.json`` is damaged or cannot be read.
        """
        folder = resolve(self.path, run_id)
        return read_json(folder / CONFIG, "run configuration")

    # ---- writing

    def save(self, result, *, excitation: Excitation | None = None) -> str:
        """Store a result computed elsewhere as a new complete run; return its id.

        An existing run of the same identity is kept: the new one gets the next suffix.

        Parameters
        ----------
        result : seatmoo.results.RunResult
            A result of a registered kind (:data:`seatmoo.results.RESULT_KINDS`).
        excitation : Excitation, optional
            The record used, to fingerprint a measured record.

        Raises
        ------
        StoreNotWritableError
            If the store folder is not writable.
        """
        return save_result(self, result, excitation)

    # ---- grids

    def grid(
        self,
        levels: int = 15,
        excitation: Excitation | None = None,
        params: SeatParameters | None = None,
        *,
        space: DesignSpace | None = None,
        weighting: str = "Wk",
        n_jobs: int | None = None,
        chunk_size: int | None = None,
        progress: bool | None = True,
        recompute: bool = False,
        backend: str | None = None,
        scheduler=None,
        body="rigid",
        wait: bool = True,
        objectives=("seat", "rs"),
        levelling=None,
    ):
        """Full-factorial grid, reused from the store, resumed, or computed and stored.

        Parameters
        ----------
        levels, excitation, params, space, weighting, n_jobs, objectives
            As in :func:`seatmoo.grid.full_factorial` (paper preset by default); the
            objectives are part of the run's identity (the default pair is neutral).
        chunk_size : int, optional
            Designs per stored chunk (default :data:`seatmoo.grid.DEFAULT_CHUNK`). Fixed
            at the first start of a run; a resumed run keeps its recorded chunk size.
        progress : bool, default True
            Progress over the chunks (:func:`seatmoo.progress.progress`): a tqdm bar
            with an ETA on a terminal, a plain line every 5 % when stderr is not one.
        recompute : bool, default False
            Do not reuse a complete run; compute a new one under the next id suffix.
        backend : {None, "dask"}, optional
            ``"dask"``: evaluate on a Dask cluster (see the module docstring).
        scheduler : str or distributed.Client, optional
            Dask scheduler address (implies ``backend="dask"``).
        body : {"rigid", "child"} or BodyModel, default "rigid"
            The load on the suspension (:mod:`seatmoo.body`); part of the run's identity
            unless rigid.
        wait : bool, default True
            When another process is computing the same run: wait for it and reuse its
            run (True), or raise :class:`RunLockedError` (False).
        levelling : Levelling or str, optional
            Gravity and levelling (:mod:`seatmoo.levelling`), part of the identity;
            ``"ideal"`` (the paper's model, a neutral default) if omitted.

        Returns
        -------
        GridResult
            Equal to :func:`seatmoo.grid.full_factorial` with the same arguments.

        Raises
        ------
        ConfigMismatchError
            If the run folder of this configuration holds another configuration.
        SchedulerError
            If the Dask scheduler cannot be reached; nothing is written then.
        StoreNotWritableError
            If the run must be computed and the store folder is not writable (a complete
            run is reused without writing anything).
        RunLockedError
            With ``wait=False``, if another process is computing the same run.
        """
        return compute_grid(
            self,
            levels=levels,
            excitation=excitation,
            params=params,
            space=space,
            weighting=weighting,
            n_jobs=n_jobs,
            chunk_size=chunk_size,
            progress=progress,
            recompute=recompute,
            backend=backend,
            scheduler=scheduler,
            body=body,
            wait=wait,
            objectives=objectives,
            levelling=levelling,
        )

    # ---- NSGA-II

    def nsga2(
        self,
        *,
        seed: int = 1,
        pop_size: int = 40,
        n_gen: int = 25,
        excitation: Excitation | None = None,
        params: SeatParameters | None = None,
        space: DesignSpace | None = None,
        weighting: str = "Wk",
        max_stroke: float | None = None,
        warmup: float = 0.0,
        failures: str = "constraint",
        n_jobs: int | None = None,
        progress: bool | None = True,
        verbose: bool = False,
        recompute: bool = False,
        backend: str | None = None,
        scheduler=None,
        wait: bool = True,
        levelling=None,
        body="rigid",
        objectives=("seat", "rs"),
    ):
        """NSGA-II run, reused from the store or computed and stored.

        Parameters
        ----------
        seed, pop_size, n_gen, verbose
            As in :func:`seatmoo.nsga.run_nsga2`.
        excitation, params, space, weighting, max_stroke, warmup, failures, n_jobs, body
            Passed to :class:`seatmoo.problem.SeatSuspensionProblem` (paper preset by
            default); all but ``n_jobs`` are part of the run's identity.
        objectives : sequence of str, default ("seat", "rs")
            Objectives minimised and recorded (:data:`seatmoo.metrics.OBJECTIVES`; an
            unknown name is refused with the known ones listed); part of the run's
            identity (the default pair is neutral), so a stored run is reused only for
            the same objectives in the same order.
        progress : bool, default True
            Progress over the generations (:func:`seatmoo.progress.progress`).
        recompute, backend, scheduler, wait, levelling
            As in :meth:`grid`.

        Returns
        -------
        NSGA2Result

        Raises
        ------
        StoreNotWritableError
            If the run must be computed and the store folder is not writable.
        RunLockedError
            With ``wait=False``, if another process is computing the same run.
        """
        return compute_nsga2(
            self,
            seed=seed,
            pop_size=pop_size,
            n_gen=n_gen,
            excitation=excitation,
            params=params,
            space=space,
            weighting=weighting,
            max_stroke=max_stroke,
            warmup=warmup,
            failures=failures,
            n_jobs=n_jobs,
            progress=progress,
            verbose=verbose,
            recompute=recompute,
            backend=backend,
            scheduler=scheduler,
            wait=wait,
            levelling=levelling,
            body=body,
            objectives=objectives,
        )

    # ---- robust runs

    def robust_grid(
        self,
        levels: int = 15,
        scenarios=None,
        *,
        levelling=None,
        seat_aggregate=DEFAULT_AGGREGATES["seat"],
        rs_aggregate=DEFAULT_AGGREGATES["rs"],
        chunk_size: int | None = None,
        n_jobs: int | None = None,
        progress: bool | None = True,
        space: DesignSpace | None = None,
        weighting: str = "Wk",
        backend: str | None = None,
        scheduler=None,
        body="rigid",
        recompute: bool = False,
        wait: bool = True,
    ):
        """Robust full-factorial grid over a scenario set, reused, resumed, or computed.

        The same run protocol as :meth:`grid`: a complete run of the same identity is
        reused (announced), the run is locked while computed (a second process waits and
        reuses it), written chunk by chunk into its own folder and resumed after an
        interruption at any moment, even ``kill -9`` during the save, under the same id.

        Parameters
        ----------
        levels, scenarios, levelling, seat_aggregate, rs_aggregate, n_jobs, space
            As in :func:`seatmoo.robust.runs.robust_grid`.
        weighting, backend, scheduler, body
            As in :func:`seatmoo.robust.runs.robust_grid`.
        chunk_size : int, optional
            Designs per chunk (default :data:`seatmoo.robust.runs.DEFAULT_CHUNK`), each
            simulated in every scenario; fixed at the first start of a run.
        progress : bool, default True
            Progress over the chunks (:func:`seatmoo.progress.progress`).
        recompute, wait
            As in :meth:`grid`.

        Returns
        -------
        RobustGridResult
            The stored run, its id in ``result.run_id``.

        Raises
        ------
        StoreNotWritableError, RunLockedError, ConfigMismatchError, SchedulerError
            As in :meth:`grid`.
        """
        from seatmoo.robust.runs import store_robust_grid

        return store_robust_grid(
            self,
            levels,
            scenarios,
            levelling=levelling,
            seat_aggregate=seat_aggregate,
            rs_aggregate=rs_aggregate,
            chunk_size=chunk_size,
            n_jobs=n_jobs,
            progress=progress,
            space=space,
            weighting=weighting,
            backend=backend,
            scheduler=scheduler,
            body=body,
            recompute=recompute,
            wait=wait,
        )

    def robust_nsga2(
        self,
        problem,
        *,
        pop_size: int = 40,
        n_gen: int = 25,
        seed: int = 1,
        progress: bool | None = True,
        stop_after: int | None = None,
        recompute: bool = False,
        wait: bool = True,
    ):
        """NSGA-II on a robust problem, reused, resumed from its checkpoint, or computed.

        The same run protocol as :meth:`grid`; the run is checkpointed after every
        generation in its own folder and resumed from the last one with the same numbers.

        Parameters
        ----------
        problem : RobustSeatProblem
            The problem (:class:`seatmoo.robust.problem.RobustSeatProblem`).
        pop_size, n_gen, seed, stop_after
            As in :func:`seatmoo.robust.runs.robust_nsga2`.
        progress : bool, default True
            Progress over the generations (:func:`seatmoo.progress.progress`).
        recompute, wait
            As in :meth:`grid`.

        Returns
        -------
        RobustNSGA2Result or None
            The stored run, its id in ``result.run_id``; None if stopped by
            ``stop_after`` (the run stays partial and the next call resumes it).

        Raises
        ------
        TypeError
            If ``problem`` is not a ``RobustSeatProblem``.
        StoreNotWritableError, RunLockedError, ConfigMismatchError
            As in :meth:`grid`.
        """
        from seatmoo.robust.runs import store_robust_nsga2

        return store_robust_nsga2(
            self,
            problem,
            pop_size=pop_size,
            n_gen=n_gen,
            seed=seed,
            progress=progress,
            stop_after=stop_after,
            recompute=recompute,
            wait=wait,
        )

    def robust_verify(
        self,
        designs,
        scenarios,
        *,
        n_jobs: int | None = None,
        progress: bool | None = True,
        levelling="ideal",
        body="rigid",
        weighting: str = "Wk",
        space: DesignSpace | None = None,
        chunk_size: int | None = None,
        recompute: bool = False,
        wait: bool = True,
    ):
        """Designs simulated in every scenario of a set, reused, resumed, or computed.

        The verification run of :func:`seatmoo.robust.verification.verify` (kind
        ``"robust_verify"``), on the same run protocol as :meth:`grid`: the design x
        scenario rows are written in chunks of whole designs and resumed after an
        interruption under the same id. Its statistics are
        :meth:`RobustVerifyResult.summary
        <seatmoo.robust.verification.RobustVerifyResult.summary>` of the result.

        Parameters
        ----------
        designs, scenarios, n_jobs, levelling, body, weighting, space
            As in :func:`seatmoo.robust.verification.verify`.
        progress : bool, default True
            Progress over the chunks (:func:`seatmoo.progress.progress`).
        chunk_size : int, optional
            Simulations per chunk (:func:`seatmoo.robust.verification.verify_run`);
            fixed at the first start of a run.
        recompute, wait
            As in :meth:`grid`.

        Returns
        -------
        RobustVerifyResult
            The stored run, its id in ``result.run_id``.

        Raises
        ------
        StoreNotWritableError, RunLockedError, ConfigMismatchError
            As in :meth:`grid`.
        """
        from seatmoo.robust.verification import verify_run

        return verify_run(
            designs,
            scenarios,
            n_jobs=n_jobs,
            progress=progress,
            levelling=levelling,
            body=body,
            weighting=weighting,
            space=space,
            store=self,
            chunk_size=chunk_size,
            wait=wait,
            recompute=recompute,
        )
