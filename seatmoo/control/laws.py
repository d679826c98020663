"""The controlled dampers' laws, written once as compiled scalars (numba, no GIL).

The controlled-seat integrator (:mod:`seatmoo.simulation._kernel.control`), the reference solver
(:func:`seatmoo.simulation.reference.reference_controlled_summary`) and the force-loop helpers of
:mod:`seatmoo.control` all evaluate :func:`controlled_derivatives`: the right-hand side of
the seat whose orifice damper is replaced by a controlled one, the spring, the bumpers
and the friction of :mod:`seatmoo.forces` staying as they are.

State of one design, in this order (:data:`N_STATE`)::

    r, v      relative displacement [m] and velocity [m/s] of the pan (as the passive seat)
    vb        the controller's estimate of the base's absolute velocity [m/s]
    s1        actuator state: damping coefficient [N s/m] (semi-active), force [N]
              (ideal skyhook, active), the MR damper's filtered voltage [V] or the
              orifice valve's position (0 open, 1 closed) [-]
    s2, s3    the MR damper's Bouc-Wen variable z [m] and internal displacement y [m]
    E, E_sup  energy dissipated in the damper, int F_d v dt [J], and energy supplied by
              an actuator, int max(-F_d v, 0) dt [J]

Sign convention (that of :mod:`seatmoo.forces`): ``F_d`` is the force against the
relative motion, the pan accelerates by ``-(F_s + F_b + F_f + F_d + f0)/m``; a damper
dissipates when ``F_d v > 0``. Absolute velocities are upwards: the pan's is ``v_s = v +
vb``, the base's ``vb``.

The base velocity is the base acceleration integrated by a leaky integrator,
``vb' = a_base - omega_hp vb`` (a first-order high-pass of corner ``omega_hp`` applied to
the true base velocity): a real controller integrates an accelerometer the same way, and
the leak removes the drift an offset or a low-frequency error of the record would build
up. Its phase lead at ``omega`` is ``atan(omega_hp/omega)``.
"""

from __future__ import annotations

import math
import warnings

from numba import njit
from numba.core.errors import NumbaIRAssumptionWarning
from numba.extending import overload

from seatmoo.forces import (
    C_F_C,
    C_INV_V_COUL,
    C_INV_V_ST,
    C_STRIBECK,
    damper_eval,
    friction_eval,
    position_force_eval,
)

# ----------------------------------------------------------------- kinds and layout
#: Controller kinds (the integer the compiled code branches on).
SKYHOOK = 1
GROUNDHOOK = 2
HYBRID = 3
SH_ADD = 4
MR = 5
LQR = 6
VALVE = 7

#: Modes of the skyhook and groundhook laws.
MODE_CONTINUOUS = 0
MODE_ON_OFF = 1
MODE_IDEAL = 2

#: Commands of the MR damper's voltage.
MR_SKYHOOK = 0
MR_CONSTANT = 1
MR_SH_ADD = 2

#: States per design (see the module notes).
N_STATE = 8
#: Length of a controller's parameter row (``Controller.as_array``).
N_CONTROL = 24

# positions in the parameter row
P_C_MIN = 0  # lowest damping [N s/m] (LQR: the actuator's passive damping)
P_C_MAX = 1  # highest damping [N s/m]
P_TAU = 2  # actuator time constant [s] (0: instantaneous)
P_OMEGA_HP = 3  # corner of the base-velocity integrator [rad/s]
P_GAIN = 4  # c_sky, c_gnd, the hybrid's reference gain [N s/m]; MR: force scale [-]
P_ALPHA = 5  # hybrid blend [-]; SH-ADD crossover [rad/s]; MR: largest voltage [V]
P_MODE = 6  # skyhook/groundhook mode; MR command
P_EXTRA = 7  # MR: constant voltage [V] or SH-ADD crossover [rad/s]
P_K_R = 7  # LQR gain on r [N/m]
P_K_V = 8  # LQR gain on v [N s/m]
P_K_VB = 9  # LQR gain on vb [N s/m]
P_F_MAX = 10  # LQR force limit [N]
P_STROKE = 11  # LQR stroke limit [m]
P_RATE = 15  # 1/tau [1/s] (0 when tau = 0): the lag's rate, set with P_TAU
P_SOFT = 16  # valve: the open orifice's (lam_B, turb_B, lam_A, turb_A), 16-19
P_HARD = 20  # valve: the closed orifice's, 20-23

# --------------------------------------------------- the MR damper (Spencer et al. 1997)
# Parameters of the phenomenological model identified by Spencer, Dyke, Sain and Carlson
# (1997) for their prototype damper, converted from their N, cm, V units to SI. The
# force scale of MRDamper multiplies the five force coefficients (c0, c1, k0, k1, alpha):
# the internal kinematics (y, z) are unchanged by it, so the force scales exactly.
MR_C0A = 21.0e2  # [N s/m]   (21.0 N s/cm)
MR_C0B = 3.50e2  # [N s/m/V] (3.50 N s/cm/V)
MR_K0 = 46.9e2  # [N/m]     (46.9 N/cm)
MR_C1A = 283.0e2  # [N s/m]  (283 N s/cm)
MR_C1B = 2.95e2  # [N s/m/V] (2.95 N s/cm/V)
MR_K1 = 5.00e2  # [N/m]     (5.00 N/cm)
MR_ALPHA_A = 140.0e2  # [N/m]  (140 N/cm)
MR_ALPHA_B = 695.0e2  # [N/m/V] (695 N/cm/V)
MR_GAMMA = 363.0e4  # [1/m^2] (363 cm^-2)
MR_BETA = 363.0e4  # [1/m^2] (363 cm^-2)
MR_A = 301.0  # [-]
MR_N = 2.0  # [-]
MR_ETA = 190.0  # [1/s] the first-order filter of the voltage
#: Largest |z| of the Bouc-Wen variable [m]: ``(A/(beta + gamma))^(1/n)``.
MR_Z_MAX = (MR_A / (MR_BETA + MR_GAMMA)) ** (1.0 / MR_N)


@njit(cache=True, nogil=True)
def bouc_wen_rates(x, xd, y, z, u, scale):
    """``(y', z', F)`` of the Spencer et al. (1997) model at the piston motion ``(x, xd)``.

    ``u`` is the filtered voltage [V], ``scale`` the force scale [-]; the accumulator's
    spring acts from ``x = 0`` (its preload belongs to the levelling). Eqs. (7)-(10) of
    the paper: ``y' = (alpha z + c0 x' + k0 (x - y))/(c0 + c1)``, ``z' = -gamma |x' - y'|
    z |z|^(n-1) - beta (x' - y') |z|^n + A (x' - y')``, ``F = c1 y' + k1 x``.
    """
    c0 = scale * (MR_C0A + MR_C0B * u)
    c1 = scale * (MR_C1A + MR_C1B * u)
    alpha = scale * (MR_ALPHA_A + MR_ALPHA_B * u)
    yd = (alpha * z + c0 * xd + scale * MR_K0 * (x - y)) / (c0 + c1)
    d = xd - yd
    az = abs(z)
    zn = az * az if MR_N == 2.0 else az**MR_N  # n = 2 exactly: no pow in the inner loop
    zn1 = az if MR_N == 2.0 else az ** (MR_N - 1.0)
    zd = -MR_GAMMA * abs(d) * z * zn1 - MR_BETA * d * zn + MR_A * d
    return yd, zd, c1 * yd + scale * MR_K1 * x


# The Bouc-Wen variable is rate-independent: dz/dw = A - gamma sgn(dw) z|z| - beta z^2 along
# the gap w = x - y, whatever the speed. With n = 2 and gamma = beta (the parameters above)
# it has a closed form along a monotone path (bouc_wen_z), which the compiled integrator
# uses instead of integrating z' (whose rate reaches 1e4 1/s in the sliding damper).
assert MR_N == 2.0 and MR_GAMMA == MR_BETA, "bouc_wen_z is the closed form for n = 2, gamma = beta"
#: ``(gamma + beta) z_max`` [1/m]: the loading branch's ``z = z_max tanh(K w + atanh(z0/z_max))``.
MR_TANH_RATE = (MR_GAMMA + MR_BETA) * MR_Z_MAX


@njit(cache=True, nogil=True)
def bouc_wen_z(z0, dw):
    """The Bouc-Wen variable ``z`` [m] after the gap ``w = x - y`` moves by ``dw`` [m] from ``z0``.

    The exact solution of ``dz/dw = A - gamma sgn(dw) z|z| - beta z^2`` (Spencer et al.
    1997, Eq. 9 divided by ``w' = x' - y'``) along a monotone path, for ``n = 2`` and
    ``gamma = beta``: unloading (``z0 dw < 0``) ``z`` moves linearly, ``dz/dw = A``, until it
    crosses zero; loading it follows ``z_max tanh((gamma + beta) z_max dw + atanh(z0/z_max))``
    towards ``sgn(dw) z_max``.
    """
    return bouc_wen_z_from(z0, bouc_wen_ratio(z0), dw)


@njit(cache=True, nogil=True, inline="always")
def bouc_wen_ratio(z0):
    """``z0/z_max`` in ``[-1, 1]``: where ``z0`` lies on the loading branch
    (:func:`bouc_wen_z`)."""
    return min(max(z0 * (1.0 / MR_Z_MAX), -1.0), 1.0)


@njit(cache=True, nogil=True, inline="always")
def _tanh(u):
    """``tanh(u)`` from ``expm1``, to a few units in the last place (12 ns a call against
    ``math.tanh``'s 18 ns in a compiled loop, measured on one processor)."""
    e = math.expm1(-2.0 * abs(u))
    t = -e / (2.0 + e)
    return t if u >= 0.0 else -t


@njit(cache=True, nogil=True, inline="always")
def bouc_wen_z_from(z0, ratio, dw):
    """:func:`bouc_wen_z` given ``ratio = bouc_wen_ratio(z0)`` (the compiled integrator takes
    it once a substep).

    The loading branch as ``z_max (t + z0/z_max)/(1 + t z0/z_max)`` with ``t = tanh(K dw)``:
    ``tanh`` of the sum ``K dw + atanh(z0/z_max)``, without the ``atanh``. Loading, ``t``
    and ``z0`` have one sign, so that neither sum cancels.
    """
    if dw == 0.0:
        return z0
    if z0 * dw < 0.0:  # unloading: dz/dw = A (gamma = beta) until z = 0
        dz = MR_A * dw
        if abs(dz) <= abs(z0):
            return z0 + dz
        return MR_Z_MAX * _tanh(MR_TANH_RATE * (dw + z0 / MR_A))  # on, past z = 0
    t = _tanh(MR_TANH_RATE * dw)
    return MR_Z_MAX * ((t + ratio) / (1.0 + t * ratio))


@njit(cache=True, nogil=True)
def bouc_wen_slope(z, loading):
    """``dz/dw`` [-] at ``z``: ``A - (gamma + beta) z^2`` loading, ``A`` unloading.

    For ``n = 2`` and ``gamma = beta`` (:func:`bouc_wen_z`).
    """
    return MR_A - (MR_GAMMA + MR_BETA) * z * z if loading else MR_A


# ------------------------------------------------------------------- semi-active laws
@njit(cache=True, nogil=True, inline="always")
def _clip_coefficient(F_want, v, c_min, c_max):
    """The damping in ``[c_min, c_max]`` closest to delivering ``F_want`` at velocity ``v``.

    A damper delivers ``c v`` only: where ``F_want v <= 0`` (the wanted force would put
    energy in) the lowest damping; else ``F_want / v`` clipped to the range.
    """
    if F_want * v <= 0.0:
        return c_min
    # compared before dividing: most of the time the command sits at a bound
    a, av = abs(F_want), abs(v)
    if a >= c_max * av:
        return c_max
    if a <= c_min * av:
        return c_min
    return F_want / v


@njit(cache=True, nogil=True)
def damping_command(kind, cp, v, vs, vb, a_pan):
    """The semi-active law's damping command [N s/m] (Skyhook to SH-ADD).

    ``v`` relative velocity, ``vs`` and ``vb`` the absolute velocities of pan and base
    [m/s], ``a_pan`` the pan's absolute acceleration [m/s^2] (used by SH-ADD only).

    * skyhook (Karnopp et al. 1974): wanted force ``c_sky vs``; on-off: ``c_max`` when
      ``vs v > 0``, else ``c_min``;
    * groundhook: wanted force ``-c_gnd vb`` (damping the base's motion); on-off:
      ``c_max`` when ``-vb v > 0``;
    * hybrid: wanted force ``c_ref (alpha vs - (1 - alpha) vb)``;
    * mixed skyhook-ADD (Savaresi and Spelta 2007): with ``alpha`` the crossover
      frequency, ``c_max`` when ``a^2 <= alpha^2 vs^2`` and ``vs v > 0`` (skyhook's
      switch) or ``a^2 > alpha^2 vs^2`` and ``a v > 0`` (the acceleration-driven
      damper's), else ``c_min``.
    """
    if kind == SH_ADD:
        return _sh_add_command(cp, v, vs, a_pan)
    return _mode_command(cp, wanted_force(kind, cp, vs, vb), v)


def hook_command(kind, cp, v, vs, vb, a_pan):
    """:func:`damping_command` of a kind known when the code is compiled (compiled code only).

    Parameters
    ----------
    kind : int
        A constant of the compiled function (:data:`SKYHOOK`, :data:`GROUNDHOOK`,
        :data:`HYBRID` or :data:`SH_ADD`): the compiler takes that law's command alone,
        inlined (not a constant: :func:`damping_command`, which chooses at run time).
    cp, v, vs, vb, a_pan
        As :func:`damping_command`.

    Returns
    -------
    float
        :func:`damping_command`'s, the same bits.
    """
    raise TypeError("hook_command is called from compiled code, with a constant kind")


@overload(hook_command, inline="always", prefer_literal=True, jit_options={"nogil": True})
def _hook_command(kind, cp, v, vs, vb, a_pan):
    value = getattr(kind, "literal_value", None)
    if value == SH_ADD:

        def command(kind, cp, v, vs, vb, a_pan):
            return _sh_add_command(cp, v, vs, a_pan)

    elif value in (SKYHOOK, GROUNDHOOK, HYBRID):  # the kind a constant: its force alone

        def command(kind, cp, v, vs, vb, a_pan):
            return _mode_command(cp, wanted_force(kind, cp, vs, vb), v)

    else:  # not a constant: chosen at run time

        def command(kind, cp, v, vs, vb, a_pan):
            return damping_command(kind, cp, v, vs, vb, a_pan)

    return command


@njit(cache=True, nogil=True, inline="always")
def _mode_command(cp, want, v):
    """The damping for the wanted force ``want`` at ``v``: on-off or clipped."""
    c_min, c_max = cp[P_C_MIN], cp[P_C_MAX]
    if cp[P_MODE] == MODE_ON_OFF:
        return c_max if want * v > 0.0 else c_min
    return _clip_coefficient(want, v, c_min, c_max)


@njit(cache=True, nogil=True, inline="always")
def wanted_force(kind, cp, vs, vb):
    """The force [N] the skyhook, groundhook or hybrid law wants (:func:`damping_command`).

    Parameters
    ----------
    kind : int
        :data:`SKYHOOK` (``c_sky vs``), :data:`GROUNDHOOK` (``-c_gnd vb``) or
        :data:`HYBRID` (``c_ref (alpha vs - (1 - alpha) vb)``).
    cp : ndarray
        The controller's parameter row.
    vs, vb : float
        The absolute velocities of pan and base [m/s].

    Returns
    -------
    float
        The force: a semi-active damper's command (:func:`damping_command`), an ideal
        actuator's force.
    """
    if kind == SKYHOOK:
        return cp[P_GAIN] * vs
    if kind == GROUNDHOOK:
        return -cp[P_GAIN] * vb
    al = cp[P_ALPHA]  # HYBRID
    return cp[P_GAIN] * (al * vs - (1.0 - al) * vb)


@njit(cache=True, nogil=True, inline="always")
def _base_velocity_rate(cp, vb, a_base):
    """``vb'`` [m/s^2]: the leaky integrator of the base acceleration (module notes),
    ``a_base - omega_hp vb``."""
    return a_base - cp[P_OMEGA_HP] * vb


@njit(cache=True, nogil=True, inline="always")
def _sh_add_command(cp, v, vs, a_pan):
    """SH-ADD's command (:func:`damping_command`)."""
    c_min, c_max = cp[P_C_MIN], cp[P_C_MAX]
    al = cp[P_ALPHA]
    if a_pan * a_pan - al * al * vs * vs <= 0.0:
        return c_max if vs * v > 0.0 else c_min
    return c_max if a_pan * v > 0.0 else c_min


@njit(cache=True, nogil=True, inline="always")
def _lqr_command(cp, r, v, vb):
    """The active force command [N]: ``-K x``, limited in force and at the stroke limit."""
    F = cp[P_K_R] * r + cp[P_K_V] * v + cp[P_K_VB] * vb
    f_max = cp[P_F_MAX]
    F = f_max if F > f_max else (-f_max if F < -f_max else F)
    # beyond the stroke limit the actuator never pushes the pan further out (F r < 0 does)
    if abs(r) >= cp[P_STROKE] and F * r < 0.0:
        F = 0.0
    return F


@njit(cache=True, nogil=True)
def controlled_derivatives(kind, cp, r, v, vb, s1, s2, s3, a_base, c, inv_m, f0):
    """Right-hand side of the controlled seat at one state.

    Parameters are those of the module notes: ``kind`` and ``cp`` the controller (a row
    of :meth:`seatmoo.control.Controller.as_array`), ``c`` the design's coefficients
    (:func:`seatmoo.forces.design_coefficients`; its orifice damper is not used), ``inv_m``
    the inverse mass [1/kg], ``f0`` the constant force [N], ``a_base`` the base
    acceleration [m/s^2].

    Returns
    -------
    tuple
        ``(v', vb', s1', s2', s3', F_d, a_pan)``: the rates of the states ``v`` to ``s3``
        (``r' = v``; ``E' = F_d v``), the controlled damper's force [N] and the pan's
        absolute acceleration [m/s^2].
    """
    F_rest = (
        position_force_eval(r, c)
        + friction_eval(v, c[C_STRIBECK], c[C_INV_V_ST], c[C_F_C], c[C_INV_V_COUL])
        + f0
    )
    return controlled_rates(
        kind, cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, (math.nan, math.nan)
    )


@njit(cache=True, nogil=True, inline="always")
def controlled_rates(kind, cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0):
    """:func:`controlled_derivatives` given ``F_rest``, the force of the passive parts.

    ``F_rest`` is the spring, bumper and friction force plus the constant force [N] at
    ``(r, v)``: the compiled integrator evaluates the friction's exponentials of four
    designs at once and passes the sum in. For the MR damper ``gap0 = (w0, ratio0)``: NaN
    ``w0`` integrates the Bouc-Wen ``z`` (``s2``) by its rate (the paper's equations, as
    the reference solver does); a number ``w0`` [m] is the gap ``x - y`` at the start of
    the compiled integrator's substep and ``ratio0`` its :func:`bouc_wen_ratio`, in which
    ``s2`` holds ``z`` at that start (its rate 0) and ``z`` is :func:`bouc_wen_z` of the
    gap's move since (the integrator sets ``s2`` after the substep).

    The law of each family of :data:`FAMILY` is a function of its own
    (:func:`_mr_rates`, :func:`_valve_rates`, :func:`_lqr_rates`, :func:`_hook_rates`);
    :func:`family_rates` picks one when the code is compiled.
    """
    if kind == MR:
        return _mr_rates(cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0)
    if kind == VALVE:
        return _valve_rates(cp, r, v, vb, s1, a_base, F_rest, inv_m)
    if kind == LQR:
        return _lqr_rates(cp, r, v, vb, s1, a_base, F_rest, inv_m)
    return _hook_rates(kind, cp, r, v, vb, s1, a_base, F_rest, inv_m)


#: The laws' families: the controller kinds whose rates are one function
#: (:func:`family_rates`). The skyhook, groundhook, hybrid and SH-ADD laws share
#: :func:`_hook_rates` (a damping command, :func:`damping_command`); the MR damper, the
#: orifice valve and the LQR force are each a family of one.
HOOKS = 0
FAMILY = {SKYHOOK: HOOKS, GROUNDHOOK: HOOKS, HYBRID: HOOKS, SH_ADD: HOOKS, MR: MR, LQR: LQR,
          VALVE: VALVE}  # fmt: skip


def family_rates(family, kind, cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0):
    """:func:`controlled_rates` of a family known when the code is compiled (compiled code only).

    Parameters
    ----------
    family : int
        A constant of the compiled function, a value of :data:`FAMILY`: the compiler
        reads it and takes that family's law alone, so that an integrator compiled for
        one family carries no code of the others' (not a constant: every law, chosen at
        run time, as :func:`controlled_rates`).
    kind, cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0
        As :func:`controlled_rates`.

    Returns
    -------
    tuple
        :func:`controlled_rates`'s, the same bits.
    """
    raise TypeError("family_rates is called from compiled code, with a constant family")


# Inlined where they are called, as the laws they pick are (a call would cost 35 % more
# time in the integrator, hook_command as a call up to 20 % more). numba's check of its
# intermediate code warns, on Python 3.11, that variables of a function inlined through
# an overload are "not in scope" (numba/numba#7802, #9489): a check of numba's own
# bookkeeping, not of the numbers, which tests/simulation/test_control.py holds against
# the reference solver. Only the warnings of these overloads' inlined code are silenced
# (their names begin with the overloads'); pyproject.toml gives pytest the same filter.
warnings.filterwarnings(
    "ignore",
    message=r"variable '_(family_rates|hook_command)__locals__",
    category=NumbaIRAssumptionWarning,
)


@overload(family_rates, inline="always", prefer_literal=True, jit_options={"nogil": True})
def _family_rates(family, kind, cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0):
    value = getattr(family, "literal_value", None)
    if value == MR:

        def rates(family, kind, cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0):
            return _mr_rates(cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0)

    elif value == VALVE:

        def rates(family, kind, cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0):
            return _valve_rates(cp, r, v, vb, s1, a_base, F_rest, inv_m)

    elif value == LQR:

        def rates(family, kind, cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0):
            return _lqr_rates(cp, r, v, vb, s1, a_base, F_rest, inv_m)

    elif value == HOOKS:

        def rates(family, kind, cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0):
            return _hook_rates(kind, cp, r, v, vb, s1, a_base, F_rest, inv_m)

    else:  # not a constant: every law, chosen at run time

        def rates(family, kind, cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0):
            return controlled_rates(kind, cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0)

    return rates


@njit(cache=True, nogil=True, inline="always")
def _mr_rates(cp, r, v, vb, s1, s2, s3, a_base, F_rest, inv_m, gap0):
    """The MR damper's rates (:func:`controlled_rates`): Spencer et al.'s model driven by
    the filtered voltage ``s1``, with ``z`` in ``s2`` and ``y`` in ``s3``."""
    vs = v + vb
    dvb = _base_velocity_rate(cp, vb, a_base)
    w0, ratio0 = gap0
    if math.isnan(w0):
        yd, zd, Fd = bouc_wen_rates(r, v, s3, s2, s1, cp[P_GAIN])
    else:  # z follows the gap in closed form: s2 held through the substep's stages
        z = bouc_wen_z_from(s2, ratio0, (r - s3) - w0)
        yd, _, Fd = bouc_wen_rates(r, v, s3, z, s1, cp[P_GAIN])
        zd = 0.0
    a_pan = -(F_rest + Fd) * inv_m
    # Eq. (11): the voltage's first-order filter
    ds1 = -MR_ETA * (s1 - _mr_command(cp, v, vs, a_pan))
    return a_pan - a_base, dvb, ds1, zd, yd, Fd, a_pan


@njit(cache=True, nogil=True, inline="always")
def _valve_rates(cp, r, v, vb, s1, a_base, F_rest, inv_m):
    """The orifice valve's rates (:func:`controlled_rates`): the valve's position in ``s1``."""
    # an orifice damper whose valve moves between two orifices (Eqs. 2.6-2.8 for each):
    # the open orifice's force plus the valve state's share of the difference, exactly
    # the orifice damper when the two are one
    vs = v + vb
    dvb = _base_velocity_rate(cp, vb, a_base)
    ds1 = 0.0
    F_soft = damper_eval(v, cp[P_SOFT], cp[P_SOFT + 1], cp[P_SOFT + 2], cp[P_SOFT + 3])
    F_hard = damper_eval(v, cp[P_HARD], cp[P_HARD + 1], cp[P_HARD + 2], cp[P_HARD + 3])
    closed = 1.0 if vs * v > 0.0 else 0.0  # the skyhook's switch
    if cp[P_TAU] > 0.0:
        Fd = F_soft + s1 * (F_hard - F_soft)
        ds1 = (closed - s1) * cp[P_RATE]
    else:
        Fd = F_soft + closed * (F_hard - F_soft)
    a_pan = -(F_rest + Fd) * inv_m
    return a_pan - a_base, dvb, ds1, 0.0, 0.0, Fd, a_pan


@njit(cache=True, nogil=True, inline="always")
def _lqr_rates(cp, r, v, vb, s1, a_base, F_rest, inv_m):
    """The active force's rates (:func:`controlled_rates`): the lagged force in ``s1``."""
    dvb = _base_velocity_rate(cp, vb, a_base)
    ds1 = 0.0
    F_cmd = _lqr_command(cp, r, v, vb)
    if cp[P_TAU] > 0.0:
        Fd = cp[P_C_MIN] * v + s1
        ds1 = (F_cmd - s1) * cp[P_RATE]
    else:
        Fd = cp[P_C_MIN] * v + F_cmd
    a_pan = -(F_rest + Fd) * inv_m
    return a_pan - a_base, dvb, ds1, 0.0, 0.0, Fd, a_pan


@njit(cache=True, nogil=True, inline="always")
def _hook_rates(kind, cp, r, v, vb, s1, a_base, F_rest, inv_m):
    """The rates of the skyhook, groundhook, hybrid and SH-ADD laws
    (:func:`controlled_rates`): the lagged damping coefficient, or the ideal actuator's
    force, in ``s1``."""
    vs = v + vb
    dvb = _base_velocity_rate(cp, vb, a_base)
    ds1 = 0.0
    tau = cp[P_TAU]
    if cp[P_MODE] == MODE_IDEAL and kind != SH_ADD:
        # an actuator delivering the wanted force exactly, on top of a passive c_min
        want = wanted_force(kind, cp, vs, vb)
        if tau > 0.0:
            Fd = cp[P_C_MIN] * v + s1
            ds1 = (want - s1) * cp[P_RATE]
        else:
            Fd = cp[P_C_MIN] * v + want
        a_pan = -(F_rest + Fd) * inv_m
    elif tau > 0.0:
        Fd = s1 * v  # the lagged damping coefficient
        a_pan = -(F_rest + Fd) * inv_m
        ds1 = (hook_command(kind, cp, v, vs, vb, a_pan) - s1) * cp[P_RATE]
    else:  # instantaneous (not SH-ADD: its command depends on the force it sets)
        Fd = hook_command(kind, cp, v, vs, vb, 0.0) * v
        a_pan = -(F_rest + Fd) * inv_m
    return a_pan - a_base, dvb, ds1, 0.0, 0.0, Fd, a_pan


@njit(cache=True, nogil=True)
def initial_actuator(kind, cp):
    """The actuator state ``s1`` at rest: the lowest damping, no force, no voltage."""
    if kind == MR or kind == LQR or kind == VALVE or cp[P_MODE] == MODE_IDEAL:
        return 0.0
    return cp[P_C_MIN]


@njit(cache=True, nogil=True)
def control_eigenvalue(kind, cp, inv_m):
    """Bounds on the controller's eigenvalues [1/s]: ``(lam_coupled, lam_lag)``.

    ``lam_coupled`` adds to the force laws' bound of the seat's own motion
    (:func:`seatmoo.simulation._kernel.stiffness.eigenvalue_bound`): the largest damping
    over the mass, ``c_max/m``; for the LQR the feedback gains' ``|K_v|/m +
    sqrt(|K_r|/m)``; for the MR damper what does not depend on the Bouc-Wen slope (the
    internal dashpot's relaxation, its damping and springs over the mass; the slope's part
    is bounded step by step: :func:`mr_slope_rate`). ``lam_lag = 1/tau`` is the actuator
    lag's own real eigenvalue (the MR damper's: its voltage filter's ``eta``), a block of
    its own: the command drives it, and it reaches the motion only through the damping it
    sets, already counted in ``lam_coupled``. The integrator keeps ``dt max(lam_seat + lam_coupled,
    lam_lag) <= Z_TARGET``.
    """
    lam = 0.0
    if kind == MR:
        # the parts that do not depend on the Bouc-Wen slope dz/dw: the internal
        # dashpot's relaxation k0/(c0 + c1), the damping c0 c1/(c0 + c1) and the springs
        # k0, k1 over the mass; the slope's part is added step by step (mr_slope_rate)
        scale = cp[P_GAIN]
        u = _mr_voltage_max(cp)
        c0 = MR_C0A + MR_C0B * u
        c1 = MR_C1A + MR_C1B * u
        lam = MR_K0 / (MR_C0A + MR_C1A)
        lam += scale * c0 * c1 / (c0 + c1) * inv_m + math.sqrt(scale * (MR_K0 + MR_K1) * inv_m)
        # the voltage filter is a block of its own, as an actuator lag: the command sets
        # its input by a switch (a derivative of zero almost everywhere), nothing else
        # of the motion reaches it
        return lam, MR_ETA
    lag = cp[P_RATE]  # 1/tau, 0 without a lag
    if kind == VALVE:  # the orifices' slopes are the force laws' (the kernel scans them)
        return 0.0, lag
    if kind == LQR:
        lam += (abs(cp[P_K_V]) + cp[P_C_MIN]) * inv_m + math.sqrt(abs(cp[P_K_R]) * inv_m)
        lam += abs(cp[P_K_VB]) * inv_m
    elif cp[P_MODE] == MODE_IDEAL:
        lam += (cp[P_C_MIN] + cp[P_GAIN]) * inv_m
    else:
        lam += cp[P_C_MAX] * inv_m
    return lam, lag


@njit(cache=True, nogil=True)
def mr_slope_rate(cp, slope, inv_m, u):
    """The MR damper's eigenvalue bound [1/s] from the Bouc-Wen slope ``dz/dw`` (``slope``)
    at voltages up to ``u`` [V] (:func:`mr_step_voltage`).

    With ``z`` a function of the gap ``w = x - y`` (:func:`bouc_wen_z`), ``y' = (alpha z +
    c0 x' + k0 w)/(c0 + c1)`` relaxes at ``(alpha slope + k0)/(c0 + c1)`` and the force
    ``c1 y' + k1 x`` stiffens the seat by ``c1 (alpha slope + k0)/(c0 + c1)``; the slope's
    part of both, at the voltage ``u`` and the smallest ``c0 + c1``: ``q + sqrt(scale c1
    q/m)`` with ``q = alpha slope/(c0 + c1)`` (both grow with the voltage). ``slope`` is
    ``A`` where the damper may reverse or unload (the hysteresis loop's steep part) and
    :func:`bouc_wen_slope` while it slides (nearly 0 once ``z`` is saturated).
    """
    q = (MR_ALPHA_A + MR_ALPHA_B * u) * slope / (MR_C0A + MR_C1A)
    return q + math.sqrt(cp[P_GAIN] * (MR_C1A + MR_C1B * u) * q * inv_m)


@njit(cache=True, nogil=True, inline="always")
def mr_step_voltage(cp, u, v, vb, may_switch):
    """The highest voltage [V] the MR damper's filter can reach within a step from ``u``.

    The filter ``u' = -eta (u - V)`` moves ``u`` towards the command ``V``, so that
    within a step in which the command holds it stays below ``max(u, V)``. That holds
    for the on-off skyhook command (:func:`_mr_command`) unless the pan's absolute or
    relative velocity may change sign in the step (``may_switch``); the SH-ADD command
    also switches on the pan's acceleration, whose sign changes are not predicted, and
    the constant command is its own largest voltage: both take the largest voltage.
    """
    if cp[P_MODE] == MR_SKYHOOK and not may_switch:  # its command needs no acceleration
        return max(u, _mr_command(cp, v, v + vb, 0.0))
    return _mr_voltage_max(cp)


@njit(cache=True, nogil=True, inline="always")
def _mr_command(cp, v, vs, a_pan):
    """The MR damper's voltage command [V]: constant, on-off skyhook or SH-ADD."""
    mode = cp[P_MODE]
    if mode == MR_CONSTANT:
        return cp[P_EXTRA]
    if mode == MR_SH_ADD:
        al = cp[P_EXTRA]
        if a_pan * a_pan - al * al * vs * vs <= 0.0:
            return cp[P_ALPHA] if vs * v > 0.0 else 0.0
        return cp[P_ALPHA] if a_pan * v > 0.0 else 0.0
    return cp[P_ALPHA] if vs * v > 0.0 else 0.0  # on-off skyhook on the voltage


@njit(cache=True, nogil=True, inline="always")
def _mr_voltage_max(cp):
    """The largest voltage the MR damper's command gives [V]."""
    return cp[P_EXTRA] if cp[P_MODE] == MR_CONSTANT else cp[P_ALPHA]


@njit(cache=True, nogil=True, inline="always")
def switches(kind, cp):
    """Whether the law switches (on-off): its force jumps where a signal changes sign."""
    if kind == SH_ADD or kind == VALVE:
        return True
    if kind == MR:
        return cp[P_MODE] != MR_CONSTANT
    if kind == LQR:
        return False
    return cp[P_MODE] == MODE_ON_OFF


@njit(cache=True, nogil=True, inline="always")
def switch_weights(kind, cp):
    """Weights ``(w_s, w_b)`` of the signal whose sign, against the relative velocity's,
    switches the law: ``w_s vs + w_b vb`` of the pan's and the base's absolute
    velocities (:func:`damping_command`).

    ``(1, 0)`` for the skyhook, SH-ADD (its skyhook part), the valve and the MR damper's
    voltage; ``(0, -1)`` for the groundhook; ``(alpha, alpha - 1)`` for the hybrid's blend.
    """
    if kind == GROUNDHOOK:
        return 0.0, -1.0
    if kind == HYBRID:
        al = cp[P_ALPHA]
        return al, -(1.0 - al)
    return 1.0, 0.0


@njit(cache=True, nogil=True, inline="always")
def switch_signal(kind, cp, v, vb, a_pan, a_base):
    """The law's switching signal and its rate: ``(s, ds/dt)`` [m/s, m/s^2]
    (:func:`switch_weights`); ``a_pan`` and ``a_base`` are the absolute accelerations of
    pan and base [m/s^2]."""
    w_s, w_b = switch_weights(kind, cp)
    return w_s * (v + vb) + w_b * vb, w_s * a_pan + w_b * a_base
