"""Robust runs: the full-factorial grid and NSGA-II over a scenario set, resumable.

:func:`robust_grid` simulates every design of the ``levels^4`` grid in every scenario of
a :class:`~seatmoo.robust.scenarios.ScenarioSet` and returns a :class:`RobustGridResult`: the
per-scenario table (design x scenario, summary values only, no time histories), the
aggregated table (one row per design, :func:`seatmoo.robust.problem.aggregate_scenarios`), its
front and the paper's epsilon-constraint selection on the aggregated objectives.
:func:`robust_nsga2` runs NSGA-II on :class:`~seatmoo.robust.problem.RobustSeatProblem`.

Both take a ``folder``: the run is then written there as it goes and resumed after an
interruption at any moment (even ``kill -9``) with the same numbers as an uninterrupted
run::

    folder/
        config.json                 the run's configuration (written first)
        chunks/chunk-000000.parquet per-scenario rows of grid chunk 0, ...
        checkpoint.pkl              NSGA-II: the algorithm after its last generation
        scenarios.parquet           grid: the per-scenario table (when complete)
        designs.parquet             aggregated table / every evaluated design
        front.parquet               the non-dominated designs
        history.parquet             NSGA-II: the population of every generation
        manifest.json               written last: the run is complete

A grid chunk ``k`` holds the designs ``k * chunk_size`` to ``(k + 1) * chunk_size - 1``
of :meth:`seatmoo.design.DesignSpace.grid`, all their scenarios simulated in one batch.
Every file is written to a temporary file, flushed, ``fsync``-ed and renamed into place,
so a file is either absent or whole. A folder holding another configuration is refused.
NSGA-II is checkpointed after every generation: the pickled algorithm (population,
random generator, termination state) and the records so far; a resumed run continues
from the last finished generation and draws the same random numbers.

The manifest lists every file with its size and SHA-256; :func:`load_robust_run` checks
them, so a truncated or edited table is reported as corrupt, never returned short.

The result classes (kinds ``"robust_grid"`` and ``"robust_nsga2"``) are
:mod:`seatmoo.robust.results`, importable from here too. In a result store the runs are
:meth:`ResultStore.robust_grid <seatmoo.store.ResultStore.robust_grid>` and
:meth:`ResultStore.robust_nsga2 <seatmoo.store.ResultStore.robust_nsga2>` (this module's
:func:`store_robust_grid` and :func:`store_robust_nsga2` on the store's one run template,
:func:`seatmoo.store.protocol.run_or_reuse`): reused, locked, resumed in the run's own
folder of the store, with the guarantees of a grid. ``robust_grid(store=...)`` and
``robust_nsga2(store=...)`` still call them, with a :class:`DeprecationWarning`; the work
folder an earlier version kept in ``<store>/.work/<run id>/`` is taken over.
"""

from __future__ import annotations

import json
import os
import pickle
import shutil
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from seatmoo._helpers import whole_number
from seatmoo.design import VARIABLES, DesignSpace
from seatmoo.metrics import DEFAULT_AGGREGATES
from seatmoo.parallel import parallel_backend
from seatmoo.progress import progress as progress_bar
from seatmoo.results import non_dominated
from seatmoo.robust.problem import RobustSeatProblem, aggregate_scenarios
from seatmoo.robust.results import (
    SCENARIO_COLUMNS,
    RobustGridResult,
    RobustNSGA2Result,
    robust_grid_config,
    robust_nsga2_config,
)
from seatmoo.robust.scenarios import ScenarioSet
from seatmoo.store.chunks import CHUNKS
from seatmoo.store.errors import StoreError
from seatmoo.store.files import DIR_MODE, atomic_write, json_bytes, parquet_table, read_json
from seatmoo.store.identity import canonical_json, config_differences, identity, run_id
from seatmoo.store.lifecycle import (
    CHECKPOINT,
    CONFIG,
    MANIFEST,
    WORK,
    WORK_FILES,
    finish_run,
    record_summary,
    verify_files,
)
from seatmoo.store.protocol import Run, run_or_reuse

__all__ = [
    "RobustGridResult",
    "RobustNSGA2Result",
    "robust_grid",
    "robust_nsga2",
    "store_robust_grid",
    "store_robust_nsga2",
    "load_robust_run",
    "robust_runs",
    "robust_grid_config",
    "robust_nsga2_config",
    "DEFAULT_CHUNK",
    "SCENARIO_COLUMNS",
]

#: Designs per chunk of :func:`robust_grid` (each simulated in all scenarios at once).
DEFAULT_CHUNK = 500
#: File of a plain run folder holding the chunk size of its first start.
_CHUNK_SIZE = "chunk_size.json"


# ------------------------------------------------------------------ run folders
def _open_folder(folder, config: dict) -> Path:
    """Create the run folder or check that it holds the same configuration."""
    folder = Path(folder)
    path = folder / CONFIG
    if path.exists():
        # the run identity: versions and options at a neutral default left out
        stored, want = identity(read_json(path, "run configuration")), identity(config)
        if canonical_json(stored) != canonical_json(want):
            keys = [key for key, *_ in config_differences(stored, want)]
            raise ValueError(
                f"folder {folder} holds a run of another configuration (differs in {keys}); "
                "use another folder"
            )
    else:
        folder.mkdir(DIR_MODE, parents=True, exist_ok=True)
        atomic_write(path, json_bytes(config))
    return folder


def _folder_run(folder: Path, config: dict, chunk: int | None, progress) -> Run:
    """A :class:`~seatmoo.store.protocol.Run` in a plain folder (no store, no lock).

    The chunk size of a grid is kept in ``chunk_size.json`` from the first start.
    """
    resumed = (folder / CHUNKS).is_dir() or (folder / CHECKPOINT).is_file()
    record = {"config": config}
    if chunk is not None:
        size_file = folder / _CHUNK_SIZE
        if size_file.exists():
            chunk = read_json(size_file, "chunk size")["chunk_size"]
        else:
            atomic_write(size_file, json_bytes({"chunk_size": chunk}))
        record["chunking"] = {"chunk_size": chunk}
    state = "partial" if resumed else "new"
    return Run(folder, state, record, quiet=False, progress=bool(progress))


class _MemoryRun(Run):
    """A run kept in memory: every chunk computed, nothing written, no checkpoint."""

    def __init__(self, config: dict, chunk: int | None, progress):
        record = {"config": config, "chunking": {"chunk_size": chunk}}
        super().__init__(Path(), "new", record, quiet=True, progress=bool(progress))

    @property
    def id(self) -> str:
        return self.config["kind"].replace("_", " ")

    def chunks(self, X, chunks_of, *, valid=None):
        size = int(self.record["chunking"]["chunk_size"])
        parts = []
        n = -(-len(X) // size)
        with progress_bar(n, unit="chunk", desc=self.id, enabled=self.progress) as bar:
            for _, part in chunks_of(set(), size):
                parts.append(part)
                bar.update(1)
        return pd.concat(parts, ignore_index=True)

    def load_checkpoint(self):
        return None

    def save_checkpoint(self, data: bytes) -> None:
        pass


def _valid_chunk(path: Path, start: int, stop: int, n_s: int) -> pd.DataFrame | None:
    """The chunk's table if the file holds exactly designs ``start:stop`` x ``n_s``."""
    try:
        part = parquet_table(path)
    except Exception:  # a damaged file is computed again
        warnings.warn(f"{path} is unreadable; it is computed again", stacklevel=4)
        return None
    if len(part) != (stop - start) * n_s or list(part.columns) != list(SCENARIO_COLUMNS):
        warnings.warn(f"{path} holds other rows than expected; computed again", stacklevel=4)
        return None
    expected = np.repeat(np.arange(start, stop), n_s)
    if not np.array_equal(part["design"].to_numpy(), expected):
        warnings.warn(f"{path} holds other designs than expected; computed again", stacklevel=4)
        return None
    return part


def _legacy_work(store, config: dict) -> Path | None:
    """The work folder an earlier version kept for this run (``<store>/.work/<id>``)."""
    work = Path(store.path) / WORK / run_id(config)
    try:
        stored = identity(read_json(work / CONFIG, "run configuration"))
    except StoreError:  # none, or unreadable: not taken over
        return None
    return work if canonical_json(stored) == canonical_json(identity(config)) else None


def _take_over(run: Run, work: Path | None) -> None:
    """Move an earlier version's work (chunks, checkpoint) into a new run folder."""
    if work is None or run.resumed:
        return
    for name in WORK_FILES:
        if (work / name).exists() and not (run.folder / name).exists():
            os.replace(work / name, run.folder / name)
            run.state = "partial"
    if run.resumed:
        run.announce(f"taking over the interrupted work of {run.id} in {work}")


def _grid_plan(levels, scenarios, chunk_size, **options):
    """The problem, configuration, designs and chunk size of a robust grid."""
    scenarios = ScenarioSet.for_group("R44-I", 3, (1, 2, 3)) if scenarios is None else scenarios
    problem = RobustSeatProblem(scenarios, **options)
    X = problem.space.grid(levels)  # refuses bad levels before any folder is made
    config = robust_grid_config(levels, problem)
    chunk = DEFAULT_CHUNK if chunk_size is None else whole_number("chunk_size", chunk_size, 1)
    return problem, config, X, chunk


def _grid_compute(problem: RobustSeatProblem, X, n_jobs, weighting, config):
    """The compute function of a robust grid (:func:`seatmoo.store.protocol.run_or_reuse`)."""
    scenarios = problem.scenarios
    n_s = len(scenarios)

    def chunks_of(skip, size):
        for k, start in enumerate(range(0, len(X), size)):
            if k in skip:
                continue
            stop = min(len(X), start + size)
            per = scenarios.simulate(
                X[start:stop],
                levelling=problem.levelling,
                weighting=weighting,
                n_jobs=n_jobs,
                space=problem.space,
                body=problem.body,
            )
            per["design"] += start
            yield k, per[list(SCENARIO_COLUMNS)]

    def valid(path, start, stop):
        return _valid_chunk(path, start, stop, n_s)

    def compute(run: Run) -> RobustGridResult:
        scenario_table = run.chunks(X, chunks_of, valid=valid)
        table = _aggregate(X, scenario_table, problem)
        return RobustGridResult(table, scenario_table, config)

    return compute


def store_robust_grid(
    store,
    levels: int = 15,
    scenarios: ScenarioSet | None = None,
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
) -> RobustGridResult:
    """The robust grid computed into a store; :meth:`seatmoo.store.ResultStore.robust_grid`.

    This is the method's work, on the store's run template
    (:func:`seatmoo.store.protocol.run_or_reuse`).

    Parameters
    ----------
    store : ResultStore
        The store.
    levels, scenarios, levelling, seat_aggregate, rs_aggregate, chunk_size, n_jobs
        As in :meth:`ResultStore.robust_grid <seatmoo.store.ResultStore.robust_grid>`.
    progress, space, weighting, backend, scheduler, body, recompute, wait
        As in :meth:`ResultStore.robust_grid <seatmoo.store.ResultStore.robust_grid>`.

    Returns
    -------
    RobustGridResult
        The stored run, its id in ``result.run_id``.
    """
    problem, config, X, chunk = _grid_plan(
        levels,
        scenarios,
        chunk_size,
        levelling=levelling,
        seat_aggregate=seat_aggregate,
        rs_aggregate=rs_aggregate,
        n_jobs=n_jobs,
        weighting=weighting,
        space=space,
        body=body,
    )
    work = _legacy_work(store, config)
    if work is not None and (work / _CHUNK_SIZE).is_file():
        chunk = int(read_json(work / _CHUNK_SIZE, "chunk size")["chunk_size"])
    compute = _grid_compute(problem, X, n_jobs, weighting, config)

    def taking_over(run):
        _take_over(run, work)
        return compute(run)

    result = run_or_reuse(
        store,
        config,
        taking_over,
        extra={
            "chunking": {"chunk_size": chunk, "n_designs": len(X)},
            **record_summary(problem.scenarios.base_excitation),  # listed by store.runs()
        },
        recompute=recompute,
        wait=wait,
        progress=progress,
        backend=backend,
        scheduler=scheduler,
        stacklevel=3,  # store_robust_grid, ResultStore.robust_grid, the user's call
    )
    if work is not None:
        shutil.rmtree(work, ignore_errors=True)
    return result


def robust_grid(
    levels: int = 15,
    scenarios: ScenarioSet | None = None,
    *,
    levelling=None,
    seat_aggregate=DEFAULT_AGGREGATES["seat"],
    rs_aggregate=DEFAULT_AGGREGATES["rs"],
    folder=None,
    store=None,
    chunk_size: int | None = None,
    n_jobs: int | None = None,
    progress: bool | None = True,
    space: DesignSpace | None = None,
    weighting: str = "Wk",
    backend: str | None = None,
    scheduler=None,
    body="rigid",
) -> RobustGridResult:
    """The full-factorial grid over a scenario set, optionally resumable in ``folder``.

    Parameters
    ----------
    levels : int, default 15
        Levels per variable (the paper: 15, 50 625 designs).
    scenarios : ScenarioSet, optional
        Default: R44 group I, 3 masses x seeds 1-3 (:meth:`ScenarioSet.for_group`).
    levelling : Levelling or str, optional
        Gravity and levelling; ``"ideal"`` by default.
    seat_aggregate, rs_aggregate : str or Aggregate
        Aggregates of SEAT and RS (:data:`seatmoo.robust.problem.DEFAULT_AGGREGATES`).
    folder : str or Path, optional
        Run folder: chunks are written as they finish and a rerun resumes.
    store : ResultStore, optional
        Deprecated: use :meth:`ResultStore.robust_grid
        <seatmoo.store.ResultStore.robust_grid>`, which this calls (not with ``folder``).
    chunk_size : int, optional
        Designs per chunk, default :data:`DEFAULT_CHUNK`; kept from the first start in
        a resumed folder. The result does not depend on it.
    n_jobs : int, optional
        Parallel workers of the simulation (``-1``: all cores).
    progress : bool, default True
        Progress over the chunks (:func:`seatmoo.progress.progress`: a bar on a
        terminal, a plain line every 5 % otherwise).
    space : DesignSpace, optional
        Bounds of the grid; the paper's by default.
    weighting : str, default "Wk"
        Frequency weighting of the SEAT factor.
    backend : {None, "dask"}, optional
        ``"dask"`` runs the simulations through joblib's Dask backend
        (:func:`seatmoo.store.dask_backend`); chunks are still written here.
    scheduler : str or distributed.Client, optional
        Dask scheduler address or client, with ``backend="dask"``.
    body : {"rigid", "child"} or BodyModel, default "rigid"
        The load on the suspension (:class:`seatmoo.robust.problem.RobustSeatProblem`); part of
        the run's configuration under ``"body"`` unless rigid.

    Returns
    -------
    RobustGridResult

    Raises
    ------
    ValueError
        If ``folder`` holds a run of another configuration, or both ``folder`` and
        ``store`` are given.
    CorruptRunError
        If a complete run's file in ``folder`` does not match its manifest.
    """
    options = {
        "levelling": levelling,
        "seat_aggregate": seat_aggregate,
        "rs_aggregate": rs_aggregate,
        "chunk_size": chunk_size,
        "n_jobs": n_jobs,
        "progress": progress,
        "space": space,
        "weighting": weighting,
        "backend": backend,
        "scheduler": scheduler,
        "body": body,
    }
    if store is not None:
        _check_store(store, folder, "robust_grid")
        return store.robust_grid(levels, scenarios, **options)
    problem, config, X, chunk = _grid_plan(
        levels,
        scenarios,
        chunk_size,
        levelling=levelling,
        seat_aggregate=seat_aggregate,
        rs_aggregate=rs_aggregate,
        n_jobs=n_jobs,
        weighting=weighting,
        space=space,
        body=body,
    )
    compute = _grid_compute(problem, X, n_jobs, weighting, config)
    if folder is None:  # in memory: the same chunks, not written
        with parallel_backend(backend, scheduler):
            return compute(_MemoryRun(config, chunk, progress))
    run = _open_folder(folder, config)
    if (run / MANIFEST).exists():
        return load_robust_run(run)
    with parallel_backend(backend, scheduler):
        result = compute(_folder_run(run, config, chunk, progress))
    tables = {"scenarios": result.scenario_table, "designs": result.table}
    finish_run(run, result, clean=False, tables={**tables, "front": result.front()})
    return result


def _check_store(store, folder, method: str) -> None:
    if folder is not None:
        raise ValueError("give either store or folder, not both")
    if not hasattr(store, method):
        raise TypeError(f"store must be a ResultStore, got {type(store).__name__}")
    warnings.warn(
        f"robust_{method.split('_')[1]}(store=...) is deprecated: use "
        f"store.{method}(...) (a ResultStore method, the same run)",
        DeprecationWarning,
        stacklevel=3,
    )


def _aggregate(X, scenario_table, problem: RobustSeatProblem) -> pd.DataFrame:
    n_s = len(problem.scenarios)
    full = scenario_table.copy()
    for j, name in enumerate(VARIABLES):
        full[name] = np.repeat(X[:, j], n_s)
    full["params_index"] = np.tile([s.params_index for s in problem.scenarios], len(X))
    return aggregate_scenarios(
        full, problem.scenarios, problem.seat_aggregate, problem.rs_aggregate
    )


def _population_table(pop, generation: int) -> pd.DataFrame:
    from seatmoo.problem import FAILED_RS, FAILED_SEAT

    X, F = pop.get("X", "F")
    F = np.asarray(F, dtype=np.float64)
    failed = (F[:, 0] == FAILED_SEAT) & (F[:, 1] == FAILED_RS)
    F = np.where(failed[:, None], np.nan, F)
    table = pd.DataFrame(np.asarray(X, dtype=np.float64), columns=list(VARIABLES))
    table.insert(0, "generation", generation)
    table["seat"] = F[:, 0]
    table["rs"] = F[:, 1]
    table["feasible"] = np.asarray(pop.get("feas"), dtype=bool).ravel()
    return table


def _nsga2_plan(problem, pop_size, n_gen, seed):
    if not isinstance(problem, RobustSeatProblem):
        raise TypeError(f"problem must be a RobustSeatProblem, got {type(problem).__name__}")
    from seatmoo.nsga import check_nsga2_counts

    pop_size, n_gen, seed = check_nsga2_counts(pop_size, n_gen, seed)
    return pop_size, n_gen, seed, robust_nsga2_config(problem, pop_size, n_gen, seed)


def _nsga2_compute(problem, pop_size, n_gen, seed, config, stop_after):
    """The compute function of a robust NSGA-II run, checkpointed every generation."""
    from pymoo.algorithms.moo.nsga2 import NSGA2

    def compute(run: Run):
        state = run.load_checkpoint()
        if state is None:
            algorithm = NSGA2(pop_size=pop_size)
            algorithm.setup(problem, termination=("n_gen", n_gen), seed=seed, verbose=False)
            state = {"algorithm": algorithm, "history": [], "evaluated": []}
        algorithm = state["algorithm"]
        algorithm.problem = problem  # the live problem (its workers), same configuration
        done = len(state["history"])
        if run.resumed:
            run.announce(f"resuming {run.id}: {done} of {n_gen} generations done")
        with progress_bar(
            n_gen, initial=done, unit="gen", desc=run.id, enabled=run.progress
        ) as bar:
            while algorithm.has_next():
                algorithm.next()
                generation = len(state["history"]) + 1  # pymoo's n_gen runs one ahead
                state["history"].append(_population_table(algorithm.pop, generation))
                if algorithm.off is not None and len(algorithm.off) > 0:
                    state["evaluated"].append(_population_table(algorithm.off, generation))
                run.save_checkpoint(_checkpoint_bytes(state))
                bar.update(1)
                if stop_after is not None and generation >= stop_after and algorithm.has_next():
                    return None
        history = pd.concat(state["history"], ignore_index=True)
        evaluated = pd.concat(state["evaluated"], ignore_index=True)
        final = history["generation"] == history["generation"].max()
        last = history[final & history["feasible"]]
        front = non_dominated(last)[[*VARIABLES, "seat", "rs"]].reset_index(drop=True)
        return RobustNSGA2Result(front, evaluated, history, config)

    return compute


def store_robust_nsga2(
    store,
    problem: RobustSeatProblem,
    *,
    pop_size: int = 40,
    n_gen: int = 25,
    seed: int = 1,
    progress: bool | None = True,
    stop_after: int | None = None,
    recompute: bool = False,
    wait: bool = True,
) -> RobustNSGA2Result | None:
    """Robust NSGA-II computed into a store; :meth:`seatmoo.store.ResultStore.robust_nsga2`.

    This is the method's work, on the store's run template
    (:func:`seatmoo.store.protocol.run_or_reuse`).

    Parameters
    ----------
    store : ResultStore
        The store.
    problem, pop_size, n_gen, seed, progress, stop_after, recompute, wait
        As in :meth:`ResultStore.robust_nsga2 <seatmoo.store.ResultStore.robust_nsga2>`.

    Returns
    -------
    RobustNSGA2Result or None
        The stored run, its id in ``result.run_id``; None if stopped by ``stop_after``.
    """
    pop_size, n_gen, seed, config = _nsga2_plan(problem, pop_size, n_gen, seed)
    work = _legacy_work(store, config)
    compute = _nsga2_compute(problem, pop_size, n_gen, seed, config, stop_after)

    def taking_over(run):
        _take_over(run, work)
        return compute(run)

    result = run_or_reuse(
        store,
        config,
        taking_over,
        extra=record_summary(problem.scenarios.base_excitation),  # listed by store.runs()
        recompute=recompute,
        wait=wait,
        progress=progress,
        stacklevel=3,  # store_robust_nsga2, ResultStore.robust_nsga2, the user's call
    )
    if work is not None:
        shutil.rmtree(work, ignore_errors=True)
    return result


def robust_nsga2(
    problem: RobustSeatProblem,
    *,
    pop_size: int = 40,
    n_gen: int = 25,
    seed: int = 1,
    folder=None,
    store=None,
    progress: bool | None = True,
    stop_after: int | None = None,
) -> RobustNSGA2Result:
    """NSGA-II on a robust problem, checkpointed after every generation in ``folder``.

    Parameters
    ----------
    problem : RobustSeatProblem
        The problem.
    pop_size : int, default 40
        Population size.
    n_gen : int, default 25
        Number of generations.
    seed : int, default 1
        Seed of the algorithm's random generator.
    folder : str or Path, optional
        Run folder: a checkpoint after every generation; a rerun resumes from the last
        one with the same numbers as an uninterrupted run.
    store : ResultStore, optional
        Deprecated: use :meth:`ResultStore.robust_nsga2
        <seatmoo.store.ResultStore.robust_nsga2>`, which this calls (not with ``folder``).
    progress : bool, default True
        Progress over the generations (:func:`seatmoo.progress.progress`).
    stop_after : int, optional
        Stop (checkpointed, incomplete) after this generation: returns ``None``. For
        splitting a long run over sessions.

    Returns
    -------
    RobustNSGA2Result or None

    Raises
    ------
    TypeError
        If ``problem`` is not a :class:`RobustSeatProblem`.
    ValueError
        If ``folder`` holds a run of another configuration.
    CorruptRunError
        If a complete run's file in ``folder`` does not match its manifest.
    """
    if store is not None:
        _check_store(store, folder, "robust_nsga2")
        return store.robust_nsga2(
            problem,
            pop_size=pop_size,
            n_gen=n_gen,
            seed=seed,
            progress=progress,
            stop_after=stop_after,
        )
    pop_size, n_gen, seed, config = _nsga2_plan(problem, pop_size, n_gen, seed)
    compute = _nsga2_compute(problem, pop_size, n_gen, seed, config, stop_after)
    if folder is None:  # in memory: no checkpoint kept
        return compute(_MemoryRun(config, None, progress))
    run = _open_folder(folder, config)
    if (run / MANIFEST).exists():
        return load_robust_run(run)
    result = compute(_folder_run(run, config, None, progress))
    if result is not None:
        tables = {"front": result.front_table, "designs": result.evaluated}
        finish_run(run, result, clean=False, tables={**tables, "history": result.history})
    return result


def _checkpoint_bytes(state) -> bytes:
    algorithm = state["algorithm"]
    problem = algorithm.problem
    algorithm.problem = None  # the problem is rebuilt by the caller, not pickled
    try:
        return pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL)
    finally:
        algorithm.problem = problem


def load_robust_run(folder):
    """Load a complete robust run from its folder.

    Parameters
    ----------
    folder : str or Path
        A folder written by :func:`robust_grid` or :func:`robust_nsga2`.

    Returns
    -------
    RobustGridResult or RobustNSGA2Result

    Raises
    ------
    FileNotFoundError
        If the run is not complete (no manifest).
    CorruptRunError
        If a file listed in the manifest is missing, of another size (a truncated
        table) or of another checksum; nothing is returned short.
    """
    folder = Path(folder)
    if not (folder / MANIFEST).exists():
        raise FileNotFoundError(f"{folder} holds no complete run (no {MANIFEST})")
    verify_files(folder, sizes_only_ok=True)  # an earlier version listed sizes only
    config = read_json(folder / CONFIG, "run configuration")
    if config["kind"] == "robust_grid":
        return RobustGridResult(
            parquet_table(folder / "designs.parquet"),
            parquet_table(folder / "scenarios.parquet"),
            config,
        )
    return RobustNSGA2Result(
        parquet_table(folder / "front.parquet"),
        parquet_table(folder / "designs.parquet"),
        parquet_table(folder / "history.parquet"),
        config,
    )


def _describe_scenarios(scenarios: dict) -> str:
    axes = scenarios["axes"]
    parts = []
    for name, values in axes.items():
        if name == "child_mass":
            parts.append(f"child_mass {min(values):.1f}-{max(values):.1f} kg x{len(values)}")
        elif name == "seed":
            parts.append(f"seed {values if len(values) <= 5 else f'x{len(values)}'}")
        else:
            parts.append(f"{name} x{len(values)}")
    return f"{len(scenarios['weights'])} scenarios: " + ", ".join(parts)


def robust_runs(store) -> pd.DataFrame:
    """The robust runs of a result store, complete and in progress, with their scenario sets.

    Parameters
    ----------
    store : ResultStore
        The store; runs in progress are its ``.work`` folders.

    Returns
    -------
    pandas.DataFrame
        Columns ``id``, ``kind``, ``status`` (``"complete"`` or ``"partial"``),
        ``scenarios`` (a description of the set), ``levelling``, ``aggregates``.
    """
    folders = [
        (p, "complete" if (p / MANIFEST).exists() else "partial")
        for p in sorted(Path(store.path).glob("robust_*"))
        if p.is_dir()
    ]
    folders += [(p, "partial") for p in sorted((Path(store.path) / WORK).glob("robust_*"))]
    rows = []
    for sub, status in folders:
        path = sub / CONFIG
        if not path.exists():
            continue
        record = json.loads(path.read_text())
        c = record.get("config", record)  # a store record, or a bare work-folder config
        lev = c.get("levelling", "ideal")
        rows.append(
            {
                "id": sub.name,
                "kind": c.get("kind"),
                "status": status,
                "scenarios": _describe_scenarios(c["scenarios"]),
                "levelling": lev if isinstance(lev, str) else lev.get("mode"),
                "aggregates": f"SEAT {c['aggregates']['seat']}, RS {c['aggregates']['rs']}",
            }
        )
    columns = ["id", "kind", "status", "scenarios", "levelling", "aggregates"]
    return pd.DataFrame(rows, columns=columns)
