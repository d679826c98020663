"""The life of a run folder: found, chosen, started, finished, loaded and reused.

A run folder is new until :func:`start_run` moves it into place holding its
``config.json``, partial while its tables are written, and complete once
:func:`finish_run` has written ``manifest.json`` last. :func:`folder_for` picks the folder
of a configuration (a complete run to reuse, a partial one to resume, or a new one under
the next free suffix); :func:`load_run` reads a complete run back, checking every file
against the manifest. The :class:`~seatmoo.store.result_store.ResultStore` methods
``load``, ``run_record`` and ``save`` are these functions on the store's folder.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import warnings
from pathlib import Path

from seatmoo._helpers import versions
from seatmoo.progress import announce
from seatmoo.results import result_kind
from seatmoo.store.access import check_writable, run_lock, writing
from seatmoo.store.chunks import CHUNKS
from seatmoo.store.errors import (
    ConfigMismatchError,
    CorruptRunError,
    RunNotFoundError,
    StoreError,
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
from seatmoo.store.identity import canonical_json, identity, parse_run_id, run_id

__all__ = [
    "CONFIG",
    "MANIFEST",
    "TABLE_SUFFIX",
    "CHECKPOINT",
    "WORK_FILES",
    "WORK",
    "run_dirs",
    "work_dirs",
    "is_complete",
    "resolve",
    "load_run",
    "verify_files",
    "folder_for",
    "record_summary",
    "reuse",
    "discard_unstarted",
    "start_run",
    "finish_run",
    "save_result",
    "differences",
]

#: Sub-folder of the store where an earlier version kept the work in progress of robust
#: runs (``<store>/.work/<run id>/``, its ``config.json`` the bare configuration); robust
#: runs now resume in their own run folder, and the next call of the run's method takes
#: such work over (:mod:`seatmoo.robust.runs`).
WORK = ".work"
#: File of a run holding its record: configuration, creation time, versions.
CONFIG = "config.json"
#: File written last, listing every file of the run: the run is complete.
MANIFEST = "manifest.json"
#: Suffix of the file of each table of a run's result.
TABLE_SUFFIX = ".parquet"
#: File of a run in progress holding the state of an iterative computation (the robust
#: NSGA-II's algorithm after its last generation); removed once the run is complete.
CHECKPOINT = "checkpoint.pkl"
#: The work files of a partial run (chunks, checkpoint), removed by :func:`finish_run`.
WORK_FILES = (CHUNKS, CHECKPOINT)


def run_dirs(store: Path) -> list[Path]:
    """The run folders of a store, sorted by name.

    Parameters
    ----------
    store : pathlib.Path
        The store folder (it may not exist).
    """
    if not store.is_dir():
        return []
    return sorted(p for p in store.iterdir() if p.is_dir() and parse_run_id(p.name))


def work_dirs(store: Path) -> list[Path]:
    """Work folders of runs in progress (:data:`WORK`) that hold a configuration.

    Parameters
    ----------
    store : pathlib.Path
        The store folder (it may not exist).
    """
    work = store / WORK
    if not work.is_dir():
        return []
    return sorted(
        p for p in work.iterdir() if p.is_dir() and parse_run_id(p.name) and (p / CONFIG).exists()
    )


def is_complete(folder: Path) -> bool:
    """True when a run folder holds its manifest (:data:`MANIFEST`).

    Parameters
    ----------
    folder : pathlib.Path
        A run folder.
    """
    return (folder / MANIFEST).is_file()


def resolve(store: Path, run_id: str) -> Path:
    """The folder of a stored run.

    Parameters
    ----------
    store : pathlib.Path
        The store folder.
    run_id : str
        Run id, as listed by :meth:`ResultStore.runs`.

    Raises
    ------
    RunNotFoundError
        If no such run is stored (the message lists the known ones).
    """
    folder = store / run_id
    if parse_run_id(run_id) and folder.is_dir():
        return folder
    known = [p.name for p in run_dirs(store)]
    raise RunNotFoundError(
        f"no run {run_id!r} in the store {store}; "
        + (f"known runs: {', '.join(known)}" if known else "the store holds no runs")
        + " (list them with `seatmoo runs`)"
    )


def load_run(store: Path, run_id: str):
    """Load a complete run, every file checked against the manifest.

    Parameters
    ----------
    store : pathlib.Path
        The store folder.
    run_id : str
        Run id, as listed by :meth:`ResultStore.runs`.

    Returns
    -------
    seatmoo.results.RunResult
        As :meth:`ResultStore.load`, which documents the errors raised.
    """
    work = store / WORK / run_id
    if parse_run_id(run_id) and not (store / run_id).is_dir() and work.is_dir():
        raise CorruptRunError(
            f"run {run_id} in {work} is not complete; it was interrupted: run the same "
            "command again to resume it"
        )
    folder = resolve(store, run_id)
    if not is_complete(folder):
        raise CorruptRunError(
            f"run {run_id} in {folder} is not complete (no {MANIFEST}); it was "
            "interrupted: run the same command again to resume it"
        )
    files = verify_files(folder)
    if CONFIG not in files:
        raise CorruptRunError(f"{folder / MANIFEST} does not list the run's files")
    record = read_json(folder / CONFIG, "run configuration")
    config = record.get("config")
    if not isinstance(config, dict):
        raise CorruptRunError(f"{folder / CONFIG} holds no run configuration")
    try:
        cls = result_kind(config.get("kind"))
    except ValueError as error:
        raise StoreError(
            f"run {run_id} in {folder} cannot be loaded: {error}. Compute it again with "
            f"this version (move the folder {folder} away and repeat the run)"
        ) from None
    names = {f"{name}{TABLE_SUFFIX}": name for name in cls.table_names}
    missing = sorted(set(names) - set(files))
    if missing:
        raise CorruptRunError(
            f"run {run_id} in {folder} lacks the tables {missing} of a {cls.kind} run; "
            f"delete the folder {folder} and compute the run again"
        )
    tables = {name: read_parquet(folder / file) for file, name in names.items()}
    result = cls.from_tables(tables, config)
    result.run_id = folder.name
    return result


def verify_files(folder: Path, *, sizes_only_ok: bool = False) -> dict:
    """Check every file a run's manifest lists: present, of its size, of its checksum.

    A file shorter or longer than listed (a truncated table, even one that is still a
    valid Parquet file) or whose SHA-256 differs is reported, never read.

    Parameters
    ----------
    folder : pathlib.Path
        A complete run folder (its :data:`MANIFEST` present).
    sizes_only_ok : bool, default False
        Accept a file listed with its size alone, as the manifest of a plain robust run
        folder written by an earlier version lists them (its sizes are still checked).
        A run of a store always lists both.

    Returns
    -------
    dict
        The manifest's ``files``: name -> ``{"bytes", "sha256"}``.

    Raises
    ------
    CorruptRunError
        If the manifest is damaged, or a listed file is missing, of another size or
        of another checksum; the message names the file and says how to recover.
    UnreadableFileError
        If a file cannot be read.
    """
    folder = Path(folder)
    manifest = read_json(folder / MANIFEST, "run manifest")
    files = manifest.get("files")
    if not isinstance(files, dict) or not files:
        raise CorruptRunError(f"{folder / MANIFEST} does not list the run's files")
    fix = f"restore it, or delete the folder {folder} and compute the run again"
    for name, meta in files.items():
        path = folder / name
        if sizes_only_ok and isinstance(meta, int) and not isinstance(meta, bool):
            meta = {"bytes": meta}  # an earlier robust folder's manifest: sizes only
        if not isinstance(meta, dict) or not ({"bytes", "sha256"} <= set(meta)):
            if not (sizes_only_ok and isinstance(meta, dict) and "bytes" in meta):
                raise CorruptRunError(
                    f"{folder / MANIFEST} lists {name} without its size and checksum; "
                    f"delete the folder {folder} and compute the run again"
                )
        if not path.is_file():
            raise CorruptRunError(f"{path} is missing but listed in the manifest; {fix}")
        size = path.stat().st_size
        if "bytes" in meta and size != meta["bytes"]:
            raise CorruptRunError(
                f"{path} holds {size} bytes but the manifest lists {meta['bytes']} "
                f"(truncated or replaced); {fix}"
            )
        if "sha256" in meta and sha256_file(path) != meta["sha256"]:
            raise CorruptRunError(
                f"{path} does not match its checksum in the manifest (damaged or edited); {fix}"
            )
    return files


def folder_for(
    store: Path,
    base_id: str,
    expected: dict,
    recompute: bool,
    warn: bool = True,
    stacklevel: int = 4,
):
    """Pick the run folder for a configuration.

    Parameters
    ----------
    store : pathlib.Path
        The store folder.
    base_id : str
        Run id of the configuration, without a suffix (:func:`~seatmoo.store.identity.run_id`).
    expected : dict
        Its identity (:func:`~seatmoo.store.identity.identity`).
    recompute : bool
        Never choose a complete run.
    warn : bool, default True
        Warn when an interrupted run of other package versions is passed over.
    stacklevel : int, default 4
        Of that warning: the frame of the user's call.

    Returns
    -------
    tuple of (pathlib.Path, str)
        The folder and its state: ``"complete"`` (reuse), ``"partial"`` (resume) or
        ``"new"``.

    Raises
    ------
    ConfigMismatchError
        If a folder of this run id holds another configuration.
    """
    candidates = []
    if store.is_dir():
        for p in store.iterdir():
            parsed = parse_run_id(p.name)
            if p.is_dir() and parsed and parsed[1] == base_id:
                candidates.append((parsed[2], p))
    candidates.sort()
    current = versions()
    for _, folder in reversed(candidates):
        record = read_json(folder / CONFIG, "run configuration")
        stored = identity(record.get("config", {}), record.get("excitation_sha256"))
        if canonical_json(stored) != canonical_json(expected):
            raise ConfigMismatchError(
                f"{folder / CONFIG} holds a configuration that differs from the one "
                f"its run id {folder.name} stands for ({differences(stored, expected)}); it "
                "was edited or written by another program. Nothing was changed: move "
                "or delete that folder to compute this run."
            )
        if is_complete(folder):
            if not recompute:
                return folder, "complete"
            continue
        if record.get("versions") != current:
            if warn:
                warnings.warn(
                    f"the interrupted run {folder.name} was started with other package "
                    f"versions ({differences(record.get('versions'), current)}); it is kept "
                    "as is and a new run is started",
                    stacklevel=stacklevel,  # the caller of the ResultStore method
                )
            continue
        return folder, "partial"
    suffix = candidates[-1][0] + 1 if candidates else 1
    name = base_id if suffix == 1 else f"{base_id}-{suffix}"
    return store / name, "new"


def reuse(store, folder: Path, meanwhile: bool = False):
    """Load a complete run, announcing its reuse.

    Parameters
    ----------
    store : ResultStore
        The store; its ``last_run_id`` becomes the run's id.
    folder : pathlib.Path
        The complete run's folder.
    meanwhile : bool, default False
        The run was completed by another process while this one waited for it.
    """
    store.last_run_id = folder.name
    result = store.load(folder.name)
    created = None
    with contextlib.suppress(StoreError, AttributeError):
        created = read_json(folder / CONFIG, "run configuration").get("created")
    how = "computed meanwhile by another process" if meanwhile else "computed"
    announce(
        f"reusing {folder.name} {how} {created or '(date unknown)'} "
        f"(stored in {folder}; recompute=True / --recompute to compute it again)",
        quiet=store.quiet,
    )
    return result


def record_summary(excitation) -> dict:
    """``{"excitation_summary": {"duration" [s], "fs" [Hz], "rms" [m/s^2]}}`` of a record.

    Kept in a run's ``config.json`` beside its configuration (not part of its identity),
    so that the table of runs shows them for records whose spec does not hold them (a
    measured record, a road record's r.m.s.).

    Parameters
    ----------
    excitation : Excitation or None
        The record; None gives ``{}``.
    """
    if excitation is None:
        return {}
    return {
        "excitation_summary": {
            "duration": float(excitation.duration),
            "fs": float(excitation.fs),
            "rms": float(excitation.rms),
        }
    }


def discard_unstarted(store: Path, folder: Path) -> bool:
    """Remove a run folder that holds its ``config.json`` alone; whether it did.

    For a run refused by an error before it kept any work (a refusal of its inputs that
    the compute found): nothing would be resumed, and a partial run would only be
    computed again, to the same refusal, by the next call. The folder is first renamed
    out of the store's names, so that no reader sees it half removed; a folder with any
    other file (chunks, a checkpoint) is kept, partial, for the next call to resume.

    Parameters
    ----------
    store : pathlib.Path
        The store folder.
    folder : pathlib.Path
        The run folder, started by :func:`start_run`.
    """
    try:
        names = {p.name for p in folder.iterdir()}
    except FileNotFoundError:
        return False
    if names - {CONFIG}:
        return False
    staging = make_temp_dir(store, folder.name)
    os.rename(folder, staging / folder.name)
    shutil.rmtree(staging, ignore_errors=True)
    fsync_dir(store)
    return True


def start_run(store: Path, folder: Path, config: dict, sha: str | None, extra: dict) -> dict:
    """Create a run folder holding its config.json, atomically (all or nothing).

    Parameters
    ----------
    store : pathlib.Path
        The store folder, created if missing.
    folder : pathlib.Path
        The run folder to create; it must not exist.
    config : dict
        The run's configuration.
    sha : str or None
        SHA-256 fingerprint of the excitation record.
    extra : dict
        Further entries of the record (a grid's ``chunking``).

    Returns
    -------
    dict
        The record written to ``config.json``.
    """
    store.mkdir(DIR_MODE, parents=True, exist_ok=True)
    record = {
        "run_id": folder.name,
        "created": utc_now(),
        "config": config,
        "excitation_sha256": sha,
        "versions": versions(),
        **extra,
    }
    staging = make_temp_dir(store, folder.name)
    try:
        atomic_write(staging / CONFIG, json_bytes(record))
        os.rename(staging, folder)  # fails if the folder appeared meanwhile
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    fsync_dir(store)
    return record


def finish_run(folder: Path, result, *, clean: bool = True, tables: dict | None = None) -> None:
    """Write a result's tables and, last, the manifest that makes the run complete.

    The manifest lists every file (``config.json`` and the tables) with its size and
    SHA-256 (:func:`verify_files` checks them on reading). Until it is in place the run
    is partial and its work files (:data:`WORK_FILES`) are kept, so a run interrupted
    while it is saved resumes under the same id and is only saved again.

    Parameters
    ----------
    folder : pathlib.Path
        The started run folder (holding its ``config.json``).
    result : seatmoo.results.RunResult
        The run's result.
    clean : bool, default True
        Remove the work files once the manifest is written.
    tables : dict of str to pandas.DataFrame, optional
        The tables to write, by name (default ``result.to_tables()``).
    """
    tables = result.to_tables() if tables is None else tables
    tables = {f"{name}{TABLE_SUFFIX}": t for name, t in tables.items()}
    for name, table in tables.items():
        atomic_write(folder / name, parquet_bytes(table))
    files = {}
    for name in (CONFIG, *tables):
        path = folder / name
        files[name] = {"sha256": sha256_file(path), "bytes": path.stat().st_size}
    manifest = {
        "run_id": folder.name,
        "status": "complete",
        "completed": utc_now(),
        "n_designs": int(result.n_designs),
        "files": files,
    }
    atomic_write(folder / MANIFEST, json_bytes(manifest))
    if clean:
        shutil.rmtree(folder / CHUNKS, ignore_errors=True)
        with contextlib.suppress(FileNotFoundError):
            (folder / CHECKPOINT).unlink()


def save_result(store, result, excitation) -> str:
    """Store a result computed elsewhere as a new complete run; return its id.

    Parameters
    ----------
    store : ResultStore
        The store (:meth:`ResultStore.save` documents the behaviour).
    result : seatmoo.results.RunResult
        A result of a registered kind.
    excitation : Excitation or None
        The record used, to fingerprint a measured record.
    """
    config = result.config
    sha = None if excitation is None else excitation.fingerprint()
    base = run_id(config, sha)
    check_writable(store.path)
    with run_lock(store.path, base, quiet=store.quiet):
        folder, _ = folder_for(store.path, base, identity(config, sha), recompute=True)
        if folder.exists():  # a partial run of this identity: leave it, take a new suffix
            n = 2
            while (store.path / f"{base}-{n}").exists():
                n += 1
            folder = store.path / f"{base}-{n}"
        with writing(store.path):
            start_run(store.path, folder, config, sha, record_summary(excitation))
            finish_run(folder, result)
    store.last_run_id = folder.name
    result.run_id = folder.name
    return folder.name


def differences(a, b) -> str:
    """The first three keys whose values differ between two flat dicts, for a message.

    Parameters
    ----------
    a, b : dict or None
        The two dicts (anything else counts as empty).
    """
    a = a if isinstance(a, dict) else {}
    b = b if isinstance(b, dict) else {}
    keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    if not keys:
        return "no difference"
    shown = [f"{k}: {a.get(k)!r} != {b.get(k)!r}" for k in keys[:3]]
    return "; ".join(s if len(s) < 160 else s[:157] + "..." for s in shown)
