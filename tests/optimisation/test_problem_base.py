"""The seat problems share one base: options refused at construction, naming them.

The nominal, the robust and the semi-active problem: the same option refused with the
same exception and text by each.
"""

import numpy as np
import pytest

from seatmoo.control import Skyhook
from seatmoo.control.problem import SemiActiveSeatProblem
from seatmoo.design import DesignSpace
from seatmoo.excitation import band_limited_noise
from seatmoo.parameters import SeatParameters
from seatmoo.problem import FAILED_RS, FAILED_VALUES, SeatProblemBase, SeatSuspensionProblem
from seatmoo.robust.problem import RobustSeatProblem
from seatmoo.robust.scenarios import ScenarioSet

RECORD = band_limited_noise(10.0, 200.0, rms=1.0, seed=2)  # 10 s at 200 Hz


@pytest.fixture(scope="module")
def scenarios():
    return ScenarioSet.product(child_mass=[9.0, 18.0], excitation=RECORD)


def nominal(**options):
    return SeatSuspensionProblem(RECORD, **options)


def robust(scenarios):
    def build(**options):
        return RobustSeatProblem(scenarios, **options)

    return build


def semi_active(**options):
    return SemiActiveSeatProblem(Skyhook(), RECORD, **options)


@pytest.fixture(params=["nominal", "robust", "semi-active"])
def build(request, scenarios):
    return {"nominal": nominal, "robust": robust(scenarios), "semi-active": semi_active}[
        request.param
    ]


def test_the_problems_derive_from_the_base(scenarios):
    assert isinstance(nominal(), SeatProblemBase)
    assert isinstance(RobustSeatProblem(scenarios), SeatProblemBase)
    assert isinstance(semi_active(), SeatProblemBase)


def test_a_stroke_in_millimetres_is_refused_with_the_metre_value(build):
    # the robust problem's message had lost the hint; one check gives both the same
    with pytest.raises(ValueError, match=r"max_stroke must be a length in metres.*"
                       r"for 40 mm give max_stroke=0\.04"):  # fmt: skip
        build(max_stroke=40.0)


def test_an_unknown_weighting_is_refused_at_construction(build):
    with pytest.raises(ValueError, match=r"unknown weighting 'wk'; valid names are: Wc, .*Wk"):
        build(weighting="wk")


@pytest.mark.parametrize("warmup", [-1.0, float("nan"), 10.0, 9.995])
def test_a_warmup_outside_the_record_is_refused_at_construction(build, warmup):
    # 10 s at 200 Hz: two samples must remain, so the latest warm-up is 9.99 s
    with pytest.raises(ValueError, match=r"warmup must lie in \[0, 9\.99\] s"):
        build(warmup=warmup)


def test_the_latest_warmup_is_accepted(build):
    assert build(warmup=9.99).warmup == 9.99


def test_a_delta_range_beyond_the_bumper_clearance_is_refused_at_construction():
    # q_C = 10 mm: the paper's delta range reaches -15 mm, a negative clearance q_C + delta
    params = SeatParameters().replace(q_C=10e-3)
    with pytest.raises(ValueError, match=r"q_C = 0\.01 m of params is smaller than the design "
                       r"space allows: its delta lower bound -0\.015 m"):  # fmt: skip
        SeatSuspensionProblem(RECORD, params)
    scenarios = ScenarioSet.product(child_mass=[9.0], params=params, excitation=RECORD)
    with pytest.raises(ValueError, match=r"q_C = 0\.01 m of params is smaller"):
        RobustSeatProblem(scenarios)
    # the same constants with a delta range inside the clearance are accepted
    space = DesignSpace(lower=(0.5e-3, -10e-3, 0.5e-3, 12.0))
    assert SeatSuspensionProblem(RECORD, params, space=space).space == space


def test_a_wire_reaching_the_coil_diameter_is_refused_at_construction():
    params = SeatParameters().replace(D_s=2.5e-3)  # the paper's d_s reaches 3 mm
    with pytest.raises(ValueError, match=r"largest d_s \(0\.003 m\) is not smaller than the "
                       r"coil diameter D_s = 0\.0025 m"):  # fmt: skip
        SeatSuspensionProblem(RECORD, params)


def test_a_space_of_another_type_is_refused(build):
    with pytest.raises(TypeError, match="space must be a seatmoo.design.DesignSpace"):
        build(space=((0.5e-3, -15e-3, 0.5e-3, 12.0), (3e-3, 15e-3, 5e-3, 50.0)))


def test_penalties_and_constraints_are_the_bases(scenarios):
    # one design simulated, one failed (ok False): the failed row gets FAILED_VALUES, its
    # failure constraint 1 and its stroke FAILED_RS, whichever problem
    for problem in (
        nominal(failures="constraint", max_stroke=0.05, objectives=("seat", "rs", "mtvv")),
        RobustSeatProblem(
            scenarios, failures="constraint", max_stroke=0.05, no_bottoming=True,
            objectives=("seat", "rs", "mtvv"),
        ),
    ):  # fmt: skip
        ok = np.array([True, False])
        F = np.array([[0.5, 0.03, 1.0], [np.nan, np.nan, np.nan]])
        np.testing.assert_array_equal(
            problem.penalised(F, ok), [F[0], [FAILED_VALUES[n] for n in problem.objectives]]
        )
        extra = [np.array([-0.01, np.nan])] if problem.n_ieq_constr == 3 else []
        G = problem.constraints(ok, np.array([0.03, np.nan]), extra)
        assert G.shape == (2, problem.n_ieq_constr)
        np.testing.assert_array_equal(G[:, 0], [0.0, 1.0])
        np.testing.assert_allclose(G[:, 1], [0.03 - 0.05, FAILED_RS - 0.05], rtol=0, atol=0)
        if extra:
            np.testing.assert_array_equal(G[:, 2], [-0.01, FAILED_RS])


@pytest.mark.parametrize(
    "options",
    [
        {"max_stroke": 40.0},
        {"max_stroke": -0.01},
        {"failures": "ignore"},
        {"objectives": ("seat", "comfort")},
        {"objectives": ("seat", "seat")},
        {"objectives": ("seat", "body_seat")},
        {"body": "adult"},
        {"weighting": "wk"},
        {"warmup": 11.0},
        {"n_jobs": 0},
        {"pop_size": 4},
        {"space": "paper"},
    ],
)
def test_the_problems_refuse_an_option_with_the_same_message(scenarios, options):
    # one check in the base: the same exception type and text, whichever problem (the
    # semi-active problem has the rigid mass only: no body option to compare)
    errors = []
    builds = [nominal, robust(scenarios)] + ([semi_active] if "body" not in options else [])
    for build in builds:
        with pytest.raises((ValueError, TypeError)) as info:
            build(**options)
        errors.append((type(info.value), str(info.value)))
    assert all(e == errors[0] for e in errors[1:])
