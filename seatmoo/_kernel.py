"""Compiled batch integrator of the seat model (numba, no GIL).

Each design runs from rest over the whole base-acceleration record: classical
fourth-order Runge-Kutta on ``r' = v, v' = -a_base(t) - F(r, v)/m``. The base
acceleration between samples is the record's band-limited reconstruction by local
quintic Lagrange interpolation (:func:`base_interpolant`, six samples around each
interval), not a straight line, so that the motion is driven by the signal the samples
stand for. The integration advances in *steps* of ``L`` samples (``L =``
:func:`samples_per_step`, a step of at most 5 ms whatever the record's rate), each split
into ``n_sub`` equal substeps (more near a kink of the force laws). After every full step
the seat acceleration ``-F/m`` is pushed through the frequency-weighting filter designed
for the step rate (second-order sections, transposed direct form II, the coefficients of
:func:`seatmoo.iso2631.weighting_sos`) and its square accumulated. The stroke extremes
are those of the continuous trajectory: at the step ends, and inside any substep where
the velocity changes sign, at the extremum of the cubic Hermite interpolant of ``r``
(:func:`turning_point`). Memory is O(T) for the input record and O(1) per design: no
design-by-time array exists.

Designs run in groups of four (:data:`GROUP`, :func:`run_group`): the four *lanes*
advance stage by stage, so that the processor overlaps four independent dependency
chains, and the eight exponentials of the friction laws at a stage are evaluated as two
4-lane vectors (:func:`seatmoo._exp.exp4`, within 2 units in the last place of
``math.exp``). The substep count is chosen per
design from the trajectory itself: every :data:`CHECK_EVERY` steps, the largest slopes
``|dF/dv|`` and ``|dF/dr|`` of the force laws over the velocity and displacement range
visited so far bound the local eigenvalues, ``|lambda| <= c/m + sqrt(k/m)``; if
``H/n_sub * |lambda|`` exceeds :data:`Z_TARGET`, the design restarts from rest with
enough substeps. A design's final run therefore satisfies the step limit over its whole
trajectory. Every choice depends on the design alone, a lane that needs fewer substeps
than another in a step keeps its state through the others' extra substeps, and each
design performs the same floating-point operations whatever the other lanes, so results
are identical however the designs are chunked, ordered or grouped.

The seat acceleration ``-(F + f0)/m`` is fed to the weighting filter at the step ends
(:func:`weigh4`, the four lanes at once) and at the filter points inside a step of a slow
record (:func:`weigh`, lane by lane); one design's point is fed by :func:`accumulate` (used by the
body kernel). The objectives beyond SEAT and RS (VDV, MTVV, peak, 4-10 Hz band r.m.s.,
end-stop contact) are streamed from each weighted point by :func:`stream_extra` and
:func:`stroke_point` into a per-design state (:func:`extra_state`: a few scalars, the
band filter's states and, for MTVV, a ring of one running window); without
that state (``None``) numba compiles the batch apart with those branches removed.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from seatmoo._exp import exp4
from seatmoo.forces import (
    design_coefficients,
    position_force_eval,
    total_exponents,
    total_from_exponentials,
    velocity_force_eval,
)
from seatmoo.parameters import PARAMETER_INDEX

_M = PARAMETER_INDEX["m"]

#: Largest ``dt * |lambda|`` accepted: a stability bound. Classical RK4 is stable to about
#: 2.8 on the negative real axis and on the imaginary axis; 2.0 leaves room for the chords'
#: under-reading of the slopes. Accuracy where the force laws are not smooth comes from the
#: local refinements below (measured: SEAT and RS within 0.06 % of the reference over 26
#: designs; at 0.5 the error is 1e-5 but the kernel does 2.5 times the work).
Z_TARGET = 2.0
#: Half-width, in units of ``V_coul``, of the velocity zone where the friction law's
#: ``tanh`` turns over (tanh(3) = 0.995).
FRICTION_ZONE = 3.0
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
#: Largest integration step [s]: the step the kernel was verified at (5 ms, 200 Hz).
#: A record sampled faster is integrated in steps of several samples
#: (:func:`samples_per_step`), the base acceleration read from the record's interpolant
#: at the stage times, so the cost does not grow with the record's rate.
MAX_STEP = 5e-3
#: Lowest rate [Hz] of the weighting filter the seat acceleration is fed at: at 200 Hz
#: the bilinear Wk is within 0.11 % of the analogue one to 10 Hz; a slower record is
#: evaluated at points between its samples.
MIN_FILTER_RATE = 200.0
STATUS_TEXT = {
    STATUS_OK: "ok",
    STATUS_NONFINITE: "failed: non-finite state",
    STATUS_OUT_OF_BOUNDS: "failed: left physical bounds (|r| > 0.5 m or |v| > 20 m/s)",
    STATUS_TOO_STIFF: "failed: too stiff for the step-size limit",
}

_N_SCAN = 48
#: Half-width [m/s and m] of the range scanned for the slopes "at rest".
_AT_REST = 1e-6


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
def required_substeps(h, vmax, rmax, c, m):
    """Substeps per interval ``h`` that keep ``dt |lambda| <= Z_TARGET`` over the range.

    ``|lambda| <= max|dF/dv| / m + sqrt(max|dF/dr| / m)`` for the local linearisation of
    ``m r'' + F(r, r') = 0``; the margin of 10 % on the visited range covers the chords'
    under-reading of the end slopes.
    """
    s_v = max_chord_slope(1.1 * vmax, c, True)
    s_r = max_chord_slope(1.1 * rmax, c, False)
    lam = s_v / m + math.sqrt(s_r / m)
    return max(1, int(math.ceil(h * lam / Z_TARGET)))


# ------------------------------------------------------------------ base interpolant
#: Samples of the local Lagrange interpolant of the base record (quintic: three samples
#: on each side of an interval).
INTERPOLANT_POINTS = 6
#: Column of :func:`base_interpolant` holding the interpolant's value at mid-interval.
MIDPOINT = INTERPOLANT_POINTS


def _lagrange_rows(nodes):
    """Monomial coefficients (in ``tau``) of the Lagrange polynomial through ``nodes``.

    Row ``p`` of the result multiplies the samples at ``nodes`` to give the coefficient of
    ``tau**p``; ``tau`` is measured in samples from the interval's start.
    """
    V = np.vander(np.asarray(nodes, dtype=np.float64), len(nodes), increasing=True)
    return np.linalg.inv(V)


def base_interpolant(a):
    """Per-interval polynomial coefficients of the record's band-limited reconstruction.

    Parameters
    ----------
    a : ndarray, shape (T,)
        Base acceleration samples [m/s^2], ``T >= 2``.

    Returns
    -------
    ndarray, shape (T, 7)
        Row ``k`` holds ``c_0 .. c_5`` of ``a(t_k + tau h) = sum_p c_p tau^p`` for
        ``0 <= tau <= 1``, with ``c_0 = a[k]`` exactly (the last row: the constant
        ``a[T-1]``), then the polynomial's value at ``tau = 1/2`` (column
        :data:`MIDPOINT`). Each interval's polynomial is the Lagrange interpolant through the
        samples ``k-2 .. k+3`` (shifted inwards at the record's ends; fewer points if
        the record has fewer than six samples).

    Notes
    -----
    A sinusoid of frequency ``f`` sampled at ``fs`` is reproduced with an error of at
    most ``4.9e-3 (2 pi f / fs)^6`` of its amplitude (the remainder term of the
    interpolant at mid-interval): 4.6e-6 at ``f/fs = 0.05`` (10 Hz at 200 Hz), 3e-4 at
    ``f/fs = 0.1``, 7 % at ``f/fs = 0.25``. Straight lines between samples attenuate the
    same sinusoid by ``1 - sinc^2(f/fs)``: 0.8 % at ``f/fs = 0.05``.
    """
    a = np.ascontiguousarray(a, dtype=np.float64)
    T = a.shape[0]
    n_pts = min(INTERPOLANT_POINTS, T)
    lead = (n_pts - 1) // 2  # stencil samples before the interval's start: 2 of 6
    out = np.zeros((T, INTERPOLANT_POINTS + 1))
    first, last = lead, T - n_pts + lead  # intervals with a centred stencil
    if last >= first:
        centre = _lagrange_rows(np.arange(n_pts) - lead)
        windows = np.lib.stride_tricks.sliding_window_view(a, n_pts)[: last - first + 1]
        out[first : last + 1, :n_pts] = windows @ centre.T
    for k in [*range(0, min(first, T - 1)), *range(max(last + 1, first), T - 1)]:
        k0 = min(max(k - lead, 0), T - n_pts)
        rows = _lagrange_rows(np.arange(k0, k0 + n_pts) - k)
        out[k, :n_pts] = rows @ a[k0 : k0 + n_pts]
    out[:, 0] = a  # tau = 0 is a node of every stencil: the sample itself
    out[T - 1, 1:] = 0.0
    mid = out[:, INTERPOLANT_POINTS - 1]
    for p in range(INTERPOLANT_POINTS - 2, -1, -1):  # Horner at tau = 1/2
        mid = out[:, p] + 0.5 * mid
    out[:, MIDPOINT] = mid
    return out


@njit(cache=True, nogil=True, inline="always")
def _horner(c, tau):
    return c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))))


@njit(cache=True, nogil=True, inline="always")
def base_at(C, i0, u, span):
    """Base acceleration ``u`` samples (``0 <= u <= span``) after sample ``i0``."""
    i = min(int(u), span - 1)
    return _horner(C[i0 + i], u - i)


@njit(cache=True, nogil=True)
def base_acceleration(C, pos):
    """Base acceleration [m/s^2] at ``pos`` samples from the start, from the interpolant.

    ``C`` is :func:`base_interpolant` of the record; ``pos`` lies in ``[0, T - 1]``.
    """
    k = min(max(int(pos), 0), C.shape[0] - 2)
    return _horner(C[k], pos - k)


def step_plan(fs):
    """Samples per integration step ``L`` and weighting-filter points per step ``Q``.

    Parameters
    ----------
    fs : float
        Sampling rate of the record [Hz].

    Returns
    -------
    (int, int)
        ``L = max(1, floor(fs * MAX_STEP))``, the most samples that keep a step
        <= :data:`MAX_STEP` (1 up to 399 Hz, 2 at 400-599 Hz, 5 at 1 kHz, 10 at 2 kHz),
        and ``Q = ceil(MIN_FILTER_RATE / fs)`` for records slower than
        :data:`MIN_FILTER_RATE` (else 1): the filter then runs at ``Q fs`` from points
        between the samples. The filter rate is ``Q fs / L``.
    """
    L = max(1, int(math.floor(fs * MAX_STEP * (1.0 + 1e-12))))
    Q = max(1, int(math.ceil(MIN_FILTER_RATE / fs * (1.0 - 1e-12))))
    return L, Q


def filter_points(n_samples, L, Q, i_start):
    """Weighted seat-acceleration samples the kernel accumulates from ``i_start`` on.

    Parameters
    ----------
    n_samples : int
        Record length [samples].
    L : int
        Samples per step.
    Q : int
        Filter points per step.
    i_start : int
        First sample of the evaluation (the warmup's end).

    Returns
    -------
    int
        Step ends ``k L`` with ``i_start <= k L <= T - 1``, plus the ``Q - 1`` points
        inside every step that starts at or after ``i_start``.
    """
    n_ends = (n_samples - 1) // L - (i_start + L - 1) // L + 1
    return n_ends + (Q - 1) * (n_ends - 1)


def resampled(C, Q):
    """The record's interpolant at ``Q`` points per sample interval.

    Parameters
    ----------
    C : ndarray, shape (T, 7)
        :func:`base_interpolant` of a record.
    Q : int
        Points per sample interval.

    Returns
    -------
    ndarray, shape ((T - 1) Q + 1,)
        Base acceleration [m/s^2] at ``t_k + q h / Q``; every ``Q``-th value is a sample.
    """
    T = C.shape[0]
    out = np.empty((T - 1) * Q + 1)
    out[::Q] = C[:, 0]
    for q in range(1, Q):
        tau = q / Q
        v = C[:-1, INTERPOLANT_POINTS - 1]
        for p in range(INTERPOLANT_POINTS - 2, -1, -1):
            v = C[:-1, p] + tau * v
        out[q::Q] = v
    return out


# ------------------------------------------------------------------ integrator pieces
@njit(cache=True, nogil=True, inline="always")
def weigh(x, z1, z2, sos):
    """Push one sample through the weighting sections (DF-II transposed); return output."""
    for s in range(sos.shape[0]):
        y = sos[s, 0] * x + z1[s]
        z1[s] = sos[s, 1] * x - sos[s, 4] * y + z2[s]
        z2[s] = sos[s, 2] * x - sos[s, 5] * y
        x = y
    return x


@njit(cache=True, nogil=True, inline="always")
def weigh4(x, z1, z2, sos):
    """:func:`weigh` for four lanes at once: ``x`` a 4-tuple, lane ``q``'s states ``z1[:, q]``.

    The same operations as :func:`weigh` lane by lane (the same bits), written out so that
    the compiler evaluates the four lanes as one vector.
    """
    for s in range(sos.shape[0]):
        b0, b1, b2, a1, a2 = sos[s, 0], sos[s, 1], sos[s, 2], sos[s, 4], sos[s, 5]
        y = (
            b0 * x[0] + z1[s, 0],
            b0 * x[1] + z1[s, 1],
            b0 * x[2] + z1[s, 2],
            b0 * x[3] + z1[s, 3],
        )
        z1[s, 0] = b1 * x[0] - a1 * y[0] + z2[s, 0]
        z1[s, 1] = b1 * x[1] - a1 * y[1] + z2[s, 1]
        z1[s, 2] = b1 * x[2] - a1 * y[2] + z2[s, 2]
        z1[s, 3] = b1 * x[3] - a1 * y[3] + z2[s, 3]
        z2[s, 0] = b2 * x[0] - a2 * y[0]
        z2[s, 1] = b2 * x[1] - a2 * y[1]
        z2[s, 2] = b2 * x[2] - a2 * y[2]
        z2[s, 3] = b2 * x[3] - a2 * y[3]
        x = y
    return x


# Layout of the streamed-objective state of one design (see :func:`extra_state`).
X_SUM4 = 0  #: sum of the weighted seat acceleration to the fourth power [m^4/s^8]
X_PEAK = 1  #: largest |weighted seat acceleration| [m/s^2]
X_BAND_SQ = 2  #: sum of the squared band-passed seat acceleration [m^2/s^4]
X_WINDOW_MAX = 3  #: largest sum of squares over a running window [m^2/s^4]
X_CONTACT = 4  #: stroke points in end-stop contact [-]
X_STROKE_POINTS = 5  #: stroke points counted [-]
X_FED = 6  #: points fed to the running window [-]
X_WINDOW_SUM = 7  #: sum of squares inside the running window [m^2/s^4]
#: Scalars at the head of the state; the band filter's states and the window follow.
N_EXTRA = 8


def extra_state(n_band_sections, window):
    """Length of one design's streamed-objective state (0: none streamed).

    Parameters
    ----------
    n_band_sections : int
        Second-order sections of the band-pass filter.
    window : int
        Filter points of the running r.m.s. window.

    Returns
    -------
    int
        :data:`N_EXTRA` scalars, two states per band section, then ``window`` squares.
    """
    return N_EXTRA + 2 * n_band_sections + window


@njit(cache=True, nogil=True, inline="always")
def stream_extra(x, seat_acc, count, ex, band):
    """Stream one weighted point ``x`` (of the seat acceleration ``seat_acc``) [m/s^2].

    ``ex`` is the design's streamed-objective state (:func:`extra_state` long, laid out as
    the ``X_*`` indices): the band-pass ``band``'s states advance always; after the
    warmup (``count``) the fourth power and peak of ``x``, the square of ``seat_acc``
    through the band-pass and the largest sum of squares over the last ``window`` points
    (a ring of squares at the end of ``ex``) are accumulated.
    """
    nb = band.shape[0]
    y = weigh(seat_acc, ex[N_EXTRA : N_EXTRA + nb], ex[N_EXTRA + nb : N_EXTRA + 2 * nb], band)
    if count:
        x2 = x * x
        ex[X_SUM4] += x2 * x2
        ex[X_PEAK] = max(ex[X_PEAK], abs(x))
        ex[X_BAND_SQ] += y * y
        ring = ex[N_EXTRA + 2 * nb :]
        window = ring.shape[0]
        fed = int(ex[X_FED])
        slot = fed % window
        total = ex[X_WINDOW_SUM] + x2 - ring[slot]  # ring[slot]: 0 until filled once
        ring[slot] = x2
        ex[X_WINDOW_SUM] = total
        ex[X_FED] = fed + 1
        if fed + 1 >= window:
            ex[X_WINDOW_MAX] = max(ex[X_WINDOW_MAX], total)


@njit(cache=True, nogil=True, inline="always")
def accumulate(seat_acc, z1, z2, sos, sum_sq, count, ex, band):
    """Feed one seat-acceleration sample [m/s^2] to the accumulated objectives.

    The filter states always advance; the weighted sample's square is added only when
    ``count`` (after the warmup). ``ex`` is the design's streamed-objective state
    (:func:`stream_extra`), or None: only SEAT, no extra work, the branch pruned at
    compile time. Returns the new sum of squares.
    """
    x = weigh(seat_acc, z1, z2, sos)
    if count:
        sum_sq += x * x
    if ex is not None:  # pruned at compile time when None
        stream_extra(x, seat_acc, count, ex, band)
    return sum_sq


@njit(cache=True, nogil=True, inline="always")
def _feed_row(seat_acc, Z1, Z2, q, sos, sums, count, EX, band):
    """:func:`accumulate` for lane ``q`` of a group (its states in columns ``q``)."""
    x = weigh(seat_acc, Z1[:, q], Z2[:, q], sos)
    if count:
        sums[q] += x * x
    if EX is not None:  # pruned at compile time when None
        stream_extra(x, seat_acc, count, EX[q], band)


@njit(cache=True, nogil=True, inline="always")
def stroke_point(ex, r, g1):
    """Count one point of the stroke (after the warmup) and whether it is in contact."""
    if ex is not None:
        ex[X_STROKE_POINTS] += 1.0
        if abs(r) > g1:
            ex[X_CONTACT] += 1.0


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
def _interval_substeps(a_k, h, F, r, v, inv_m, g1, g2, v_coul, n_sub):
    """Substeps of one step of length ``h``: ``n_sub``, more near the laws' kinks.

    Where the velocity may sweep through the friction's sharp zone, each substep changes
    it by at most ``SWEEP_FRACTION * V_coul``; where the stroke may cross a bumper
    threshold (a kink of the force law), the step gets :data:`N_KINK` substeps.
    """
    n_k = n_sub
    acc_rel = abs(a_k + F * inv_m)
    sweep = acc_rel * h  # predicted |dv| over the step
    if abs(v) - sweep < FRICTION_ZONE * v_coul:
        n_k = max(n_k, min(N_SUB_MAX, int(math.ceil(sweep / (SWEEP_FRACTION * v_coul)))))
    reach = 1.5 * (abs(v) * h + 0.5 * acc_rel * h * h)  # predicted |dr|, with margin
    if abs(abs(r) - g1) < reach or abs(abs(r) - g2) < reach:
        n_k = max(n_k, N_KINK)
    return n_k


@njit(cache=True, nogil=True, inline="always")
def rk4_combine(y, dt, k1, k2, k3, k4):
    return y + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


# ------------------------------------------------------------------ four designs at once
#: Designs integrated side by side by :func:`run_group`.
GROUP = 4


@njit(cache=True, nogil=True, inline="always")
def _forces4(r, v, c, f0):
    """Suspension force plus constant force [N] of the four lanes at ``(r, v)``.

    The lanes' eight exponentials are evaluated as two 4-lane vectors
    (:func:`seatmoo._exp.exp4`); each lane's force is ``total_eval(r, v, c) + f0``
    (:func:`seatmoo.forces.total_from_exponentials`) up to the exponentials' 2 units in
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
def _axpy4(y, a, x):
    """``y + a x`` lane by lane."""
    return (y[0] + a[0] * x[0], y[1] + a[1] * x[1], y[2] + a[2] * x[2], y[3] + a[3] * x[3])


@njit(cache=True, nogil=True, inline="always")
def _accel4(a, F, inv_m):
    """Relative acceleration ``-a - F/m`` lane by lane [m/s^2]."""
    return (
        -a[0] - F[0] * inv_m[0],
        -a[1] - F[1] * inv_m[1],
        -a[2] - F[2] * inv_m[2],
        -a[3] - F[3] * inv_m[3],
    )


@njit(cache=True, nogil=True, inline="always")
def _stage4(r, v, kr, kv, frac, a_t, c, inv_m, f0):
    """RK4 stage slopes of the four lanes at ``(r + frac kr, v + frac kv)``."""
    vs = _axpy4(v, frac, kv)
    return vs, _accel4(a_t, _forces4(_axpy4(r, frac, kr), vs, c, f0), inv_m)


@njit(cache=True, nogil=True, inline="always")
def _combine4(y, dt, k1, k2, k3, k4):
    return (
        rk4_combine(y[0], dt[0], k1[0], k2[0], k3[0], k4[0]),
        rk4_combine(y[1], dt[1], k1[1], k2[1], k3[1], k4[1]),
        rk4_combine(y[2], dt[2], k1[2], k2[2], k3[2], k4[2]),
        rk4_combine(y[3], dt[3], k1[3], k2[3], k3[3], k4[3]),
    )


@njit(cache=True, nogil=True, inline="always")
def _pick4(do, new, old):
    """``new`` in the lanes that took the substep, ``old`` elsewhere."""
    return (
        new[0] if do[0] else old[0],
        new[1] if do[1] else old[1],
        new[2] if do[2] else old[2],
        new[3] if do[3] else old[3],
    )


@njit(cache=True, nogil=True)
def _refined_base(C, i0, j, k, span):
    """Base acceleration at the middle and the end of substep ``j`` of ``k`` of a step."""
    du = span / max(k, 1)
    return base_at(C, i0, (j + 0.5) * du, span), base_at(C, i0, (j + 1.0) * du, span)


@njit(cache=True, nogil=True, inline="always")
def _lane_base(C, i0, j, k, span, L, half, mid_col):
    """A lane's base acceleration at the middle and the end of its substep ``j`` of ``k``."""
    if k == 1 and span == L:  # one substep a step: tabulated values
        return C[i0 + half, mid_col], C[i0 + L, 0]
    return _refined_base(C, i0, j, k, span)


@njit(cache=True, nogil=True)
def _advance(
    Cs,
    h,
    L,
    Q,
    c,
    inv_m,
    f0,
    sos,
    band,
    EX,
    i_start,
    k_from,
    k_to,
    n_steps,
    n,
    lanes,
    Z1,
    Z2,
    sums,
    lo,
    hi,
    v_abs,
    r_abs,
    on,
    r_out,
    v_out,
    acc_out,
):
    """Steps ``k_from .. k_to`` of a group (:func:`run_group`): no slope scan inside.

    ``lanes`` holds the lanes' ``(r, v, F)`` (updated), ``n`` their substeps per step;
    the bookkeeping arrays are as in :func:`run_group`. Returns the last step done.
    """
    C0, C1, C2, C3 = Cs
    last = C0.shape[0] - 1
    # the middle of a step: a sample (L even) or the middle of the interval after sample
    # i0 + L // 2 (L odd)
    half = L // 2
    mid_col = 0 if L % 2 == 0 else MIDPOINT
    H = L * h
    dt_n = (H / n[0], H / n[1], H / n[2], H / n[3])  # the substep without refinement
    record = r_out.shape[0] == C0.shape[0]
    r = (lanes[0, 0], lanes[1, 0], lanes[2, 0], lanes[3, 0])
    v = (lanes[0, 1], lanes[1, 1], lanes[2, 1], lanes[3, 1])
    F = (lanes[0, 2], lanes[1, 2], lanes[2, 2], lanes[3, 2])
    g1 = (c[0][1], c[1][1], c[2][1], c[3][1])  # bumper thresholds
    g2 = (c[0][2], c[1][2], c[2][2], c[3][2])
    v_coul = (1.0 / c[0][12], 1.0 / c[1][12], 1.0 / c[2][12], 1.0 / c[3][12])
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
            acc = _accel4((0.0, 0.0, 0.0, 0.0), F, inv_m)  # the seat acceleration -F/m
            x = weigh4(acc, Z1, Z2, sos)
            if counted:
                for q in range(GROUP):
                    sums[q] += x[q] * x[q]
            if EX is not None:
                for q in range(GROUP):
                    stream_extra(x[q], acc[q], counted, EX[q], band)
        if counted:
            for q in range(GROUP):
                lo[q] = min(lo[q], r[q])
                hi[q] = max(hi[q], r[q])
                if EX is not None:
                    stroke_point(EX[q], r[q], g1[q])
        if record and on[0]:
            r_out[k] = r[0]
            v_out[k] = v[0]
            acc_out[k] = -F[0] * inv_m[0]
        if k == n_steps or not (on[0] or on[1] or on[2] or on[3]):
            break
        span = min(L, last - i0)
        Hk = span * h
        # step [t_i0, t_i0 + Hk], base acceleration from the interpolant
        a0 = (C0[i0, 0], C1[i0, 0], C2[i0, 0], C3[i0, 0])
        for q in range(GROUP):
            kq = 0
            if on[q]:
                kq = _interval_substeps(
                    a0[q], Hk, F[q], r[q], v[q], inv_m[q], g1[q], g2[q], v_coul[q], n[q]
                )
            if Q > 1:
                kq = -(-kq // Q) * Q
                ps[q] = max(kq // Q, 1)
            ks[q] = kq
            dts[q] = dt_n[q] if (kq == n[q] and span == L) else Hk / max(kq, 1)
        k0, k1, k2, k3 = ks[0], ks[1], ks[2], ks[3]
        dt = (dts[0], dts[1], dts[2], dts[3])
        hdt = (0.5 * dts[0], 0.5 * dts[1], 0.5 * dts[2], 0.5 * dts[3])
        for j in range(max(max(k0, k1), max(k2, k3))):
            b0, e0 = _lane_base(C0, i0, j, k0, span, L, half, mid_col)
            b1, e1 = _lane_base(C1, i0, j, k1, span, L, half, mid_col)
            b2, e2 = _lane_base(C2, i0, j, k2, span, L, half, mid_col)
            b3, e3 = _lane_base(C3, i0, j, k3, span, L, half, mid_col)
            am = (b0, b1, b2, b3)
            a1 = (e0, e1, e2, e3)
            k1v = _accel4(a0, F, inv_m)
            k2r, k2v = _stage4(r, v, v, k1v, hdt, am, c, inv_m, f0)
            k3r, k3v = _stage4(r, v, k2r, k2v, hdt, am, c, inv_m, f0)
            k4r, k4v = _stage4(r, v, k3r, k3v, dt, a1, c, inv_m, f0)
            r_new = _combine4(r, dt, v, k2r, k3r, k4r)
            v_new = _combine4(v, dt, k1v, k2v, k3v, k4v)
            F_new = _forces4(r_new, v_new, c, f0)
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
                        _feed_row(-F_new[q] * inv_m[q], Z1, Z2, q, sos, sums, counted, EX, band)
            do = (j < k0, j < k1, j < k2, j < k3)
            r = _pick4(do, r_new, r)
            v = _pick4(do, v_new, v)
            F = _pick4(do, F_new, F)
            a0 = _pick4(do, a1, a0)
        for q in range(GROUP):  # the visited range
            v_abs[q] = max(v_abs[q], abs(v[q]))
            r_abs[q] = max(r_abs[q], abs(r[q]))
    for q in range(GROUP):
        lanes[q, 0], lanes[q, 1], lanes[q, 2] = r[q], v[q], F[q]
    return k_done


@njit(cache=True, nogil=True)
def run_group(
    Cs, h, L, Q, c, m, r0, f0, sos, n_in, active, i_start, r_out, v_out, acc_out, band, EX
):
    """Integrate four designs side by side over their records with RK4 substeps.

    The four designs (the *lanes*) advance together, stage by stage, so that the
    processor overlaps four independent dependency chains, and the eight exponentials of
    a stage are evaluated as two 4-lane vectors (:func:`_forces4`). A lane takes its own
    substeps (a lane that needs fewer in a step skips the rest: its state is kept), so
    each design performs exactly the floating-point operations it would perform alone and
    its result does not depend on the other lanes. Lanes with ``active`` False are not
    integrated (their inputs may be copies of an active lane's).

    Each lane has its own base record, given as its interpolant (``Cs``: four
    :func:`base_interpolant` arrays of records of one length and sample interval ``h``
    [s]; they may be the same array), coefficients ``c`` (of
    :func:`seatmoo.forces.design_coefficients`), suspended mass ``m`` [kg], initial
    displacement ``r0`` [m] (it starts at rest there) and constant force ``f0`` [N] added to
    the suspension force: the equation of motion is ``m r'' = -m a_base - F(r, r') - f0``
    (``f0 = 0`` and ``r0 = 0``: the seat levelled for its load, the model of the paper);
    these are 4-tuples. A step spans ``L`` samples (the last one what remains of the
    record) and feeds the weighting filter ``Q`` times (``Q > 1`` needs ``L = 1``:
    substep counts are then multiples of ``Q`` and the filter is fed at every ``n/Q``-th
    substep end); ``sos`` is the weighting filter for the rate ``Q / (L h)``; ``n_in`` are
    the lanes' substeps per step.

    Returns ``(sums, lo, hi, status, need)``, arrays of four: per lane the sum of the
    squared weighted seat acceleration over the step ends from sample ``i_start`` on
    (:func:`filter_points` of them) and the extremes of ``r`` from there on, the status
    (``STATUS_RESTART``: the visited range needs ``need`` substeps per step; checked every
    :data:`CHECK_EVERY` steps). If ``r_out`` has the record's length (use with ``L = 1``),
    lane 0's ``r``, ``v`` and seat acceleration are written at every sample. ``EX`` is
    (4, :func:`extra_state`): the lanes' streamed-objective states (:func:`stream_extra`,
    :func:`stroke_point`; ``band`` is the band-pass of the filter rate), or None: then
    nothing beyond SEAT and RS is computed (numba compiles that case apart, its branches
    pruned).
    """
    T = Cs[0].shape[0]
    last = T - 1
    n_steps = (last + L - 1) // L
    inv_m = (1.0 / m[0], 1.0 / m[1], 1.0 / m[2], 1.0 / m[3])
    n_sec = sos.shape[0]
    Z1 = np.zeros((n_sec, GROUP))  # weighting filter states, lane by lane
    Z2 = np.zeros((n_sec, GROUP))
    sums = np.zeros(GROUP)
    lo = np.full(GROUP, np.inf)
    hi = np.full(GROUP, -np.inf)
    v_abs = np.zeros(GROUP)
    r_abs = np.array([abs(r0[0]), abs(r0[1]), abs(r0[2]), abs(r0[3])])
    seen = np.zeros((GROUP, 2))  # visited range (v, r) at the last slope scan
    status = np.full(GROUP, STATUS_OK)
    need = np.zeros(GROUP, dtype=np.int64)
    on = np.array([active[0], active[1], active[2], active[3]])
    n = np.array([-(-n_in[q] // Q) * Q for q in range(GROUP)])  # whole substeps a point
    if EX is not None:  # pruned at compile time when None
        EX[:] = 0.0
    F = _forces4(r0, (0.0, 0.0, 0.0, 0.0), c, f0)
    lanes = np.zeros((GROUP, 3))
    for q in range(GROUP):
        lanes[q, 0], lanes[q, 2] = r0[q], F[q]
    H = L * h
    k_from = 0
    while k_from <= n_steps:
        # to the next step after which the visited range is checked (every CHECK_EVERY
        # steps and after the last one), then the final point alone
        k_to = min(k_from - k_from % CHECK_EVERY + CHECK_EVERY - 1, n_steps - 1)
        if k_from == n_steps:
            k_to = n_steps
        k = _advance(
            Cs, h, L, Q, c, inv_m, f0, sos, band, EX, i_start, k_from, k_to, n_steps, n,
            lanes, Z1, Z2, sums, lo, hi, v_abs, r_abs, on, r_out, v_out, acc_out,
        )  # fmt: skip
        if k_to == n_steps or k < k_to:  # the end, or every lane stopped
            break
        # a run that left the bounds or turned non-finite stays so until here: its range
        # is a running maximum and NaN persists
        for q in range(GROUP):
            if not on[q]:
                continue
            r, v, F_q = lanes[q, 0], lanes[q, 1], lanes[q, 2]
            if r_abs[q] > R_LIMIT or v_abs[q] > V_LIMIT:
                status[q] = STATUS_OUT_OF_BOUNDS
            elif not (math.isfinite(r) and math.isfinite(v) and math.isfinite(F_q)):
                status[q] = STATUS_NONFINITE
            elif v_abs[q] > seen[q, 0] or r_abs[q] > seen[q, 1]:
                seen[q, 0], seen[q, 1] = v_abs[q], r_abs[q]
                need[q] = required_substeps(H, v_abs[q], r_abs[q], c[q], m[q])
                if need[q] > n[q]:
                    status[q] = STATUS_RESTART
            on[q] = status[q] == STATUS_OK
        k_from = k_to + 1
    return sums, lo, hi, status, need


@njit(cache=True, nogil=True)
def _streamed(extra, states):
    """``states`` when ``extra`` holds streamed-objective states, else None.

    A function of its own so that numba compiles the None case apart: with ``extra``
    None it returns None, and the callee's ``is None`` branches are pruned.
    """
    if extra is None:
        return None
    return states


@njit(cache=True, nogil=True, inline="always")
def _settle(q, s, lo, hi, st, need, sum_sq, r_min, r_max, status, n_sub, again):
    """Record design ``q``'s run, or queue it again with more substeps."""
    if st == STATUS_OK:
        sum_sq[q], r_min[q], r_max[q], status[q] = s, lo, hi, STATUS_OK
        return
    if n_sub[q] >= N_SUB_MAX:
        status[q] = STATUS_TOO_STIFF if st == STATUS_RESTART else st
        return
    # a run that blew up tells nothing about the range it needs
    want = need if st == STATUS_RESTART else 4 * n_sub[q]
    n_sub[q] = min(max(want, n_sub[q] + 1), N_SUB_MAX)
    again[q] = True


@njit(cache=True, nogil=True)
def run_batch(C, rec, h, L, Q, X, P, r0, f0, sos, i_start, r_out, v_out, acc_out, band, extra):
    """Run every row of ``X`` (N, 4) to a trustworthy substep count.

    Row ``i`` is design ``X[i]`` with the model constants ``P[i]`` (rows of
    :meth:`SeatParameters.as_array`), driven by the base record ``C[rec[i]]`` (``C`` is
    (S, T, 6): the :func:`base_interpolant` of records of one sample interval ``h`` [s]
    and one length), starting at rest at ``r0[i]`` [m] with the constant force ``f0[i]``
    [N], integrated in steps of ``L`` samples feeding the weighting ``sos`` ``Q`` times a
    step (see :func:`run_group`; :func:`step_plan` gives ``L`` and ``Q``).

    Rows run in groups of four (:func:`run_group`) in the order of their substep counts
    (lanes of equal counts waste no stages), from the substeps their laws' slopes at the
    initial state demand; a row whose visited range needs more substeps, or that blew up with
    fewer, is queued again, from its initial state, with more. Returns
    ``(sum_sq, r_min, r_max, status, n_sub)`` per row. If ``r_out``, ``v_out``,
    ``acc_out`` have the record's length (use with ``N = 1`` and ``L = Q = 1``), they
    receive the first row's histories. ``extra`` is (N, :func:`extra_state`) to stream
    the objectives beyond SEAT and RS through the band-pass ``band`` (row ``i`` receives
    design ``i``'s final state), or None for none (a separate compilation, which does no
    work beyond SEAT and RS).
    """
    N = X.shape[0]
    coefs = [design_coefficients(X[i, 0], X[i, 1], X[i, 2], X[i, 3], P[i]) for i in range(N)]
    mass = P[:, _M].copy()
    sum_sq = np.zeros(N)
    r_min = np.full(N, np.nan)
    r_max = np.full(N, np.nan)
    status = np.full(N, STATUS_OK)
    H = L * h
    # Start from the substeps the slopes at the initial state already demand (friction and
    # laminar damper at v = 0, spring and bumper up to |r0|): every later check scans a
    # range that contains them, so a run with fewer would be restarted anyway.
    n_sub = np.empty(N, dtype=np.int64)
    for i in range(N):
        r_init = max(_AT_REST, abs(r0[i]))
        n_sub[i] = min(required_substeps(H, _AT_REST, r_init, coefs[i], mass[i]), N_SUB_MAX)
    queue = np.argsort(n_sub, kind="mergesort")
    lanes = np.zeros((GROUP, 0 if extra is None else extra.shape[1]))  # a group's states
    while queue.shape[0] > 0:
        again = np.zeros(N, dtype=np.bool_)
        for g in range(0, queue.shape[0], GROUP):
            size = min(GROUP, queue.shape[0] - g)
            # idle lanes repeat the group's first row; they are not integrated
            i0 = queue[g]
            i1 = queue[g + 1] if size > 1 else i0
            i2 = queue[g + 2] if size > 2 else i0
            i3 = queue[g + 3] if size > 3 else i0
            Cs = (C[rec[i0]], C[rec[i1]], C[rec[i2]], C[rec[i3]])
            cs = (coefs[i0], coefs[i1], coefs[i2], coefs[i3])
            ms = (mass[i0], mass[i1], mass[i2], mass[i3])
            r0s = (r0[i0], r0[i1], r0[i2], r0[i3])
            f0s = (f0[i0], f0[i1], f0[i2], f0[i3])
            ns = (n_sub[i0], n_sub[i1], n_sub[i2], n_sub[i3])
            act = (True, size > 1, size > 2, size > 3)
            EX = _streamed(extra, lanes)  # None: SEAT and RS only, pruned at compile time
            sums, lo, hi, st, need = run_group(
                Cs, h, L, Q, cs, ms, r0s, f0s, sos, ns, act, i_start, r_out, v_out, acc_out,
                band, EX,
            )  # fmt: skip
            if extra is not None:
                for q in range(size):  # the lanes' streamed states back to their rows
                    extra[queue[g + q]] = lanes[q]
            for q in range(size):
                _settle(
                    queue[g + q], sums[q], lo[q], hi[q], st[q], need[q], sum_sq, r_min, r_max,
                    status, n_sub, again,
                )  # fmt: skip
        queue = np.nonzero(again)[0]
        queue = queue[np.argsort(n_sub[queue], kind="mergesort")]
    return sum_sq, r_min, r_max, status, n_sub
