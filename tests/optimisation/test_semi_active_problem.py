"""SemiActiveSeatProblem: the controlled seat as a pymoo problem, its grid, NSGA-II, the store.

Every number is checked against a direct :func:`seatmoo.simulate` of the same designs
and controllers (same process: bit for bit), against numpy's weighted means over a
scenario set, or against the problem's own bounds.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import seatmoo
from seatmoo.control import Hybrid, Skyhook
from seatmoo.control.problem import SemiActiveSeatProblem, semi_active_grid
from seatmoo.excitation import band_limited_noise
from seatmoo.nsga import run_nsga2
from seatmoo.parameters import SeatParameters


@pytest.fixture(scope="module")
def record():
    return band_limited_noise(4.0, 200.0, (0.5, 10.0), rms=1.025, seed=2)


@pytest.fixture(scope="module")
def problem(record):
    return SemiActiveSeatProblem(Skyhook(), record, SeatParameters())


def test_variables_bounds_and_config(problem):
    assert problem.variables == ("d_s", "delta", "F_c", "c_sky", "c_min", "c_max")
    assert problem.n_var == 6 and problem.n_obj == 3
    assert np.all(problem.xl < problem.xu)
    config = json.loads(json.dumps(problem.config()))  # JSON-serialisable
    assert config["control"]["controller"]["type"] == "Skyhook"
    assert config["control"]["variables"] == list(problem.variables)
    assert config["objectives"] == ["seat", "rs", "power"]


def test_evaluation_is_the_simulation_of_its_designs(problem, record):
    rng = np.random.default_rng(1)
    X = problem.xl + rng.random((5, problem.n_var)) * (problem.xu - problem.xl)
    F = problem.evaluate(X)
    D, controllers = problem.designs(X)
    assert [c.c_sky for c in controllers] == list(X[:, 3])
    assert all(c.c_max > c.c_min for c in controllers)
    direct = seatmoo.simulate(D, record, SeatParameters(), control=controllers)
    np.testing.assert_array_equal(F, direct[["seat", "rs", "power"]].to_numpy())


def test_lqr_corner_of_the_bounds_is_a_valid_design(record):
    # q_r = q_v = 0 has no stabilising LQR gain (ActiveLQR refuses it): the problem's box
    # keeps its corner, whose row takes the floor weight; the other rows are as given
    from seatmoo.control import ActiveLQR
    from seatmoo.control.problem import Q_R_FLOOR

    p = SemiActiveSeatProblem(ActiveLQR(), record)
    X = np.tile(0.5 * (p.xl + p.xu), (2, 1))
    X[0, 3:] = 0.0  # the corner (q_r, q_v) = (0, 0)
    _, controllers = p.designs(X)
    assert (controllers[0].q_r, controllers[0].q_v) == (Q_R_FLOOR, 0.0)
    assert (controllers[1].q_r, controllers[1].q_v) == (X[1, 3], X[1, 4])
    F = p.evaluate(X)
    assert np.isfinite(F).all()


def test_refusals(record):
    with pytest.raises(TypeError, match="controller"):
        SemiActiveSeatProblem("skyhook", record)
    with pytest.raises(ValueError, match="alpha"):
        SemiActiveSeatProblem(Skyhook(), record, bounds={"alpha": (0, 1)})
    with pytest.raises(ValueError, match="bounds of c_sky"):
        SemiActiveSeatProblem(Skyhook(), record, bounds={"c_sky": (10.0, 5.0)})
    with pytest.raises(ValueError, match="objective"):
        SemiActiveSeatProblem(Skyhook(), record, objectives=["seat", "watts"])
    with pytest.raises(ValueError, match="max_stroke"):
        SemiActiveSeatProblem(Skyhook(), record, max_stroke=40.0)
    with pytest.raises(ValueError, match="aggregates need scenarios"):
        SemiActiveSeatProblem(Skyhook(), record, aggregates={"seat": "worst"})


def test_grid_is_the_full_factorial(record):
    p = SemiActiveSeatProblem(
        Hybrid(), record, SeatParameters(), objectives=("seat", "rs"),
        bounds={"c_min": (5.0, 50.0), "c_max": (300.0, 600.0)},
    )  # fmt: skip
    table, front = semi_active_grid(p, 2, chunk_size=50)
    assert len(table) == 2**7
    for j, name in enumerate(p.variables):  # each variable at its two bounds
        assert set(table[name]) == {p.xl[j], p.xu[j]}
    ok = table[table.feasible]
    # the front: no feasible design dominates a front member (numpy, by hand)
    F, P = ok[["seat", "rs"]].to_numpy(), front[["seat", "rs"]].to_numpy()
    dominated = ((F[None] <= P[:, None]).all(-1) & (F[None] < P[:, None]).any(-1)).any(1)
    assert len(front) > 0 and not dominated.any()
    with pytest.raises(ValueError, match="levels"):
        semi_active_grid(p, 1)
    with pytest.raises(ValueError, match="one per variable"):
        semi_active_grid(p, [2, 2])


def test_nsga2_and_the_store(problem, tmp_path):
    from seatmoo.store import ResultStore
    from seatmoo.store.identity import run_id

    res = run_nsga2(problem, pop_size=6, n_gen=2, seed=4, progress=False)
    front = res.front()
    assert list(front.columns) == [*problem.variables, "seat", "rs", "power"]
    assert len(res.evaluated) == 12 and res.config["control"]["variables"][3] == "c_sky"
    # every evaluated design is the problem's evaluation of its variables (bit for bit)
    ev = res.evaluated
    F = problem.evaluate(ev[list(problem.variables)].to_numpy())
    np.testing.assert_array_equal(F, ev[["seat", "rs", "power"]].to_numpy())
    # the controller is part of the identity: another lag is another run
    other = SemiActiveSeatProblem(Skyhook(tau=0.02), problem.excitation, problem.params)
    cfg = dict(res.config)
    cfg_other = {**cfg, **other.config()}
    assert run_id(cfg) != run_id(cfg_other)
    store = ResultStore(tmp_path / "store", quiet=True)
    rid = store.save(res)
    back = store.load(rid)
    assert back.front().equals(front)
    assert back.config["control"] == res.config["control"]


def test_passive_run_ids_unchanged():
    """The new neutral keys (control, scenarios, aggregates) leave passive ids as they were."""
    from seatmoo.problem import SeatSuspensionProblem
    from seatmoo.store.identity import identity

    p = SeatSuspensionProblem(band_limited_noise(4.0, 200.0, rms=1.0, seed=1))
    config = {"kind": "nsga2", "algorithm": "NSGA2", "pop_size": 4, "n_gen": 1, "seed": 1,
              **p.config()}  # fmt: skip
    ident = identity(config)
    assert not {"control", "scenarios", "aggregates"} & set(ident)


def test_scenarios_aggregate_each_design(record):
    from seatmoo.robust.scenarios import ScenarioSet

    scenarios = ScenarioSet.product(child_mass=[10.0, 18.0], seed=[1], excitation=record)
    p = SemiActiveSeatProblem(Skyhook(), scenarios=scenarios, max_stroke=0.04)
    rng = np.random.default_rng(3)
    X = p.xl + rng.random((3, p.n_var)) * (p.xu - p.xl)
    out = p.evaluate(X, return_as_dictionary=True)
    per = p.last_scenario_table
    w = scenarios.weights
    seat = per.seat.to_numpy().reshape(3, 2)
    rs = per.rs.to_numpy().reshape(3, 2)
    power = per.power.to_numpy().reshape(3, 2)
    # mean SEAT, worst RS, mean power (numpy); the stroke constraint on the worst RS
    np.testing.assert_allclose(out["F"][:, 0], seat @ w, rtol=1e-15)
    np.testing.assert_array_equal(out["F"][:, 1], rs.max(axis=1))
    np.testing.assert_allclose(out["F"][:, 2], power @ w, rtol=1e-15)
    np.testing.assert_array_equal(out["G"][:, 0], rs.max(axis=1) - 0.04)
    assert p.config()["scenarios"] == scenarios.to_config()
    with pytest.raises(ValueError, match="either scenarios"):
        SemiActiveSeatProblem(Skyhook(), record, scenarios=scenarios)


# ------------------------------------------------- a controller that holds the passive seat
def _hypervolume(F, ref):
    from pymoo.indicators.hv import HV

    F = F[np.isfinite(F).all(axis=1) & (F < ref).all(axis=1)]
    return float(HV(ref_point=ref)(F))


def test_valve_front_holds_the_passive_front(record):
    # the criterion: where the controller can reproduce the passive damper, the
    # semi-active front is at least as good as the passive one on the same reference
    # point. The passive front of a 3^4 grid on the 4 s record; the valve's NSGA-II
    # starts from it (passive_start) and its front is taken over every design evaluated.
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize

    from seatmoo.control import OrificeValve
    from seatmoo.control.problem import passive_start
    from seatmoo.grid import full_factorial
    from seatmoo.results import non_dominated

    params = SeatParameters()
    grid = full_factorial(3, record, params, progress=False, n_jobs=1).table
    grid = grid[grid.status == "ok"]
    passive = non_dominated(grid, ["seat", "rs"])
    problem = SemiActiveSeatProblem(
        OrificeValve(), record, params, objectives=("seat", "rs"), n_jobs=1
    )
    X0 = passive_start(problem, passive)
    F0 = problem.evaluate(X0)
    # each seed is its passive design: SEAT and RS within 1e-3 (the two integrators'
    # accuracy against the reference, 0.06 % and 0.5 %)
    P = passive.drop_duplicates(["d_s", "delta", "d_o", "F_c"])[["seat", "rs"]].to_numpy()
    assert len(F0) == len(P)
    np.testing.assert_allclose(np.sort(F0[:, 0]), np.sort(P[:, 0]), rtol=1e-3)
    np.testing.assert_allclose(np.sort(F0[:, 1]), np.sort(P[:, 1]), rtol=1e-3)
    res = minimize(problem, NSGA2(pop_size=8, sampling=X0), ("n_gen", 3), seed=1,
                   save_history=True)  # fmt: skip
    F = np.vstack([F0, *[h.off.get("F") for h in res.history if h.off is not None]])
    ref = np.array([1.2, 0.08])
    hv_passive = _hypervolume(passive[["seat", "rs"]].to_numpy(), ref)
    hv_valve = _hypervolume(F, ref)
    # at least the passive hypervolume, less the integrators' agreement (1e-3 of SEAT and
    # RS moves the hypervolume by at most about 2e-3 of itself)
    assert hv_valve >= hv_passive * (1 - 2e-3)
    # and not by luck: a skyhook problem cannot start from the passive designs
    with pytest.raises(ValueError, match="cannot reproduce the passive orifice damper"):
        passive_start(SemiActiveSeatProblem(Skyhook(), record, params), passive)
