"""Reference solution of the seat model with :func:`scipy.integrate.solve_ivp`.

The same equations as the fast kernel (Eq. 2.1 in relative coordinates, the force laws of
:mod:`seatmoo.forces`, the base acceleration between samples from the record's interpolant
:func:`seatmoo.simulation._kernel.integrator.base_interpolant`), solved by an adaptive
implicit/explicit-switching integrator with tight tolerances and sampled at the record's sample
times (and, for the stroke extremes, :data:`OVERSAMPLE` times as often); the weighting is applied
afterwards with :func:`scipy.signal.sosfilt` at the record's rate. Slow
(seconds per design and record minute) and independent of the kernel's time stepping and
its streamed filter, it is the yardstick of the tests and of anyone who doubts the fast
path: ``simulate(..., method="reference")``.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from scipy.integrate import solve_ivp

from seatmoo import iso2631
from seatmoo.body_equations import mode_acceleration_eval, mode_force_eval, pan_acceleration_eval
from seatmoo.control.laws import controlled_derivatives, initial_actuator
from seatmoo.forces import design_coefficients, total_eval
from seatmoo.simulation._kernel import integrator as _kernel
from seatmoo.simulation._kernel.integrator import base_acceleration, base_interpolant

__all__ = [
    "reference_history",
    "reference_summary",
    "reference_body_history",
    "reference_body_summary",
    "rigid_base_response",
    "reference_controlled_summary",
    "RTOL",
    "ATOL",
    "OVERSAMPLE",
]

#: Relative tolerance of the reference integration.
RTOL = 1e-9
#: Absolute tolerance on (r [m], v [m/s]): far below the micrometre strokes of the
#: stiffest designs.
ATOL = (1e-12, 1e-11)
#: Points per sample interval at which the stroke extremes are read: an extreme between
#: two points is missed by at most ``(pi f / (8 fs))^2 / 2`` of the amplitude of motion at
#: ``f``, 3e-5 for 4 Hz motion at 200 Hz.
OVERSAMPLE = 8


@njit(cache=True)
def _rhs(t, y, C, fs, c, m, f0):
    a_base = base_acceleration(C, t * fs)  # the record's interpolant
    out = np.empty(2)
    out[0] = y[1]
    out[1] = -a_base - (total_eval(y[0], y[1], c) + f0) / m  # Eq. 2.1, constant force f0
    return out


def reference_history(
    x, excitation, params, *, r0=0.0, f0=0.0, method="LSODA", rtol=RTOL, atol=ATOL, oversample=1
):
    """Integrate one design; return ``(r, v, seat_acc, status_code)`` at the samples.

    Parameters
    ----------
    x : ndarray, shape (4,)
        Design ``(d_s, delta, d_o, F_c)`` [m, m, m, N].
    excitation : Excitation
        Base acceleration record.
    params : SeatParameters
        Model constants.
    r0 : float, default 0.0
        Initial relative displacement [m]; the seat starts at rest there.
    f0 : float, default 0.0
        Constant force [N] added to the suspension force (e.g. the weight a levelling
        preload leaves unbalanced).
    method : str, default "LSODA"
        :func:`scipy.integrate.solve_ivp` method.
    rtol, atol : float
        Tolerances passed to the solver.
    oversample : int, default 1
        Output points per sample interval: the histories have ``(T - 1) oversample + 1``
        points, the samples at every ``oversample``-th.
    """
    C = base_interpolant(excitation.acceleration)
    fs = float(excitation.fs)
    x = np.ascontiguousarray(x, dtype=np.float64)
    c = design_coefficients(x[0], x[1], x[2], x[3], params.as_tuple())
    oversample = int(oversample)
    t = np.arange((excitation.n_samples - 1) * oversample + 1) / (fs * oversample)
    sol = solve_ivp(
        lambda tt, y: _rhs(tt, y, C, fs, c, params.m, float(f0)),
        (t[0], t[-1]),
        np.array([float(r0), 0.0]),
        method=method,
        t_eval=t,
        rtol=rtol,
        atol=np.asarray(atol),
        max_step=1.0 / fs,
    )
    n = t.shape[0]
    if not sol.success or sol.y.shape[1] != n or not np.isfinite(sol.y).all():
        nan = np.full(n, np.nan)
        return nan, nan, nan, _kernel.STATUS_NONFINITE
    r, v = sol.y
    force = np.array([total_eval(ri, vi, c) for ri, vi in zip(r, v, strict=True)]) + f0
    status = _kernel.STATUS_OK
    if np.abs(r).max() > _kernel.R_LIMIT or np.abs(v).max() > _kernel.V_LIMIT:
        status = _kernel.STATUS_OUT_OF_BOUNDS
    return r, v, -force / params.m, status


def reference_summary(x, excitation, params, *, weighting="Wk", i_start=0, **kwargs):
    """Reference ``(sum_sq_weighted_seat, r_min, r_max, status_code)`` of one design.

    The weighted sum over the record's samples from ``i_start`` on; the stroke extremes
    over :data:`OVERSAMPLE` points per sample interval.

    Parameters
    ----------
    x : ndarray, shape (4,)
        Design ``(d_s, delta, d_o, F_c)`` [m, m, m, N].
    excitation : Excitation
        Base acceleration record.
    params : SeatParameters
        Model constants.
    weighting : str, default "Wk"
        ISO 2631-1 weighting of the seat acceleration.
    i_start : int, default 0
        First sample counted (samples before it are a warm-up).
    **kwargs
        Passed to :func:`reference_history` (``r0``, ``f0``, ``method``, ...).
    """
    r, v, acc, status = reference_history(x, excitation, params, oversample=OVERSAMPLE, **kwargs)
    if status != _kernel.STATUS_OK:
        return 0.0, np.nan, np.nan, status
    acc_w = iso2631.weighted(acc[::OVERSAMPLE], excitation.fs, weighting)[i_start:]
    r = r[i_start * OVERSAMPLE :]  # the stroke extremes between samples too
    return float(np.sum(acc_w**2)), float(r.min()), float(r.max()), status


# ------------------------------------------------------------------- the child's body modes
@njit(cache=True)
def _body_rhs(t, y, C, fs, c, B, f0):
    """``(r, v, u_1, w_1, ...)'`` of the seat carrying the body modes (seatmoo.body)."""
    a_base = base_acceleration(C, t * fs)  # the record's interpolant
    n_modes = (B.shape[0] - 1) // 3
    F_body = 0.0
    for j in range(n_modes):
        F_body += mode_force_eval(
            y[2 + 2 * j], y[3 + 2 * j], B[1 + 3 * j], B[2 + 3 * j], B[3 + 3 * j]
        )
    a_pan = pan_acceleration_eval(total_eval(y[0], y[1], c) + f0, F_body, 1.0 / B[0])
    out = np.empty(y.shape[0])
    out[0] = y[1]
    out[1] = a_pan - a_base
    for j in range(n_modes):
        out[2 + 2 * j] = y[3 + 2 * j]
        out[3 + 2 * j] = mode_acceleration_eval(
            y[2 + 2 * j], y[3 + 2 * j], B[2 + 3 * j], B[3 + 3 * j], a_pan
        )
    return out


def reference_body_history(
    x,
    excitation,
    params,
    body,
    *,
    r0=0.0,
    f0=0.0,
    method="LSODA",
    rtol=RTOL,
    atol=ATOL,
    oversample=1,
):
    """Integrate one design carrying a body model; histories at the samples.

    Parameters
    ----------
    x : ndarray, shape (4,)
        Design ``(d_s, delta, d_o, F_c)`` [m, m, m, N].
    excitation : Excitation
        Base acceleration record.
    params : SeatParameters
        Model constants; ``params.m`` is the shell plus the child [kg].
    body : BodyModel
        The child's body model (:mod:`seatmoo.body`).
    r0 : float, default 0.0
        Initial relative displacement of the pan [m]; everything starts at rest there,
        the body modes at their static positions.
    f0 : float, default 0.0
        Constant force on the pan [N], added to the suspension force.
    method : str, default "LSODA"
        :func:`scipy.integrate.solve_ivp` method.
    rtol, atol : float or tuple
        Relative tolerance; absolute tolerance of ``(r, v)``, also used for every
        mode's ``(u, w)``.
    oversample : int, default 1
        Output points per sample interval, as in :func:`reference_history`.

    Returns
    -------
    (r, v, pan_acc, body_acc, status)
        Relative displacement [m] and velocity [m/s] of the pan, absolute pan (shell)
        acceleration and the modes' mass-weighted absolute acceleration [m/s^2] at the
        samples, and the status code of :mod:`seatmoo.simulation._kernel.integrator`.
    """
    C = base_interpolant(excitation.acceleration)
    fs = float(excitation.fs)
    x = np.ascontiguousarray(x, dtype=np.float64)
    c = design_coefficients(x[0], x[1], x[2], x[3], params.as_tuple())
    B = body.coefficients(params)
    n_modes = body.n_modes
    oversample = int(oversample)
    t = np.arange((excitation.n_samples - 1) * oversample + 1) / (fs * oversample)
    y0 = np.zeros(2 + 2 * n_modes)
    y0[0] = float(r0)
    atol = np.resize(np.asarray(atol, dtype=np.float64), y0.shape[0])
    sol = solve_ivp(
        lambda tt, y: _body_rhs(tt, y, C, fs, c, B, float(f0)),
        (t[0], t[-1]),
        y0,
        method=method,
        t_eval=t,
        rtol=rtol,
        atol=atol,
        max_step=1.0 / fs,
    )
    n = t.shape[0]
    if not sol.success or sol.y.shape[1] != n or not np.isfinite(sol.y).all():
        nan = np.full(n, np.nan)
        return nan, nan, nan, nan, _kernel.STATUS_NONFINITE
    r, v = sol.y[0], sol.y[1]
    F = np.array([total_eval(ri, vi, c) for ri, vi in zip(r, v, strict=True)]) + f0
    F_modes = [
        B[1 + 3 * j] * (B[2 + 3 * j] * sol.y[2 + 2 * j] + B[3 + 3 * j] * sol.y[3 + 2 * j])
        for j in range(n_modes)
    ]
    pan_acc = (np.sum(F_modes, axis=0) - F) / B[0]
    m_modes = sum(B[1 + 3 * j] for j in range(n_modes))
    # each mode's absolute acceleration is -F_j / m_j: the weighted mean is -sum F_j / sum m_j
    body_acc = -np.sum(F_modes, axis=0) / m_modes if m_modes > 0 else pan_acc.copy()
    status = _kernel.STATUS_OK
    if np.abs(r).max() > _kernel.R_LIMIT or np.abs(v).max() > _kernel.V_LIMIT:
        status = _kernel.STATUS_OUT_OF_BOUNDS
    return r, v, pan_acc, body_acc, status


def reference_body_summary(x, excitation, params, body, *, weighting="Wk", i_start=0, **kwargs):
    """Reference summary of one design carrying a body model.

    Parameters
    ----------
    x : ndarray, shape (4,)
        Design ``(d_s, delta, d_o, F_c)`` [m, m, m, N].
    excitation : Excitation
        Base acceleration record.
    params : SeatParameters
        Model constants.
    body : BodyModel
        The child's body model.
    weighting : str, default "Wk"
        Frequency weighting of the pan and body accelerations.
    i_start : int, default 0
        First sample counted in the sums and extremes.
    **kwargs
        ``r0``, ``f0``, ``method``, ... of :func:`reference_body_history`.

    Returns
    -------
    (sum_sq_pan, r_min, r_max, status, sum_sq_body)
        Sums of the squared weighted pan and body accelerations [m^2/s^4] over samples
        ``i_start`` onwards and the extremes of ``r`` [m] over :data:`OVERSAMPLE` points
        per sample interval from there; the status code.
    """
    r, v, pan, bod, status = reference_body_history(
        x, excitation, params, body, oversample=OVERSAMPLE, **kwargs
    )
    if status != _kernel.STATUS_OK:
        return 0.0, np.nan, np.nan, status, 0.0
    pan_w = iso2631.weighted(pan[::OVERSAMPLE], excitation.fs, weighting)[i_start:]
    body_w = iso2631.weighted(bod[::OVERSAMPLE], excitation.fs, weighting)[i_start:]
    r = r[i_start * OVERSAMPLE :]  # the stroke extremes between samples too
    return (
        float(np.sum(pan_w**2)),
        float(r.min()),
        float(r.max()),
        status,
        float(np.sum(body_w**2)),
    )


@njit(cache=True)
def _rigid_base_rhs(t, y, C, fs, B):
    a_pan = base_acceleration(C, t * fs)  # the record's interpolant
    out = np.empty(y.shape[0])
    for j in range((B.shape[0] - 1) // 3):
        out[2 * j] = y[2 * j + 1]
        out[2 * j + 1] = mode_acceleration_eval(
            y[2 * j], y[2 * j + 1], B[2 + 3 * j], B[3 + 3 * j], a_pan
        )
    return out


def rigid_base_response(body, acceleration, fs, child_mass=1.0, *, rtol=RTOL, atol=1e-13):
    """The child on a rigid seat pan driven by a given acceleration: the pan force.

    The measurement of an apparent mass (Giacomin 2004): the pan moves with the imposed
    acceleration, the body modes respond, and the force the pan exerts on the child is
    ``F_pan = m_0 a_pan + sum_j m_j a_j``. Integrated with
    :func:`scipy.integrate.solve_ivp`, independently of the closed-form apparent mass.

    Parameters
    ----------
    body : BodyModel
        The child's body model.
    acceleration : array_like
        Pan acceleration [m/s^2], sampled at ``fs`` (read between samples through
        :func:`seatmoo.simulation._kernel.integrator.base_interpolant`, as every record).
    fs : float
        Sampling rate [Hz].
    child_mass : float, default 1.0
        The child's mass [kg].
    rtol, atol : float
        Solver tolerances (``atol`` on the modes' displacements [m] and velocities [m/s]).

    Returns
    -------
    force : ndarray
        Force of the pan on the child [N] at the samples.
    body_acc : ndarray
        The modes' mass-weighted absolute acceleration [m/s^2] at the samples.
    """
    from seatmoo.parameters import SeatParameters

    a = np.ascontiguousarray(acceleration, dtype=np.float64)
    C = base_interpolant(a)
    params = SeatParameters(m=body.shell_mass + float(child_mass))
    B = body.coefficients(params)
    n_modes = body.n_modes
    t = np.arange(a.shape[0]) / float(fs)
    sol = solve_ivp(
        lambda tt, y: _rigid_base_rhs(tt, y, C, float(fs), B),
        (t[0], t[-1]),
        np.zeros(2 * n_modes),
        method="DOP853",
        t_eval=t,
        rtol=rtol,
        atol=atol,
        max_step=1.0 / fs,
    )
    if not sol.success:
        raise RuntimeError(f"the rigid-base integration failed: {sol.message}")
    F_modes = [
        B[1 + 3 * j] * (B[2 + 3 * j] * sol.y[2 * j] + B[3 + 3 * j] * sol.y[2 * j + 1])
        for j in range(n_modes)
    ]
    m_0 = B[0] - body.shell_mass
    # the pan carries m_0 with it and the modes' springs and dampers push the pan down
    # by F_j, so it pushes the child up by m_0 a_pan - sum F_j (Newton on the child)
    force = m_0 * a - np.sum(F_modes, axis=0)
    m_modes = sum(B[1 + 3 * j] for j in range(n_modes))
    body_acc = -np.sum(F_modes, axis=0) / m_modes if m_modes > 0 else a.copy()
    return force, body_acc


# ------------------------------------------------------------ the seat with a controlled damper
@njit(cache=True)
def _controlled_rhs(t, y, C, fs, c, inv_m, f0, kind, cp):
    """The eight rates of the controlled seat (:mod:`seatmoo.control.laws`)."""
    a_base = base_acceleration(C, t * fs)  # the record's interpolant
    dv, dvb, ds1, ds2, ds3, Fd, _ = controlled_derivatives(
        kind, cp, y[0], y[1], y[2], y[3], y[4], y[5], a_base, c, inv_m, f0
    )
    out = np.empty(8)
    out[0] = y[1]
    out[1] = dv
    out[2] = dvb
    out[3] = ds1
    out[4] = ds2
    out[5] = ds3
    p = Fd * y[1]
    out[6] = p
    out[7] = -p if p < 0.0 else 0.0
    return out


@njit(cache=True)
def _controlled_pan(y, c, inv_m, f0, kind, cp):
    """The pan's absolute acceleration along the solution's columns ``y`` (8, n)."""
    n = y.shape[1]
    out = np.empty(n)
    for j in range(n):
        out[j] = controlled_derivatives(
            kind, cp, y[0, j], y[1, j], y[2, j], y[3, j], y[4, j], y[5, j], 0.0, c, inv_m, f0
        )[6]
    return out


def reference_controlled_summary(
    x, excitation, params, kind, cp, *, weighting="Wk", i_start=0, r0=0.0, f0=0.0,
    method="LSODA", rtol=RTOL,
):  # fmt: skip
    """Reference summary of one design with a controlled damper.

    The same equations as the compiled integrator's
    (:data:`seatmoo.simulation._kernel.control.RUN_CONTROLLED`, the laws of
    :mod:`seatmoo.control.laws`), solved by :func:`scipy.integrate.solve_ivp` with
    tight tolerances (at most one sample interval a step, so that no switch of an
    on-off law is stepped over unseen), sampled :data:`OVERSAMPLE` times per sample
    interval; the pan acceleration weighted afterwards at the record's rate.

    Parameters
    ----------
    x : ndarray, shape (4,)
        Design ``(d_s, delta, d_o, F_c)`` [m, m, m, N] (``d_o`` unused).
    excitation : Excitation
        Base acceleration record.
    params : SeatParameters
        Model constants.
    kind : int
        Controller kind (:mod:`seatmoo.control.laws`).
    cp : ndarray
        The controller's parameter row (:meth:`seatmoo.control.Controller.as_array`).
    weighting : str, default "Wk"
        Frequency weighting of the pan acceleration.
    i_start : int, default 0
        First sample counted.
    r0, f0 : float
        Initial displacement [m] (at rest) and constant force [N].
    method : str, default "LSODA"
        :func:`scipy.integrate.solve_ivp` method.
    rtol : float
        Relative tolerance.

    Returns
    -------
    (sum_sq, r_min, r_max, status, energy, energy_supplied)
        The weighted sum of squares over samples ``i_start`` on, the stroke extremes, the
        status code, and the damper's dissipated and supplied energies [J] from sample
        ``i_start`` to the end.
    """
    C = base_interpolant(excitation.acceleration)
    fs = float(excitation.fs)
    x = np.ascontiguousarray(x, dtype=np.float64)
    c = design_coefficients(x[0], x[1], x[2], x[3], params.as_tuple())
    cp = np.ascontiguousarray(cp, dtype=np.float64)
    inv_m = 1.0 / params.m
    t = np.arange((excitation.n_samples - 1) * OVERSAMPLE + 1) / (fs * OVERSAMPLE)
    y0 = np.zeros(8)
    y0[0] = float(r0)
    y0[3] = initial_actuator(int(kind), cp)
    y0[5] = float(r0)
    # tolerances: r, v as the passive reference; vb as v; the actuator state in its own
    # unit (N s/m, N or V: 1e-9 of any of them is far below what moves the pan); z, y as
    # r; the energies in J
    atol = np.array([1e-12, 1e-11, 1e-11, 1e-9, 1e-12, 1e-12, 1e-12, 1e-12])
    sol = solve_ivp(
        lambda tt, y: _controlled_rhs(tt, y, C, fs, c, inv_m, float(f0), int(kind), cp),
        (t[0], t[-1]),
        y0,
        method=method,
        t_eval=t,
        rtol=rtol,
        atol=atol,
        max_step=1.0 / fs,
    )
    n = t.shape[0]
    if not sol.success or sol.y.shape[1] != n or not np.isfinite(sol.y).all():
        return 0.0, np.nan, np.nan, _kernel.STATUS_NONFINITE, np.nan, np.nan
    r = sol.y[0]
    if np.abs(r).max() > _kernel.R_LIMIT or np.abs(sol.y[1]).max() > _kernel.V_LIMIT:
        return 0.0, np.nan, np.nan, _kernel.STATUS_OUT_OF_BOUNDS, np.nan, np.nan
    ys = np.ascontiguousarray(sol.y[:, ::OVERSAMPLE])
    acc = _controlled_pan(ys, c, inv_m, float(f0), int(kind), cp)
    acc_w = iso2631.weighted(acc, fs, weighting)[i_start:]
    rr = r[i_start * OVERSAMPLE :]
    E = ys[6, -1] - ys[6, i_start]
    Es = ys[7, -1] - ys[7, i_start]
    return float(np.sum(acc_w**2)), float(rr.min()), float(rr.max()), _kernel.STATUS_OK, E, Es
