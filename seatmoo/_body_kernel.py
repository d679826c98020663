"""Compiled batch integrator of the seat carrying a biodynamic child (numba, no GIL).

The code path of :mod:`seatmoo._kernel` for a load with one body mode
(:mod:`seatmoo.body`): four states per design, ``(r, v)`` of the seat pan relative to the
base and ``(u, w)`` of the body mode relative to the pan, with the equations written once
in :func:`seatmoo.body.mode_force_eval`, :func:`seatmoo.body.mode_acceleration_eval` and
:func:`seatmoo.body.pan_acceleration_eval`. The rules are the rigid kernel's, with its
constants: classical RK4 with ``n_sub`` substeps per sample interval, more where the
velocity may sweep through the friction's sharp zone or the stroke may cross a bumper
threshold; the substep count chosen from the trajectory (checked every
:data:`seatmoo._kernel.CHECK_EVERY` samples, restart from rest with more substeps when
the visited range demands it) so that ``dt |lambda| <= Z_TARGET``; designs in pairs with
interleaved stages, each performing the same operations whatever its partner.

The eigenvalue bound now covers the coupled system. With the force laws' largest chord
slopes ``s_v = max |dF/dv|`` and ``s_r = max |dF/dr|`` over the visited range, the
linearised system ``M x'' + C x' + K x = 0`` in the coordinates of the rigid mass ``m_r``
and the mode mass ``m_1`` has, for an eigenvector ``x`` normalised in ``M``, ``lambda^2 +
lambda x* C~ x + x* K~ x = 0`` with ``C~ = M^-1/2 C M^-1/2``, ``K~`` alike; hence
``|lambda| <= ||C~|| + sqrt(||K~||)``, the 2x2 symmetric matrices' largest eigenvalues

    C~ = [[(s_v + c_1)/m_r, -c_1/sqrt(m_r m_1)], [., c_1/m_1]],   K~ likewise with s_r, k_1,

which reduces to the rigid kernel's ``s_v/m + sqrt(s_r/m)`` for ``m_1 = 0``. The body
mode's own eigenvalue (``|lambda| ~ 2 pi 7 Hz``) and the lighter mass the suspension
acts on (``m_r``, not ``m``) both enter it.

At every sample the pan acceleration is pushed through the weighting filter (SEAT, as
ISO 10326-1 measures it) and so is the body's absolute acceleration ``-(omega^2 u +
2 zeta omega w)``; both go through the rigid kernel's :func:`seatmoo._kernel.accumulate`
(the stroke through its :func:`seatmoo._kernel.stroke_point`), which accumulates the
squares and, given the streamed-objective states (:func:`seatmoo._kernel.extra_state`,
one for the pan and one for the body, each only when objectives of it are asked for),
the extra objectives; without them (None) numba compiles the batch apart with those
branches removed. The drivers that build the inputs
and call the kernel are :mod:`seatmoo._body_batch`.

Gravity needs nothing of its own: with ``u`` measured from the mode's static sag
``-g / omega_1^2`` the weights of the modes join the constant force on the pan,
``f_0 = m g - F_pre`` (see :func:`seatmoo.simulation.simulate_batch`, Notes), and a
design starts at rest at its static equilibrium ``r_0`` with ``u = u' = 0``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from seatmoo._kernel import (
    CHECK_EVERY,
    FRICTION_ZONE,
    MIDPOINT,
    N_KINK,
    N_SUB_MAX,
    R_LIMIT,
    STATUS_NONFINITE,
    STATUS_OK,
    STATUS_OUT_OF_BOUNDS,
    STATUS_RESTART,
    STATUS_TOO_STIFF,
    SWEEP_FRACTION,
    V_LIMIT,
    Z_TARGET,
    accumulate,
    base_at,
    max_chord_slope,
    rk4_combine,
    stroke_point,
    turning_point,
)
from seatmoo.body import mode_acceleration_eval, mode_force_eval, pan_acceleration_eval
from seatmoo.forces import (
    design_coefficients,
    total_eval,
    velocity_force_eval,
)

_N_SCAN = 48
_AT_REST = 1e-6


@njit(cache=True, nogil=True)
def _velocity_slope_outside(vmax, c):
    """Largest chord slope of damper + friction for ``|v|`` between the edge of the
    friction's sharp zone, ``FRICTION_ZONE V_coul``, and ``vmax`` (at least 1.5 times
    the edge, so that the laws just outside the zone are always scanned)."""
    lo = FRICTION_ZONE / c[12]
    hi = max(vmax, 1.5 * lo)
    best = 0.0
    for side in (-1.0, 1.0):
        x_prev = side * lo
        f_prev = velocity_force_eval(x_prev, c)
        for j in range(1, _N_SCAN + 1):
            x = side * (lo + (hi - lo) * j / _N_SCAN)
            f = velocity_force_eval(x, c)
            s = abs((f - f_prev) / (x - x_prev))
            if s > best:
                best = s
            x_prev = x
            f_prev = f
    return best


@njit(cache=True, nogil=True)
def _sym2_max(a, b, e):
    """Largest eigenvalue of the symmetric matrix ``[[a, b], [b, e]]``."""
    half = 0.5 * (a - e)
    return 0.5 * (a + e) + math.sqrt(half * half + b * b)


@njit(cache=True, nogil=True)
def coupled_eigenvalue_bound(s_v, s_r, m_r, m_1, w2, d):
    """Bound on ``|lambda|`` of the seat + body mode linearisation [1/s].

    ``s_v``, ``s_r``: suspension slopes [N s/m], [N/m]; ``m_r``, ``m_1``: rigid and mode
    masses [kg]; ``w2 = omega_1^2`` [1/s^2], ``d = 2 zeta_1 omega_1`` [1/s].
    """
    ratio = math.sqrt(m_1 / m_r)
    c_max = _sym2_max((s_v + m_1 * d) / m_r, -d * ratio, d)
    k_max = _sym2_max((s_r + m_1 * w2) / m_r, -w2 * ratio, w2)
    return c_max + math.sqrt(k_max)


@njit(cache=True, nogil=True)
def required_substeps_body(h, vmax, rmax, c, body):
    """Substeps per interval ``h`` keeping ``dt |lambda| <= Z_TARGET`` over the range.

    ``body`` is ``(m_r, m_1, omega_1^2, 2 zeta_1 omega_1)``; the 10 % margin on the
    visited range is the rigid kernel's. Returns ``(n_zone, n_out)``: the count for
    intervals that may reach the friction's sharp zone (all slopes of the visited
    range) and for intervals that stay outside it (the velocity slopes outside the
    zone only: there the friction's tanh is flat to within ``1 - tanh(3)^2 = 1 %``).
    """
    s_r = max_chord_slope(1.1 * rmax, c, False)
    m_r, m_1, w2, d = body[0], body[1], body[2], body[3]
    lam = coupled_eigenvalue_bound(max_chord_slope(1.1 * vmax, c, True), s_r, m_r, m_1, w2, d)
    lam_out = coupled_eigenvalue_bound(
        _velocity_slope_outside(1.1 * vmax, c), s_r, m_r, m_1, w2, d
    )
    n_zone = max(1, int(math.ceil(h * lam / Z_TARGET)))
    n_out = max(1, int(math.ceil(h * lam_out / Z_TARGET)))
    return n_zone, min(n_out, n_zone)


@njit(cache=True, nogil=True, inline="always")
def _feed(pan, body, zp1, zp2, zb1, zb2, sos, s_pan, s_body, count, ex, eb, band):
    """Feed one pan and one body acceleration sample [m/s^2] to their accumulated sums.

    Both go through the rigid kernel's :func:`seatmoo._kernel.accumulate`: the
    weighting filter and its sum of squares, and, with the streamed-objective states
    ``ex`` (pan) and ``eb`` (body) of :func:`seatmoo._kernel.extra_state`, the extras
    (None: SEAT only, the branches pruned at compile time).
    """
    s_pan = accumulate(pan, zp1, zp2, sos, s_pan, count, ex, band)
    s_body = accumulate(body, zb1, zb2, sos, s_body, count, eb, band)
    return s_pan, s_body


@njit(cache=True, nogil=True, inline="always")
def _interval_substeps(a_k, h, a_pan, r, v, c, v_coul, n_sub, n_out):
    """Substeps of one step of length ``h``, by the rigid kernel's rules (relative
    acceleration ``a_pan - a_base``); ``n_out`` where the step cannot reach the friction
    zone."""
    n_k = n_out
    acc_rel = abs(a_pan - a_k)
    sweep = acc_rel * h
    if abs(v) - sweep < FRICTION_ZONE * v_coul:
        n_k = max(n_sub, min(N_SUB_MAX, int(math.ceil(sweep / (SWEEP_FRACTION * v_coul)))))
    reach = 1.5 * (abs(v) * h + 0.5 * acc_rel * h * h)
    if abs(abs(r) - c[1]) < reach or abs(abs(r) - c[2]) < reach:
        n_k = max(n_k, N_KINK)
    return n_k


@njit(cache=True, nogil=True, inline="always")
def _pan(r, v, u, w, c, f0, inv_mr, m1, w2, d):
    """Pan acceleration at a state [m/s^2]."""
    return pan_acceleration_eval(
        total_eval(r, v, c) + f0, mode_force_eval(u, w, m1, w2, d), inv_mr
    )


@njit(cache=True, nogil=True, inline="always")
def _stage(r, v, u, w, kr, kv, ku, kw, frac, a_t, c, f0, inv_mr, m1, w2, d):
    """RK4 stage slope at ``state + frac k``: ``(r', v', u', w')``."""
    vs = v + frac * kv
    us = u + frac * ku
    ws = w + frac * kw
    a_pan = _pan(r + frac * kr, vs, us, ws, c, f0, inv_mr, m1, w2, d)
    return vs, a_pan - a_t, ws, mode_acceleration_eval(us, ws, w2, d, a_pan)


@njit(cache=True, nogil=True, inline="always")
def _check(k, n_steps, H, r, v, u, P, v_abs, r_abs, checked, c, body, n_sub, n_out):
    """Status after a step and the substeps needed (as the rigid kernel's).

    Returns ``(status, needed_zone, needed_out, checked)``.
    """
    if not (math.isfinite(r) and math.isfinite(v) and math.isfinite(u) and math.isfinite(P)):
        return STATUS_NONFINITE, 0, 0, checked
    if r_abs > R_LIMIT or v_abs > V_LIMIT:
        return STATUS_OUT_OF_BOUNDS, 0, 0, checked
    if (k % CHECK_EVERY == CHECK_EVERY - 1 or k == n_steps - 1) and (
        v_abs > checked[0] or r_abs > checked[1]
    ):
        checked = (v_abs, r_abs)
        need_zone, need_out = required_substeps_body(H, v_abs, r_abs, c, body)
        if need_zone > n_sub or need_out > n_out:
            return STATUS_RESTART, need_zone, need_out, checked
    return STATUS_OK, 0, 0, checked


@njit(cache=True, nogil=True)
def run_pair_body(
    CA, CB, h, L, Q, cA, cB, bA, bB, r0A, r0B, f0A, f0B, sos, nA, nB, oA, oB,
    active_B, i_start, out, band, exA, exB, ebA, ebB,
):  # fmt: skip
    """Integrate two designs carrying the child side by side (see the module notes).

    As :func:`seatmoo._kernel.run_pair` (records as interpolants ``CA``, ``CB``; steps
    of ``L`` samples feeding the weighting ``Q`` times; stroke extremes of the continuous
    trajectory through the cubic Hermite reading of :func:`turning_point`), with the body mode:
    ``bA``, ``bB`` are ``(m_r, m_1, omega_1^2, 2 zeta_1 omega_1)``; ``nA``, ``oA`` the
    substeps of steps that may reach the friction zone and of those that cannot. Returns
    per design ``(sum_sq_pan, lo, hi, status, need_zone, need_out, sum_sq_body)``, A's
    then B's. If ``out`` has shape ``(4, T)`` (use with ``L = Q = 1``), design A's ``r``,
    ``v``, pan and body accelerations are written at every sample. ``exA``, ``exB``
    receive the designs' streamed-objective states of the pan acceleration and the
    stroke, ``ebA``, ``ebB`` those of the body acceleration (the rigid kernel's
    :func:`seatmoo._kernel.accumulate` and :func:`seatmoo._kernel.stroke_point`,
    ``band`` the band pass of the filter rate); None for the pan's pair or the body's
    pair (or both) leaves those out (compiled apart, the branches pruned).
    """
    if exA is not None:  # pruned at compile time when None
        exA[:] = 0.0
        exB[:] = 0.0
    if ebA is not None:
        ebA[:] = 0.0
        ebB[:] = 0.0
    T = CA.shape[0]
    last = T - 1
    n_steps = (last + L - 1) // L
    record = out.shape[0] == 4 and out.shape[1] == T
    inv_mA, m1A, w2A, dA = 1.0 / bA[0], bA[1], bA[2], bA[3]
    inv_mB, m1B, w2B, dB = 1.0 / bB[0], bB[1], bB[2], bB[3]
    n_sec = sos.shape[0]
    zpA1, zpA2, zbA1, zbA2 = np.zeros(n_sec), np.zeros(n_sec), np.zeros(n_sec), np.zeros(n_sec)
    zpB1, zpB2, zbB1, zbB2 = np.zeros(n_sec), np.zeros(n_sec), np.zeros(n_sec), np.zeros(n_sec)
    rA, rB = r0A, r0B
    vA = vB = uA = uB = wA = wB = 0.0
    PA = _pan(rA, 0.0, 0.0, 0.0, cA, f0A, inv_mA, m1A, w2A, dA)
    PB = _pan(rB, 0.0, 0.0, 0.0, cB, f0B, inv_mB, m1B, w2B, dB)
    sA = sB = qA = qB = 0.0
    loA = loB = np.inf
    hiA = hiB = -np.inf
    vmA = vmB = 0.0
    rmA, rmB = abs(r0A), abs(r0B)
    stA, needA, needoA = STATUS_OK, 0, 0
    stB, needB, needoB = STATUS_OK, 0, 0
    seenA = seenB = (0.0, 0.0)
    vcA, vcB = 1.0 / cA[12], 1.0 / cB[12]
    H = L * h
    half = L // 2
    mid_col = 0 if L % 2 == 0 else MIDPOINT
    nA, nB = -(-nA // Q) * Q, -(-nB // Q) * Q  # whole substeps between filter points
    oA, oB = -(-oA // Q) * Q, -(-oB // Q) * Q
    dt_oA, dt_oB = H / oA, H / oB
    onA, onB = True, active_B
    for k in range(n_steps + 1):
        i0 = k * L
        on_grid = i0 <= last
        counted = i0 >= i_start
        if onA:
            if on_grid:
                bodyA = -(w2A * uA + dA * wA)
                sA, qA = _feed(
                    PA, bodyA, zpA1, zpA2, zbA1, zbA2, sos, sA, qA, counted, exA,
                    ebA, band,
                )  # fmt: skip
            if counted:
                loA = min(loA, rA)
                hiA = max(hiA, rA)
                stroke_point(exA, rA, cA[1])
            if record:
                out[0, k] = rA
                out[1, k] = vA
                out[2, k] = PA
                out[3, k] = -(w2A * uA + dA * wA)
        if onB:
            if on_grid:
                bodyB = -(w2B * uB + dB * wB)
                sB, qB = _feed(
                    PB, bodyB, zpB1, zpB2, zbB1, zbB2, sos, sB, qB, counted, exB,
                    ebB, band,
                )  # fmt: skip
            if counted:
                loB = min(loB, rB)
                hiB = max(hiB, rB)
                stroke_point(exB, rB, cB[1])
        if k == n_steps or not (onA or onB):
            break
        span = min(L, last - i0)
        Hk = span * h
        a0A = CA[i0, 0]
        a0B = CB[i0, 0]
        kA = _interval_substeps(a0A, Hk, PA, rA, vA, cA, vcA, nA, oA) if onA else 0
        kB = _interval_substeps(a0B, Hk, PB, rB, vB, cB, vcB, nB, oB) if onB else 0
        pA = pB = 1
        if Q > 1:
            kA, kB = -(-kA // Q) * Q, -(-kB // Q) * Q
            pA, pB = max(kA // Q, 1), max(kB // Q, 1)
        dtA = dt_oA if (kA == oA and span == L) else Hk / max(kA, 1)
        dtB = dt_oB if (kB == oB and span == L) else Hk / max(kB, 1)
        for j in range(max(kA, kB)):
            doA = j < kA
            doB = j < kB
            if doA:
                if kA == 1 and span == L:  # one substep a step: tabulated values
                    amA, a1A = CA[i0 + half, mid_col], CA[i0 + L, 0]
                else:
                    duA = span / kA
                    amA = base_at(CA, i0, (j + 0.5) * duA, span)
                    a1A = base_at(CA, i0, (j + 1.0) * duA, span)
                k1r_A, k1v_A = vA, PA - a0A
                k1u_A, k1w_A = wA, mode_acceleration_eval(uA, wA, w2A, dA, PA)
            if doB:
                if kB == 1 and span == L:
                    amB, a1B = CB[i0 + half, mid_col], CB[i0 + L, 0]
                else:
                    duB = span / kB
                    amB = base_at(CB, i0, (j + 0.5) * duB, span)
                    a1B = base_at(CB, i0, (j + 1.0) * duB, span)
                k1r_B, k1v_B = vB, PB - a0B
                k1u_B, k1w_B = wB, mode_acceleration_eval(uB, wB, w2B, dB, PB)
            if doA:
                k2r_A, k2v_A, k2u_A, k2w_A = _stage(
                    rA, vA, uA, wA, k1r_A, k1v_A, k1u_A, k1w_A, 0.5 * dtA, amA,
                    cA, f0A, inv_mA, m1A, w2A, dA,
                )  # fmt: skip
            if doB:
                k2r_B, k2v_B, k2u_B, k2w_B = _stage(
                    rB, vB, uB, wB, k1r_B, k1v_B, k1u_B, k1w_B, 0.5 * dtB, amB,
                    cB, f0B, inv_mB, m1B, w2B, dB,
                )  # fmt: skip
            if doA:
                k3r_A, k3v_A, k3u_A, k3w_A = _stage(
                    rA, vA, uA, wA, k2r_A, k2v_A, k2u_A, k2w_A, 0.5 * dtA, amA,
                    cA, f0A, inv_mA, m1A, w2A, dA,
                )  # fmt: skip
            if doB:
                k3r_B, k3v_B, k3u_B, k3w_B = _stage(
                    rB, vB, uB, wB, k2r_B, k2v_B, k2u_B, k2w_B, 0.5 * dtB, amB,
                    cB, f0B, inv_mB, m1B, w2B, dB,
                )  # fmt: skip
            if doA:
                k4r_A, k4v_A, k4u_A, k4w_A = _stage(
                    rA, vA, uA, wA, k3r_A, k3v_A, k3u_A, k3w_A, dtA, a1A,
                    cA, f0A, inv_mA, m1A, w2A, dA,
                )  # fmt: skip
            if doB:
                k4r_B, k4v_B, k4u_B, k4w_B = _stage(
                    rB, vB, uB, wB, k3r_B, k3v_B, k3u_B, k3w_B, dtB, a1B,
                    cB, f0B, inv_mB, m1B, w2B, dB,
                )  # fmt: skip
            if doA:
                r_newA = rk4_combine(rA, dtA, k1r_A, k2r_A, k3r_A, k4r_A)
                v_newA = rk4_combine(vA, dtA, k1v_A, k2v_A, k3v_A, k4v_A)
                if counted and (vA > 0.0) != (v_newA > 0.0):
                    x = turning_point(rA, vA, r_newA, v_newA, dtA)
                    loA = min(loA, x)
                    hiA = max(hiA, x)
                uA = rk4_combine(uA, dtA, k1u_A, k2u_A, k3u_A, k4u_A)
                wA = rk4_combine(wA, dtA, k1w_A, k2w_A, k3w_A, k4w_A)
                rA, vA, a0A = r_newA, v_newA, a1A
                PA = _pan(rA, vA, uA, wA, cA, f0A, inv_mA, m1A, w2A, dA)
                if Q > 1 and (j + 1) % pA == 0 and j + 1 < kA:
                    bodyA = -(w2A * uA + dA * wA)
                    sA, qA = _feed(
                        PA, bodyA, zpA1, zpA2, zbA1, zbA2, sos, sA, qA, counted, exA,
                        ebA, band,
                    )  # fmt: skip
            if doB:
                r_newB = rk4_combine(rB, dtB, k1r_B, k2r_B, k3r_B, k4r_B)
                v_newB = rk4_combine(vB, dtB, k1v_B, k2v_B, k3v_B, k4v_B)
                if counted and (vB > 0.0) != (v_newB > 0.0):
                    x = turning_point(rB, vB, r_newB, v_newB, dtB)
                    loB = min(loB, x)
                    hiB = max(hiB, x)
                uB = rk4_combine(uB, dtB, k1u_B, k2u_B, k3u_B, k4u_B)
                wB = rk4_combine(wB, dtB, k1w_B, k2w_B, k3w_B, k4w_B)
                rB, vB, a0B = r_newB, v_newB, a1B
                PB = _pan(rB, vB, uB, wB, cB, f0B, inv_mB, m1B, w2B, dB)
                if Q > 1 and (j + 1) % pB == 0 and j + 1 < kB:
                    bodyB = -(w2B * uB + dB * wB)
                    sB, qB = _feed(
                        PB, bodyB, zpB1, zpB2, zbB1, zbB2, sos, sB, qB, counted, exB,
                        ebB, band,
                    )  # fmt: skip
        if onA:
            vmA = max(vmA, abs(vA))
            rmA = max(rmA, abs(rA))
            stA, needA, needoA, seenA = _check(
                k, n_steps, H, rA, vA, uA, PA, vmA, rmA, seenA, cA, bA, nA, oA
            )
            onA = stA == STATUS_OK
        if onB:
            vmB = max(vmB, abs(vB))
            rmB = max(rmB, abs(rB))
            stB, needB, needoB, seenB = _check(
                k, n_steps, H, rB, vB, uB, PB, vmB, rmB, seenB, cB, bB, nB, oB
            )
            onB = stB == STATUS_OK
    return sA, loA, hiA, stA, needA, needoA, qA, sB, loB, hiB, stB, needB, needoB, qB


@njit(cache=True, nogil=True, inline="always")
def _settle(q, res, sum_sq, r_min, r_max, status, n_sub, n_out, again, body_sq):
    """Record design ``q``'s run ``res``, or queue it again with more substeps.

    The rigid kernel's rule on both counts: a restart takes what the visited range
    needs (at least one more substep on the count that was short); a run that blew up
    tells nothing about the range it needs, so both counts are multiplied by four.
    """
    s, lo, hi, st, need, need_out, sb = res
    if st == STATUS_OK:
        sum_sq[q], r_min[q], r_max[q], status[q], body_sq[q] = s, lo, hi, STATUS_OK, sb
        return
    if n_sub[q] >= N_SUB_MAX:
        status[q] = STATUS_TOO_STIFF if st == STATUS_RESTART else st
        return
    if st == STATUS_RESTART:
        zone, outside = max(need, n_sub[q]), max(need_out, n_out[q])
        if zone == n_sub[q] and outside == n_out[q]:
            zone += 1
    else:
        zone, outside = 4 * n_sub[q], 4 * n_out[q]
    n_sub[q] = min(zone, N_SUB_MAX)
    n_out[q] = min(outside, n_sub[q])
    again[q] = True


@njit(cache=True, nogil=True)
def _rows(states, i, j):
    """Rows ``i`` and ``j`` of streamed-objective ``states``, or ``(None, None)``.

    A function of its own so that numba compiles the None case apart: the pair kernel
    then receives None and its ``is None`` branches are pruned.
    """
    if states is None:
        return None, None
    return states[i], states[j]


@njit(cache=True, nogil=True)
def run_batch_body(C, rec, h, L, Q, X, P, Bd, r0, f0, sos, i_start, out, band, extra, extra_b):
    """Run every row of ``X`` carrying its body mode ``Bd[i]`` to a trustworthy substep count.

    As :func:`seatmoo._kernel.run_batch` (``C``: the records' interpolants; ``L``, ``Q``
    of :func:`seatmoo._kernel.step_plan`), with ``Bd`` (N, 4) rows ``(m_r, m_1,
    omega_1^2, 2 zeta_1 omega_1)`` (:meth:`seatmoo.body.BodyModel.coefficients` for one
    mode). Returns ``(sum_sq_pan, r_min, r_max, status, n_sub, sum_sq_body)`` per row
    (``n_sub``: the substeps of the steps that may reach the friction zone); ``out`` of
    shape (4, T) receives the first row's histories (use with ``N = 1``, ``L = Q = 1``).
    ``extra`` and ``extra_b`` are (N, :func:`seatmoo._kernel.extra_state`): row ``i``
    receives design ``i``'s streamed-objective states of the pan (with the stroke's
    contact count) and of the body acceleration through the band pass ``band``; either
    may be None for none (a separate compilation without that work; both None: SEAT,
    RS and the body's weighted r.m.s. only).
    """
    N = X.shape[0]
    coefs = [design_coefficients(X[i, 0], X[i, 1], X[i, 2], X[i, 3], P[i]) for i in range(N)]
    sum_sq = np.zeros(N)
    body_sq = np.zeros(N)
    r_min = np.full(N, np.nan)
    r_max = np.full(N, np.nan)
    status = np.full(N, STATUS_OK)
    H = L * h
    n_sub = np.empty(N, dtype=np.int64)
    n_out = np.empty(N, dtype=np.int64)
    for i in range(N):
        r_init = max(_AT_REST, abs(r0[i]))
        zone, outside = required_substeps_body(H, _AT_REST, r_init, coefs[i], Bd[i])
        n_sub[i] = min(zone, N_SUB_MAX)
        n_out[i] = min(outside, n_sub[i])
    # Partners of similar substep counts keep both interleaved chains busy; the results
    # do not depend on the pairing (each design performs its own operations).
    queue = np.argsort(n_sub * (N_SUB_MAX + 1) + n_out, kind="mergesort")
    while queue.shape[0] > 0:
        again = np.zeros(N, dtype=np.bool_)
        for g in range(0, queue.shape[0], 2):
            i = queue[g]
            pair = g + 1 < queue.shape[0]
            j = queue[g + 1] if pair else i
            exA, exB = _rows(extra, i, j)  # (None, None): pruned at compile time
            ebA, ebB = _rows(extra_b, i, j)
            res = run_pair_body(
                C[rec[i]], C[rec[j]], h, L, Q, coefs[i], coefs[j], Bd[i], Bd[j], r0[i],
                r0[j], f0[i], f0[j], sos, n_sub[i], n_sub[j], n_out[i], n_out[j], pair,
                i_start, out, band, exA, exB, ebA, ebB,
            )  # fmt: skip
            sA, loA, hiA, stA, nzA, noA, qA, sB, loB, hiB, stB, nzB, noB, qB = res
            resA = (sA, loA, hiA, stA, nzA, noA, qA)
            _settle(i, resA, sum_sq, r_min, r_max, status, n_sub, n_out, again, body_sq)
            if pair:
                resB = (sB, loB, hiB, stB, nzB, noB, qB)
                _settle(j, resB, sum_sq, r_min, r_max, status, n_sub, n_out, again, body_sq)
        queue = np.nonzero(again)[0]
        queue = queue[np.argsort(n_sub[queue] * (N_SUB_MAX + 1) + n_out[queue], kind="mergesort")]
    return sum_sq, r_min, r_max, status, n_sub, body_sq
