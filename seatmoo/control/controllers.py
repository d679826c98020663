"""Semi-active and active dampers for the child seat, in place of the orifice damper.

Each controller is a frozen dataclass of its parameters, checked on construction; pass
one to :func:`seatmoo.simulation.simulate` as ``control=`` and the compiled integrator
runs the seat with that damper instead of the orifice damper of Eqs. 2.6-2.8 (the
spring, the bumpers and the friction stay; the design's ``d_o`` is then not used). The
laws are compiled once (:mod:`seatmoo.control.laws`) and evaluated by the integrator,
by the reference solver and by :func:`mr_force_loop` alike.

Semi-active dampers (a damping coefficient between ``c_min`` and ``c_max``, reached
through a first-order lag of time constant ``tau``):

* :class:`Skyhook` (Karnopp, Crosby and Harwood 1974), on-off or continuous (clipped);
  ``mode="ideal"`` is the active skyhook force ``c_sky v_s`` on top of a passive
  ``c_min`` (the closed form the tests check);
* :class:`Groundhook` (the base's velocity in place of the pan's; Valasek et al. 1997);
* :class:`Hybrid` (a blend ``alpha`` of the two; Ahmadian and Pare 2000);
* :class:`SkyhookADD`, the mixed skyhook / acceleration-driven damper of Savaresi and
  Spelta (2007);
* :class:`MRDamper`, a magnetorheological damper with the Bouc-Wen phenomenological model
  of Spencer, Dyke, Sain and Carlson (1997), scaled to the child seat's forces, driven by
  a voltage.

Active: :class:`ActiveLQR`, a force from an LQR design on the linearised seat, with force
and stroke limits: the upper bound of what control can do, at a cost in power.

The absolute velocities the laws need come from the controller's own integration of the
base acceleration, with a leak (a first-order high-pass of corner ``f_hp``) that removes
the drift of an integrated accelerometer: see :mod:`seatmoo.control.laws`.

References
----------
Ahmadian, M. and Pare, C. A. (2000). A quarter-car experimental analysis of alternative
semiactive control methods. Journal of Intelligent Material Systems and Structures 11(8),
604-612.

Karnopp, D., Crosby, M. J. and Harwood, R. A. (1974). Vibration control using semi-active
force generators. Journal of Engineering for Industry 96(2), 619-626.

Savaresi, S. M. and Spelta, C. (2007). Mixed sky-hook and ADD: approaching the filtering
limits of a semi-active suspension. Journal of Dynamic Systems, Measurement, and Control
129(4), 382-392.

Spencer, B. F., Dyke, S. J., Sain, M. K. and Carlson, J. D. (1997). Phenomenological model
for magnetorheological dampers. Journal of Engineering Mechanics 123(3), 230-238.

Valasek, M., Novak, M., Sika, Z. and Vaculin, O. (1997). Extended ground-hook: new concept
of semi-active control of truck's suspension. Vehicle System Dynamics 27(5-6), 289-303.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from seatmoo.control import laws

__all__ = [
    "Controller",
    "Skyhook",
    "Groundhook",
    "Hybrid",
    "SkyhookADD",
    "MRDamper",
    "ActiveLQR",
    "OrificeValve",
    "lqr_gains",
    "DEFAULT_TAU",
    "DEFAULT_F_HP",
    "DEFAULT_MR_SCALE",
    "MODES",
    "mr_force_loop",
]

#: Default actuator time constant [s]: ``1/eta`` with ``eta = 190 1/s``, the first-order
#: response of the MR damper identified by Spencer et al. (1997), Eq. (11).
DEFAULT_TAU = 1.0 / laws.MR_ETA
#: Default corner of the controller's base-velocity integrator [Hz]: a decade below the
#: paper's band (0.5-10 Hz), a phase lead of 5.7 degrees at 0.5 Hz and of 1.4 degrees at
#: 2 Hz; a record's offset decays with the time constant 1/(2 pi f_hp) = 3.2 s.
DEFAULT_F_HP = 0.05
#: Default force scale of :class:`MRDamper` [-]: Spencer et al.'s prototype is a
#: 3000 N device; at 0.15 m/s its model gives about 400 N at 0 V and 1500 N at 2.25 V,
#: scaled by 1/40 to 10 N and 38 N, the order of a child seat's spring and friction
#: forces (tens of newtons on a 20 kg suspended mass).
DEFAULT_MR_SCALE = 1.0 / 40.0
#: Modes of :class:`Skyhook`, :class:`Groundhook` and :class:`Hybrid`.
MODES = {
    "continuous": laws.MODE_CONTINUOUS,
    "on-off": laws.MODE_ON_OFF,
    "ideal": laws.MODE_IDEAL,
}
#: Commands of :class:`MRDamper`'s voltage.
MR_COMMANDS = {"skyhook": laws.MR_SKYHOOK, "constant": laws.MR_CONSTANT, "sh-add": laws.MR_SH_ADD}

#: The most damping any controller may ask [N s/m]: a hundred times the critical damping
#: of the stiffest paper seat (2 sqrt(k m) = 830 N s/m); beyond it a value in other units.
_C_LIMIT = 1e5


def _number(name, value, lo, hi, unit, *, lo_open=False, hint=""):
    """``value`` as a float in ``[lo, hi]`` (``(lo, hi]`` if ``lo_open``), or a ValueError."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number [{unit}], got {value!r}") from None
    ok = math.isfinite(x) and (x > lo if lo_open else x >= lo) and x <= hi
    if not ok:
        left = "(" if lo_open else "["
        raise ValueError(f"{name} must lie in {left}{lo:g}, {hi:g}] {unit}, got {value!r}{hint}")
    return x


@dataclass(frozen=True)
class Controller:
    """Common part of the controlled dampers (not used directly).

    Notes
    -----
    Each controller class sets ``kind``, the compiled law's kind
    (:mod:`seatmoo.control.laws`), and ``variables``, the fields a
    :class:`seatmoo.control.problem.SemiActiveSeatProblem` optimises.
    """

    kind = 0
    variables = ()

    def as_array(self) -> np.ndarray:
        """The parameter row of the compiled laws (:data:`seatmoo.control.laws.N_CONTROL`)."""
        raise NotImplementedError

    @classmethod
    def rows(cls, items, X, P) -> np.ndarray:
        """The parameter rows of many controllers of this class, one per design.

        :meth:`design_row` row by row, unless a class computes them as a batch
        (:class:`ActiveLQR` solves its Riccati equations together).

        Parameters
        ----------
        items : sequence of Controller
            One controller of this class per design.
        X : ndarray, shape (N, 4)
            The designs ``(d_s, delta, d_o, F_c)``.
        P : ndarray, shape (N, n_parameters)
            Their constants (:meth:`seatmoo.parameters.SeatParameters.as_array`).

        Returns
        -------
        ndarray, shape (N, N_CONTROL)
            The rows of the compiled laws.
        """
        return np.array([c.design_row(x, p) for c, x, p in zip(items, X, P, strict=True)])

    def design_row(self, x, p) -> np.ndarray:
        """The parameter row of the compiled laws for one design.

        :meth:`as_array`, unless the law needs the design (:class:`ActiveLQR`: the spring
        rate and the mass; :class:`OrificeValve`: the orifices' coefficients).

        Parameters
        ----------
        x : ndarray, shape (4,)
            The design ``(d_s, delta, d_o, F_c)``.
        p : ndarray
            Its constants (:meth:`seatmoo.parameters.SeatParameters.as_array`).

        Returns
        -------
        ndarray, shape (N_CONTROL,)
            The row.
        """
        return self.as_array()

    def _row(self, **values):
        row = np.zeros(laws.N_CONTROL)
        for index, value in values.items():
            row[getattr(laws, index)] = value
        if row[laws.P_TAU] > 0.0:  # the lag's rate, multiplied in the compiled laws
            row[laws.P_RATE] = 1.0 / row[laws.P_TAU]
        return row

    def replace(self, **changes):
        """A copy with some fields changed (checked again)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """The controller's name and fields, JSON-serialisable."""
        return {"type": type(self).__name__, **dataclasses.asdict(self)}

    @property
    def name(self) -> str:
        """A short label for tables and figures."""
        return type(self).__name__


def _check_common(obj, with_range=True):
    if with_range:
        c_min = _number("c_min", obj.c_min, 0.0, _C_LIMIT, "N s/m")
        _number(
            "c_max", obj.c_max, c_min, _C_LIMIT, "N s/m", lo_open=True,
            hint=f" (it must exceed c_min = {c_min:g} N s/m)",
        )  # fmt: skip
    _number("tau", obj.tau, 0.0, 1.0, "s", hint=" (an actuator's lag: 0 for none, ~5 ms for MR)")
    _number(
        "f_hp", obj.f_hp, 0.0, 1.0, "Hz", lo_open=True,
        hint=" (the base-velocity integrator's corner, below the record's band)",
    )  # fmt: skip


def _check_mode(mode, allowed=tuple(MODES)):
    if mode not in allowed:
        raise ValueError(f"mode must be one of {allowed}, got {mode!r}")
    return MODES[mode]


@dataclass(frozen=True)
class Skyhook(Controller):
    """Skyhook damping (Karnopp et al. 1974): a damper acting on the pan's absolute velocity.

    Parameters
    ----------
    c_sky : float, default 300.0
        Skyhook gain [N s/m]: the wanted force is ``c_sky v_s`` (``v_s`` the pan's
        absolute velocity), in ``[0, 1e5]``.
    c_min, c_max : float, default 10.0 and 400.0
        Damping range of the semi-active damper [N s/m], ``0 <= c_min < c_max``.
    mode : {"continuous", "on-off", "ideal"}, default "continuous"
        ``"continuous"``: the damping nearest the wanted force, ``clip(c_sky v_s / v,
        c_min, c_max)`` when ``v_s v > 0``, else ``c_min``; ``"on-off"``: ``c_max`` when
        ``v_s v > 0``, else ``c_min``; ``"ideal"``: an actuator adding ``c_sky v_s`` to a
        passive ``c_min v`` (``c_max`` unused), the textbook skyhook.
    tau : float, default :data:`DEFAULT_TAU`
        Time constant of the actuator's first-order lag [s], in ``[0, 1]``.
    f_hp : float, default :data:`DEFAULT_F_HP`
        Corner of the base-velocity integrator [Hz], in ``(0, 1]``.

    Raises
    ------
    ValueError
        On a value outside its range (the message names it), or an unknown mode.

    Notes
    -----
    With a linear spring ``k``, no friction and no bumper contact, the ideal skyhook's
    transmissibility is ``(k + i w c_min)/(k - m w^2 + i w (c_min + c_sky))`` (the base
    velocity known exactly); the leaky integrator adds ``i w c_sky w_hp/(i w + w_hp)`` to
    the numerator.
    """

    c_sky: float = 300.0
    c_min: float = 10.0
    c_max: float = 400.0
    mode: str = "continuous"
    tau: float = DEFAULT_TAU
    f_hp: float = DEFAULT_F_HP

    kind = laws.SKYHOOK
    variables = ("c_sky", "c_min", "c_max")

    def __post_init__(self):
        _check_common(self)
        _number("c_sky", self.c_sky, 0.0, _C_LIMIT, "N s/m")
        _check_mode(self.mode)

    def as_array(self):
        return self._row(
            P_C_MIN=self.c_min, P_C_MAX=self.c_max, P_TAU=self.tau,
            P_OMEGA_HP=2 * math.pi * self.f_hp, P_GAIN=self.c_sky, P_MODE=MODES[self.mode],
        )  # fmt: skip


@dataclass(frozen=True)
class Groundhook(Controller):
    """Groundhook damping: a damper acting on the base's absolute velocity.

    Parameters
    ----------
    c_gnd : float, default 300.0
        Groundhook gain [N s/m]: the wanted force on the pan is ``-c_gnd v_b`` (the
        damper's reaction ``c_gnd v_b`` opposes the base's velocity ``v_b``).
    c_min, c_max, mode, tau, f_hp
        As :class:`Skyhook` (on-off: ``c_max`` when ``-v_b v > 0``).

    Raises
    ------
    ValueError
        On a value outside its range, or an unknown mode.
    """

    c_gnd: float = 300.0
    c_min: float = 10.0
    c_max: float = 400.0
    mode: str = "continuous"
    tau: float = DEFAULT_TAU
    f_hp: float = DEFAULT_F_HP

    kind = laws.GROUNDHOOK
    variables = ("c_gnd", "c_min", "c_max")

    def __post_init__(self):
        _check_common(self)
        _number("c_gnd", self.c_gnd, 0.0, _C_LIMIT, "N s/m")
        _check_mode(self.mode)

    def as_array(self):
        return self._row(
            P_C_MIN=self.c_min, P_C_MAX=self.c_max, P_TAU=self.tau,
            P_OMEGA_HP=2 * math.pi * self.f_hp, P_GAIN=self.c_gnd, P_MODE=MODES[self.mode],
        )  # fmt: skip


@dataclass(frozen=True)
class Hybrid(Controller):
    """Hybrid skyhook-groundhook damping: the wanted force ``c_ref (alpha v_s - (1 - alpha) v_b)``.

    Parameters
    ----------
    c_ref : float, default 300.0
        Gain [N s/m].
    alpha : float, default 0.5
        Blend in ``[0, 1]``: 1 is :class:`Skyhook`, 0 :class:`Groundhook`.
    c_min, c_max, mode, tau, f_hp
        As :class:`Skyhook`.

    Raises
    ------
    ValueError
        On a value outside its range, or an unknown mode.
    """

    c_ref: float = 300.0
    alpha: float = 0.5
    c_min: float = 10.0
    c_max: float = 400.0
    mode: str = "continuous"
    tau: float = DEFAULT_TAU
    f_hp: float = DEFAULT_F_HP

    kind = laws.HYBRID
    variables = ("c_ref", "alpha", "c_min", "c_max")

    def __post_init__(self):
        _check_common(self)
        _number("c_ref", self.c_ref, 0.0, _C_LIMIT, "N s/m")
        _number("alpha", self.alpha, 0.0, 1.0, "-")
        _check_mode(self.mode)

    def as_array(self):
        return self._row(
            P_C_MIN=self.c_min, P_C_MAX=self.c_max, P_TAU=self.tau,
            P_OMEGA_HP=2 * math.pi * self.f_hp, P_GAIN=self.c_ref, P_ALPHA=self.alpha,
            P_MODE=MODES[self.mode],
        )  # fmt: skip


@dataclass(frozen=True)
class SkyhookADD(Controller):
    """Mixed skyhook / acceleration-driven damper (Savaresi and Spelta 2007), on-off.

    Parameters
    ----------
    c_min, c_max : float, default 10.0 and 400.0
        Damping range [N s/m].
    f_cross : float, default 1.0
        Crossover frequency [Hz] between the two switches, ``alpha = 2 pi f_cross``: where
        ``|a_s| <= alpha |v_s|`` (slow motion) the skyhook switch (``c_max`` when ``v_s v >
        0``), elsewhere the acceleration-driven one (``c_max`` when ``a_s v > 0``), in
        ``(0, 50]``.
    tau : float, default :data:`DEFAULT_TAU`
        Actuator lag [s], in ``(0, 1]``: the ADD switch depends on the acceleration its
        own damping causes, which the lag makes explicit.
    f_hp : float, default :data:`DEFAULT_F_HP`
        Corner of the base-velocity integrator [Hz].

    Raises
    ------
    ValueError
        On a value outside its range (``tau = 0`` included).
    """

    c_min: float = 10.0
    c_max: float = 400.0
    f_cross: float = 1.0
    tau: float = DEFAULT_TAU
    f_hp: float = DEFAULT_F_HP

    kind = laws.SH_ADD
    variables = ("c_min", "c_max", "f_cross")

    def __post_init__(self):
        _check_common(self)
        _number("f_cross", self.f_cross, 0.0, 50.0, "Hz", lo_open=True)
        _number(
            "tau", self.tau, 0.0, 1.0, "s", lo_open=True,
            hint=" (SH-ADD switches on the acceleration its damping causes: it needs a lag)",
        )  # fmt: skip

    def as_array(self):
        return self._row(
            P_C_MIN=self.c_min, P_C_MAX=self.c_max, P_TAU=self.tau,
            P_OMEGA_HP=2 * math.pi * self.f_hp, P_ALPHA=2 * math.pi * self.f_cross,
        )  # fmt: skip


@dataclass(frozen=True)
class MRDamper(Controller):
    """A magnetorheological damper: Bouc-Wen model of Spencer et al. (1997), scaled.

    Parameters
    ----------
    voltage_max : float, default 2.25
        Largest voltage of the command [V], in ``[0, 2.25]`` (the range the model was
        identified over).
    command : {"skyhook", "sh-add", "constant"}, default "skyhook"
        The voltage: on-off skyhook (``voltage_max`` when ``v_s v > 0``, else 0), the
        mixed skyhook-ADD switch, or the constant ``voltage`` (a passive MR damper).
    voltage : float, default 0.0
        The constant voltage of ``command="constant"`` [V], in ``[0, voltage_max]``.
    force_scale : float, default :data:`DEFAULT_MR_SCALE`
        Factor on the model's five force coefficients ``c0, c1, k0, k1, alpha`` [-], in
        ``(0, 1]``. The internal motion ``(y, z)`` does not change with it, so the force
        at a given motion is the prototype's times ``force_scale`` exactly.
    f_cross : float, default 1.0
        Crossover of the ``"sh-add"`` command [Hz].
    f_hp : float, default :data:`DEFAULT_F_HP`
        Corner of the base-velocity integrator [Hz].

    Raises
    ------
    ValueError
        On a value outside its range, or an unknown command.

    Notes
    -----
    Spencer et al. (1997), Eqs. (7)-(11), with the parameters of their Table 1 (SI units
    in :mod:`seatmoo.control.laws`)::

        F  = c1 y' + k1 x,             y' = (alpha z + c0 x' + k0 (x - y))/(c0 + c1)
        z' = -gamma |x' - y'| z |z|^(n-1) - beta (x' - y') |z|^n + A (x' - y')
        alpha = alpha_a + alpha_b u,   c0 = c0a + c0b u,   c1 = c1a + c1b u
        u' = -eta (u - V)

    with ``x = r`` the piston's stroke, ``V`` the commanded voltage and ``u`` its
    filtered value. The accumulator's force ``k1 x`` acts from ``r = 0``; its preload
    ``k1 x0`` belongs with the levelling. The model is stiff (``|dz'/dz|`` reaches 1e4
    1/s at 0.3 m/s): the integrator takes as many substeps as the velocity demands, step
    by step, so an MR seat costs several times a semi-active one.
    """

    voltage_max: float = 2.25
    command: str = "skyhook"
    voltage: float = 0.0
    force_scale: float = DEFAULT_MR_SCALE
    f_cross: float = 1.0
    f_hp: float = DEFAULT_F_HP

    kind = laws.MR
    variables = ("voltage_max", "force_scale")

    def __post_init__(self):
        v_max = _number("voltage_max", self.voltage_max, 0.0, 2.25, "V")
        _number("voltage", self.voltage, 0.0, v_max, "V")
        _number("force_scale", self.force_scale, 0.0, 1.0, "-", lo_open=True)
        _number("f_cross", self.f_cross, 0.0, 50.0, "Hz", lo_open=True)
        _number("f_hp", self.f_hp, 0.0, 1.0, "Hz", lo_open=True)
        if self.command not in MR_COMMANDS:
            raise ValueError(f"command must be one of {tuple(MR_COMMANDS)}, got {self.command!r}")

    def as_array(self):
        extra = self.voltage if self.command == "constant" else 2 * math.pi * self.f_cross
        return self._row(
            P_OMEGA_HP=2 * math.pi * self.f_hp, P_GAIN=self.force_scale,
            P_ALPHA=self.voltage_max, P_MODE=MR_COMMANDS[self.command], P_EXTRA=extra,
        )  # fmt: skip


def lqr_gains(k, m, c_min, q_r, q_v, f_hp):
    """LQR gains ``K`` (N, 3) of many linearised seats at once (see :class:`ActiveLQR`).

    The stabilising solution of each continuous algebraic Riccati equation from the
    stable invariant subspace of its Hamiltonian matrix (the eigenvector method; the
    cross term between state and force eliminated first), all designs in one stacked
    eigen-decomposition: about 20 us a design, against 2 ms for
    :func:`scipy.linalg.solve_continuous_are` one design at a time, which the tests
    compare it with (to 1e-10 of the gains' size). A design whose Hamiltonian has an
    eigenvalue on the imaginary axis is handed to scipy; one without a stabilising solution
    is refused with a :class:`ValueError` naming the design (``ActiveLQR`` refuses the
    case of ``q_r = q_v = 0`` when it is made).

    Parameters
    ----------
    k, m, c_min, q_r, q_v, f_hp : array_like, shape (N,)
        Spring rate [N/m], mass [kg], passive damping [N s/m], weights [1/s^4], [1/s^2]
        and the base-velocity integrator's corner [Hz], one per design.

    Returns
    -------
    ndarray, shape (N, 3)
        ``K`` on ``(r, v, v_b)`` [N/m, N s/m, N s/m]; the command is ``F = -K x``.

    Raises
    ------
    ValueError
        If a design's Riccati equation has no stabilising solution.
    """
    k, m, c_min, q_r, q_v, f_hp = (
        np.atleast_1d(np.asarray(a, dtype=np.float64)) for a in (k, m, c_min, q_r, q_v, f_hp)
    )
    n = k.shape[0]
    w_hp = 2 * math.pi * f_hp
    # x = (r, v, v_b), force F against the motion: x' = A x + B F, a_s = Cs x + D F; the
    # cost a_s^2 + q_r r^2 + q_v (v + v_b)^2 is x'Qx + 2 x'S F + R F^2 with Q = Cs'Cs + W,
    # S = Cs' D, R = D^2; eliminating S leaves A - B S'/R and the weights W alone
    A = np.zeros((n, 3, 3))
    A[:, 0, 1] = 1.0
    A[:, 1, 0] = -k / m
    A[:, 1, 1] = -c_min / m
    A[:, 2, 2] = -w_hp
    B = np.zeros((n, 3))
    B[:, 1] = -1.0 / m
    Cs = np.zeros((n, 3))
    Cs[:, 0], Cs[:, 1] = -k / m, -c_min / m
    D = -1.0 / m
    R = D * D
    S = Cs * D[:, None]
    W = np.zeros((n, 3, 3))
    W[:, 0, 0] = q_r
    W[:, 1, 1] = W[:, 2, 2] = W[:, 1, 2] = W[:, 2, 1] = q_v
    Ab = A - B[:, :, None] * S[:, None, :] / R[:, None, None]
    G = B[:, :, None] * B[:, None, :] / R[:, None, None]
    H = np.zeros((n, 6, 6))
    H[:, :3, :3] = Ab
    H[:, :3, 3:] = -G
    H[:, 3:, :3] = -W
    H[:, 3:, 3:] = -np.transpose(Ab, (0, 2, 1))
    lam, V = np.linalg.eig(H)
    order = np.argsort(lam.real, axis=1)[:, :3]
    stable = np.take_along_axis(lam.real, order, axis=1)
    scale = np.abs(lam).max(axis=1)
    ok = (stable < -1e-9 * scale[:, None]).all(axis=1)
    U = np.take_along_axis(V, order[:, None, :], axis=2)
    U1, U2 = U[:, :3, :], U[:, 3:, :]
    K = np.empty((n, 3))
    good = np.flatnonzero(ok)
    if len(good):
        # P = U2 U1^-1, solved as U1' P' = U2'; symmetric and real up to rounding
        Pt = np.linalg.solve(np.transpose(U1[good], (0, 2, 1)), np.transpose(U2[good], (0, 2, 1)))
        Pm = np.real(np.transpose(Pt, (0, 2, 1)))
        Pm = 0.5 * (Pm + np.transpose(Pm, (0, 2, 1)))
        K[good] = (np.einsum("ni,nij->nj", B[good], Pm) + S[good]) / R[good, None]
    for i in np.flatnonzero(~ok):
        from scipy.linalg import solve_continuous_are

        Q = Cs[i, :, None] * Cs[i, None, :] + W[i]
        try:
            P_i = solve_continuous_are(A[i], B[i, :, None], Q, np.array([[R[i]]]), s=S[i, :, None])
        except np.linalg.LinAlgError as e:
            raise ValueError(
                f"no stabilising LQR gain for design {i} (k = {k[i]:g} N/m, m = {m[i]:g} "
                f"kg, c_min = {c_min[i]:g} N s/m, q_r = {q_r[i]:g}, q_v = {q_v[i]:g}): "
                f"{e}; give q_r > 0 or q_v > 0"
            ) from None
        K[i] = (B[i] @ P_i + S[i]) / R[i]
    return K


@dataclass(frozen=True)
class ActiveLQR(Controller):
    """An active force from an LQR design on the linearised seat, limited in force and stroke.

    The seat is linearised without friction or bumpers, with the design's spring rate
    ``k`` and mass ``m`` and a passive damping ``c_min``: states ``x = (r, v, v_b)``
    (``v_b`` the base velocity as the controller integrates it, ``v_b' = a_base -
    omega_hp v_b``), input the actuator force ``F`` (against the relative motion, as the
    dampers' forces), pan acceleration ``a_s = -(k r + c_min v + F)/m``. The gain ``K``
    minimises ``int a_s^2 + q_r r^2 + q_v v_s^2 dt`` (``v_s = v + v_b``; the weight on
    the force is that of ``a_s``, ``1/m^2``) and is computed per design by
    :func:`scipy.linalg.solve_continuous_are`; the command ``-K x`` is clipped to
    ``+-f_max`` and, beyond ``|r| >= stroke_max``, set to zero when it would push the pan
    further out.

    Parameters
    ----------
    q_r : float, default 1e4
        Weight of the stroke [1/s^4], in ``[0, 1e12]``.
    q_v : float, default 10.0
        Weight of the pan's absolute velocity [1/s^2], in ``[0, 1e8]``.
    f_max : float, default 100.0
        Force limit [N], in ``(0, 1e4]``.
    stroke_max : float, default 0.02
        Stroke limit [m], in ``(0, 0.5]`` (20 mm: the default bumper clearance).
    c_min : float, default 0.0
        Passive damping of the actuator [N s/m].
    tau : float, default :data:`DEFAULT_TAU`
        Actuator lag [s].
    f_hp : float, default :data:`DEFAULT_F_HP`
        Corner of the base-velocity integrator [Hz].

    Raises
    ------
    ValueError
        On a value outside its range (the message names it and says how to fix it).
    """

    q_r: float = 1e4
    q_v: float = 10.0
    f_max: float = 100.0
    stroke_max: float = 0.02
    c_min: float = 0.0
    tau: float = DEFAULT_TAU
    f_hp: float = DEFAULT_F_HP

    kind = laws.LQR
    variables = ("q_r", "q_v")

    def __post_init__(self):
        _number("q_r", self.q_r, 0.0, 1e12, "1/s^4")
        _number("q_v", self.q_v, 0.0, 1e8, "1/s^2")
        _number("f_max", self.f_max, 0.0, 1e4, "N", lo_open=True)
        _number(
            "stroke_max", self.stroke_max, 0.0, 0.5, "m", lo_open=True,
            hint=" (for 20 mm give 0.02)",
        )  # fmt: skip
        _number("c_min", self.c_min, 0.0, _C_LIMIT, "N s/m")
        if self.q_r == 0.0 and self.q_v == 0.0:
            # the cost is the pan's acceleration alone: its optimum cancels the spring and
            # the damping, the pan hangs still and the stroke drifts (the stroke's mode on
            # the imaginary axis: no stabilising Riccati solution)
            raise ValueError(
                "ActiveLQR: q_r and q_v are both 0, so the cost weighs the pan's "
                "acceleration alone and the best force lets the stroke drift (no "
                "stabilising LQR solution); give q_r > 0 (the stroke's weight, e.g. 1e4 "
                "1/s^4) or q_v > 0"
            )
        _check_common(self, with_range=False)

    def gains(self, k, m):
        """The LQR gain ``K`` (on ``r, v, v_b``) for spring rate ``k`` [N/m] and mass ``m`` [kg].

        Parameters
        ----------
        k : float
            Spring rate of the linearised seat [N/m].
        m : float
            Suspended mass [kg].

        Returns
        -------
        ndarray, shape (3,)
            ``K`` in [N/m, N s/m, N s/m]; the command is ``F = -K x``.
        """
        return lqr_gains([k], [m], [self.c_min], [self.q_r], [self.q_v], [self.f_hp])[0]

    @classmethod
    def rows(cls, items, X, P):
        from seatmoo.forces import C_K, design_coefficients

        k = [design_coefficients(*x, p)[C_K] for x, p in zip(X, P, strict=True)]
        fields = {f: [getattr(c, f) for c in items] for f in ("c_min", "q_r", "q_v", "f_hp")}
        K = lqr_gains(k, P[:, 0], **fields)
        return np.array([c._gain_row(Ki) for c, Ki in zip(items, K, strict=True)])

    rows.__func__.__doc__ = Controller.rows.__doc__

    def _gain_row(self, K):
        return self._row(
            P_C_MIN=self.c_min, P_TAU=self.tau, P_OMEGA_HP=2 * math.pi * self.f_hp,
            P_K_R=-K[0], P_K_V=-K[1], P_K_VB=-K[2], P_F_MAX=self.f_max,
            P_STROKE=self.stroke_max,
        )  # fmt: skip

    def as_array(self, k=None, m=None):
        """The parameter row; the gains need the design's spring rate and mass.

        Parameters
        ----------
        k : float
            The design's spring rate [N/m].
        m : float
            The suspended mass [kg].

        Returns
        -------
        ndarray, shape (N_CONTROL,)
            The row of the compiled laws.

        Raises
        ------
        ValueError
            If ``k`` or ``m`` is missing.
        """
        if k is None or m is None:
            raise ValueError("ActiveLQR's row needs the design's spring rate k and mass m")
        return self._gain_row(self.gains(k, m))

    def design_row(self, x, p):
        return self.rows([self], np.atleast_2d(x), np.atleast_2d(p))[0]

    design_row.__doc__ = Controller.design_row.__doc__


#: Orifice diameters an :class:`OrificeValve` accepts [m]: 0.1 to 20 mm.
_D_RANGE = (1e-4, 0.02)


@dataclass(frozen=True)
class OrificeValve(Controller):
    """The seat's orifice damper with a two-position valve, switched by the skyhook rule.

    A semi-active version of the paper's damper (Eqs. 2.6-2.8): the oil passes an open
    orifice ``d_soft`` or, with the valve closed, an orifice ``d_hard``; the valve closes
    when the skyhook asks for damping (``v_s v > 0``, Karnopp et al. 1974, on-off form)
    and opens otherwise, through a first-order lag. The damper force is ``F_soft(v) + s
    (F_hard(v) - F_soft(v))``, ``s`` the valve's position (0 open, 1 closed), each force
    the orifice law of :func:`seatmoo.forces.damper_eval` with the design's fluid and
    piston constants. With ``d_soft == d_hard`` it is the passive orifice damper, force
    for force: the passive seat is one of its settings, so its front holds the passive
    front.

    Parameters
    ----------
    d_soft, d_hard : float, default 4e-3 and 2e-3
        Orifice diameters [m] with the valve open and closed, in ``[1e-4, 0.02]``
        (0.1-20 mm; the paper's ``d_o`` spans 0.5-5 mm).
    tau : float, default :data:`DEFAULT_TAU`
        Time constant of the valve's first-order lag [s], in ``[0, 1]``.
    f_hp : float, default :data:`DEFAULT_F_HP`
        Corner of the base-velocity integrator [Hz], in ``(0, 1]``.

    Raises
    ------
    ValueError
        On a value outside its range (the message names it; a diameter in mm is caught).
    """

    d_soft: float = 4e-3
    d_hard: float = 2e-3
    tau: float = DEFAULT_TAU
    f_hp: float = DEFAULT_F_HP

    kind = laws.VALVE
    variables = ("d_soft", "d_hard")

    def __post_init__(self):
        _check_common(self, with_range=False)
        for name in ("d_soft", "d_hard"):
            _number(name, getattr(self, name), *_D_RANGE, "m",
                    hint=" (a diameter in metres: 4 mm is 0.004)")  # fmt: skip

    def as_array(self):
        raise ValueError("OrificeValve's row needs the design: use design_row(x, p)")

    def design_row(self, x, p):
        from seatmoo.forces import C_LAM_A, C_LAM_B, C_TURB_A, C_TURB_B, design_coefficients

        row = self._row(P_TAU=self.tau, P_OMEGA_HP=2 * math.pi * self.f_hp)
        for start, d in ((laws.P_SOFT, self.d_soft), (laws.P_HARD, self.d_hard)):
            c = design_coefficients(x[0], x[1], d, x[3], p)
            row[start : start + 4] = c[C_LAM_B], c[C_TURB_B], c[C_LAM_A], c[C_TURB_A]
        return row

    design_row.__doc__ = Controller.design_row.__doc__


def _mr_loop(t_end, fs, amplitude, frequency, voltage, force_scale=1.0, substeps=64):
    """Force [N] of the MR damper along ``x = amplitude sin(2 pi frequency t)``, at ``fs``."""
    from seatmoo.simulation._loops import mr_sine_force

    return mr_sine_force(t_end, fs, amplitude, frequency, voltage, force_scale, substeps)


def mr_force_loop(amplitude, frequency, voltage, *, force_scale=1.0, cycles=3, fs=2000.0):
    """The MR damper's force along a sine motion of its piston (a force loop).

    Integrates Eqs. (7)-(10) of Spencer et al. (1997) with the integrator's law
    (:func:`seatmoo.control.laws.bouc_wen_rates`) by classical RK4 at 64 substeps per
    output sample, from rest at ``x = y = z = 0``, at a constant voltage (the voltage
    filter at rest).

    Parameters
    ----------
    amplitude : float
        Displacement amplitude [m] of ``x = amplitude sin(2 pi frequency t)``.
    frequency : float
        Frequency [Hz].
    voltage : float
        Constant voltage [V], in ``[0, 2.25]``.
    force_scale : float, default 1.0
        The force scale of :class:`MRDamper` (1: the prototype's forces).
    cycles : int, default 3
        Periods simulated.
    fs : float, default 2000.0
        Output rate [Hz].

    Returns
    -------
    pandas.DataFrame
        Columns ``t`` [s], ``x`` [m], ``v`` [m/s], ``force`` [N].

    Raises
    ------
    ValueError
        On an amplitude, frequency or rate that is not positive, or a voltage outside
        ``[0, 2.25]`` V.
    """
    import pandas as pd

    amplitude = _number("amplitude", amplitude, 0.0, 0.5, "m", lo_open=True)
    frequency = _number("frequency", frequency, 0.0, 1e3, "Hz", lo_open=True)
    voltage = _number("voltage", voltage, 0.0, 2.25, "V")
    force_scale = _number("force_scale", force_scale, 0.0, 1.0, "-", lo_open=True)
    fs = _number("fs", fs, 0.0, 1e6, "Hz", lo_open=True)
    t_end = int(cycles) / frequency
    t, F = _mr_loop(t_end, fs, amplitude, frequency, voltage, force_scale)
    w = 2 * math.pi * frequency
    return pd.DataFrame(
        {"t": t, "x": amplitude * np.sin(w * t), "v": amplitude * w * np.cos(w * t), "force": F}
    )
