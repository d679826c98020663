"""The controlled dampers (seatmoo.control) against outside references.

* the ideal skyhook's steady-state transmissibility on sine records against its closed
  form (Karnopp et al. 1974), with and without the controller's leaky integrator;
* the MR damper's force loops (Spencer et al. 1997) against an independent solution of
  the paper's equations, written here in the paper's own units (N, cm, V);
* the compiled controlled seat against the scipy reference solver;
* ``control=None``: the passive seat, bit for bit, on its own integrator.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import seatmoo
from seatmoo.control import (
    ActiveLQR,
    Groundhook,
    Hybrid,
    MRDamper,
    OrificeValve,
    Skyhook,
    SkyhookADD,
    mr_force_loop,
)
from seatmoo.design import DesignSpace
from seatmoo.excitation import Excitation
from seatmoo.forces import spring_rate
from seatmoo.parameters import SeatParameters

# A space whose Coulomb force may be (almost) nothing: the linear limit of the seat.
LINEAR_SPACE = DesignSpace((0.5e-3, -15e-3, 0.5e-3, 1e-9), (3e-3, 5e-3, 5e-3, 50.0))
D_S = 1.39e-3  # the paper headline's wire: k = 395 N/m on 20 kg, f_n = 0.71 Hz
LINEAR_DESIGN = np.array([[D_S, 5e-3, 4e-3, 1e-9]])  # 1e-9 N of friction; bumpers at 25 mm


def _cosine(f, fs=200.0, duration=30.0, amplitude=0.2):
    """A cosine base acceleration: its exact velocity, a sine, has no offset."""
    t = np.arange(int(round(duration * fs)) + 1) / fs
    return Excitation.from_array(amplitude * np.cos(2 * math.pi * f * t), fs, name=f"{f} Hz")


def _transmissibility(w, k, m, c_p, c_sky, w_hp=0.0):
    """Skyhook closed form; with a leaky integrator of corner ``w_hp`` [rad/s] too."""
    leak = w_hp / (1j * w + w_hp) if w_hp > 0 else 0.0
    return abs((k + 1j * w * (c_p + c_sky * leak)) / (k - m * w * w + 1j * w * (c_p + c_sky)))


# whole periods in the last 10 s (multiples of 0.1 Hz): the r.m.s. of a fraction of a
# period would err by up to 1/(2 w 10 s), 1 % at 0.71 Hz
@pytest.mark.parametrize("f", [0.5, 0.7, 1.0, 2.0, 4.0])
def test_ideal_skyhook_transmissibility(f):
    k = spring_rate(D_S)
    m = SeatParameters().m
    c_p, c_sky = 20.0, 150.0
    e = _cosine(f)
    w = 2 * math.pi * f
    # (1) the closed form, the base velocity all but exact (a leak of 1e-4 Hz
    # shifts |T| by c_sky w_hp / |k + i w c_p| <= 2.4e-4 at 0.5 Hz)
    sky = Skyhook(c_sky=c_sky, c_min=c_p, mode="ideal", tau=0.0, f_hp=1e-4)
    row = seatmoo.simulate(LINEAR_DESIGN, e, control=sky, warmup=20.0, space=LINEAR_SPACE)
    assert row.status[0] == "ok"
    assert row.r_max[0] < 0.025 and row.r_min[0] > -0.025  # no bumper contact
    # 1e-3: the sums hold one point beyond whole periods of the last 10 s (at most
    # 1/2000 of the mean square, 2.5e-4 of the r.m.s.), the leak's 2.4e-4, the transient
    # decayed as exp(-(c_p + c_sky)/(2 m) 20 s) = 1e-37 and RK4 at 5 ms (below 1e-6)
    expected = _transmissibility(w, k, m, c_p, c_sky)
    assert row.seat[0] == pytest.approx(expected, rel=1e-3)
    # (2) with the default kind of leak (0.1 Hz), the closed form that includes it
    sky = Skyhook(c_sky=c_sky, c_min=c_p, mode="ideal", tau=0.0, f_hp=0.1)
    row = seatmoo.simulate(LINEAR_DESIGN, e, control=sky, warmup=20.0, space=LINEAR_SPACE)
    expected_leak = _transmissibility(w, k, m, c_p, c_sky, 2 * math.pi * 0.1)
    # 5e-4: the last point as above; the integrator's offset decays as exp(-0.63 * 20)
    assert row.seat[0] == pytest.approx(expected_leak, rel=5e-4)


def test_skyhook_beats_its_passive_floor_near_resonance():
    """At resonance the skyhook's added absolute damping lowers |T| below c_min's alone."""
    e = _cosine(0.7, amplitude=0.05)  # 11 mm of stroke at resonance: no bumper contact
    kw = {"warmup": 20.0, "space": LINEAR_SPACE}
    semi = Skyhook(c_sky=300.0, c_min=20.0, c_max=600.0, mode="continuous", tau=0.0)
    low = Skyhook(c_sky=0.0, c_min=20.0, c_max=600.0, mode="continuous", tau=0.0)
    s = seatmoo.simulate(LINEAR_DESIGN, e, control=semi, **kw).seat[0]
    passive = seatmoo.simulate(LINEAR_DESIGN, e, control=low, **kw)
    assert passive.r_max[0] < 0.025 and passive.r_min[0] > -0.025
    p = passive.seat[0]
    k, m = spring_rate(D_S), SeatParameters().m
    # the zero-gain skyhook is the passive damper c_min exactly (up to the 1e-3 above;
    # the transient decays as exp(-c_min/(2 m) 20 s) = 5e-5)
    assert p == pytest.approx(_transmissibility(2 * math.pi * 0.7, k, m, 20.0, 0.0), rel=1e-3)
    assert s < 0.5 * p


# ------------------------------------------------------------------ the MR damper
# Spencer et al. (1997), Table 1, in the paper's own units: N, cm, s, V.
SPENCER_CM = dict(
    c0a=21.0, c0b=3.50, k0=46.9, c1a=283.0, c1b=2.95, k1=5.00,
    alpha_a=140.0, alpha_b=695.0, gamma=363.0, beta=363.0, A=301.0, n=2,
)  # fmt: skip


def _spencer_force_cm(amplitude_cm, f, voltage, t):
    """Force [N] of the paper's equations at x = X sin(w t) [cm], by scipy (Radau)."""
    p = SPENCER_CM
    w = 2 * math.pi * f
    c0 = p["c0a"] + p["c0b"] * voltage
    c1 = p["c1a"] + p["c1b"] * voltage
    al = p["alpha_a"] + p["alpha_b"] * voltage

    def rates(tt, s):
        y, z = s
        x, xd = amplitude_cm * math.sin(w * tt), amplitude_cm * w * math.cos(w * tt)
        yd = (al * z + c0 * xd + p["k0"] * (x - y)) / (c0 + c1)
        d = xd - yd
        zd = -p["gamma"] * abs(d) * z * abs(z) ** (p["n"] - 1) - p["beta"] * d * abs(z) ** p["n"]
        return [yd, zd + p["A"] * d]

    sol = solve_ivp(rates, (0, t[-1]), [0.0, 0.0], method="Radau", t_eval=t, rtol=1e-11,
                    atol=1e-13)  # fmt: skip
    y, z = sol.y
    x, xd = amplitude_cm * np.sin(w * t), amplitude_cm * w * np.cos(w * t)
    yd = (al * z + c0 * xd + p["k0"] * (x - y)) / (c0 + c1)
    return c1 * yd + p["k1"] * x  # the accumulator from x = 0, as the library's


# z0 as a fraction of z_max, and the gap's move [m]: loading from rest, part-way and
# nearly saturated; unloading within the linear part and on past z = 0, both directions
@pytest.mark.parametrize(
    "z0_frac, dw",
    [(0.0, 2e-5), (0.5, 1e-5), (0.99, 1e-4), (-0.9, 1e-5), (-0.9, 6e-5), (0.95, -4e-5),
     (0.3, -1e-6), (-0.99, -1e-5)],
)  # fmt: skip
def test_bouc_wen_closed_form_against_the_ode(z0_frac, dw):
    # the compiled integrator takes z along the gap w = x - y in closed form; here the
    # paper's law dz/dw = A - gamma sgn(dw) z|z|^(n-1) - beta |z|^n (Eq. 9 over w'), in its
    # own parameters, by an independent solver at rtol 1e-12
    from seatmoo.control import laws

    A, g, b, n = laws.MR_A, laws.MR_GAMMA, laws.MR_BETA, laws.MR_N
    s = math.copysign(1.0, dw)
    z0 = z0_frac * laws.MR_Z_MAX
    sol = solve_ivp(
        lambda w, z: A - g * s * z * np.abs(z) ** (n - 1) - b * np.abs(z) ** n,
        (0.0, dw), [z0], method="DOP853", rtol=1e-12, atol=1e-15,
    )  # fmt: skip
    expected = sol.y[0, -1]
    # 1e-9 of z_max: the solver's rtol 1e-12 over a path whose slope reaches A = 301
    assert abs(laws.bouc_wen_z(z0, dw) - expected) <= 1e-9 * laws.MR_Z_MAX
    assert laws.bouc_wen_z(z0, 0.0) == z0


def test_bouc_wen_tanh_against_math():
    # the closed form's tanh from expm1: within 4 units in the last place of math.tanh
    # (expm1 and the quotient each round once, math.tanh within 1 ulp), from the
    # linear range to saturation and through zero
    from seatmoo.control import laws

    for u in np.concatenate([-np.logspace(-12, 1.5, 200), [0.0], np.logspace(-12, 1.5, 200)]):
        want = math.tanh(u)
        assert abs(laws._tanh(u) - want) <= 4 * np.spacing(abs(want)) + 1e-300
    assert laws._tanh(-0.3) == -laws._tanh(0.3)


def test_mr_step_voltage():
    # the voltage the MR damper's substeps are sized for: the filtered voltage moves
    # towards the command, so within a step in which the on-off skyhook command holds
    # it stays below the larger of the two; otherwise the largest voltage
    from seatmoo.control import laws

    sky = MRDamper(voltage_max=2.0).as_array()
    assert laws.mr_step_voltage(sky, 0.3, 0.1, 0.05, False) == 2.0  # v_s v > 0: on
    assert laws.mr_step_voltage(sky, 0.3, 0.1, -0.2, False) == 0.3  # v_s v < 0: off
    assert laws.mr_step_voltage(sky, 0.3, 0.1, -0.2, True) == 2.0  # may switch
    add = MRDamper(voltage_max=2.0, command="sh-add").as_array()
    assert laws.mr_step_voltage(add, 0.3, 0.1, -0.2, False) == 2.0
    const = MRDamper(voltage_max=2.0, command="constant", voltage=1.5).as_array()
    assert laws.mr_step_voltage(const, 0.3, 0.1, -0.2, False) == 1.5
    # the bound the substeps come from grows with the voltage
    assert laws.mr_slope_rate(sky, laws.MR_A, 0.05, 0.3) < laws.mr_slope_rate(
        sky, laws.MR_A, 0.05, 2.0
    )


def test_switch_prediction_misses_no_crossing_of_its_model():
    # the on-off laws' switch prediction: a signal s + ds t + j t^2/2 whose rate changes
    # by D = |j| H over the step and that reaches zero within it is always flagged (its
    # margins only add); one that moves away from zero without curvature never is
    from seatmoo.simulation._kernel.control import _may_change_sign, _may_cross

    H = 5e-3
    rng = np.random.default_rng(7)
    towards = away = 0  # crossings of a signal moving towards zero, and turned back
    for _ in range(20000):
        s, ds, j = rng.normal(0.0, [1e-3, 0.3, 200.0])
        roots = np.roots([0.5 * j, ds, s])
        real = roots[np.isreal(roots)].real
        if np.any((real >= 0.0) & (real <= H)):
            towards, away = (towards + 1, away) if s * ds <= 0.0 else (towards, away + 1)
            assert _may_cross(s, ds, abs(j) * H, H), (s, ds, j)
    assert towards > 500 and away > 500  # the sample holds crossings of both kinds
    # moving away from zero on a straight line: not flagged, where the undirected
    # prediction flags it
    assert not _may_cross(1e-4, 0.05, 0.0, H) and _may_change_sign(1e-4, 0.05, H)
    assert not _may_cross(-1e-4, -0.05, 0.0, H)
    # towards zero: flagged as before
    assert _may_cross(1e-4, -0.05, 0.0, H) and _may_cross(-1e-4, 0.05, 0.0, H)


@pytest.mark.slow  # the Radau reference at rtol 1e-11: a few seconds per voltage
@pytest.mark.parametrize("voltage", [0.0, 0.75, 1.5, 2.25])
def test_mr_force_loop_against_the_papers_equations(voltage):
    # Spencer et al.'s test condition: a 2.5 Hz sine of 1.5 cm amplitude
    loop = mr_force_loop(0.015, 2.5, voltage, cycles=2, fs=2000.0)
    F_ref = _spencer_force_cm(1.5, 2.5, voltage, loop.t.to_numpy())
    # 1e-6 of the peak force: RK4 at 7.8 us steps (|dz'/dz| dt < 0.2) against Radau at
    # rtol 1e-11
    assert np.abs(loop.force - F_ref).max() < 1e-6 * np.abs(F_ref).max()


@pytest.mark.parametrize("voltage", [0.0, 0.75, 1.5, 2.25])
def test_mr_post_yield_force_from_the_papers_parameters(voltage):
    """The force at the velocity peak of the published test, from Table 1 by hand.

    Past yield the Bouc-Wen variable sits at its bound ``z_max = (A/(beta + gamma))^(1/n)``
    (0.0644 cm) and ``y`` follows ``x`` within ``|x - y| < 0.02 cm``, so at ``x = 0``,
    ``x' = X w`` Eqs. (7)-(9) of Spencer et al. (1997) give ``F = c1/(c0 + c1) (alpha
    z_max + c0 X w)`` less ``c1 k0 (x - y)/(c0 + c1) < 1 N``: the yield force and the
    viscous force of the published 2.5 Hz, 1.5 cm loops (545 N at 0 V to 1616 N at 2.25
    V: about half of the 3000 N the prototype was built for).
    """
    p = SPENCER_CM
    X, f = 1.5, 2.5  # [cm], [Hz]
    c0 = p["c0a"] + p["c0b"] * voltage
    c1 = p["c1a"] + p["c1b"] * voltage
    alpha = p["alpha_a"] + p["alpha_b"] * voltage
    z_max = (p["A"] / (p["gamma"] + p["beta"])) ** (1 / p["n"])
    expected = c1 / (c0 + c1) * (alpha * z_max + c0 * X * 2 * math.pi * f)
    loop = mr_force_loop(X / 100, f, voltage, cycles=3, fs=2000.0)
    # the upward zero crossings of x in the second and third periods (t = 1/f, 2/f)
    for t_cross in (1 / f, 2 / f):
        i = int(round(t_cross * 2000.0))
        # 5e-3: the neglected k0 (x - y) term. The loop starts from rest, and the offset
        # of y it leaves decays only with k0/(c0 + c1) = 0.15 1/s (6.5 s, past the three
        # periods): |x - y| stays below 0.05 cm, k0 |x - y| below 2.3 N (4e-3 of 545 N);
        # z is within 1e-12 of z_max half a period after a reversal (|z'/z| ~ 1e5 1/s)
        assert loop.force.iloc[i] == pytest.approx(expected, rel=5e-3)
        # the descending branch at the same point of the loop is its mirror image
        j = int(round((t_cross + 0.5 / f) * 2000.0))
        assert loop.force.iloc[j] == pytest.approx(-expected, rel=5e-3)
    # the peak force of the loop lies within 2 % of it (the force still grows past x = 0
    # by the accumulator and the k0 term: 0.9 % at 0 V)
    peak = loop.force.iloc[int(round(2000.0 / f)) :].abs().max()
    assert expected <= peak <= 1.02 * expected


def test_mr_force_loop_behaviour():
    """The published model's features: voltage raises the force, the loop is hysteretic."""
    peaks = [mr_force_loop(0.015, 2.5, u, cycles=2).force.abs().max() for u in (0, 1, 2.25)]
    assert peaks[0] < peaks[1] < peaks[2]
    assert peaks[2] > 2.0 * peaks[0]  # the controllable range of an MR damper
    last = mr_force_loop(0.015, 2.5, 2.25, cycles=2).iloc[-800:]  # the second period
    # at x = 0 the force going up (v > 0) and coming down (v < 0) differ in sign: the
    # force follows the velocity, with the yield force's plateau (Bingham-like)
    near0 = last[np.abs(last.x) < 5e-4]
    assert (near0[near0.v > 0].force > 0).all() and (near0[near0.v < 0].force < 0).all()
    # force scale: the force at a given motion times the scale, exactly but for rounding
    a = mr_force_loop(0.015, 2.5, 1.0, cycles=1).force.to_numpy()
    b = mr_force_loop(0.015, 2.5, 1.0, cycles=1, force_scale=0.025).force.to_numpy()
    np.testing.assert_allclose(b, 0.025 * a, rtol=1e-10, atol=1e-12 * np.abs(a).max())


# ------------------------------------------------------------- against the reference
# SkyhookADD is not among them: its switch on the pan's acceleration, which its own
# damping sets, chatters in the adaptive reference solver (LSODA's steps shrink without
# bound while the friction holds the pan: more than 6 min for 4 s of record), so the
# reference cannot judge it. test_sh_add_limit checks it in its skyhook limit instead.
CONTROLLERS = [
    Skyhook(),
    Skyhook(mode="on-off"),
    Groundhook(),
    Groundhook(mode="on-off"),
    Hybrid(alpha=0.7),
    Hybrid(alpha=0.7, mode="on-off"),  # its signal holds the base's (jerky) velocity
    MRDamper(),
    ActiveLQR(),
    OrificeValve(),
]


@pytest.fixture(scope="module")
def short_record():
    from seatmoo.excitation import band_limited_noise

    return band_limited_noise(10.0, 200.0, (0.5, 10.0), rms=1.025, seed=3)


@pytest.mark.slow
@pytest.mark.parametrize("control", CONTROLLERS, ids=lambda c: f"{c.name}")
def test_controlled_kernel_against_reference(control, short_record):
    # the friction at the space's lower bound: at 30 N the pan sticks for long spells, in
    # which the groundhook's switch chatters in the reference solver as SH-ADD's does
    X = np.array([[1.39e-3, 2.1e-3, 4.36e-3, 12.0], [2.5e-3, -5e-3, 2e-3, 12.0]])
    fast = seatmoo.simulate(X, short_record, control=control)
    ref = seatmoo.simulate(X, short_record, control=control, method="reference")
    assert (fast.status == "ok").all() and (ref.status == "ok").all()
    # SEAT within 0.5 %, RS within 0.5 %, the power within 1 %: the fast path's stated
    # 0.1 % for the passive seat, widened for the on-off laws' switches, which RK4
    # steps through at a fixed step (the switch lands inside a substep)
    np.testing.assert_allclose(fast.seat, ref.seat, rtol=5e-3)
    np.testing.assert_allclose(fast.rs, ref.rs, rtol=5e-3)
    np.testing.assert_allclose(fast.power, ref.power, rtol=1e-2)


def test_sh_add_limit(short_record):
    """With a crossover far above the record's band, SH-ADD is the on-off skyhook.

    ``|a_s| <= 2 pi f_cross |v_s|`` selects the skyhook switch; at f_cross = 50 Hz it
    fails only where ``|v_s| < |a_s|/314 s``, near the pan's velocity reversals, where the
    two switches differ for a fraction of a millisecond.
    """
    X = np.array([[1.39e-3, 2.1e-3, 4.36e-3, 12.0], [2.5e-3, -5e-3, 2e-3, 30.0]])
    add = seatmoo.simulate(X, short_record, control=SkyhookADD(f_cross=50.0))
    sky = seatmoo.simulate(X, short_record, control=Skyhook(mode="on-off"))
    # 1 %: the reversals' share of the time (their sub-millisecond spells at 0.5-10 Hz)
    np.testing.assert_allclose(add.seat, sky.seat, rtol=1e-2)
    # 2 % on the stroke: an extreme, moved by where one switch falls (4 mm of stroke on
    # the second design, which its 30 N of friction holds)
    np.testing.assert_allclose(add.rs, sky.rs, rtol=2e-2)
    # and at a crossover in the band the acceleration switch does change the seat
    mid = seatmoo.simulate(X, short_record, control=SkyhookADD(f_cross=1.0))
    assert np.abs(mid.seat.to_numpy() / sky.seat.to_numpy() - 1).max() > 1e-2


# ----------------------------------------------------------------- control=None
def test_control_none_is_the_passive_seat(short_record):
    rng = np.random.default_rng(5)
    sp = DesignSpace.paper()
    X = sp.xl + rng.random((9, 4)) * (sp.xu - sp.xl)
    a = seatmoo.simulate(X, short_record, objectives=["seat", "rs", "vdv_ratio"])
    b = seatmoo.simulate(X, short_record, objectives=["seat", "rs", "vdv_ratio"], control=None)
    assert list(a.columns) == list(b.columns)
    for col in ("seat", "rs", "r_min", "r_max", "vdv_ratio", "n_sub"):
        assert np.array_equal(a[col].to_numpy(), b[col].to_numpy())


@pytest.mark.parametrize(
    "control", [Skyhook(mode="on-off"), Hybrid(alpha=0.3), ActiveLQR()], ids=lambda c: c.name
)
def test_controlled_rows_do_not_depend_on_their_lanes(control, short_record):
    # the controlled kernel runs rows four at a time: a row's bits must not depend on the
    # rows it shares a group with, on the chunking or on the order (within one process)
    rng = np.random.default_rng(11)
    sp = DesignSpace.paper()
    X = sp.xl + rng.random((9, 4)) * (sp.xu - sp.xl)
    cols = ["seat", "rs", "r_min", "r_max", "power", "power_supplied", "vdv_ratio"]
    kw = dict(control=control, objectives=["seat", "rs", "vdv_ratio"])
    whole = seatmoo.simulate(X, short_record, n_jobs=1, **kw)
    chunked = seatmoo.simulate(X, short_record, n_jobs=2, chunk_size=3, **kw)
    order = rng.permutation(9)
    shuffled = seatmoo.simulate(X[order], short_record, n_jobs=1, **kw)
    alone = seatmoo.simulate(X[4], short_record, **kw)
    for col in cols:
        a = whole[col].to_numpy()
        assert np.array_equal(a, chunked[col].to_numpy()), col
        assert np.array_equal(a[order], shuffled[col].to_numpy()), col
        assert np.array_equal(a[4:5], alone[col].to_numpy()), col


def test_valve_with_one_orifice_is_the_passive_seat():
    # OrificeValve with d_soft == d_hard is the orifice damper force for force: the
    # controlled kernel (its own integrator, its own substep counts) must give the passive
    # kernel's answer on the paper record, to both integrators' accuracy: the passive
    # kernel is within 0.06 % of the reference (docs: validation), so 1e-3 relative;
    # measured 3.7e-5 (SEAT) and 8.7e-6 (RS) on these designs
    from seatmoo.presets import paper_excitation

    rng = np.random.default_rng(0)
    sp = DesignSpace.paper()
    X = sp.xl + rng.random((6, 4)) * (sp.xu - sp.xl)
    record = paper_excitation()
    passive = seatmoo.simulate(X, record)
    one = [OrificeValve(d_soft=x[2], d_hard=x[2]) for x in X]
    valve = seatmoo.simulate(X, record, control=one)
    np.testing.assert_allclose(valve.seat, passive.seat, rtol=1e-3)
    np.testing.assert_allclose(valve.rs, passive.rs, rtol=1e-3)
    # the power it dissipates is the orifice's: positive, and no power is supplied
    assert (valve.power > 0).all() and (valve.power_supplied == 0).all()
    # a closed orifice that differs does change the seat (the valve acts)
    harder = seatmoo.simulate(
        X, record, control=[OrificeValve(d_soft=x[2], d_hard=0.6 * x[2]) for x in X]
    )
    assert np.abs(harder.rs.to_numpy() / passive.rs.to_numpy() - 1).max() > 0.05


def test_valve_refuses_a_diameter_in_mm():
    with pytest.raises(ValueError, match=r"d_soft must lie in \[0.0001, 0.02\] m.*0.004"):
        OrificeValve(d_soft=4.0)
    with pytest.raises(ValueError, match="needs the design"):
        OrificeValve().as_array()


def test_controlled_table_columns(short_record):
    x = np.array([1.39e-3, 2.1e-3, 4.36e-3, 12.0])
    t = seatmoo.simulate(x, short_record, control=Skyhook(), objectives=["seat", "rs", "mtvv"])
    assert list(t.columns)[-3:] == ["mtvv", "power", "power_supplied"]
    assert t.power[0] > 0.0
    # a semi-active damper supplies no power (up to RK4's stage values)
    assert t.power_supplied[0] < 1e-6 * t.power[0]


def test_active_supplies_power(short_record):
    x = np.array([1.39e-3, 2.1e-3, 4.36e-3, 12.0])
    t = seatmoo.simulate(x, short_record, control=ActiveLQR(q_v=1e3))
    assert t.power_supplied[0] > 0.0


# -------------------------------------------------------------------- refusals
@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: Skyhook(c_min=50.0, c_max=40.0), "c_max"),
        (lambda: Skyhook(c_min=-1.0), "c_min"),
        (lambda: Skyhook(tau=2.0), "tau"),
        (lambda: Skyhook(mode="fast"), "mode"),
        (lambda: Hybrid(alpha=1.5), "alpha"),
        (lambda: SkyhookADD(tau=0.0), "tau"),
        (lambda: MRDamper(voltage_max=5.0), "voltage_max"),
        (lambda: MRDamper(command="x"), "command"),
        (lambda: ActiveLQR(stroke_max=20.0), "stroke_max"),
        (lambda: Groundhook(f_hp=0.0), "f_hp"),
        (lambda: ActiveLQR(q_r=0.0, q_v=0.0), "q_r and q_v are both 0"),
    ],
)
def test_controllers_refuse_bad_values(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_lqr_gains_without_a_stabilising_solution_are_refused():
    # no weight on the stroke or the pan's velocity: the cost is the pan's acceleration
    # alone and the stroke's mode sits on the imaginary axis (scipy finds no solution)
    from seatmoo.control.controllers import lqr_gains

    with pytest.raises(ValueError, match="no stabilising LQR gain for design 1"):
        lqr_gains([395.0] * 2, [20.0] * 2, [50.0] * 2, [1e4, 0.0], [10.0, 0.0], [0.05] * 2)


def test_control_refusals(short_record):
    x = np.array([1.39e-3, 2.1e-3, 4.36e-3, 12.0])
    with pytest.raises(NotImplementedError, match="rigid"):
        seatmoo.simulate(x, short_record, control=Skyhook(), body="child")
    with pytest.raises(ValueError, match="one per row"):
        seatmoo.simulate(x, short_record, control=[Skyhook(), Skyhook()])
    with pytest.raises(ValueError, match="several kinds"):
        seatmoo.simulate(np.vstack([x, x]), short_record, control=[Skyhook(), Groundhook()])
    slow = Excitation.from_array(short_record.acceleration[::2], 100.0)
    with pytest.raises(NotImplementedError, match="200 Hz"):
        seatmoo.simulate(x, slow, control=Skyhook())


def test_lqr_gains_against_scipy():
    # the batched Hamiltonian-eigenvector solution against scipy's Schur-based CARE
    # solver on matrices built here from the model (a_s^2 + q_r r^2 + q_v v_s^2, the
    # force against the motion): to 1e-9 of the gains' size (measured: 2e-13; the
    # eigenvector method loses a few digits more than Schur on ill-scaled problems)
    from scipy.linalg import solve_continuous_are

    from seatmoo.control.controllers import lqr_gains

    rng = np.random.default_rng(4)
    n = 40
    k = 10 ** rng.uniform(2.5, 5.0, n)
    m = rng.uniform(8.0, 40.0, n)
    c_min = rng.choice([0.0, 20.0, 100.0], n)
    q_r = 10 ** rng.uniform(1.0, 6.0, n)
    q_v = rng.choice([0.0, 10.0, 2e3], n)
    f_hp = rng.uniform(0.02, 0.2, n)
    K = lqr_gains(k, m, c_min, q_r, q_v, f_hp)
    for i in range(n):
        w = 2 * math.pi * f_hp[i]
        A = np.array([[0, 1, 0], [-k[i] / m[i], -c_min[i] / m[i], 0], [0, 0, -w]])
        B = np.array([[0.0], [-1.0 / m[i]], [0.0]])
        Cs = np.array([[-k[i] / m[i], -c_min[i] / m[i], 0.0]])
        D = -1.0 / m[i]
        Q = Cs.T @ Cs + np.array([[q_r[i], 0, 0], [0, q_v[i], q_v[i]], [0, q_v[i], q_v[i]]])
        P = solve_continuous_are(A, B, Q, np.array([[D * D]]), s=Cs.T * D)
        expected = ((B.T @ P + Cs * D) / (D * D)).ravel()
        np.testing.assert_allclose(K[i], expected, rtol=0, atol=1e-9 * np.abs(expected).max())
    # the one-design form is the batch's
    c = ActiveLQR(q_r=q_r[0], q_v=q_v[0], c_min=c_min[0], f_hp=f_hp[0])
    np.testing.assert_array_equal(c.gains(k[0], m[0]), lqr_gains(*[[a[0]] for a in (
        k, m, c_min, q_r, q_v, f_hp)])[0])  # fmt: skip


# ------------------------------------------------- one integrator per controller kind
def _controller_classes(cls):
    for sub in cls.__subclasses__():
        yield sub
        yield from _controller_classes(sub)


def test_every_controller_kind_has_its_integrator():
    # the compiled integrator is compiled per kind (the kind a constant of its code): a
    # controller class without its entry would be refused by simulate, not run
    from seatmoo.control.controllers import Controller
    from seatmoo.control.laws import FAMILY
    from seatmoo.simulation._kernel.control import RUN_CONTROLLED

    kinds = {c.kind for c in _controller_classes(Controller)}
    assert kinds == set(RUN_CONTROLLED) == set(FAMILY)
    assert len(kinds) == len(list(_controller_classes(Controller)))  # one kind a class


def _law_caller(family, kind):
    """A compiled caller of ``family_rates`` with ``family`` and ``kind`` constants of its
    code, as the integrator's entries call it (the law and its command chosen when it is
    compiled: :func:`seatmoo.control.laws.hook_command` too)."""
    from numba import njit

    from seatmoo.control import laws

    @njit
    def call(cp, x, a_base, F_rest, inv_m, gap0):
        return laws.family_rates(
            family, kind, cp, x[0], x[1], x[2], x[3], x[4], x[5], a_base, F_rest, inv_m, gap0
        )

    return call


@pytest.mark.parametrize(
    "control",
    [
        *CONTROLLERS,
        Skyhook(mode="ideal", tau=0.01),
        SkyhookADD(),
        Skyhook(tau=0.0),
        MRDamper(command="sh-add"),
        ActiveLQR(tau=0.01),
    ],  # fmt: skip
    ids=lambda c: f"{c.name}",
)
def test_each_integrators_law_is_the_reference_solvers(control):
    # the compiled integrator of a kind takes its law through family_rates and
    # hook_command (chosen when it is compiled), the reference solver through
    # controlled_rates and damping_command (chosen at run time): the same function of
    # the state, bit for bit, on random states
    from seatmoo.control.laws import FAMILY, MR_Z_MAX, bouc_wen_ratio, controlled_rates
    from seatmoo.simulation._controlled import control_rows

    rng = np.random.default_rng(control.kind)
    p = SeatParameters()
    X = np.array([[1.39e-3, 2.1e-3, 4.36e-3, 12.0]])
    kind, CP = control_rows(control, X, p.as_array()[None, :])
    call = _law_caller(FAMILY[kind], kind)
    for _ in range(50):
        x = (rng.normal(0, 0.02), rng.normal(0, 0.2), rng.normal(0, 0.2),
             rng.uniform(0, 2.0) if kind == MRDamper.kind else rng.normal(0, 300.0),
             rng.uniform(-1, 1) * MR_Z_MAX, rng.normal(0, 0.02))  # fmt: skip
        a, F, inv_m = rng.normal(0, 2.0), rng.normal(0, 50.0), 1.0 / 20.0
        gaps = [(math.nan, math.nan)]
        if kind == MRDamper.kind:
            gaps.append((x[0] - x[5] + rng.normal(0, 1e-4), bouc_wen_ratio(x[4])))
        for gap0 in gaps:
            want = controlled_rates(kind, CP[0], *x, a, F, inv_m, gap0)
            got = call(CP[0], x, a, F, inv_m, gap0)
            assert got == want
