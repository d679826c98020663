"""The controlled child seat's design problem: passive variables plus the controller's.

:class:`SemiActiveSeatProblem` is a vectorised pymoo :class:`~pymoo.core.problem.Problem`
like :class:`seatmoo.problem.SeatSuspensionProblem`, whose orifice damper is replaced by
a controlled one (:mod:`seatmoo.control`). Its variables are the passive ones the
controlled seat still has (``d_s``, ``delta``, ``F_c``: the orifice ``d_o`` is gone) and
the controller's (``Controller.variables``: e.g. ``c_min, c_max`` and a gain or a blend);
its objectives are names of :data:`seatmoo.metrics.OBJECTIVES` and the damper's
``"power"`` (or an actuator's ``"power_supplied"``) [W].
"""

from __future__ import annotations

import numpy as np

from seatmoo.control.controllers import Controller
from seatmoo.design import DesignSpace
from seatmoo.excitation import Excitation
from seatmoo.metrics import CONTROL_OBJECTIVES, FRONT_OBJECTIVES
from seatmoo.parameters import SeatParameters
from seatmoo.problem import SeatProblemBase

__all__ = [
    "SemiActiveSeatProblem",
    "CONTROL_BOUNDS",
    "PASSIVE_VARIABLES",
    "POWER_OBJECTIVES",
    "FAILED_POWER",
    "semi_active_grid",
    "passive_start",
]

#: The passive variables a controlled seat keeps (its damper replaces the orifice).
PASSIVE_VARIABLES = ("d_s", "delta", "F_c")
#: Objectives of the controlled damper beyond those of :data:`seatmoo.metrics.OBJECTIVES`:
#: the names of :data:`seatmoo.metrics.CONTROL_OBJECTIVES`.
POWER_OBJECTIVES = tuple(CONTROL_OBJECTIVES)
#: The power given to a failed design [W] (:attr:`seatmoo.metrics.Objective.failed` of
#: ``"power"``): more than any damper on a 20 kg seat takes.
FAILED_POWER = CONTROL_OBJECTIVES["power"].failed
#: Default bounds of the controllers' variables, in their units: damping and gains
#: [N s/m] up to about twice the critical damping of the stiffest paper seat (2 sqrt(k m)
#: = 830 N s/m), blends [-], crossover [Hz] around the seat's resonance (0.3-2 Hz), MR
#: voltage [V] over its identified range and force scale [-] from 1/200 to 1/10 of the
#: prototype, LQR weights [1/s^4], [1/s^2], the valve's orifices [m] over the paper's
#: ``d_o`` range (0.5-5 mm).
CONTROL_BOUNDS = {
    "c_sky": (0.0, 1500.0),
    "c_gnd": (0.0, 1500.0),
    "c_ref": (0.0, 1500.0),
    "c_min": (0.0, 100.0),
    "c_max": (50.0, 1500.0),
    "alpha": (0.0, 1.0),
    "f_cross": (0.2, 5.0),
    "voltage_max": (0.05, 2.25),
    "force_scale": (0.005, 0.1),
    "q_r": (0.0, 1e6),
    "q_v": (0.0, 1e4),
    "d_soft": (0.5e-3, 5e-3),
    "d_hard": (0.5e-3, 5e-3),
}


#: The stroke's LQR weight [1/s^4] taken at the corner ``q_r = q_v = 0`` of the bounds, where
#: the cost weighs the pan's acceleration alone and has no stabilising solution
#: (:class:`seatmoo.control.ActiveLQR` refuses it): a weight that holds the stroke
#: without changing the gains otherwise (the stroke's gain moves by about 0.02 N/m on a
#: 395 N/m spring).
Q_R_FLOOR = 1e-6


class SemiActiveSeatProblem(SeatProblemBase):
    """Minimise the objectives of the child seat with a controlled damper.

    Parameters
    ----------
    control : Controller
        The controller whose :attr:`~seatmoo.control.Controller.variables` are optimised;
        its other fields (mode, lag ``tau``, ``f_hp``, ...) stay as given.
    excitation : Excitation, optional
        Base record (200 Hz or faster); :func:`seatmoo.presets.paper_excitation` by
        default.
    params : SeatParameters, optional
        Model constants; :func:`seatmoo.presets.paper_parameters` by default.
    space : DesignSpace, optional
        Bounds of the passive variables ``d_s``, ``delta``, ``F_c``; the paper's by
        default (its ``d_o`` bounds are not used).
    bounds : dict, optional
        Bounds of the controller's variables, overriding :data:`CONTROL_BOUNDS`.
    objectives : sequence of str, default ("seat", "rs", "power")
        Names of :data:`seatmoo.metrics.OBJECTIVES` (rigid mass) and
        :data:`POWER_OBJECTIVES`.
    n_jobs : int, optional
        Parallel workers of :func:`seatmoo.simulation.simulate`.
    weighting : str, default "Wk"
        Frequency weighting.
    levelling : Levelling or str, optional
        As :class:`seatmoo.problem.SeatSuspensionProblem`.
    warmup : float, default 0.0
        Initial time [s] left out.
    max_stroke : float, optional
        Largest admissible stroke [m]: the constraint ``RS - max_stroke <= 0`` (with
        ``scenarios``, on the worst case over them).
    failures : {"penalty", "constraint"}, default "penalty"
        As :class:`seatmoo.problem.SeatSuspensionProblem`: a failed design gets the
        penalty objectives, and with ``"constraint"`` also an infeasible constraint.
    scenarios : seatmoo.robust.scenarios.ScenarioSet, optional
        Judge each design over a scenario set (children, records) instead of one record
        (``excitation`` and ``params`` must then be left out): SEAT by its weighted
        mean, RS by its worst case (the defaults of
        :class:`seatmoo.robust.problem.RobustSeatProblem`) and the power by its weighted
        mean, or as ``aggregates`` says.
    aggregates : dict, optional
        With ``scenarios``: objective name -> aggregate (:class:`seatmoo.robust.problem
        .Aggregate` or its text, e.g. ``{"seat": "cvar:0.9"}``).
    **kwargs
        Passed to :class:`pymoo.core.problem.Problem`.

    Raises
    ------
    TypeError
        If ``control`` is not a controller of :mod:`seatmoo.control`; as
        :class:`seatmoo.problem.SeatProblemBase` (a keyword pymoo does not take, a space
        that is not a DesignSpace).
    ValueError
        On an unknown objective, a bound for a variable the controller does not have, or
        bounds that are not finite and increasing; on the options every seat problem
        refuses with the same message (:class:`seatmoo.problem.SeatProblemBase`: the
        weighting, the warm-up, ``n_jobs``, ``max_stroke``, ``failures``).

    Notes
    -----
    The variables are :attr:`variables`, ``(d_s, delta, F_c, *control.variables)``;
    :meth:`config` records the controller and its bounds under ``"control"``, which
    :func:`seatmoo.nsga.run_nsga2` and a result store take as part of the run's
    identity. Where a row's ``c_max`` does not exceed its ``c_min`` the damper's range is empty;
    the row is evaluated with ``c_max = c_min + 1 N s/m`` (a nearly passive damper), so
    every point of the box is a valid design; at the LQR weights' corner ``q_r = q_v = 0``
    (no stabilising gain) the row takes ``q_r =`` :data:`Q_R_FLOOR`. A failed simulation gets
    :data:`seatmoo.metrics.FAILED_VALUES` (the powers' :data:`FAILED_POWER`).
    """

    def __init__(
        self,
        control: Controller,
        excitation: Excitation | None = None,
        params: SeatParameters | None = None,
        *,
        space: DesignSpace | None = None,
        bounds: dict | None = None,
        objectives=(*FRONT_OBJECTIVES, "power"),
        n_jobs: int | None = None,
        weighting: str = "Wk",
        levelling=None,
        warmup: float = 0.0,
        max_stroke: float | None = None,
        failures: str = "penalty",
        scenarios=None,
        aggregates=None,
        **kwargs,
    ):
        from seatmoo.presets import paper_excitation, paper_parameters

        if not isinstance(control, Controller):
            raise TypeError(
                f"control must be a seatmoo.control controller, got {type(control).__name__}"
            )
        self.control = control
        self.scenarios = scenarios
        param_sets = None
        if scenarios is not None:
            from seatmoo.robust.scenarios import ScenarioSet

            if not isinstance(scenarios, ScenarioSet):
                raise TypeError(f"scenarios must be a ScenarioSet, got {type(scenarios).__name__}")
            if excitation is not None or params is not None:
                raise ValueError(
                    "give either scenarios or excitation/params: a scenario set holds its "
                    "own records and constants"
                )
            excitation, params = scenarios.records[0], scenarios.param_sets[0]
            param_sets = list(scenarios.param_sets)
        self.excitation = paper_excitation() if excitation is None else excitation
        self.params = paper_parameters() if params is None else params
        names = [str(o) for o in objectives]
        registry = [n for n in names if n not in POWER_OBJECTIVES]
        # the options every seat problem shares, checked with the same messages
        # (SeatProblemBase); the rigid mass only, the objectives with the powers
        self._set_options(
            excitation=self.excitation,
            params=self.params if param_sets is None else param_sets,
            space=space,
            weighting=weighting,
            warmup=warmup,
            n_jobs=n_jobs,
            max_stroke=max_stroke,
            failures=failures,
            objectives=registry or ["seat"],
            body="rigid",
            levelling=levelling,
            kwargs=kwargs,
        )
        self.objectives = tuple(names)
        self.registry_objectives = tuple(registry)
        given = dict(bounds or {})
        unknown = sorted(set(given) - set(control.variables))
        if unknown:
            raise ValueError(
                f"bounds for {unknown}, which {control.name} does not have; its variables: "
                f"{list(control.variables)}"
            )
        self.control_bounds = {
            v: tuple(given.get(v, CONTROL_BOUNDS[v])) for v in control.variables
        }
        for v, (lo, hi) in self.control_bounds.items():
            if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
                raise ValueError(f"bounds of {v} must be finite with lower < upper, got {lo, hi}")
        self.variables = (*PASSIVE_VARIABLES, *control.variables)
        j = [self.space.index(n) for n in PASSIVE_VARIABLES]
        xl = [self.space.lower[i] for i in j] + [b[0] for b in self.control_bounds.values()]
        xu = [self.space.upper[i] for i in j] + [b[1] for b in self.control_bounds.values()]
        self.aggregates = self._check_aggregates(aggregates)
        self.last_scenario_table = None
        self._init_problem(kwargs, xl=xl, xu=xu)

    def designs(self, X):
        """The passive designs (N, 4) and the controllers of the rows of ``X``.

        Parameters
        ----------
        X : array_like, shape (N, n_var)
            Rows of the problem's variables (:attr:`variables`).

        Returns
        -------
        (ndarray, list of Controller)
            ``(d_s, delta, d_o, F_c)`` with ``d_o`` the middle of its bounds (unused), and
            one controller per row.
        """
        X = np.atleast_2d(np.asarray(X, dtype=np.float64))
        d_o = 0.5 * (self.space.lower[2] + self.space.upper[2])
        D = np.column_stack([X[:, 0], X[:, 1], np.full(X.shape[0], d_o), X[:, 2]])
        controllers = []
        names = self.control.variables
        for row in X[:, 3:]:
            values = dict(zip(names, (float(v) for v in row), strict=True))
            if "c_max" in values and "c_min" in values:
                values["c_max"] = max(values["c_max"], values["c_min"] + 1.0)
            if "q_r" in values and values["q_r"] == 0.0 and values.get("q_v", 1.0) == 0.0:
                values["q_r"] = Q_R_FLOOR  # the corner without an LQR solution
            controllers.append(self.control.replace(**values))
        return D, controllers

    def _check_aggregates(self, aggregates):
        if self.scenarios is None:
            if aggregates:
                raise ValueError("aggregates need scenarios: one record has nothing to reduce")
            return {}
        from seatmoo.robust.problem import DEFAULT_AGGREGATES, Aggregate

        given = dict(aggregates or {})
        stray = sorted(set(given) - set(self.objectives))
        if stray:
            raise ValueError(f"aggregates for {stray}, not objectives of {list(self.objectives)}")
        out = {}
        for name in self.objectives:
            default = DEFAULT_AGGREGATES[name]  # the powers' too (Objective.aggregate)
            agg = Aggregate.coerce(given.get(name, default))
            if name not in POWER_OBJECTIVES:
                agg = agg.check_objective(name)
            out[name] = agg.check_weights(self.scenarios.weights)
        return out

    @property
    def failed_values(self) -> dict:
        """The objective values of a failed design (:data:`seatmoo.metrics.FAILED_VALUES`,
        the powers' :data:`FAILED_POWER` among them)."""
        from seatmoo.metrics import FAILED_VALUES

        return dict(FAILED_VALUES)

    def config(self) -> dict:
        """JSON-serialisable record of the problem, the controller under ``"control"``.

        ``control`` holds the controller (:meth:`~seatmoo.control.Controller.to_dict`,
        its fields the values of those not optimised), the optimised variables (in the
        order of the tables' columns) and their bounds.
        """
        config = self._options_config()  # with the objectives and the powers among them
        config["control"] = {
            "controller": self.control.to_dict(),
            "variables": list(self.variables),
            "bounds": {k: list(v) for k, v in self.control_bounds.items()},
        }
        if self.scenarios is None:
            config["params"] = self.params.to_dict()
            config["excitation"] = self.excitation.to_spec()
        else:
            config["scenarios"] = self.scenarios.to_config()
            config["aggregates"] = {n: a.to_config() for n, a in self.aggregates.items()}
        return config

    def simulate(self, X):
        """The table of the rows of ``X``: one row per design (aggregated over the scenarios).

        Parameters
        ----------
        X : array_like, shape (N, n_var)
            Rows of the problem's variables (:attr:`variables`).

        Returns
        -------
        pandas.DataFrame
            With one record: :func:`seatmoo.simulation.simulate`'s table (its design
            columns the passive four, ``d_o`` unused) with the power columns. With
            scenarios: :func:`seatmoo.robust.problem.aggregate_scenarios`'s table with
            the power columns aggregated; the design x scenario table is kept as
            :attr:`last_scenario_table`.
        """
        from seatmoo.simulation import simulate

        D, controllers = self.designs(X)
        kw = dict(
            levelling=self.levelling, weighting=self.weighting, n_jobs=self.n_jobs,
            warmup=self.warmup, space=self.space,
        )  # fmt: skip
        extra = [n for n in self.registry_objectives if n not in ("seat", "rs")]
        if self.scenarios is None:
            return simulate(
                D, self.excitation, self.params, objectives=extra or None,
                control=controllers, **kw,
            )  # fmt: skip
        from seatmoo.robust.problem import aggregate_scenarios

        n_s = len(self.scenarios)
        per = self.scenarios.simulate(
            D, objectives=extra or None, control=[c for c in controllers for _ in range(n_s)],
            **kw,
        )  # fmt: skip
        self.last_scenario_table = per
        agg = {n: self.aggregates.get(n) for n in ("seat", "rs")}
        table = aggregate_scenarios(
            per, self.scenarios, agg["seat"] or "mean", agg["rs"] or "worst"
        )
        ok = (table["status"] == "ok").to_numpy()
        w = self.scenarios.weights
        for name in (*extra, *POWER_OBJECTIVES):
            values = per[name].to_numpy(dtype=np.float64).reshape(-1, n_s)
            a = self.aggregates.get(name)
            table[name] = np.where(ok, a(values, w) if a else values @ w, np.nan)
        return table

    def _evaluate(self, X, out, *args, **kwargs):
        table = self.simulate(X)
        self.last_table = table
        F = table[list(self.objectives)].to_numpy(dtype=np.float64)
        ok = (table["status"] == "ok").to_numpy() & np.isfinite(F).all(axis=1)
        out["F"] = self.penalised(F, ok)
        col = "rs" if self.scenarios is None else "rs_worst"
        G = self.constraints(ok, table[col].to_numpy(dtype=np.float64))
        if G is not None:
            out["G"] = G


def semi_active_grid(problem: SemiActiveSeatProblem, levels, *, chunk_size: int = 2000):
    """Every combination of equally spaced values of the problem's variables, evaluated.

    The full factorial of :mod:`seatmoo.grid` for a controlled seat: ``levels`` values of
    each variable of :attr:`SemiActiveSeatProblem.variables` from its lower to its upper
    bound, simulated ``chunk_size`` rows at a time through the problem (so with its
    objectives, its scenario set and its constraints).

    Parameters
    ----------
    problem : SemiActiveSeatProblem
        The problem.
    levels : int or sequence of int
        Values per variable (at least 2), one for all or one per variable.
    chunk_size : int, default 2000
        Rows per evaluation.

    Returns
    -------
    (pandas.DataFrame, pandas.DataFrame)
        Every design (the variables, the objectives, ``feasible``; a failed design has
        NaN objectives) and its non-dominated feasible front, ascending in the last
        objective.

    Raises
    ------
    ValueError
        On a level count below 2, or one per variable of the wrong length.
    """
    import pandas as pd

    from seatmoo.results import non_dominated

    if not isinstance(problem, SemiActiveSeatProblem):
        raise TypeError(f"problem must be a SemiActiveSeatProblem, got {type(problem).__name__}")
    n = problem.n_var
    counts = [levels] * n if np.ndim(levels) == 0 else list(levels)
    if len(counts) != n:
        raise ValueError(f"levels must be one count or {n} (one per variable), got {levels!r}")
    for c in counts:
        if isinstance(c, bool) or int(c) != c or c < 2:
            raise ValueError(f"levels must be whole numbers >= 2, got {levels!r}")
    bounds = zip(problem.xl, problem.xu, counts, strict=True)
    axes = [np.linspace(lo, hi, int(c)) for lo, hi, c in bounds]
    X = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, n)
    names = list(problem.objectives)
    failed = np.array([problem.failed_values[o] for o in names])
    parts = []
    for s in range(0, len(X), int(chunk_size)):
        out = problem.evaluate(X[s : s + int(chunk_size)], return_as_dictionary=True)
        F = np.asarray(out["F"], dtype=np.float64)
        G = out.get("G")
        bad = (F == failed).all(axis=1)
        feasible = ~bad if G is None else ~bad & (np.asarray(G) <= 0).all(axis=1)
        part = pd.DataFrame(X[s : s + int(chunk_size)], columns=list(problem.variables))
        for j, name in enumerate(names):
            part[name] = np.where(bad, np.nan, F[:, j])
        part["feasible"] = feasible
        parts.append(part)
    table = pd.concat(parts, ignore_index=True)
    front = non_dominated(table[table["feasible"]], names)
    return table, front[[*problem.variables, *names]].reset_index(drop=True)


def passive_start(problem: SemiActiveSeatProblem, designs):
    """Rows of the problem's variables that reproduce passive seats, to start a search.

    For a controller that contains the passive orifice damper as one of its settings
    (:class:`seatmoo.control.OrificeValve` with ``d_soft == d_hard == d_o``), each passive
    design ``(d_s, delta, d_o, F_c)`` becomes the controlled seat with the same force
    laws. Started from a passive front (``sampling=`` of a pymoo algorithm) and judged on
    every design it evaluated, a search's front then holds the passive front, to the two
    integrators' agreement (SEAT and RS within 4e-5 on the paper record,
    ``tests/simulation/test_control.py``), and can only add to it.

    Parameters
    ----------
    problem : SemiActiveSeatProblem
        A problem on an :class:`~seatmoo.control.OrificeValve`.
    designs : array_like, shape (N, 4), or pandas.DataFrame
        Passive designs (the columns ``d_s, delta, d_o, F_c`` of a frame, or rows in that
        order [m, m, m, N]); duplicates are dropped.

    Returns
    -------
    ndarray, shape (M, problem.n_var)
        The rows, clipped to the problem's bounds.

    Raises
    ------
    ValueError
        If the problem's controller cannot reproduce the orifice damper (the linear
        dampers of the skyhook family, the MR damper and the active seat cannot), or the
        designs are not (N, 4).
    """
    from seatmoo.control.controllers import OrificeValve
    from seatmoo.design import VARIABLES

    if not isinstance(problem, SemiActiveSeatProblem):
        raise TypeError(f"problem must be a SemiActiveSeatProblem, got {type(problem).__name__}")
    if not isinstance(problem.control, OrificeValve):
        raise ValueError(
            f"{problem.control.name} cannot reproduce the passive orifice damper (its force "
            "is not the orifice law at any setting): only an OrificeValve problem starts "
            "from passive designs"
        )
    if hasattr(designs, "columns"):
        D = designs[list(VARIABLES)].to_numpy(dtype=np.float64)
    else:
        D = np.atleast_2d(np.asarray(designs, dtype=np.float64))
    if D.ndim != 2 or D.shape[1] != 4:
        raise ValueError(f"designs must be (N, 4) rows of {list(VARIABLES)}, got {D.shape}")
    values = {"d_s": D[:, 0], "delta": D[:, 1], "F_c": D[:, 3], "d_soft": D[:, 2],
              "d_hard": D[:, 2]}  # fmt: skip
    X = np.column_stack([values[v] for v in problem.variables])
    X = np.unique(X, axis=0)
    return np.clip(X, problem.xl, problem.xu)
