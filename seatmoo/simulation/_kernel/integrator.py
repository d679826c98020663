"""Compiled batch integrator of the seat model (numba, no GIL).

Each design runs from rest over the whole base-acceleration record: classical
fourth-order Runge-Kutta on ``r' = v, v' = a_pan - a_base(t)``, with the seat-pan
acceleration ``a_pan = -(F(r, v) + f0)/m`` of the rigid mass, or, for a seat carrying a
child with one body mode (:mod:`seatmoo.body`), on the two more states ``(u, w)`` of the
mode relative to the pan, with :func:`seatmoo.body.pan_acceleration_eval` and
:func:`seatmoo.body.mode_acceleration_eval`. The base acceleration between samples is the
record's band-limited reconstruction by local quintic Lagrange interpolation
(:func:`base_interpolant`, six samples around each interval), not a straight line, so
that the motion is driven by the signal the samples stand for. The integration advances
in *steps* of ``L`` samples (``L`` of :func:`step_plan`, a step of at most 5 ms whatever
the record's rate), each split into ``n_sub`` equal substeps (more near a kink of the
force laws). After every full step the pan acceleration (and the body's, with a body
mode) is pushed through the frequency-weighting filter designed for the step rate
(second-order sections, transposed direct form II, the coefficients of
:func:`seatmoo.iso2631.weighting_sos`) and its square accumulated. The stroke extremes
are those of the continuous trajectory: at the step ends, and inside any substep where
the velocity changes sign, at the extremum of the cubic Hermite interpolant of ``r``
(:func:`turning_point`). Memory is O(T) for the input record and O(1) per design: no
design-by-time array exists.

Designs run in groups of four (:data:`GROUP`, :func:`run_group`): the four *lanes*
advance stage by stage, so that the processor overlaps four independent dependency
chains, and the eight exponentials of the friction laws at a stage are evaluated as two
4-lane vectors (:func:`seatmoo.simulation._kernel.exp.exp4`, within 2 units in the last place of
``math.exp``). One integrator serves both loads: the body mode's terms sit in branches
on ``B is None`` that numba prunes when it compiles the rigid case. The substep count is
chosen per design from the trajectory itself: every :data:`CHECK_EVERY` steps, the
largest slopes ``|dF/dv|`` and ``|dF/dr|`` of the force laws over the velocity and
displacement range visited so far bound the local eigenvalues
(:mod:`seatmoo.simulation._kernel.stiffness`); if ``H/n_sub * |lambda|`` exceeds
:data:`seatmoo.simulation._kernel.stiffness.Z_TARGET`, the design restarts from rest with enough
substeps. A design's final run therefore satisfies the step limit over its whole trajectory. Every
choice depends on the design alone, a lane that needs fewer substeps than another in a step keeps
its state through the others' extra substeps, and each design performs the same floating-point
operations whatever the other lanes, so results are identical however the designs are chunked,
ordered or grouped.

The pan acceleration is fed to the weighting filter at the step ends (:func:`weigh4`,
the four lanes at once) and at the filter points inside a step of a slow record
(:func:`weigh`, lane by lane, by :func:`seatmoo.simulation._kernel.streams.feed_row`). The
objectives beyond SEAT and RS (VDV, MTVV, peak, 4-10 Hz band r.m.s., end-stop contact)
are streamed from each weighted point by :func:`stream_extra` and :func:`stroke_point`
into a per-design state (:func:`extra_state`: a few scalars, the band filter's states
and, for MTVV, a ring of one running window), for the pan and for the body; without
that state (``None``) numba compiles the batch apart with those branches removed.

Gravity needs nothing of its own: with ``u`` measured from the mode's static sag
``-g / omega_1^2`` the weights of the modes join the constant force on the pan, ``f0 =
m g - F_pre`` (see :func:`seatmoo.simulation.core.simulate_batch`, Notes), and a design
starts at rest at its static equilibrium ``r0`` with ``u = w = 0``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types
from numba.extending import overload

from seatmoo.body import body_acceleration_eval
from seatmoo.forces import C_G1, C_G2, C_INV_V_COUL
from seatmoo.simulation._kernel.interpolant import (
    INTERPOLANT_POINTS,
    MAX_STEP,
    MIDPOINT,
    MIN_FILTER_RATE,
    base_acceleration,
    base_interpolant,
    filter_points,
    resampled,
    step_plan,
)
from seatmoo.simulation._kernel.lanes import (
    body4,
    combine4,
    forces4,
    lane_bases4,
    mode4,
    pan4,
    pick4,
    rigid_pan4,
    stage4,
    stage4_body,
    sub4,
)
from seatmoo.simulation._kernel.stiffness import (
    FRICTION_ZONE,
    required_substeps,
    required_substeps_body,
)
from seatmoo.simulation._kernel.streams import (
    N_EXTRA,
    X_BAND_SQ,
    X_CONTACT,
    X_PEAK,
    X_STROKE_POINTS,
    X_SUM4,
    X_WINDOW_MAX,
    extra_state,
    feed_row,
    stream_extra,
    stroke_point,
    weigh,
    weigh4,
)

# What the drivers, the reference solver, the studies and the tests use of the kernel.
__all__ = [
    "CHECK_EVERY",
    "GROUP",
    "INTERPOLANT_POINTS",
    "MAX_STEP",
    "MIDPOINT",
    "MIN_FILTER_RATE",
    "N_EXTRA",
    "R_LIMIT",
    "STATUS_NONFINITE",
    "STATUS_OK",
    "STATUS_OUT_OF_BOUNDS",
    "STATUS_TEXT",
    "STATUS_TOO_STIFF",
    "V_LIMIT",
    "X_BAND_SQ",
    "X_CONTACT",
    "X_PEAK",
    "X_STROKE_POINTS",
    "X_SUM4",
    "X_WINDOW_MAX",
    "base_acceleration",
    "base_interpolant",
    "extra_state",
    "filter_points",
    "resampled",
    "run_group",
    "step_plan",
    "stream_extra",
    "stroke_point",
    "turning_point",
    "weigh",
    "weigh4",
]


#: Largest velocity change per substep inside that zone, in units of ``V_coul`` (measured
#: on 200 random designs against the same signal at 4 kHz: 1.0 leaves the SEAT errors as
#: they are at 0.5 and moves the largest RS error from 0.006 % to 0.009 %, for 8 % less work).
SWEEP_FRACTION = 1.0
#: Substeps of an interval that may cross a bumper threshold (a kink of the force law).
N_KINK = 8
#: Most substeps per sample interval before a design is declared too stiff.
N_SUB_MAX = 512
#: A relative displacement beyond this [m] has left the physical range of any child-seat
#: suspension (the bumpers stop it within a few centimetres).
R_LIMIT = 0.5
#: A relative velocity beyond this [m/s] is physically impossible under floor vibration.
V_LIMIT = 20.0

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_OUT_OF_BOUNDS = 2
STATUS_TOO_STIFF = 3
STATUS_RESTART = 4  # internal: the run needs more substeps
#: Steps between checks of the visited range against the substep count.
CHECK_EVERY = 200
STATUS_TEXT = {
    STATUS_OK: "ok",
    STATUS_NONFINITE: "failed: non-finite state",
    STATUS_OUT_OF_BOUNDS: "failed: left physical bounds (|r| > 0.5 m or |v| > 20 m/s)",
    STATUS_TOO_STIFF: "failed: too stiff for the step-size limit",
}


# ------------------------------------------------------------------ integrator pieces
@njit(cache=True, nogil=True, inline="always")
def turning_point(r0, v0, r1, v1, dt):
    """Extremum of ``r`` inside a substep whose end velocities differ in sign.

    The cubic Hermite interpolant of ``r`` through ``(r0, v0)`` and ``(r1, v1)`` over
    ``dt``; its derivative, a quadratic in ``s = (t - t0)/dt``, has exactly one root in
    ``[0, 1]``, where the interpolant is evaluated. Its error is of order ``dt^4`` times
    the fourth derivative of ``r``: below 1e-7 of the stroke for the 0.5-10 Hz motion
    at 5 ms substeps.
    """
    d = r1 - r0
    qa = 3.0 * dt * (v0 + v1) - 6.0 * d
    qb = 6.0 * d - dt * (4.0 * v0 + 2.0 * v1)
    qc = dt * v0
    if qa == 0.0:
        s = -qc / qb if qb != 0.0 else 0.0
    else:
        disc = math.sqrt(max(qb * qb - 4.0 * qa * qc, 0.0))
        q = -0.5 * (qb + disc if qb >= 0.0 else qb - disc)
        s = q / qa
        if not 0.0 <= s <= 1.0 and q != 0.0:
            s = qc / q
    s = min(max(s, 0.0), 1.0)
    s2 = s * s
    s3 = s2 * s
    return (
        (2.0 * s3 - 3.0 * s2 + 1.0) * r0
        + (s3 - 2.0 * s2 + s) * dt * v0
        + (3.0 * s2 - 2.0 * s3) * r1
        + (s3 - s2) * dt * v1
    )


@njit(cache=True, nogil=True, inline="always")
def interval_substeps(acc_rel, h, r, v, g1, g2, v_coul, n_zone, n_out):
    """Substeps of one step of length ``h``: ``n_out``, more near the laws' kinks.

    ``acc_rel`` is ``|r''|`` at the step's start. Where the velocity may sweep through
    the friction's sharp zone, the step takes at least ``n_zone`` substeps, each changing
    the velocity by at most ``SWEEP_FRACTION * V_coul``; where the stroke may cross a
    bumper threshold (a kink of the force law), it takes at least :data:`N_KINK`.
    """
    n_k = n_out
    sweep = acc_rel * h  # predicted |dv| over the step
    if abs(v) - sweep < FRICTION_ZONE * v_coul:
        ratio = sweep / (SWEEP_FRACTION * v_coul)
        # a run that blew up (inf, NaN) takes the most substeps until its check stops it
        n_k = max(n_zone, int(math.ceil(ratio)) if ratio < N_SUB_MAX else N_SUB_MAX)
    reach = 1.5 * (abs(v) * h + 0.5 * acc_rel * h * h)  # predicted |dr|, with margin
    if abs(abs(r) - g1) < reach or abs(abs(r) - g2) < reach:
        n_k = max(n_k, N_KINK)
    return n_k


# ------------------------------------------------------------------ four designs at once
#: Designs integrated side by side by :func:`run_group`.
GROUP = 4


@njit(cache=True, nogil=True)
def _advance(
    Cs,
    h,
    L,
    Q,
    c,
    inv_m,
    f0,
    B,
    sos,
    band,
    EX,
    EB,
    i_start,
    k_from,
    k_to,
    n_steps,
    n,
    n_out,
    lanes,
    Z,
    sums,
    lo,
    hi,
    v_abs,
    r_abs,
    on,
    out,
):
    """Steps ``k_from .. k_to`` of a group (:func:`run_group`): no slope scan inside.

    ``lanes`` holds the lanes' ``(r, v, a_pan, u, w)`` (updated; ``u = w = 0`` for the
    rigid mass), ``n`` and ``n_out`` their substeps per step that may reach the
    friction zone and that cannot; ``B`` the body modes' coefficients (:func:`_modes`)
    or None for the rigid mass (its branches pruned at compile time). ``Z`` holds the
    weighting filter states (pan, then body: ``Z[0]``, ``Z[1]`` the pan's, ``Z[2]``,
    ``Z[3]`` the body's), ``sums`` the sums of squares (row 0 pan, row 1 body); the other
    bookkeeping arrays are as in :func:`run_group`. Returns the last step done.
    """
    C0, C1, C2, C3 = Cs
    last = C0.shape[0] - 1
    # the middle of a step: a sample (L even) or the middle of the interval after sample
    # i0 + L // 2 (L odd)
    half = L // 2
    mid_col = 0 if L % 2 == 0 else MIDPOINT
    H = L * h
    dt_n = (H / n_out[0], H / n_out[1], H / n_out[2], H / n_out[3])  # without refinement
    Z1, Z2, Zb1, Zb2 = Z[0], Z[1], Z[2], Z[3]
    s_pan, s_body = sums[0], sums[1]
    r = (lanes[0, 0], lanes[1, 0], lanes[2, 0], lanes[3, 0])
    v = (lanes[0, 1], lanes[1, 1], lanes[2, 1], lanes[3, 1])
    A = (lanes[0, 2], lanes[1, 2], lanes[2, 2], lanes[3, 2])  # the pan's acceleration
    u = (lanes[0, 3], lanes[1, 3], lanes[2, 3], lanes[3, 3])
    w = (lanes[0, 4], lanes[1, 4], lanes[2, 4], lanes[3, 4])
    g1 = (c[0][C_G1], c[1][C_G1], c[2][C_G1], c[3][C_G1])  # bumper thresholds
    g2 = (c[0][C_G2], c[1][C_G2], c[2][C_G2], c[3][C_G2])
    v_coul = (
        1.0 / c[0][C_INV_V_COUL],
        1.0 / c[1][C_INV_V_COUL],
        1.0 / c[2][C_INV_V_COUL],
        1.0 / c[3][C_INV_V_COUL],
    )
    ks = np.zeros(GROUP, dtype=np.int64)  # the lanes' substeps in the current step
    ps = np.ones(GROUP, dtype=np.int64)  # substeps between filter points (Q > 1)
    dts = np.zeros(GROUP)
    k_done = k_from
    for k in range(k_from, k_to + 1):
        k_done = k
        i0 = k * L
        on_grid = i0 <= last
        counted = i0 >= i_start
        if on_grid:
            x = weigh4(A, Z1, Z2, sos)
            if counted:
                for q in range(GROUP):
                    s_pan[q] += x[q] * x[q]
            if EX is not None:  # pruned at compile time when None
                for q in range(GROUP):
                    stream_extra(x[q], A[q], counted, EX[q], band)
            if B is not None:  # the body's acceleration (pruned for the rigid mass)
                ab = body4(u, w, B)
                xb = weigh4(ab, Zb1, Zb2, sos)
                if counted:
                    for q in range(GROUP):
                        s_body[q] += xb[q] * xb[q]
                if EB is not None:
                    for q in range(GROUP):
                        stream_extra(xb[q], ab[q], counted, EB[q], band)
        if counted:
            for q in range(GROUP):
                lo[q] = min(lo[q], r[q])
                hi[q] = max(hi[q], r[q])
                if EX is not None:
                    stroke_point(EX[q], r[q], g1[q])
        if out is not None:  # lane 0's histories; pruned at compile time when None
            if on[0]:
                out[0, k] = r[0]
                out[1, k] = v[0]
                out[2, k] = A[0]
                if B is not None:
                    out[3, k] = body_acceleration_eval(u[0], w[0], B[1][0], B[2][0])
        if k == n_steps or not (on[0] or on[1] or on[2] or on[3]):
            break
        span = min(L, last - i0)
        Hk = span * h
        # step [t_i0, t_i0 + Hk], base acceleration from the interpolant
        a0 = (C0[i0, 0], C1[i0, 0], C2[i0, 0], C3[i0, 0])
        for q in range(GROUP):
            kq = 0
            if on[q]:
                kq = interval_substeps(
                    abs(a0[q] - A[q]), Hk, r[q], v[q], g1[q], g2[q], v_coul[q], n[q], n_out[q]
                )
            if Q > 1:
                kq = -(-kq // Q) * Q
                ps[q] = max(kq // Q, 1)
            ks[q] = kq
            dts[q] = dt_n[q] if (kq == n_out[q] and span == L) else Hk / max(kq, 1)
        k0, k1, k2, k3 = ks[0], ks[1], ks[2], ks[3]
        dt = (dts[0], dts[1], dts[2], dts[3])
        hdt = (0.5 * dts[0], 0.5 * dts[1], 0.5 * dts[2], 0.5 * dts[3])
        for j in range(max(max(k0, k1), max(k2, k3))):
            am, a1 = lane_bases4(Cs, i0, j, (k0, k1, k2, k3), span, L, half, mid_col)
            k1v = sub4(A, a0)  # for the rigid mass the bits of -a0 - F/m
            if B is None:
                k2r, k2v = stage4(r, v, v, k1v, hdt, am, c, inv_m, f0)
                k3r, k3v = stage4(r, v, k2r, k2v, hdt, am, c, inv_m, f0)
                k4r, k4v = stage4(r, v, k3r, k3v, dt, a1, c, inv_m, f0)
                r_new = combine4(r, dt, v, k2r, k3r, k4r)
                v_new = combine4(v, dt, k1v, k2v, k3v, k4v)
                A_new = rigid_pan4(forces4(r_new, v_new, c, f0), inv_m)
            else:
                k1w = mode4(u, w, B, A)
                k2r, k2v, k2u, k2w = stage4_body(
                    r, v, u, w, v, k1v, w, k1w, hdt, am, c, inv_m, f0, B
                )
                k3r, k3v, k3u, k3w = stage4_body(
                    r, v, u, w, k2r, k2v, k2u, k2w, hdt, am, c, inv_m, f0, B
                )
                k4r, k4v, k4u, k4w = stage4_body(
                    r, v, u, w, k3r, k3v, k3u, k3w, dt, a1, c, inv_m, f0, B
                )
                r_new = combine4(r, dt, v, k2r, k3r, k4r)
                v_new = combine4(v, dt, k1v, k2v, k3v, k4v)
                u_new = combine4(u, dt, w, k2u, k3u, k4u)
                w_new = combine4(w, dt, k1w, k2w, k3w, k4w)
                A_new = pan4(forces4(r_new, v_new, c, f0), u_new, w_new, inv_m, B)
            turned = (
                ((v[0] > 0.0) != (v_new[0] > 0.0))
                or ((v[1] > 0.0) != (v_new[1] > 0.0))
                or ((v[2] > 0.0) != (v_new[2] > 0.0))
                or ((v[3] > 0.0) != (v_new[3] > 0.0))
            )
            if (turned and counted) or Q > 1:  # turning points, filter points inside a step
                for q in range(GROUP):
                    if j >= ks[q]:
                        continue
                    if counted and (v[q] > 0.0) != (v_new[q] > 0.0):
                        x = turning_point(r[q], v[q], r_new[q], v_new[q], dts[q])
                        lo[q] = min(lo[q], x)
                        hi[q] = max(hi[q], x)
                    if Q > 1 and (j + 1) % ps[q] == 0 and j + 1 < ks[q]:
                        feed_row(A_new[q], Z1, Z2, q, sos, s_pan, counted, EX, band)
                        if B is not None:
                            ab_q = body_acceleration_eval(u_new[q], w_new[q], B[1][q], B[2][q])
                            feed_row(ab_q, Zb1, Zb2, q, sos, s_body, counted, EB, band)
            do = (j < k0, j < k1, j < k2, j < k3)
            r = pick4(do, r_new, r)
            v = pick4(do, v_new, v)
            A = pick4(do, A_new, A)
            if B is not None:
                u = pick4(do, u_new, u)
                w = pick4(do, w_new, w)
            a0 = pick4(do, a1, a0)
        for q in range(GROUP):  # the visited range
            v_abs[q] = max(v_abs[q], abs(v[q]))
            r_abs[q] = max(r_abs[q], abs(r[q]))
    for q in range(GROUP):
        lanes[q, 0], lanes[q, 1], lanes[q, 2] = r[q], v[q], A[q]
        lanes[q, 3], lanes[q, 4] = u[q], w[q]
    return k_done


def _modes(body):
    """The lanes' ``(m_1, omega_1^2, 2 zeta_1 omega_1)`` as three 4-tuples, or None.

    ``body`` holds the lanes' rows ``(m_r, m_1, omega_1^2, 2 zeta_1 omega_1)``, or is
    None (the rigid mass). Compiled by type (:func:`_modes_typed`), so that the None case
    is None at compile time and the integrator's ``B is None`` branches are pruned (a
    function compiled for both would return an optional).
    """
    raise NotImplementedError("compiled code only")


@overload(_modes)
def _modes_typed(body):
    if isinstance(body, types.NoneType):
        return lambda body: None

    def coefficients(body):
        b0, b1, b2, b3 = body
        return (
            (b0[1], b1[1], b2[1], b3[1]),
            (b0[2], b1[2], b2[2], b3[2]),
            (b0[3], b1[3], b2[3], b3[3]),
        )

    return coefficients


@njit(cache=True, nogil=True)
def run_group(
    Cs, h, L, Q, c, m, r0, f0, body, sos, n_in, n_out_in, active, i_start, out, band, EX, EB
):
    """Integrate four designs side by side over their records with RK4 substeps.

    The four designs (the *lanes*) advance together, stage by stage, so that the
    processor overlaps four independent dependency chains, and the eight exponentials of
    a stage are evaluated as two 4-lane vectors (:func:`forces4`). A lane takes its own
    substeps (a lane that needs fewer in a step skips the rest: its state is kept), so
    each design performs exactly the floating-point operations it would perform alone and
    its result does not depend on the other lanes. Lanes with ``active`` False are not
    integrated (their inputs may be copies of an active lane's).

    Each lane has its own base record, given as its interpolant (``Cs``: four
    :func:`base_interpolant` arrays of records of one length and sample interval ``h``
    [s]; they may be the same array), coefficients ``c`` (of
    :func:`seatmoo.forces.design_coefficients`), mass ``m`` [kg], initial displacement
    ``r0`` [m] (it starts at rest there) and constant force ``f0`` [N] added to the
    suspension force: the equation of motion is ``m r'' = -m a_base - F(r, r') - f0``
    (``f0 = 0`` and ``r0 = 0``: the seat levelled for its load, the model of the paper);
    these are 4-tuples. ``body`` is None for the rigid mass, or the lanes' rows ``(m_r,
    m_1, omega_1^2, 2 zeta_1 omega_1)`` of one body mode (:mod:`seatmoo.body`; ``m`` is
    then ``m_r``, and the mode's force joins: ``m_r r'' = -m_r a_base - F - f0 + m_1
    (omega_1^2 u + 2 zeta_1 omega_1 u')``), whose state ``(u, w)`` starts at rest at the
    mode's static sag. A step
    spans ``L`` samples (the last one what remains of the record) and feeds the
    weighting filter ``Q`` times (``Q > 1`` needs ``L = 1``: substep counts are then
    multiples of ``Q`` and the filter is fed at every ``n/Q``-th substep end); ``sos`` is
    the weighting filter for the rate ``Q / (L h)``; ``n_in`` are the lanes' substeps per
    step, ``n_out_in`` those of steps that cannot reach the friction zone (equal to
    ``n_in`` for the rigid mass).

    Returns ``(sums, lo, hi, status, need, need_out, sums_body)``, arrays of four: per
    lane the sum of the squared weighted pan acceleration over the step ends from sample
    ``i_start`` on (:func:`filter_points` of them) and the extremes of ``r`` from there
    on, the status (``STATUS_RESTART``: the visited range needs ``need`` and
    ``need_out`` substeps per step; checked every :data:`CHECK_EVERY` steps), and the
    body's sum of squares (zeros for the rigid mass). ``out`` is None (no histories: a
    compilation apart, its branch pruned) or a (3, T) array (4, T with a body), T the
    record's length (use with ``L = 1``): lane 0's ``r``, ``v``, pan acceleration and
    (with a body) the body's acceleration are written in its rows at every sample. ``EX``
    and ``EB`` are (4, :func:`extra_state`): the lanes' streamed-objective states of the
    pan (:func:`stream_extra`, :func:`stroke_point`) and of the body (``band`` is the
    band-pass of the filter rate), or None: then nothing beyond SEAT and RS is computed
    for that part (numba compiles that case apart, its branches pruned).
    """
    T = Cs[0].shape[0]
    last = T - 1
    n_steps = (last + L - 1) // L
    inv_m = (1.0 / m[0], 1.0 / m[1], 1.0 / m[2], 1.0 / m[3])
    B = _modes(body)  # None: the rigid mass, pruned at compile time
    n_sec = sos.shape[0]
    Z = np.zeros((4, n_sec, GROUP))  # weighting filter states (pan, body), lane by lane
    sums = np.zeros((2, GROUP))  # sums of squares (pan, body)
    lo = np.full(GROUP, np.inf)
    hi = np.full(GROUP, -np.inf)
    v_abs = np.zeros(GROUP)
    r_abs = np.array([abs(r0[0]), abs(r0[1]), abs(r0[2]), abs(r0[3])])
    seen = np.zeros((GROUP, 2))  # visited range (v, r) at the last slope scan
    status = np.full(GROUP, STATUS_OK)
    need = np.zeros(GROUP, dtype=np.int64)
    need_out = np.zeros(GROUP, dtype=np.int64)
    on = np.array([active[0], active[1], active[2], active[3]])
    n = np.array([-(-n_in[q] // Q) * Q for q in range(GROUP)])  # whole substeps a point
    n_out = np.array([-(-n_out_in[q] // Q) * Q for q in range(GROUP)])
    if EX is not None:  # pruned at compile time when None
        EX[:] = 0.0
    if EB is not None:
        EB[:] = 0.0
    zero = (0.0, 0.0, 0.0, 0.0)
    F = forces4(r0, zero, c, f0)
    if body is None:  # pruned at compile time
        A = rigid_pan4(F, inv_m)
    else:
        A = pan4(F, zero, zero, inv_m, B)
    lanes = np.zeros((GROUP, 5))
    for q in range(GROUP):
        lanes[q, 0], lanes[q, 2] = r0[q], A[q]
    H = L * h
    k_from = 0
    while k_from <= n_steps:
        # to the next step after which the visited range is checked (every CHECK_EVERY
        # steps and after the last one), then the final point alone
        k_to = min(k_from - k_from % CHECK_EVERY + CHECK_EVERY - 1, n_steps - 1)
        if k_from == n_steps:
            k_to = n_steps
        k = _advance(
            Cs, h, L, Q, c, inv_m, f0, B, sos, band, EX, EB, i_start, k_from, k_to, n_steps,
            n, n_out, lanes, Z, sums, lo, hi, v_abs, r_abs, on, out,
        )  # fmt: skip
        if k_to == n_steps or k < k_to:  # the end, or every lane stopped
            break
        # a run that left the bounds or turned non-finite stays so until here: its range
        # is a running maximum and NaN persists
        for q in range(GROUP):
            if not on[q]:
                continue
            if r_abs[q] > R_LIMIT or v_abs[q] > V_LIMIT:
                status[q] = STATUS_OUT_OF_BOUNDS
            elif not (
                math.isfinite(lanes[q, 0])
                and math.isfinite(lanes[q, 1])
                and math.isfinite(lanes[q, 2])
                and math.isfinite(lanes[q, 3])
            ):
                status[q] = STATUS_NONFINITE
            elif v_abs[q] > seen[q, 0] or r_abs[q] > seen[q, 1]:
                seen[q, 0], seen[q, 1] = v_abs[q], r_abs[q]
                if body is None:
                    need[q] = required_substeps(H, v_abs[q], r_abs[q], c[q], m[q])
                    need_out[q] = need[q]
                else:
                    need[q], need_out[q] = required_substeps_body(
                        H, v_abs[q], r_abs[q], c[q], body[q]
                    )
                if need[q] > n[q] or need_out[q] > n_out[q]:
                    status[q] = STATUS_RESTART
            on[q] = status[q] == STATUS_OK
        k_from = k_to + 1
    return sums[0], lo, hi, status, need, need_out, sums[1]
