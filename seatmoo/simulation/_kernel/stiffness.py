"""Substep counts of the batch integrator from the force laws' slopes (numba, no GIL).

The integrator of :mod:`seatmoo.simulation._kernel.integrator` keeps ``dt |lambda| <= Z_TARGET``
for every eigenvalue ``lambda`` of the local linearisation of the equations of motion over the
range of velocity and displacement a design visits. The largest chord slopes of the
force laws over that range, ``s_v = max |dF/dv|`` (damper plus friction) and ``s_r =
max |dF/dr|`` (spring plus bumpers, :func:`max_chord_slope`), bound the eigenvalues.

Write the linearised system as ``M x'' + C x' + K x = 0``. For an eigenvector ``x``
normalised in ``M``, ``lambda^2 + a lambda + b = 0`` with ``a = x* C~ x`` and ``b = x* K~
x`` (``C~ = M^-1/2 C M^-1/2``, ``K~`` alike; both real and symmetric). The position
forces only grow with the stroke, so ``K~`` is positive semi-definite and ``0 <= b <=
k_max = ||K~||``; the velocity slope may have either sign (the Stribeck law falls), but
``|a| <= c_max``, the largest eigenvalue of ``C~`` built with ``|s_v|``. If ``a^2 >=
4 b`` the roots are real and ``|lambda| <= |a|``; otherwise ``|lambda| = sqrt(b)``.
Hence

    |lambda| <= max(c_max, sqrt(k_max)) <= c_max + sqrt(k_max).

The kernel uses the sum. The sharper maximum was measured: it lets ``dt |lambda|`` of
the friction's real eigenvalue reach ``Z_TARGET`` in the stick zone where the sum keeps
some margin, which saved 7 % of the child model's time but moved the pan acceleration
at stick-slip instants by up to 3.2 % of its range from the reference (with the sum:
0.19 %; ``tests/test_body.py``, its harsh record), so the sum stays. For

* the rigid mass ``m``: ``c_max = s_v / m``, ``k_max = s_r / m``
  (:func:`required_substeps`);
* the seat carrying a body mode (:mod:`seatmoo.body`), in the coordinates of the rigid
  mass ``m_r`` and the mode mass ``m_1``, the 2x2 matrices

      C~ = [[(s_v + c_1)/m_r, -c_1/sqrt(m_r m_1)], [., c_1/m_1]],   K~ likewise with s_r, k_1,

  which for ``m_1 = 0`` give ``max(s_v/m_r, 2 zeta_1 omega_1) + sqrt(max(s_r/m_r,
  omega_1^2))``: at least the larger of the rigid mass's bound and the mode's own, at most
  their sum (:func:`coupled_eigenvalue_bound`).
  The body mode's own eigenvalue (``|lambda| ~ 2 pi 7 Hz``) and the lighter mass the
  suspension acts on (``m_r``, not ``m``) both enter it. Its substep counts come in two
  (:func:`required_substeps_body`): one for steps that may reach the friction's sharp
  zone and one, from the velocity slopes outside that zone, for the others.
"""

from __future__ import annotations

import math

from numba import njit

from seatmoo.forces import C_INV_V_COUL, position_force_eval, velocity_force_eval

#: Largest ``dt * |lambda|`` accepted: a stability bound. Classical RK4 is stable to about
#: 2.8 on the negative real axis and on the imaginary axis; 2.0 leaves room for the chords'
#: under-reading of the slopes. Accuracy where the force laws are not smooth comes from the
#: integrator's local refinements (measured: SEAT and RS within 0.06 % of the reference
#: over 26 designs; at 0.5 the error is 1e-5 but the kernel does 2.5 times the work).
Z_TARGET = 2.0
#: Half-width, in units of ``V_coul``, of the velocity zone where the friction law's
#: ``tanh`` turns over (tanh(3) = 0.995).
FRICTION_ZONE = 3.0
#: Half-width [m/s and m] of the range scanned for the slopes "at rest".
AT_REST = 1e-6

_N_SCAN = 48


@njit(cache=True, nogil=True)
def max_chord_slope(xmax, c, velocity):
    """Largest chord slope of a force part over ``[-xmax, xmax]``.

    ``velocity`` selects damper + friction, |dF/dv| on chords dense near 0 (where the
    friction's tanh is steepest); otherwise spring + bumper, |dF/dr| on equal chords.
    """
    best = 0.0
    if not xmax > 0.0:
        return best
    for side in (-1.0, 1.0):
        x_prev = 0.0
        f_prev = velocity_force_eval(0.0, c) if velocity else position_force_eval(0.0, c)
        for j in range(1, _N_SCAN + 1):
            u = j / _N_SCAN
            x = side * xmax * (u * u if velocity else u)
            f = velocity_force_eval(x, c) if velocity else position_force_eval(x, c)
            s = abs((f - f_prev) / (x - x_prev))
            if s > best:
                best = s
            x_prev = x
            f_prev = f
    return best


@njit(cache=True, nogil=True)
def eigenvalue_bound(vmax, rmax, c, m):
    """Bound on ``|lambda|`` of the rigid mass over the visited range [1/s].

    ``|lambda| <= max|dF/dv| / m + sqrt(max|dF/dr| / m)`` for the local linearisation of
    ``m r'' + F(r, r') = 0`` (the module notes); the margin of 10 % on the visited
    range covers the chords' under-reading of the end slopes.
    """
    s_v = max_chord_slope(1.1 * vmax, c, True)
    s_r = max_chord_slope(1.1 * rmax, c, False)
    return s_v / m + math.sqrt(s_r / m)


@njit(cache=True, nogil=True, inline="always")
def substeps_for(h, lam):
    """Substeps per interval ``h`` that keep ``dt |lambda| <= Z_TARGET`` (at least one)."""
    return max(1, int(math.ceil(h * lam / Z_TARGET)))


@njit(cache=True, nogil=True)
def required_substeps(h, vmax, rmax, c, m):
    """Substeps per interval ``h`` that keep ``dt |lambda| <= Z_TARGET`` over the range
    (:func:`eigenvalue_bound`)."""
    return substeps_for(h, eigenvalue_bound(vmax, rmax, c, m))


@njit(cache=True, nogil=True)
def _velocity_slope_outside(vmax, c):
    """Largest chord slope of damper + friction for ``|v|`` between the edge of the
    friction's sharp zone, ``FRICTION_ZONE V_coul``, and ``vmax`` (at least 1.5 times
    the edge, so that the laws just outside the zone are always scanned)."""
    lo = FRICTION_ZONE / c[C_INV_V_COUL]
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
    visited range is the rigid bound's. Returns ``(n_zone, n_out)``: the count for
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
