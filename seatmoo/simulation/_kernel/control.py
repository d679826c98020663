"""Compiled integrator of the seat with a controlled damper (numba, no GIL).

A separate integrator from the passive seat's kernel
(:mod:`seatmoo.simulation._kernel.integrator`), so that the passive seat keeps its code,
its bits and its speed whatever the controllers do: ``simulate(..., control=None)``
never reaches this module. It shares everything else with the passive kernel: the force
laws (:mod:`seatmoo.forces`: spring, bumpers, friction; the orifice damper is replaced
by the controller's, :mod:`seatmoo.control.laws`), the base record's interpolant and
step plan (:mod:`seatmoo.simulation._kernel.interpolant`), the weighting filter and the
streamed objectives (:mod:`seatmoo.simulation._kernel.streams`), the stroke's turning
points, the refinement near the friction zone and the bumper thresholds
(:func:`seatmoo.simulation._kernel.integrator.interval_substeps`), and the eigenvalue
bound of the force laws (:func:`seatmoo.simulation._kernel.stiffness.eigenvalue_bound`),
to which the controller's damping is added (:func:`seatmoo.control.laws.control_eigenvalue`,
and for the MR damper its Bouc-Wen slope's rate at the step's highest voltage, step by
step); the actuator lag's own eigenvalue is a block apart, taken if larger.

Four designs at a time (:data:`GROUP` lanes, as the passive kernel), classical RK4 on the
eight states of :mod:`seatmoo.control.laws`, steps of ``L`` samples each split in
substeps: the lanes advance in lockstep, their eight friction exponentials at a stage
evaluated as two 4-lane vectors (:func:`seatmoo.simulation._kernel.exp.exp4`), and a lane
that needs fewer substeps in a step keeps its state through the others' (each lane does
exactly the operations it would do alone). The rates at a substep's end serve as the
next substep's first stage (four evaluations a substep, in one loop: the law is compiled
into it once). The integrator is compiled once for each controller kind
(:data:`RUN_CONTROLLED`): the kind is a constant of its code, its law the only one in it
(:func:`seatmoo.control.laws.family_rates`, with the semi-active command
:func:`seatmoo.control.laws.hook_command`), so that no branch on the kind is left to run
(1.19-1.59 times the passive seat's time against 1.67-2.27 with one integrator for all
the kinds, the MR damper then 11.5 against 12.8; the same bits; 28-50 s to compile each
against 54 s for the one). The
substeps per step come
from one eigenvalue bound, not from counts added; an on-off law takes
:data:`N_SWITCH` substeps in a step where it may switch. The
pan's acceleration is weighted at the step ends, the stroke extremes taken at the step
ends and at the turning points inside substeps. A design whose visited range demands
more substeps than it ran with restarts from rest with enough (as the passive kernel
does), in a later group.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from seatmoo.control.laws import (
    GROUNDHOOK,
    HOOKS,
    HYBRID,
    LQR,
    MR,
    N_STATE,
    P_HARD,
    P_SOFT,
    SH_ADD,
    SKYHOOK,
    VALVE,
    bouc_wen_rates,
    bouc_wen_ratio,
    bouc_wen_slope,
    bouc_wen_z_from,
    control_eigenvalue,
    family_rates,
    initial_actuator,
    mr_slope_rate,
    mr_step_voltage,
    switch_signal,
    switch_weights,
    switches,
)
from seatmoo.forces import (
    C_B1,
    C_B3,
    C_F_C,
    C_G1,
    C_G2,
    C_INV_V_COUL,
    C_INV_V_ST,
    C_K,
    C_STRIBECK,
    design_coefficients,
    friction_exponents,
    friction_from_exponentials,
    position_force_eval,
)
from seatmoo.simulation._kernel.exp import exp4
from seatmoo.simulation._kernel.integrator import (
    CHECK_EVERY,
    N_SUB_MAX,
    R_LIMIT,
    STATUS_NONFINITE,
    STATUS_OK,
    STATUS_OUT_OF_BOUNDS,
    STATUS_TOO_STIFF,
    V_LIMIT,
    interval_substeps,
    turning_point,
)
from seatmoo.simulation._kernel.interpolant import MIDPOINT
from seatmoo.simulation._kernel.lanes import lane_bases4, pick4
from seatmoo.simulation._kernel.stiffness import (
    AT_REST,
    eigenvalue_bound,
    substeps_for,
)
from seatmoo.simulation._kernel.streams import stream_extra, stroke_point, weigh4

_RESTART = 4
#: Designs integrated side by side (as the passive kernel's lanes).
GROUP = 4
#: Substeps of a step in which an on-off law may switch. RK4 stepping through the jump of
#: the command loses an order at the switch; measured on the reference test's records
#: (tests/simulation/test_control.py): the on-off skyhook's RS moves from the
#: reference by 0.57 % with one substep a step and by 0.14 % with four in the steps
#: where its signal may change sign (0.10 % if the relative velocity's sign changes
#: were refined too, for 50 % more time: there the force ``c v`` does not jump).
N_SWITCH = 4


@njit(cache=True, nogil=True, inline="always")
def _axpy(x, a, k):
    """The stage state ``x + a k`` of the eight states."""
    return (
        x[0] + a * k[0], x[1] + a * k[1], x[2] + a * k[2], x[3] + a * k[3],
        x[4] + a * k[4], x[5] + a * k[5], x[6] + a * k[6], x[7] + a * k[7],
    )  # fmt: skip


@njit(cache=True, nogil=True, inline="always")
def _passive_force(r, v, c, f0, e_st, e_coul):
    """Spring, bumpers, friction and the constant force [N], from the exponentials."""
    F_f = friction_from_exponentials(v, e_st, e_coul, c[C_STRIBECK], c[C_INV_V_ST], c[C_F_C])
    return position_force_eval(r, c) + F_f + f0


@njit(cache=True, nogil=True, inline="always")
def _lane_rates(family, kind, cp, y, a_t, F_rest, inv_m, gap0):
    """Rates of the eight states at ``y`` and the pan's acceleration (``gap0``: the MR
    damper's gap at the substep's start, :func:`seatmoo.control.laws.controlled_rates`;
    the law of ``family`` alone, :func:`seatmoo.control.laws.family_rates`)."""
    dv, dvb, ds1, ds2, ds3, Fd, a_pan = family_rates(
        family, kind, cp, y[0], y[1], y[2], y[3], y[4], y[5], a_t, F_rest, inv_m, gap0
    )
    p = Fd * y[1]
    return (y[1], dv, dvb, ds1, ds2, ds3, p, -p if p < 0.0 else 0.0), a_pan


@njit(cache=True, nogil=True, inline="always")
def _rates4(family, kind, cps, Y, a_t, c, inv_m, f0, W0):
    """Rates and pan accelerations of four lanes at their states ``Y`` (``W0``: the MR
    damper's gaps at the substep's start).

    The passive parts' forces as :func:`seatmoo.forces.total_from_exponentials` with the
    eight exponentials as two 4-lane vectors (:func:`seatmoo.simulation._kernel.exp.exp4`,
    within 2 units in the last place of ``math.exp``); the controlled damper's law is
    :func:`seatmoo.control.laws.controlled_rates`.
    """
    y0, y1, y2, y3 = Y
    z0, w0 = friction_exponents(y0[1], c[0][C_INV_V_ST], c[0][C_INV_V_COUL])
    z1, w1 = friction_exponents(y1[1], c[1][C_INV_V_ST], c[1][C_INV_V_COUL])
    z2, w2 = friction_exponents(y2[1], c[2][C_INV_V_ST], c[2][C_INV_V_COUL])
    z3, w3 = friction_exponents(y3[1], c[3][C_INV_V_ST], c[3][C_INV_V_COUL])
    e0, g0, e1, g1 = exp4(z0, w0, z1, w1)
    e2, g2, e3, g3 = exp4(z2, w2, z3, w3)
    F0 = _passive_force(y0[0], y0[1], c[0], f0[0], e0, g0)
    k0, A0 = _lane_rates(family, kind, cps[0], y0, a_t[0], F0, inv_m[0], W0[0])
    F1 = _passive_force(y1[0], y1[1], c[1], f0[1], e1, g1)
    k1, A1 = _lane_rates(family, kind, cps[1], y1, a_t[1], F1, inv_m[1], W0[1])
    F2 = _passive_force(y2[0], y2[1], c[2], f0[2], e2, g2)
    k2, A2 = _lane_rates(family, kind, cps[2], y2, a_t[2], F2, inv_m[2], W0[2])
    F3 = _passive_force(y3[0], y3[1], c[3], f0[3], e3, g3)
    k3, A3 = _lane_rates(family, kind, cps[3], y3, a_t[3], F3, inv_m[3], W0[3])
    return (k0, k1, k2, k3), (A0, A1, A2, A3)


@njit(cache=True, nogil=True, inline="always")
def _gap(family, x):
    """The MR damper's gap ``w = x - y`` and its ``z`` over ``z_max`` at a substep's start
    (:func:`seatmoo.control.laws.bouc_wen_ratio`); zeros for the other laws (unused)."""
    if family != MR:
        return (0.0, 0.0)
    return (x[0] - x[5], bouc_wen_ratio(x[4]))


@njit(cache=True, nogil=True, inline="always")
def _gaps(family, X):
    return (_gap(family, X[0]), _gap(family, X[1]), _gap(family, X[2]), _gap(family, X[3]))


@njit(cache=True, nogil=True, inline="always")
def _with_z(x, z0, gap0):
    """State ``x`` with the Bouc-Wen ``z`` moved from ``z0`` along the gap's move since the
    substep's start (:func:`seatmoo.control.laws.bouc_wen_z`; the bits the rates at ``x``
    took)."""
    z = bouc_wen_z_from(z0, gap0[1], (x[0] - x[5]) - gap0[0])
    return (x[0], x[1], x[2], x[3], z, x[5], x[6], x[7])


@njit(cache=True, nogil=True, inline="always")
def _finite(x):
    ok = True
    for q in range(N_STATE):
        ok = ok and math.isfinite(x[q])
    return ok


@njit(cache=True, nogil=True, inline="always")
def _may_change_sign(s, ds, Hk):
    """Whether ``s``, of rate ``ds`` in either direction, may change sign within ``Hk``
    (predicted from its rate, with a margin of 1.5)."""
    return abs(s) < 1.5 * abs(ds) * Hk


@njit(cache=True, nogil=True, inline="always")
def _may_cross(s, ds, D, Hk):
    """Whether the signal ``s``, of rate ``ds`` whose change over the step is about ``D``,
    may change sign within ``Hk``.

    Along ``s + ds t + j t^2/2`` with ``|j| <= D/Hk`` it reaches zero within the step only
    if ``|s| <= (|ds| + D/2) Hk`` where it moves towards zero (``s ds <= 0``), and only if
    ``|s| <= (D/2 - |ds|) Hk`` where it moves away and its curvature turns it back. The
    margins: 1.5 on the rate's part (as :func:`_may_change_sign`), 3 on the curvature's,
    whose ``D`` is in part the change over the previous step (the pan's acceleration at
    the step's end is not known before it): with 1.5 there, the on-off hybrid's stroke
    moved 0.62 % from the reference solver's on the test's record, 0.15 % with 3.
    """
    if s * ds <= 0.0:
        return abs(s) < 1.5 * (abs(ds) + D) * Hk
    return abs(s) < (1.5 * D - abs(ds)) * Hk


@njit(cache=True, nogil=True, inline="always")
def _lane_count(acc_rel, Hk, x, yd, a_pan, a_base, g1, g2, v_coul, n_base, family, kind, cp, lam,
                inv_m, da_pan, da_base):  # fmt: skip
    """Substeps of one lane's step.

    The passive kernel's refinements near the friction zone and the bumper thresholds;
    :data:`N_SWITCH` where an on-off law may switch inside the step (:func:`_may_cross`,
    from the change of the signal's rate over the step: ``da_base``, the base's
    acceleration's from its record, and ``da_pan``, the pan's over the previous step);
    for the MR damper the part of its eigenvalue bound that grows with the Bouc-Wen
    slope over the step (:func:`seatmoo.control.laws.mr_slope_rate`) at the highest
    voltage the step can reach (:func:`seatmoo.control.laws.mr_step_voltage`), added to
    the lane's bound ``lam``; ``yd`` is the rate of ``y`` at ``x`` (from the lane's first
    stage, which holds it).
    """
    nk = interval_substeps(acc_rel, Hk, x[0], x[1], g1, g2, v_coul, n_base, n_base)
    may_switch = False
    if switches(kind, cp):
        # a switch may fall inside the step: the law's signal may change sign. Where the
        # relative velocity changes sign the force c v is zero on either side: no jump
        # to resolve.
        s, ds = switch_signal(kind, cp, x[1], x[2], a_pan, a_base)
        w_s, w_b = switch_weights(kind, cp)
        may_switch = _may_cross(s, ds, abs(w_s) * da_pan + abs(w_b) * da_base, Hk)
        if may_switch and nk < N_SWITCH:
            nk = N_SWITCH
    if family == MR:
        # the Bouc-Wen slope dz/dw over the step: A (the loop's steep part) unless the
        # damper slides on the loading branch and its gap rate d = x' - y' keeps its sign
        # through the step (a margin of twice the velocity change the step may bring)
        z, d = x[4], x[1] - yd
        sliding = z * d > 0.0 and abs(d) > 2.0 * acc_rel * Hk
        # at the highest voltage the step can reach: the command's, unless it may switch,
        # on the pan's absolute velocity (may_switch) or on the relative velocity, whose
        # sign change also reverses the damper onto its steep branch
        reverse = _may_change_sign(x[1], acc_rel, Hk)
        u = mr_step_voltage(cp, x[3], x[1], x[2], may_switch or reverse)
        slope = bouc_wen_slope(z, sliding)
        nk = max(nk, substeps_for(Hk, lam + mr_slope_rate(cp, slope, inv_m, u)))
    return nk


@njit(cache=True, nogil=True)
def _run_group(Cs, h, L, c, m, r0, f0, kind, family, cps, sos, i_start, n, lam, lam_ctrl,
               lam_lag, on, band, EX, use_ex):  # fmt: skip
    """Four designs (lanes) side by side, each with its substeps per step ``n[q]``.

    ``lam[q]`` is the eigenvalue bound ``n[q]`` comes from: the force laws' over the range
    expected plus the controller's ``lam_ctrl[q]``, or the actuator lag's ``lam_lag[q]``
    if larger (:func:`seatmoo.control.laws.control_eigenvalue`); the MR damper adds its
    Bouc-Wen rate to it step by step.

    The lanes advance together substep by substep, so that the processor overlaps their
    four dependency chains; a lane that needs fewer substeps in a step keeps its state
    through the others' extra ones, and each lane performs exactly the operations it
    would perform alone (its result does not depend on the other lanes). ``on`` marks
    the lanes to integrate (updated: a lane stops on failure or restart). Returns per
    lane ``(sum_sq, lo, hi, status, need, lam_need, E0, E1, Es0, Es1)`` as arrays: the
    weighted sum of squares, the stroke extremes, the status (``_RESTART`` when the
    visited range needs ``need`` substeps, from the bound ``lam_need``), and the
    energies at the warmup's end and the record's end.
    """
    C0, C1, C2, C3 = Cs
    T = C0.shape[0]
    last = T - 1
    n_steps = (last + L - 1) // L
    H = L * h
    half = L // 2
    mid_col = 0 if L % 2 == 0 else MIDPOINT
    cp0, cp1, cp2, cp3 = cps
    c0, c1, c2, c3 = c
    inv_m = (1.0 / m[0], 1.0 / m[1], 1.0 / m[2], 1.0 / m[3])
    g1 = (c0[C_G1], c1[C_G1], c2[C_G1], c3[C_G1])
    g2 = (c0[C_G2], c1[C_G2], c2[C_G2], c3[C_G2])
    v_coul = (1.0 / c0[C_INV_V_COUL], 1.0 / c1[C_INV_V_COUL], 1.0 / c2[C_INV_V_COUL],
              1.0 / c3[C_INV_V_COUL])  # fmt: skip
    n_sec = sos.shape[0]
    Z1 = np.zeros((n_sec, GROUP))
    Z2 = np.zeros((n_sec, GROUP))
    sums = np.zeros(GROUP)
    lo = np.full(GROUP, np.inf)
    hi = np.full(GROUP, -np.inf)
    status = np.full(GROUP, STATUS_OK)
    need = np.zeros(GROUP, dtype=np.int64)
    E0 = np.zeros(GROUP)
    Es0 = np.zeros(GROUP)
    v_abs = np.zeros(GROUP)
    r_abs = np.array([abs(r0[0]), abs(r0[1]), abs(r0[2]), abs(r0[3])])
    seen = np.zeros((GROUP, 2))
    ks = np.zeros(GROUP, dtype=np.int64)
    lam_need = np.zeros(GROUP)
    x0 = (r0[0], 0.0, 0.0, initial_actuator(kind, cp0), 0.0, r0[0], 0.0, 0.0)
    x1 = (r0[1], 0.0, 0.0, initial_actuator(kind, cp1), 0.0, r0[1], 0.0, 0.0)
    x2 = (r0[2], 0.0, 0.0, initial_actuator(kind, cp2), 0.0, r0[2], 0.0, 0.0)
    x3 = (r0[3], 0.0, 0.0, initial_actuator(kind, cp3), 0.0, r0[3], 0.0, 0.0)
    X = (x0, x1, x2, x3)
    cps = (cp0, cp1, cp2, cp3)
    K1, A = _rates4(family, kind, cps, X, (C0[0, 0], C1[0, 0], C2[0, 0], C3[0, 0]), c, inv_m,
                    f0, _gaps(family, X))  # fmt: skip
    started = False
    A_prev = A  # the pan's accelerations at the previous step's start
    for k in range(n_steps + 1):
        if not (on[0] or on[1] or on[2] or on[3]):
            break
        i0 = k * L
        counted = i0 >= i_start
        if counted and not started:  # the energies from the first counted step end on
            for q in range(GROUP):
                E0[q], Es0[q] = X[q][6], X[q][7]
            started = True
        if i0 <= last:  # a step end on the record's grid: weighed (as the passive kernel)
            xw = weigh4(A, Z1, Z2, sos)
            if counted:
                for q in range(GROUP):
                    sums[q] += xw[q] * xw[q]
            if use_ex:
                for q in range(GROUP):
                    stream_extra(xw[q], A[q], counted, EX[q], band)
        if counted:
            for q in range(GROUP):
                lo[q] = min(lo[q], X[q][0])
                hi[q] = max(hi[q], X[q][0])
                if use_ex:
                    stroke_point(EX[q], X[q][0], g1[q])
        if k == n_steps:
            break
        span = min(L, last - i0)
        Hk = span * h
        a0 = (C0[i0, 0], C1[i0, 0], C2[i0, 0], C3[i0, 0])
        ie = i0 + span  # the base's acceleration at the step's end, from its record
        a_end = (C0[ie, 0], C1[ie, 0], C2[ie, 0], C3[ie, 0])
        for q in range(GROUP):
            if on[q]:
                ks[q] = _lane_count(
                    abs(a0[q] - A[q]), Hk, X[q], K1[q][5], A[q], a0[q], g1[q], g2[q],
                    v_coul[q], n[q], family, kind, cps[q], lam[q], inv_m[q],
                    abs(A[q] - A_prev[q]), abs(a_end[q] - a0[q]),
                )  # fmt: skip
            else:
                ks[q] = 0
        A_prev = A
        for q in range(GROUP):
            if ks[q] > 64 * N_SUB_MAX:
                status[q] = STATUS_TOO_STIFF
                need[q] = ks[q]
                on[q] = False
                ks[q] = 0
        n0, n1, n2, n3 = ks[0], ks[1], ks[2], ks[3]
        dt = (Hk / max(n0, 1), Hk / max(n1, 1), Hk / max(n2, 1), Hk / max(n3, 1))
        hdt = (0.5 * dt[0], 0.5 * dt[1], 0.5 * dt[2], 0.5 * dt[3])
        for j in range(max(max(n0, n1), max(n2, n3))):
            am, a1 = lane_bases4(Cs, i0, j, (n0, n1, n2, n3), span, L, half, mid_col)
            # the stages k2, k3, k4 and then the rates at the new state (the next
            # substep's k1) in one loop, so that the law is compiled into it once; the
            # RK4 sum k1 + 2 k2 + 2 k3 + k4 accumulated in its order (the same bits)
            Kp, S, Y, AN = K1, K1, X, A
            W0 = _gaps(family, X)
            for s in range(4):
                if s < 3:
                    frac = hdt if s < 2 else dt
                    Y = (
                        _axpy(X[0], frac[0], Kp[0]),
                        _axpy(X[1], frac[1], Kp[1]),
                        _axpy(X[2], frac[2], Kp[2]),
                        _axpy(X[3], frac[3], Kp[3]),
                    )
                else:
                    Y = (
                        _axpy(X[0], dt[0] / 6.0, S[0]),
                        _axpy(X[1], dt[1] / 6.0, S[1]),
                        _axpy(X[2], dt[2] / 6.0, S[2]),
                        _axpy(X[3], dt[3] / 6.0, S[3]),
                    )
                Kp, AN = _rates4(family, kind, cps, Y, am if s < 2 else a1, c, inv_m, f0, W0)
                if s < 3:
                    w = 2.0 if s < 2 else 1.0
                    S = (_axpy(S[0], w, Kp[0]), _axpy(S[1], w, Kp[1]), _axpy(S[2], w, Kp[2]),
                         _axpy(S[3], w, Kp[3]))  # fmt: skip
            XN, KN = Y, Kp
            if family == MR:  # z after the substep: the closed form along the gap's move
                XN = (_with_z(XN[0], X[0][4], W0[0]), _with_z(XN[1], X[1][4], W0[1]),
                      _with_z(XN[2], X[2][4], W0[2]), _with_z(XN[3], X[3][4], W0[3]))  # fmt: skip
            do = (j < n0, j < n1, j < n2, j < n3)
            if counted:
                for q in range(GROUP):
                    if do[q] and (X[q][1] > 0.0) != (XN[q][1] > 0.0):
                        tp = turning_point(X[q][0], X[q][1], XN[q][0], XN[q][1], dt[q])
                        lo[q] = min(lo[q], tp)
                        hi[q] = max(hi[q], tp)
            X = (
                XN[0] if do[0] else X[0],
                XN[1] if do[1] else X[1],
                XN[2] if do[2] else X[2],
                XN[3] if do[3] else X[3],
            )
            K1 = (
                KN[0] if do[0] else K1[0],
                KN[1] if do[1] else K1[1],
                KN[2] if do[2] else K1[2],
                KN[3] if do[3] else K1[3],
            )
            A = pick4(do, AN, A)
        xs = X
        for q in range(GROUP):  # the visited range
            v_abs[q] = max(v_abs[q], abs(xs[q][1]))
            r_abs[q] = max(r_abs[q], abs(xs[q][0]))
        if k % CHECK_EVERY == CHECK_EVERY - 1:
            for q in range(GROUP):
                if not on[q]:
                    continue
                if r_abs[q] > R_LIMIT or v_abs[q] > V_LIMIT:
                    status[q] = STATUS_OUT_OF_BOUNDS
                elif not _finite(xs[q]):
                    status[q] = STATUS_NONFINITE
                elif v_abs[q] > seen[q, 0] or r_abs[q] > seen[q, 1]:
                    seen[q, 0], seen[q, 1] = v_abs[q], r_abs[q]
                    lam_f = eigenvalue_bound(v_abs[q], r_abs[q], c[q], m[q])
                    lam_need[q] = max(lam_f + lam_ctrl[q], lam_lag[q])
                    need[q] = substeps_for(H, lam_need[q])
                    if need[q] > n[q]:
                        status[q] = _RESTART
                on[q] = status[q] == STATUS_OK
    xs = X
    E1 = np.array([X[0][6], X[1][6], X[2][6], X[3][6]])
    Es1 = np.array([X[0][7], X[1][7], X[2][7], X[3][7]])
    for q in range(GROUP):
        if on[q]:
            if not _finite(xs[q]):
                status[q] = STATUS_NONFINITE
            elif r_abs[q] > R_LIMIT or v_abs[q] > V_LIMIT:
                status[q] = STATUS_OUT_OF_BOUNDS
    return sums, lo, hi, status, need, lam_need, E0, E1, Es0, Es1


@njit(cache=True, nogil=True)
def _scanned(c, kind, cp):
    """The design's coefficients whose slopes bound the substeps, the control apart.

    For :func:`seatmoo.simulation._kernel.stiffness.eigenvalue_bound` only (the integrator
    takes the damper's force from the controller's law): the spring, the bumpers and the
    friction, with no damper, or for the orifice valve the larger of its two orifices'
    coefficients (a damper at least as steep as either).
    """
    dB, tB, dA, tA = 0.0, 0.0, 0.0, 0.0
    if kind == VALVE:
        dB = max(cp[P_SOFT], cp[P_HARD])
        tB = max(cp[P_SOFT + 1], cp[P_HARD + 1])
        dA = max(cp[P_SOFT + 2], cp[P_HARD + 2])
        tA = max(cp[P_SOFT + 3], cp[P_HARD + 3])
    return (  # in the order of seatmoo.forces.COEFFICIENTS
        c[C_K], c[C_G1], c[C_G2], c[C_B1], c[C_B3],
        dB, tB, dA, tA,  # lam_B, turb_B, lam_A, turb_A
        c[C_STRIBECK], c[C_INV_V_ST], c[C_F_C], c[C_INV_V_COUL],
    )  # fmt: skip


@njit(cache=True, nogil=True)
def _run_controlled(C, rec, h, L, X, P, kind, family, CP, r0, f0, sos, i_start, band, extra):
    """Every row of ``X`` (N, 4) with its controller row ``CP[i]`` to a trustworthy count.

    ``C`` (S, T, 7) holds the records' interpolants, ``rec`` each row's record, ``P``
    the rows' constants (:meth:`SeatParameters.as_array`), ``kind`` the controller kind
    (one for the batch) and ``family`` its :data:`seatmoo.control.laws.FAMILY`, both
    constants of the compiled code (called from an entry of :data:`RUN_CONTROLLED`),
    ``r0`` and ``f0`` the rows' initial displacement [m] and
    constant force [N]; ``extra`` (N, width) receives the streamed-objective states
    (width 0: none). Returns ``(sum_sq, r_min, r_max, status, n_sub, energy,
    energy_supplied)``: per row the weighted sum of squares, the stroke extremes, the
    status, the base substeps per step, and the damper's dissipated and supplied
    energies from the warmup's end to the record's end [J].

    Rows run four at a time (:func:`_run_group`); a row whose visited range needs more
    substeps than it ran with runs again from rest with enough, in a later group. A
    row's result depends on its own inputs alone, whatever the grouping.
    """
    N = X.shape[0]
    sum_sq = np.zeros(N)
    r_min = np.full(N, np.nan)
    r_max = np.full(N, np.nan)
    status = np.zeros(N, dtype=np.int64)
    n_sub = np.zeros(N, dtype=np.int64)
    energy = np.full(N, np.nan)
    supplied = np.full(N, np.nan)
    if N == 0:
        return sum_sq, r_min, r_max, status, n_sub, energy, supplied
    H = L * h
    use_ex = extra.shape[1] > 0
    width = max(extra.shape[1], 1)
    cz = []
    lam_ctrl = np.zeros(N)
    lam_lag = np.zeros(N)
    lam = np.zeros(N)  # each row's eigenvalue bound, of its substeps per step
    for i in range(N):
        c = design_coefficients(X[i, 0], X[i, 1], X[i, 2], X[i, 3], P[i])
        cz.append(_scanned(c, kind, CP[i]))
        lam_ctrl[i], lam_lag[i] = control_eigenvalue(kind, CP[i], 1.0 / P[i, 0])
        lam_rest = eigenvalue_bound(AT_REST, max(AT_REST, abs(r0[i])), cz[i], P[i, 0])
        lam[i] = max(lam_rest + lam_ctrl[i], lam_lag[i])
        n_sub[i] = min(substeps_for(H, lam[i]), N_SUB_MAX)
    pending = list(range(N))
    while len(pending) > 0:
        retry = []
        for g in range(0, len(pending), GROUP):
            rows = [pending[min(g + q, len(pending) - 1)] for q in range(GROUP)]
            on = np.array([g + q < len(pending) for q in range(GROUP)])
            i0, i1, i2, i3 = rows[0], rows[1], rows[2], rows[3]
            EX = np.zeros((GROUP, width))
            out = _run_group(
                (C[rec[i0]], C[rec[i1]], C[rec[i2]], C[rec[i3]]), h, L,
                (cz[i0], cz[i1], cz[i2], cz[i3]),
                (P[i0, 0], P[i1, 0], P[i2, 0], P[i3, 0]),
                (r0[i0], r0[i1], r0[i2], r0[i3]), (f0[i0], f0[i1], f0[i2], f0[i3]),
                kind, family, (CP[i0], CP[i1], CP[i2], CP[i3]), sos, i_start,
                np.array([n_sub[i0], n_sub[i1], n_sub[i2], n_sub[i3]]),
                np.array([lam[i0], lam[i1], lam[i2], lam[i3]]),
                np.array([lam_ctrl[i0], lam_ctrl[i1], lam_ctrl[i2], lam_ctrl[i3]]),
                np.array([lam_lag[i0], lam_lag[i1], lam_lag[i2], lam_lag[i3]]),
                on.copy(), band, EX, use_ex,
            )  # fmt: skip
            s, lo, hi, st, need, lam_need, E0, E1, Es0, Es1 = out
            for q in range(GROUP):
                if g + q >= len(pending):
                    break
                i = rows[q]
                if st[q] == _RESTART:
                    if need[q] >= N_SUB_MAX:
                        status[i] = STATUS_TOO_STIFF
                    else:
                        n_sub[i] = min(max(need[q], n_sub[i] + 1), N_SUB_MAX)
                        lam[i] = max(lam[i], lam_need[q])
                        retry.append(i)
                    continue
                status[i] = st[q]
                if st[q] == STATUS_OK:
                    sum_sq[i], r_min[i], r_max[i] = s[q], lo[q], hi[q]
                    energy[i], supplied[i] = E1[q] - E0[q], Es1[q] - Es0[q]
                    if use_ex:
                        extra[i, :] = EX[q]
        pending = retry
    return sum_sq, r_min, r_max, status, n_sub, energy, supplied


@njit(cache=True, nogil=True)
def _run_skyhook(C, rec, h, L, X, P, CP, r0, f0, sos, i_start, band, extra):
    return _run_controlled(
        C, rec, h, L, X, P, SKYHOOK, HOOKS, CP, r0, f0, sos, i_start, band, extra
    )


@njit(cache=True, nogil=True)
def _run_groundhook(C, rec, h, L, X, P, CP, r0, f0, sos, i_start, band, extra):
    return _run_controlled(
        C, rec, h, L, X, P, GROUNDHOOK, HOOKS, CP, r0, f0, sos, i_start, band, extra
    )


@njit(cache=True, nogil=True)
def _run_hybrid(C, rec, h, L, X, P, CP, r0, f0, sos, i_start, band, extra):
    return _run_controlled(
        C, rec, h, L, X, P, HYBRID, HOOKS, CP, r0, f0, sos, i_start, band, extra
    )


@njit(cache=True, nogil=True)
def _run_sh_add(C, rec, h, L, X, P, CP, r0, f0, sos, i_start, band, extra):
    return _run_controlled(
        C, rec, h, L, X, P, SH_ADD, HOOKS, CP, r0, f0, sos, i_start, band, extra
    )


@njit(cache=True, nogil=True)
def _run_mr(C, rec, h, L, X, P, CP, r0, f0, sos, i_start, band, extra):
    return _run_controlled(C, rec, h, L, X, P, MR, MR, CP, r0, f0, sos, i_start, band, extra)


@njit(cache=True, nogil=True)
def _run_lqr(C, rec, h, L, X, P, CP, r0, f0, sos, i_start, band, extra):
    return _run_controlled(C, rec, h, L, X, P, LQR, LQR, CP, r0, f0, sos, i_start, band, extra)


@njit(cache=True, nogil=True)
def _run_valve(C, rec, h, L, X, P, CP, r0, f0, sos, i_start, band, extra):
    return _run_controlled(C, rec, h, L, X, P, VALVE, VALVE, CP, r0, f0, sos, i_start, band, extra)


#: The compiled integrator of each controller kind: :func:`_run_controlled` with the kind
#: and its family constants of the compiled code (the signature without them), so that
#: it carries its own law alone (:func:`seatmoo.control.laws.family_rates`) and its
#: branches on the kind are settled when it is compiled. Each is compiled (and cached)
#: on its first use.
RUN_CONTROLLED = {
    SKYHOOK: _run_skyhook,
    GROUNDHOOK: _run_groundhook,
    HYBRID: _run_hybrid,
    SH_ADD: _run_sh_add,
    MR: _run_mr,
    LQR: _run_lqr,
    VALVE: _run_valve,
}


@njit(cache=True, nogil=True)
def mr_sine_loop(t_end, fs, amplitude, frequency, voltage, scale, substeps):
    """The MR damper's force [N] along ``x = amplitude sin(2 pi frequency t)`` at ``fs``.

    RK4 on ``(y, z)`` of :func:`seatmoo.control.laws.bouc_wen_rates` at ``substeps``
    per output interval, from rest (``y = z = 0``) at a constant voltage.
    """
    n = int(round(t_end * fs)) + 1
    t = np.arange(n) / fs
    F = np.zeros(n)
    w = 2.0 * math.pi * frequency
    y = 0.0
    z = 0.0
    dt = 1.0 / (fs * substeps)
    for i in range(n):
        ti = t[i]
        F[i] = bouc_wen_rates(amplitude * math.sin(w * ti), amplitude * w * math.cos(w * ti),
                              y, z, voltage, scale)[2]  # fmt: skip
        if i == n - 1:
            break
        for j in range(substeps):
            t0 = ti + j * dt
            x0, v0 = amplitude * math.sin(w * t0), amplitude * w * math.cos(w * t0)
            th = t0 + 0.5 * dt
            xh, vh = amplitude * math.sin(w * th), amplitude * w * math.cos(w * th)
            t1 = t0 + dt
            x1, v1 = amplitude * math.sin(w * t1), amplitude * w * math.cos(w * t1)
            a1, b1, _ = bouc_wen_rates(x0, v0, y, z, voltage, scale)
            a2, b2, _ = bouc_wen_rates(
                xh, vh, y + 0.5 * dt * a1, z + 0.5 * dt * b1, voltage, scale
            )
            a3, b3, _ = bouc_wen_rates(
                xh, vh, y + 0.5 * dt * a2, z + 0.5 * dt * b2, voltage, scale
            )
            a4, b4, _ = bouc_wen_rates(x1, v1, y + dt * a3, z + dt * b3, voltage, scale)
            y += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
            z += dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
    return t, F
