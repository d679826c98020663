"""Each objective defined once: the tables of failed values, aggregates and streams derive
from its :class:`seatmoo.metrics.Objective`."""

import ast
import importlib

import numpy as np
import pytest

from seatmoo import metrics
from seatmoo.excitation import band_limited_noise
from seatmoo.robust.problem import AGGREGATES, Aggregate
from seatmoo.simulation import simulate

ALL = (*metrics.OBJECTIVES, *metrics.CONTROL_OBJECTIVES)
RIGID = tuple(n for n in metrics.OBJECTIVES if n not in metrics.BODY_OBJECTIVES)


def test_every_objective_carries_its_failed_value_aggregate_stream_and_label():
    for name, o in metrics.OBJECTIVES.items():
        assert np.isfinite(o.failed) and o.failed > 0, name
        assert Aggregate.coerce(o.aggregate).name in AGGREGATES, name
        assert o.stream in metrics.STREAMS, name
        scale, text = o.axis
        assert text.endswith("[mm]" if o.unit == "m" else f"[{o.unit}]"), name
        assert scale == (1e3 if o.unit == "m" else 1.0), name
    assert metrics.OBJECTIVES["seat"].axis == (1.0, "SEAT [-]")
    assert metrics.OBJECTIVES["rs"].axis == (1e3, "RS [mm]")


def test_the_tables_are_read_from_the_objectives():
    from seatmoo import problem
    from seatmoo.robust import problem as robust_problem
    from seatmoo.simulation._objectives import STREAMED

    every = {**metrics.OBJECTIVES, **metrics.CONTROL_OBJECTIVES}
    assert dict(metrics.FAILED_VALUES) == {n: o.failed for n, o in every.items()}
    assert dict(metrics.DEFAULT_AGGREGATES) == {n: o.aggregate for n, o in every.items()}
    assert problem.FAILED_VALUES is metrics.FAILED_VALUES
    assert (problem.FAILED_SEAT, problem.FAILED_RS) == (
        metrics.OBJECTIVES["seat"].failed,
        metrics.OBJECTIVES["rs"].failed,
    )
    assert robust_problem.DEFAULT_AGGREGATES is metrics.DEFAULT_AGGREGATES
    assert set(STREAMED) == {
        n for n, o in metrics.OBJECTIVES.items() if o.stream in metrics.STATE_STREAMS
    }
    # the tables are read-only views: a caller cannot change a failed value in one place
    with pytest.raises(TypeError):
        metrics.FAILED_VALUES["seat"] = 1.0  # type: ignore[index]


def test_the_powers_of_a_controlled_damper_are_objective_definitions_too():
    from seatmoo.control import problem as control_problem
    from seatmoo.simulation._controlled import CONTROL_COLUMNS

    for name, o in metrics.CONTROL_OBJECTIVES.items():
        assert o.control and not o.body and o.unit == "W", name
        assert o.stream == "energy" and o.stream not in metrics.STATE_STREAMS, name
        assert name not in metrics.OBJECTIVES  # a passive seat has no damper power
    assert CONTROL_COLUMNS == control_problem.POWER_OBJECTIVES == tuple(metrics.CONTROL_OBJECTIVES)
    assert control_problem.FAILED_POWER == metrics.FAILED_VALUES["power"]
    # a passive simulation refuses them as objectives, naming the known ones
    with pytest.raises(ValueError, match="unknown objective 'power'"):
        metrics.check_objectives(["seat", "power"])


def test_the_front_pairs_have_names_that_say_what_they_are_and_keep_their_old_ones():
    from seatmoo import decision, problem, results
    from seatmoo.sensitivity import analysis

    assert metrics.FRONT_OBJECTIVES == ("seat", "rs")
    assert results.FRONT_OBJECTIVES is results.OBJECTIVES is metrics.FRONT_OBJECTIVES
    assert decision.FRONT_OBJECTIVES is decision.OBJECTIVES is metrics.FRONT_OBJECTIVES
    assert analysis.ANALYSED_OBJECTIVES is analysis.OBJECTIVES is metrics.FRONT_OBJECTIVES
    assert problem.DEFAULT_OBJECTIVES is metrics.FRONT_OBJECTIVES


def test_failed_values_are_worse_than_any_simulated_design():
    # rough floor, soft and stiff designs, bumpers struck: every simulated value stays
    # below the failed one, so a failed design is dominated by every simulated one
    record = band_limited_noise(20.0, 200.0, rms=4.0, seed=5)
    designs = np.array(
        [
            [0.5e-3, -15e-3, 5e-3, 12.0],
            [1.393e-3, 2.1e-3, 4.357e-3, 12.0],
            [3.0e-3, 5e-3, 0.5e-3, 50.0],
        ]
    )
    rigid = simulate(designs, record, objectives=RIGID)
    child = simulate(designs, record, objectives=metrics.BODY_OBJECTIVES, body="child")
    assert (rigid["status"] == "ok").all() and (child["status"] == "ok").all()
    assert rigid["contact_time"].max() > 0.0  # the end stops are exercised
    for table, names in ((rigid, RIGID), (child, metrics.BODY_OBJECTIVES)):
        for name in names:
            assert table[name].max() < metrics.OBJECTIVES[name].failed, name


def _literal_tables(module):
    """Literal dicts, tuples, lists or sets of three or more objective names in a module."""
    path = importlib.import_module(module).__file__
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read())
    found = []
    for node in ast.walk(tree):
        items = node.keys if isinstance(node, ast.Dict) else getattr(node, "elts", None)
        if isinstance(node, (ast.Dict, ast.Tuple, ast.List, ast.Set)):
            names = {k.value for k in items if isinstance(k, ast.Constant)}
            if len(names & set(ALL)) >= 3:
                found.append(node.lineno)
    return found


@pytest.mark.parametrize(
    "module",
    [
        "seatmoo.problem",
        "seatmoo.robust.problem",
        "seatmoo.nsga",
        "seatmoo.simulation._objectives",
        "seatmoo.simulation.core",
        "seatmoo.cli",
        "seatmoo.results",
        "seatmoo.decision",
        "seatmoo.sensitivity.analysis",
        "seatmoo.control.problem",
        "seatmoo.simulation._controlled",
    ],
)
def test_no_second_table_of_objectives(module):
    assert _literal_tables(module) == []


def _aggregate_defaults():
    """``(where, parameter, default)`` of every ``seat_aggregate``/``rs_aggregate`` default
    in the package's functions and methods, found by walking every module."""
    import inspect
    import pkgutil

    import seatmoo

    found = []
    for info in pkgutil.walk_packages(seatmoo.__path__, prefix="seatmoo."):
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            if getattr(obj, "__module__", None) != info.name:
                continue
            members = [(name, obj)]
            if inspect.isclass(obj):
                members += [(f"{name}.{m}", f) for m, f in vars(obj).items() if callable(f)]
            for where, f in members:
                try:
                    params = inspect.signature(f).parameters
                except (TypeError, ValueError):
                    continue
                for p in ("seat_aggregate", "rs_aggregate"):
                    if p in params and params[p].default is not inspect.Parameter.empty:
                        found.append((f"{info.name}.{where}", p, params[p].default))
    return found


def test_every_aggregate_default_is_the_objectives_own():
    # one source of truth: a signature restating "mean"/"worst" would drift from the
    # objective definitions; each default must be DEFAULT_AGGREGATES' (same label)
    found = _aggregate_defaults()
    assert len(found) >= 6  # RobustSeatProblem, robust_grid and the store's, at least
    own = {
        "seat_aggregate": Aggregate.coerce(metrics.DEFAULT_AGGREGATES["seat"]).label,
        "rs_aggregate": Aggregate.coerce(metrics.DEFAULT_AGGREGATES["rs"]).label,
    }
    wrong = [(w, p, d) for w, p, d in found if Aggregate.coerce(d).label != own[p]]
    assert wrong == []
