"""The :class:`ResultStore`: a folder of runs, reused, resumed and checked on reading.

See :mod:`seatmoo.store` for the layout of a store and its guarantees.
"""

from __future__ import annotations

import contextlib
import copy
import datetime
import os
import shutil
import warnings
from pathlib import Path

import pandas as pd

from seatmoo._helpers import versions
from seatmoo.design import VARIABLES, DesignSpace
from seatmoo.excitation import Excitation
from seatmoo.parallel import parallel_backend
from seatmoo.parameters import SeatParameters
from seatmoo.progress import announce
from seatmoo.results import result_kind
from seatmoo.store.access import check_writable, run_lock, writing
from seatmoo.store.chunks import CHUNKS, chunk_count, read_chunks, write_missing_chunks
from seatmoo.store.errors import (
    ConfigMismatchError,
    CorruptRunError,
    RunNotFoundError,
    StoreError,
    UnreadableFileError,
)
from seatmoo.store.files import (
    DIR_MODE,
    atomic_write,
    fsync_dir,
    json_bytes,
    make_temp_dir,
    parquet_bytes,
    read_json,
    read_parquet,
    sha256_file,
    utc_now,
)
from seatmoo.store.identity import (
    ABSENT_MEANS,
    NEUTRAL_DEFAULTS,
    canonical_json,
    flatten_config,
    identity,
    parse_run_id,
    run_id,
)

__all__ = ["ResultStore", "DEFAULT_STORE", "STORE_ENV", "WORK"]

#: Folder of the store when none is given and ``SEATMOO_STORE`` is unset.
DEFAULT_STORE = "seatmoo-store"
#: Environment variable naming the default store folder.
STORE_ENV = "SEATMOO_STORE"
#: Sub-folder of the store holding the work in progress of runs that resume in a folder
#: of their own and are saved as a run of the store once complete (the robust runs of
#: :mod:`seatmoo.robust_runs`): ``<store>/.work/<run id>/``, its ``config.json`` the bare
#: configuration.
WORK = ".work"

_CONFIG = "config.json"
_MANIFEST = "manifest.json"
_TABLE_SUFFIX = ".parquet"
#: identity leaves that runs() shows in columns of their own
_SHOWN = {
    "kind",
    "levels",
    "pop_size",
    "n_gen",
    "seed",
    "weighting",
    "excitation.name",
    "excitation.duration",
    "excitation.fs",
    "excitation.rms",
    "excitation.seed",
}


class ResultStore:
    """A folder of stored runs (grids and NSGA-II runs).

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

    Attributes
    ----------
    path : pathlib.Path
        The store folder.
    quiet : bool
        No announcements on stderr.
    last_run_id : str or None
        Id of the run the last :meth:`grid`, :meth:`nsga2` or :meth:`save` of this object
        returned; None until then (also when the folder already holds runs: list them
        with :meth:`runs`).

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
        self.path = Path(path)
        self.quiet = bool(quiet)
        self.last_run_id: str | None = None

    def __repr__(self):
        return f"ResultStore({str(self.path)!r})"

    # ---- listing and loading

    def _run_dirs(self) -> list[Path]:
        if not self.path.is_dir():
            return []
        return sorted(p for p in self.path.iterdir() if p.is_dir() and parse_run_id(p.name))

    def _is_complete(self, folder: Path) -> bool:
        return (folder / _MANIFEST).is_file()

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
            Runs in progress in the store's :data:`WORK` folder (the resumable robust
            runs) are listed as ``"partial"``, ``created`` being when their work folder's
            configuration was written and ``n_designs`` the designs of the finished grid
            chunks (unknown, ``<NA>``, for NSGA-II, whose progress is its checkpoint).
        """
        rows = []
        leaves = []
        folders = [(p, False) for p in self._run_dirs()] + [(p, True) for p in self._work_dirs()]
        for folder, in_work in folders:
            row = {"id": folder.name, "kind": folder.name.split("-")[0]}
            try:
                record = read_json(folder / _CONFIG, "run configuration")
                # a work folder holds the bare configuration, a run its record
                config = record if in_work else record["config"]
            except UnreadableFileError:
                rows.append({**row, "status": "unreadable"})
                continue
            except (CorruptRunError, KeyError):
                rows.append({**row, "status": "corrupt"})
                continue
            row["status"] = "partial"
            if in_work:
                mtime = (folder / _CONFIG).stat().st_mtime
                row["created"] = datetime.datetime.fromtimestamp(
                    mtime, datetime.timezone.utc
                ).isoformat(timespec="seconds")
                row["n_designs"] = _work_designs(folder, config)
            else:
                row["created"] = record.get("created")
                row["n_designs"] = chunk_count(folder, record.get("chunking"))
            if not in_work and self._is_complete(folder):
                try:
                    manifest = read_json(folder / _MANIFEST, "run manifest")
                    row["status"] = "complete"
                    row["n_designs"] = manifest.get("n_designs")
                except UnreadableFileError:
                    row["status"] = "unreadable"
                except CorruptRunError:
                    row["status"] = "corrupt"
            _describe(row, config)
            sha = None if in_work else record.get("excitation_sha256")
            leaves.append((len(rows), _listed_leaves(config, sha)))
            rows.append(row)
        # a key distinguishes runs when the runs that have it hold different values (a
        # key of one kind only, with one value, says no more than the kind)
        other = sorted({key for _, leaf in leaves for key in leaf} - _SHOWN)
        varying = [
            key
            for key in other
            if len({canonical_json(leaf[key]) for _, leaf in leaves if key in leaf}) > 1
        ]
        for i, leaf in leaves:
            for key in varying:
                rows[i][key] = leaf.get(key)
        columns = [
            "id",
            "kind",
            "created",
            "status",
            "n_designs",
            "levels",
            "pop_size",
            "n_gen",
            "seed",
            "weighting",
            "excitation",
            "duration",
            "fs",
            "rms",
            "excitation_seed",
            *varying,
        ]
        table = pd.DataFrame(rows, columns=columns)
        # counts stay integers where a kind has no value (a grid has no seed)
        counts = ["n_designs", "levels", "pop_size", "n_gen", "seed", "excitation_seed"]
        table[counts] = table[counts].astype("Int64")
        return table.sort_values(["created", "id"], kind="mergesort", na_position="last")

    def _work_dirs(self) -> list[Path]:
        """Work folders of runs in progress (:data:`WORK`) that hold a configuration."""
        work = self.path / WORK
        if not work.is_dir():
            return []
        return sorted(
            p
            for p in work.iterdir()
            if p.is_dir() and parse_run_id(p.name) and (p / _CONFIG).exists()
        )

    def _resolve(self, run_id: str) -> Path:
        folder = self.path / run_id
        if parse_run_id(run_id) and folder.is_dir():
            return folder
        known = [p.name for p in self._run_dirs()]
        raise RunNotFoundError(
            f"no run {run_id!r} in the store {self.path}; "
            + (f"known runs: {', '.join(known)}" if known else "the store holds no runs")
            + " (list them with `seatmoo runs`)"
        )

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
        work = self.path / WORK / run_id
        if parse_run_id(run_id) and not (self.path / run_id).is_dir() and work.is_dir():
            raise CorruptRunError(
                f"run {run_id} in {work} is not complete; it was interrupted: run the same "
                "command again to resume it"
            )
        folder = self._resolve(run_id)
        if not self._is_complete(folder):
            raise CorruptRunError(
                f"run {run_id} in {folder} is not complete (no {_MANIFEST}); it was "
                "interrupted: run the same command again to resume it"
            )
        manifest = read_json(folder / _MANIFEST, "run manifest")
        files = manifest.get("files")
        if not isinstance(files, dict) or _CONFIG not in files:
            raise CorruptRunError(f"{folder / _MANIFEST} does not list the run's files")
        for name, meta in files.items():
            path = folder / name
            if not path.is_file():
                raise CorruptRunError(
                    f"{path} is missing but listed in the manifest; restore it, or delete "
                    f"the folder {folder} and compute the run again"
                )
            if sha256_file(path) != meta.get("sha256"):
                raise CorruptRunError(
                    f"{path} does not match its checksum in the manifest (damaged or edited); "
                    f"restore it, or delete the folder {folder} and compute the run again"
                )
        record = read_json(folder / _CONFIG, "run configuration")
        config = record.get("config")
        if not isinstance(config, dict):
            raise CorruptRunError(f"{folder / _CONFIG} holds no run configuration")
        try:
            cls = result_kind(config.get("kind"))
        except ValueError as error:
            raise StoreError(
                f"run {run_id} in {folder} cannot be loaded: {error}. Compute it again with "
                f"this version (move the folder {folder} away and repeat the run)"
            ) from None
        names = {f"{name}{_TABLE_SUFFIX}": name for name in cls.table_names}
        missing = sorted(set(names) - set(files))
        if missing:
            raise CorruptRunError(
                f"run {run_id} in {folder} lacks the tables {missing} of a {cls.kind} run; "
                f"delete the folder {folder} and compute the run again"
            )
        tables = {name: read_parquet(folder / file) for file, name in names.items()}
        return cls.from_tables(tables, config)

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
        folder = self._resolve(run_id)
        return read_json(folder / _CONFIG, "run configuration")

    # ---- writing

    def _folder_for(self, base_id: str, expected: dict, recompute: bool, warn: bool = True):
        """Pick the run folder for a configuration.

        Returns ``(folder, state)``: state is ``"complete"`` (reuse), ``"partial"``
        (resume) or ``"new"``.
        """
        candidates = []
        if self.path.is_dir():
            for p in self.path.iterdir():
                parsed = parse_run_id(p.name)
                if p.is_dir() and parsed and parsed[1] == base_id:
                    candidates.append((parsed[2], p))
        candidates.sort()
        current = versions()
        for _, folder in reversed(candidates):
            record = read_json(folder / _CONFIG, "run configuration")
            stored = identity(record.get("config", {}), record.get("excitation_sha256"))
            if canonical_json(stored) != canonical_json(expected):
                raise ConfigMismatchError(
                    f"{folder / _CONFIG} holds a configuration that differs from the one "
                    f"its run id {folder.name} stands for ({_diff(stored, expected)}); it "
                    "was edited or written by another program. Nothing was changed: move "
                    "or delete that folder to compute this run."
                )
            if self._is_complete(folder):
                if not recompute:
                    return folder, "complete"
                continue
            if record.get("versions") != current:
                if warn:
                    warnings.warn(
                        f"the interrupted run {folder.name} was started with other package "
                        f"versions ({_diff(record.get('versions'), current)}); it is kept as "
                        "is and a new run is started",
                        stacklevel=3,
                    )
                continue
            return folder, "partial"
        suffix = candidates[-1][0] + 1 if candidates else 1
        name = base_id if suffix == 1 else f"{base_id}-{suffix}"
        return self.path / name, "new"

    def _reuse(self, folder: Path, meanwhile: bool = False):
        """Load a complete run, announcing its reuse."""
        self.last_run_id = folder.name
        result = self.load(folder.name)
        created = None
        with contextlib.suppress(StoreError, AttributeError):
            created = read_json(folder / _CONFIG, "run configuration").get("created")
        how = "computed meanwhile by another process" if meanwhile else "computed"
        announce(
            f"reusing {folder.name} {how} {created or '(date unknown)'} "
            f"(stored in {folder}; recompute=True / --recompute to compute it again)",
            quiet=self.quiet,
        )
        return result

    def _start(self, folder: Path, config: dict, sha: str | None, extra: dict) -> dict:
        """Create a run folder holding its config.json, atomically (all or nothing)."""
        self.path.mkdir(DIR_MODE, parents=True, exist_ok=True)
        record = {
            "run_id": folder.name,
            "created": utc_now(),
            "config": config,
            "excitation_sha256": sha,
            "versions": versions(),
            **extra,
        }
        staging = make_temp_dir(self.path, folder.name)
        try:
            atomic_write(staging / _CONFIG, json_bytes(record))
            os.rename(staging, folder)  # fails if the folder appeared meanwhile
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise
        fsync_dir(self.path)
        return record

    def _finish(self, folder: Path, result) -> None:
        """Write a result's tables and, last, the manifest that makes the run complete."""
        tables = {f"{name}{_TABLE_SUFFIX}": t for name, t in result.to_tables().items()}
        for name, table in tables.items():
            atomic_write(folder / name, parquet_bytes(table))
        files = {}
        for name in (_CONFIG, *tables):
            path = folder / name
            files[name] = {"sha256": sha256_file(path), "bytes": path.stat().st_size}
        manifest = {
            "run_id": folder.name,
            "status": "complete",
            "completed": utc_now(),
            "n_designs": int(result.n_designs),
            "files": files,
        }
        atomic_write(folder / _MANIFEST, json_bytes(manifest))
        shutil.rmtree(folder / CHUNKS, ignore_errors=True)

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
        config = result.config
        sha = None if excitation is None else excitation.fingerprint()
        base = run_id(config, sha)
        check_writable(self.path)
        with run_lock(self.path, base, quiet=self.quiet):
            folder, _ = self._folder_for(base, identity(config, sha), recompute=True)
            if folder.exists():  # a partial run of this identity: leave it, take a new suffix
                n = 2
                while (self.path / f"{base}-{n}").exists():
                    n += 1
                folder = self.path / f"{base}-{n}"
            with writing(self.path):
                self._start(folder, config, sha, {})
                self._finish(folder, result)
        self.last_run_id = folder.name
        return folder.name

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
        from seatmoo.grid import DEFAULT_CHUNK, GridResult, grid_chunks, grid_config
        from seatmoo.presets import paper_excitation, paper_parameters

        excitation = paper_excitation() if excitation is None else excitation
        params = paper_parameters() if params is None else params
        space = DesignSpace.paper() if space is None else space
        X = space.grid(levels)  # validates levels
        config = grid_config(
            levels, excitation, params, space, weighting, levelling, objectives=objectives
        )
        names = config["objectives"]
        from seatmoo.body import body_config
        from seatmoo.metrics import check_objectives

        check_objectives(config["objectives"], body=body)  # the body's objectives need one
        if body_config(body) is not None:  # the rigid mass is the neutral default
            config["body"] = body_config(body)
        size = DEFAULT_CHUNK if chunk_size is None else int(chunk_size)
        if size < 1:
            raise ValueError(f"chunk_size must be >= 1, got {chunk_size!r}")
        sha = excitation.fingerprint()
        expected = identity(config, sha)
        base = run_id(config, sha)
        folder, state = self._folder_for(base, expected, recompute, warn=False)
        if state == "complete":
            return self._reuse(folder)
        check_writable(self.path, folder if state == "partial" else None)
        with parallel_backend(backend, scheduler):  # connect before anything is written
            with run_lock(self.path, base, wait=wait, quiet=self.quiet):
                # the state again, under the lock: another process may have finished it
                folder, state = self._folder_for(base, expected, recompute)
                self.last_run_id = folder.name
                if state == "complete":
                    return self._reuse(folder, meanwhile=True)

                def chunks_of(skip, size):
                    options = {"space": space, "weighting": weighting, "n_jobs": n_jobs}
                    options["objectives"] = names
                    options["levelling"] = levelling
                    options["body"] = body
                    return grid_chunks(
                        X, excitation, params, chunk_size=size, skip=skip, **options
                    )

                with writing(self.path):
                    config = self._grid_chunks(
                        folder, state, config, sha, X, size, chunk_size, progress, chunks_of
                    )
                    result = GridResult(read_chunks(folder), config)
                    self._finish(folder, result)
        return self.load(folder.name)

    def _grid_chunks(self, folder, state, config, sha, X, size, asked, show, chunks_of):
        """Compute and write the missing chunks of a grid run; return its config."""
        if state == "new":
            chunking = {"chunk_size": size, "n_designs": len(X)}
            self._start(folder, config, sha, {"chunking": chunking})
        else:
            record = read_json(folder / _CONFIG, "run configuration")
            config = record["config"]
            recorded = record["chunking"]["chunk_size"]
            if asked is not None and recorded != size:
                warnings.warn(
                    f"resuming {folder.name} with its recorded chunk size {recorded} "
                    f"(asked for {size})",
                    stacklevel=3,
                )
            size = recorded
        resumed = state != "new"
        write_missing_chunks(
            folder, X, size, chunks_of, resumed=resumed, show=show, quiet=self.quiet
        )
        return config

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
        from seatmoo.nsga import nsga2_config, run_nsga2
        from seatmoo.problem import SeatSuspensionProblem

        problem = SeatSuspensionProblem(
            excitation,
            params,
            n_jobs=n_jobs,
            weighting=weighting,
            space=space,
            max_stroke=max_stroke,
            warmup=warmup,
            failures=failures,
            levelling=levelling,
            body=body,
            objectives=objectives,
        )
        config = nsga2_config(problem, pop_size=pop_size, n_gen=n_gen, seed=seed)
        sha = problem.excitation.fingerprint()
        base, expected = run_id(config, sha), identity(config, sha)
        folder, state = self._folder_for(base, expected, recompute, warn=False)
        if state == "complete":
            return self._reuse(folder)
        check_writable(self.path, folder if state == "partial" else None)
        with (
            parallel_backend(backend, scheduler),
            run_lock(self.path, base, wait=wait, quiet=self.quiet),
        ):
            folder, state = self._folder_for(base, expected, recompute)
            self.last_run_id = folder.name
            if state == "complete":
                return self._reuse(folder, meanwhile=True)
            if state == "partial":
                announce(
                    f"{folder.name} was interrupted: computing it again from the start "
                    "(same seed, same numbers)",
                    quiet=self.quiet,
                )
            result = run_nsga2(
                problem,
                pop_size=pop_size,
                n_gen=n_gen,
                seed=seed,
                verbose=verbose,
                progress=progress,
            )
            with writing(self.path):
                if state == "new":
                    self._start(folder, result.config, sha, {})
                else:  # an interrupted run: computed again from the start, same seed
                    record = read_json(folder / _CONFIG, "run configuration")
                    record["config"] = result.config
                    atomic_write(folder / _CONFIG, json_bytes(record))
                self._finish(folder, result)
        return self.load(folder.name)


def _describe(row: dict, config: dict) -> None:
    """The columns of :meth:`ResultStore.runs` that every kind has, from a configuration."""
    for key in ("levels", "pop_size", "n_gen", "seed", "weighting"):
        row[key] = config.get(key)
    spec = config.get("excitation") or {}
    row["excitation"] = spec.get("name")
    for key in ("duration", "fs", "rms"):
        row[key] = spec.get(key)
    row["excitation_seed"] = spec.get("seed")


def _listed_leaves(config: dict, sha: str | None) -> dict:
    """The identity of a run as :meth:`ResultStore.runs` compares it: dotted leaves.

    Keys a kind lacks count as their :data:`ABSENT_MEANS` value; keys of the kind left out
    at their neutral default (:data:`NEUTRAL_DEFAULTS`) count as that default. A key whose
    neutral default is a single value (``levelling``, ``body``) stays one leaf, so that
    ``"rigid"`` and a body model's fields are one column.
    """
    try:
        ident = identity(config, sha)
        keys = set(result_kind(config.get("kind")).identity_keys)
    except ValueError:  # a kind unknown to this version
        ident, keys = copy.deepcopy(config), set()
    for path, value in ABSENT_MEANS.items():  # a grid's "no stroke limit"
        if len(path) == 1:
            ident.setdefault(path[0], value)
    for path, value in NEUTRAL_DEFAULTS.items():
        if path[0] not in keys:
            continue
        node = ident
        for key in path[:-1]:
            node = node.get(key) if isinstance(node, dict) else None
        if isinstance(node, dict):
            node.setdefault(path[-1], copy.deepcopy(value))
    whole = {
        path[0]
        for path, value in NEUTRAL_DEFAULTS.items()
        if len(path) == 1 and not isinstance(value, (dict, list))
    }
    leaves = flatten_config({k: v for k, v in ident.items() if k not in whole})
    leaves.update({k: ident[k] for k in whole if k in ident})
    return leaves


def _work_designs(folder: Path, config: dict):
    """Designs of the finished chunks of a robust grid in progress; None for NSGA-II."""
    size_file = folder / "chunk_size.json"
    levels = config.get("levels")
    if config.get("kind") != "robust_grid" or not size_file.is_file() or levels is None:
        return None
    try:
        size = read_json(size_file, "chunk size")["chunk_size"]
    except (StoreError, KeyError, TypeError):
        return None
    chunking = {"n_designs": int(levels) ** len(VARIABLES), "chunk_size": int(size)}
    return chunk_count(folder, chunking)


def _diff(a, b) -> str:
    a = a if isinstance(a, dict) else {}
    b = b if isinstance(b, dict) else {}
    keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    if not keys:
        return "no difference"
    shown = [f"{k}: {a.get(k)!r} != {b.get(k)!r}" for k in keys[:3]]
    return "; ".join(s if len(s) < 160 else s[:157] + "..." for s in shown)
