"""The table of :func:`seatmoo.simulation.simulate_batch` for a seat with a controlled damper.

Called by :func:`seatmoo.simulation.simulate_batch` when ``control`` is given (never
otherwise: the passive seat's path does not pass here). The rows run through the
compiled controlled-seat integrator of their controller's kind
(:data:`seatmoo.simulation._kernel.control.RUN_CONTROLLED`) or, with
``method="reference"``, through
:func:`seatmoo.simulation.reference.reference_controlled_summary`.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from seatmoo._jitcache import compile_notice
from seatmoo.control.controllers import Controller
from seatmoo.control.laws import N_CONTROL
from seatmoo.metrics import CONTROL_OBJECTIVES
from seatmoo.simulation._kernel import COMPILE_SECONDS
from seatmoo.simulation._kernel import driver as _batch
from seatmoo.simulation._kernel import integrator as _kernel

__all__ = ["CONTROL_COLUMNS", "control_rows", "controlled_table"]

#: Columns a controlled seat adds to the table: the time-mean power dissipated in the
#: damper, ``int F_d v dt / T`` [W] (an MR or semi-active damper turns it into heat), and
#: the time-mean power an actuator supplies, ``int max(-F_d v, 0) dt / T`` [W] (zero for a
#: damper that only dissipates), both over the evaluated part of the record.
#: The names of :data:`seatmoo.metrics.CONTROL_OBJECTIVES`, where each is defined.
CONTROL_COLUMNS = tuple(CONTROL_OBJECTIVES)


def _as_controllers(control, n):
    if isinstance(control, Controller):
        return [control] * n
    items = list(control)
    if len(items) != n:
        raise ValueError(
            f"control must be one controller or one per row: got {len(items)} for {n} rows"
        )
    for j, c in enumerate(items):
        if not isinstance(c, Controller):
            raise TypeError(
                f"control[{j}] must be a seatmoo.control controller (Skyhook, ..., ActiveLQR), "
                f"got {type(c).__name__}"
            )
    kinds = {type(c) for c in items}
    if len(kinds) > 1:
        raise ValueError(
            f"control holds several kinds of controller {sorted(k.__name__ for k in kinds)}: "
            "one batch runs one kind"
        )
    return items


def control_rows(control, X, P):
    """The controller kind and its parameter rows (N, N_CONTROL) for designs ``X``.

    Parameters
    ----------
    control : Controller or sequence of Controller
        One controller for all rows, or one per row (of one kind).
    X, P : ndarray
        Designs (N, 4) and their constants (N, n_parameters).

    Returns
    -------
    (int, ndarray)
        The kind and the rows.
    """
    n = X.shape[0]
    items = _as_controllers(control, n)
    kind = items[0].kind if items else 0
    rows = np.zeros((n, N_CONTROL))
    if items:
        rows[:] = type(items[0]).rows(items, X, P)
    return kind, rows


def _fast_chunk(C, rec, h, L, X, P, kind, CP, r0, f0, sos, i_start, band, width):
    from seatmoo.simulation._kernel.control import RUN_CONTROLLED

    run_controlled = RUN_CONTROLLED[kind]
    extra = np.zeros((X.shape[0], width))
    args = (C, rec, h, L, X, P, CP, r0, f0, sos, i_start, band, extra)
    what = "controlled-damper simulator"
    name = run_controlled.__name__.removeprefix("_run_").replace("_", "-")
    compile_notice(run_controlled, args, f"the {what} ({name})", COMPILE_SECONDS[what])
    out = run_controlled(*args)
    return (*out, extra)


def controlled_table(X, records, p_list, rec, pix, r0, f0, weighting, i_start, control, **kw):
    """Rows of (design, record, constants, initial state) with a controlled damper.

    ``kw``: ``method``, ``n_jobs``, ``chunk_size``, ``extras`` (the extra objectives),
    ``base_rms`` (the records' weighted r.m.s.), ``chunks`` (the chunking function of
    :mod:`seatmoo.simulation.core`) and ``summary`` (its table builder, shared with the
    passive seat; passed in, so that this module does not import the one importing it).
    Returns the table of :func:`simulate_batch` with :data:`CONTROL_COLUMNS` after the
    extra objectives.
    """
    from seatmoo.simulation._objectives import stream_plan, streamed_values

    method, n_jobs, extras = kw["method"], kw["n_jobs"], kw["extras"]
    base_rms = kw["base_rms"]
    P = np.array([p.as_array() for p in p_list])[pix]
    kind, CP = control_rows(control, X, P)
    first = records[0]
    n = X.shape[0]
    T = first.n_samples
    h = 1.0 / first.fs
    if method == "reference":
        from seatmoo.simulation.reference import reference_controlled_summary

        rows = [
            reference_controlled_summary(
                X[i], records[rec[i]], p_list[pix[i]], kind, CP[i],
                weighting=weighting, i_start=i_start, r0=r0[i], f0=f0[i],
            )
            for i in range(n)
        ]  # fmt: skip
        sum_sq, r_min, r_max, status, energy, supplied = (
            np.array(c) for c in zip(*rows, strict=True)
        )
        n_sub = np.zeros(n, dtype=np.int64)
        n_used = T - i_start
        duration = (T - 1 - i_start) * h
        extra = np.zeros((n, 0))
        C, L, Q = None, 1, 1
    else:
        from joblib import Parallel, delayed

        C, h, L, Q, sos, _ = _batch.record_inputs(records, weighting, i_start)
        if Q > 1:
            raise NotImplementedError(
                f"a controlled damper needs a record sampled at "
                f"{_kernel.MIN_FILTER_RATE:g} Hz or faster (got fs = {first.fs:g} Hz): "
                "resample it first (Excitation.resample)"
            )
        band, width = stream_plan(extras, first.fs * Q / L, T, L, Q, i_start)
        parts = Parallel(n_jobs=n_jobs, prefer="threads")(
            delayed(_fast_chunk)(
                C, rec[s], h, L, X[s], P[s], kind, CP[s], r0[s], f0[s], sos, i_start, band,
                width,
            )
            for s in kw["chunks"](n, n_jobs, kw["chunk_size"])
        )  # fmt: skip
        sum_sq, r_min, r_max, status, n_sub, energy, supplied, extra = (
            np.concatenate(c) for c in zip(*parts, strict=True)
        )
        n_used = _kernel.filter_points(T, L, Q, i_start)
        first_end = int(math.ceil(i_start / L)) * L
        duration = (T - 1 - first_end) * h
    table = kw["summary"](X, sum_sq, r_min, r_max, status, n_sub, n_used, base_rms, rec, pix)
    ok = status == _kernel.STATUS_OK
    if extras:
        values = streamed_values(
            extras, extra, X, P, r_min, r_max, C, rec, first.fs, L, Q, n_used, i_start, weighting
        )
        for name in extras:
            table[name] = np.where(ok, values[name], np.nan)
    table["power"] = np.where(ok, energy / duration, np.nan)
    table["power_supplied"] = np.where(ok, supplied / duration, np.nan)
    return table


def empty_columns():
    """The columns a controlled seat adds, for an empty table."""
    return {c: pd.Series(dtype=float) for c in CONTROL_COLUMNS}
