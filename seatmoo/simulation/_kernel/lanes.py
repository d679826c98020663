"""Four designs side by side: the lane-wise pieces of the batch integrator (numba).

Each function takes 4-tuples, one entry per *lane* (a design of
:func:`seatmoo.simulation._kernel.integrator.run_group`), and performs on each lane exactly the
operations of the one-design law it is built from, so that a design's result does not depend on the
other lanes. Written out lane by lane so that the compiler keeps the four independent
dependency chains side by side; the eight exponentials of the friction laws at a stage
are evaluated as two 4-lane vectors (:func:`seatmoo.simulation._kernel.exp.exp4`). The force laws
are those of :mod:`seatmoo.forces`, the body mode's equations those of :mod:`seatmoo.body`.
"""

from __future__ import annotations

from numba import njit

from seatmoo.body_equations import (
    body_acceleration_eval,
    mode_acceleration_eval,
    mode_force_eval,
    pan_acceleration_eval,
)
from seatmoo.forces import total_exponents, total_from_exponentials
from seatmoo.simulation._kernel.exp import exp4
from seatmoo.simulation._kernel.interpolant import base_at


@njit(cache=True, nogil=True, inline="always")
def rk4_combine(y, dt, k1, k2, k3, k4):
    return y + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@njit(cache=True, nogil=True, inline="always")
def forces4(r, v, c, f0):
    """Suspension force plus constant force [N] of the four lanes at ``(r, v)``.

    The lanes' eight exponentials are evaluated as two 4-lane vectors
    (:func:`seatmoo.simulation._kernel.exp.exp4`); each lane's force is ``total_eval(r, v, c) +
    f0`` (:func:`seatmoo.forces.total_from_exponentials`) up to the exponentials' 2 units in
    the last place.
    """
    s0, t0 = total_exponents(v[0], c[0])
    s1, t1 = total_exponents(v[1], c[1])
    s2, t2 = total_exponents(v[2], c[2])
    s3, t3 = total_exponents(v[3], c[3])
    e0, g0, e1, g1 = exp4(s0, t0, s1, t1)
    e2, g2, e3, g3 = exp4(s2, t2, s3, t3)
    return (
        total_from_exponentials(r[0], v[0], c[0], e0, g0) + f0[0],
        total_from_exponentials(r[1], v[1], c[1], e1, g1) + f0[1],
        total_from_exponentials(r[2], v[2], c[2], e2, g2) + f0[2],
        total_from_exponentials(r[3], v[3], c[3], e3, g3) + f0[3],
    )


@njit(cache=True, nogil=True, inline="always")
def axpy4(y, a, x):
    """``y + a x`` lane by lane."""
    return (y[0] + a[0] * x[0], y[1] + a[1] * x[1], y[2] + a[2] * x[2], y[3] + a[3] * x[3])


@njit(cache=True, nogil=True, inline="always")
def sub4(x, y):
    """``x - y`` lane by lane."""
    return (x[0] - y[0], x[1] - y[1], x[2] - y[2], x[3] - y[3])


@njit(cache=True, nogil=True, inline="always")
def rigid_pan4(F, inv_m):
    """Absolute acceleration ``-F/m`` of the rigid mass, lane by lane [m/s^2]."""
    return (-F[0] * inv_m[0], -F[1] * inv_m[1], -F[2] * inv_m[2], -F[3] * inv_m[3])


@njit(cache=True, nogil=True, inline="always")
def pan4(F, u, w, inv_m, B):
    """Absolute seat-pan acceleration carrying the body modes, lane by lane [m/s^2].

    :func:`seatmoo.body_equations.pan_acceleration_eval` of the suspension force ``F`` and the
    mode's force :func:`seatmoo.body_equations.mode_force_eval`; ``B`` holds the lanes' ``(m_1,
    omega_1^2, 2 zeta_1 omega_1)`` as three 4-tuples, ``inv_m`` their ``1 / m_r``.
    """
    m1, w2, d = B
    return (
        pan_acceleration_eval(F[0], mode_force_eval(u[0], w[0], m1[0], w2[0], d[0]), inv_m[0]),
        pan_acceleration_eval(F[1], mode_force_eval(u[1], w[1], m1[1], w2[1], d[1]), inv_m[1]),
        pan_acceleration_eval(F[2], mode_force_eval(u[2], w[2], m1[2], w2[2], d[2]), inv_m[2]),
        pan_acceleration_eval(F[3], mode_force_eval(u[3], w[3], m1[3], w2[3], d[3]), inv_m[3]),
    )


@njit(cache=True, nogil=True, inline="always")
def mode4(u, w, B, P):
    """The body mode's acceleration relative to the pan, lane by lane [m/s^2]."""
    w2, d = B[1], B[2]
    return (
        mode_acceleration_eval(u[0], w[0], w2[0], d[0], P[0]),
        mode_acceleration_eval(u[1], w[1], w2[1], d[1], P[1]),
        mode_acceleration_eval(u[2], w[2], w2[2], d[2], P[2]),
        mode_acceleration_eval(u[3], w[3], w2[3], d[3], P[3]),
    )


@njit(cache=True, nogil=True, inline="always")
def body4(u, w, B):
    """The body's absolute acceleration, lane by lane [m/s^2]."""
    w2, d = B[1], B[2]
    return (
        body_acceleration_eval(u[0], w[0], w2[0], d[0]),
        body_acceleration_eval(u[1], w[1], w2[1], d[1]),
        body_acceleration_eval(u[2], w[2], w2[2], d[2]),
        body_acceleration_eval(u[3], w[3], w2[3], d[3]),
    )


@njit(cache=True, nogil=True, inline="always")
def stage4(r, v, kr, kv, frac, a_t, c, inv_m, f0):
    """RK4 stage slopes of the four rigid lanes at ``(r + frac kr, v + frac kv)``."""
    vs = axpy4(v, frac, kv)
    # a_pan - a_base with a_pan = -F/m: the bits of -a_base - F/m (negation and the sum's
    # order are exact), as the integrator's first stage forms it
    return vs, sub4(rigid_pan4(forces4(axpy4(r, frac, kr), vs, c, f0), inv_m), a_t)


@njit(cache=True, nogil=True, inline="always")
def stage4_body(r, v, u, w, kr, kv, ku, kw, frac, a_t, c, inv_m, f0, B):
    """RK4 stage slopes ``(r', v', u', w')`` of four lanes carrying the body mode."""
    vs = axpy4(v, frac, kv)
    us = axpy4(u, frac, ku)
    ws = axpy4(w, frac, kw)
    P = pan4(forces4(axpy4(r, frac, kr), vs, c, f0), us, ws, inv_m, B)
    return vs, sub4(P, a_t), ws, mode4(us, ws, B, P)


@njit(cache=True, nogil=True, inline="always")
def combine4(y, dt, k1, k2, k3, k4):
    return (
        rk4_combine(y[0], dt[0], k1[0], k2[0], k3[0], k4[0]),
        rk4_combine(y[1], dt[1], k1[1], k2[1], k3[1], k4[1]),
        rk4_combine(y[2], dt[2], k1[2], k2[2], k3[2], k4[2]),
        rk4_combine(y[3], dt[3], k1[3], k2[3], k3[3], k4[3]),
    )


@njit(cache=True, nogil=True, inline="always")
def pick4(do, new, old):
    """``new`` in the lanes that took the substep, ``old`` elsewhere."""
    return (
        new[0] if do[0] else old[0],
        new[1] if do[1] else old[1],
        new[2] if do[2] else old[2],
        new[3] if do[3] else old[3],
    )


@njit(cache=True, nogil=True)
def refined_base(C, i0, j, k, span):
    """Base acceleration at the middle and the end of substep ``j`` of ``k`` of a step."""
    du = span / max(k, 1)
    return base_at(C, i0, (j + 0.5) * du, span), base_at(C, i0, (j + 1.0) * du, span)


@njit(cache=True, nogil=True, inline="always")
def lane_base(C, i0, j, k, span, L, half, mid_col):
    """A lane's base acceleration at the middle and the end of its substep ``j`` of ``k``."""
    if k == 1 and span == L:  # one substep a step: tabulated values
        return C[i0 + half, mid_col], C[i0 + L, 0]
    return refined_base(C, i0, j, k, span)


@njit(cache=True, nogil=True, inline="always")
def lane_bases4(Cs, i0, j, ks, span, L, half, mid_col):
    """:func:`lane_base` of the four lanes (records ``Cs``, substep counts ``ks``): the
    base accelerations at the middle and at the end of each lane's substep ``j``."""
    m0, e0 = lane_base(Cs[0], i0, j, ks[0], span, L, half, mid_col)
    m1, e1 = lane_base(Cs[1], i0, j, ks[1], span, L, half, mid_col)
    m2, e2 = lane_base(Cs[2], i0, j, ks[2], span, L, half, mid_col)
    m3, e3 = lane_base(Cs[3], i0, j, ks[3], span, L, half, mid_col)
    return (m0, m1, m2, m3), (e0, e1, e2, e3)
