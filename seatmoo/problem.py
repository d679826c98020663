"""The child-seat design problem as a vectorised pymoo :class:`~pymoo.core.problem.Problem`.

Four decision variables (``d_s`` [m], ``delta`` [m], ``d_o`` [m], ``F_c`` [N], bounds of
:class:`seatmoo.design.DesignSpace`) and two objectives to minimise: the SEAT factor [-]
and the relative stroke RS [m]. Each population is simulated by one
:func:`seatmoo.simulation.core.simulate` call.

Like pymoo's test problems, the problem knows its reference front where one is known: on
the paper preset, :meth:`SeatSuspensionProblem.pareto_front` is the front of the paper's
15^4 grid, shipped with the package (:func:`paper_grid_front`), so that an optimiser's
front can be scored without running the grid again.
"""

from __future__ import annotations

import functools
import json
from importlib import resources

import numpy as np
import pandas as pd
from pymoo.core.problem import Problem

from seatmoo._helpers import package_version
from seatmoo.design import DesignSpace
from seatmoo.excitation.records import Excitation
from seatmoo.metrics import FAILED_VALUES, FRONT_OBJECTIVES, OBJECTIVES
from seatmoo.parameters import SeatParameters
from seatmoo.simulation.core import simulate

__all__ = [
    "SeatProblemBase",
    "SeatSuspensionProblem",
    "paper_grid_front",
    "PAPER_FRONT_FILE",
    "FAILED_SEAT",
    "FAILED_RS",
    "FAILED_VALUES",
    "DEFAULT_OBJECTIVES",
    "FAILURE_MODES",
    "PROBLEM_KEYWORDS",
    "MAX_PLAUSIBLE_STROKE",
    "check_problem_inputs",
]

#: How failed simulations reach the algorithm (see :class:`SeatSuspensionProblem`); the
#: first is the default.
FAILURE_MODES = ("penalty", "constraint")

#: Objective values given to a design whose simulation failed: finite, so that every
#: pymoo algorithm can rank it, and worse than any simulated design (a passive seat's
#: SEAT factor stays far below 10 in the paper's band; 1 m exceeds any stroke the bumpers
#: allow). With ``failures="constraint"`` such designs are also infeasible. Those of SEAT
#: and RS, read from their :class:`seatmoo.metrics.Objective`.
FAILED_SEAT = OBJECTIVES["seat"].failed
FAILED_RS = OBJECTIVES["rs"].failed  # [m]
# FAILED_VALUES, the failed design's value of every objective, is
# seatmoo.metrics.FAILED_VALUES (each Objective's ``failed``), imported above and kept
# here as a public name.
#: The objectives of the paper, the problem's default: SEAT [-] and RS [m]; an alias of
#: :data:`seatmoo.metrics.FRONT_OBJECTIVES`.
DEFAULT_OBJECTIVES = FRONT_OBJECTIVES

#: Largest ``max_stroke`` accepted [m]: the simulator stops any design whose relative
#: displacement leaves +-0.5 m (far beyond the bumpers), so a larger limit can never bind;
#: it is a length given in millimetres by mistake.
MAX_PLAUSIBLE_STROKE = 0.5

#: Keywords passed on to :class:`pymoo.core.problem.Problem`; pymoo silently ignores
#: unknown keywords, so the problem rejects everything else.
PROBLEM_KEYWORDS = (
    "callback",
    "exclude_from_serialization",
    "replace_nan_values_by",
    "requires_kwargs",
    "strict",
)


#: Package data file of :func:`paper_grid_front` (with its provenance in a ``.json`` of
#: the same stem: the grid's configuration, run id and package versions).
PAPER_FRONT_FILE = "data/paper_grid_front.csv"


@functools.lru_cache(maxsize=1)
def _paper_front_data() -> tuple[pd.DataFrame, dict]:
    root = resources.files("seatmoo")
    table = pd.read_csv(root.joinpath(PAPER_FRONT_FILE).open("r", encoding="utf-8"))
    meta_file = root.joinpath(PAPER_FRONT_FILE.replace(".csv", ".json"))
    meta = json.loads(meta_file.read_text(encoding="utf-8"))
    return table, meta


def paper_grid_front() -> pd.DataFrame:
    """The front of the paper preset's full-factorial grid, as shipped with the package.

    The non-dominated designs of :func:`seatmoo.grid.full_factorial` with 15 levels on the
    paper preset (:func:`seatmoo.presets.paper_parameters`,
    :func:`seatmoo.presets.paper_excitation`, :meth:`DesignSpace.paper`, Wk weighting).

    Returns
    -------
    pandas.DataFrame
        Ascending RS: the four design columns (SI units), ``seat`` [-] and ``rs`` [m];
        ``attrs["config"]`` holds the grid's configuration record and
        ``attrs["run_id"]`` its run id.
    """
    stored, meta = _paper_front_data()
    config = meta["config"]
    s = config["space"]
    space = DesignSpace(tuple(s["lower"]), tuple(s["upper"]), s["levels"])
    front = pd.DataFrame(
        {
            name: np.linspace(space.lower[j], space.upper[j], config["levels"])[
                stored[f"level_{name}"].to_numpy()
            ]
            for j, name in enumerate(space.names)
        }
    )
    front["seat"] = stored["seat"].to_numpy(dtype=np.float64)
    front["rs"] = stored["rs"].to_numpy(dtype=np.float64)
    front.attrs["config"] = json.loads(json.dumps(config))
    front.attrs["run_id"] = meta["run_id"]
    return front


def check_problem_inputs(excitation, params, space, weighting, warmup, n_jobs):
    """Refuse, when a problem is built, what its first evaluation would refuse.

    Parameters
    ----------
    excitation : Excitation
        The record (its sampling rate is checked against the weighting).
    params : SeatParameters or sequence of SeatParameters
        The constants of every scenario.
    space : DesignSpace
        The bounds; every design inside must fit every set of constants.
    weighting : str
        Frequency weighting of SEAT.
    warmup : float
        Time [s] left out of SEAT and RS.
    n_jobs : int or None
        Parallel workers.

    Returns
    -------
    (float, int or None)
        The warm-up [s] and ``n_jobs``, checked.

    Raises
    ------
    ValueError
        Naming the argument: a design space whose thickest wire is not thinner than a
        coil diameter ``D_s``, or whose most negative bumper offset leaves a negative
        clearance ``q_C + delta`` (``q_C - delta`` for the ``"text"`` reading); an
        unknown weighting or a record sampled too slowly for it; a warm-up outside the
        record; ``n_jobs`` of 0 or not a whole number.
    """
    from seatmoo._helpers import check_n_jobs
    from seatmoo.simulation._inputs import check_inputs

    n_jobs = check_n_jobs(n_jobs)
    for p in params if isinstance(params, (list, tuple)) else [params]:
        d_s_max = float(space.xu[0])
        if d_s_max >= p.D_s:
            raise ValueError(
                f"the design space's largest d_s ({d_s_max:g} m) is not smaller than the "
                f"coil diameter D_s = {p.D_s:g} m of params: narrow the space or give a "
                "larger D_s"
            )
        sign = p.bumper_sign
        worst = float(space.xl[1] if sign > 0 else space.xu[1])  # least clearance
        if p.q_C + sign * worst < 0:
            bound = "lower" if sign > 0 else "upper"
            raise ValueError(
                f"q_C = {p.q_C:g} m of params is smaller than the design space allows: its "
                f"delta {bound} bound {worst:g} m makes the bumper clearance q_C "
                f"{'+' if sign > 0 else '-'} delta negative; give q_C >= {abs(worst):g} m "
                "or narrow the space's delta bounds"
            )
    first = params[0] if isinstance(params, (list, tuple)) else params
    centre = 0.5 * (space.xl + space.xu)
    check_inputs(centre, excitation, first, weighting, warmup, space)  # weighting, warmup
    return float(warmup), n_jobs


class SeatProblemBase(Problem):
    """The part the seat problems share: options, penalties, constraints, configuration.

    :class:`SeatSuspensionProblem`, :class:`seatmoo.robust.problem.RobustSeatProblem` and
    :class:`seatmoo.control.problem.SemiActiveSeatProblem` derive from it, so that an
    option is checked once, with one message, and a failed design is penalised and
    constrained the same way in each. Not built directly.

    The options (``space``, ``weighting``, ``warmup``, ``n_jobs``, ``max_stroke``,
    ``failures``, ``objectives``, ``body``, ``levelling`` and the pymoo keywords of
    :data:`PROBLEM_KEYWORDS`) are those of :class:`SeatSuspensionProblem`; every one is
    refused at construction (:meth:`_set_options`), never at the first evaluation.
    """

    def _set_options(
        self,
        *,
        excitation,
        params,
        space,
        weighting,
        warmup,
        n_jobs,
        max_stroke,
        failures,
        objectives,
        body,
        levelling,
        kwargs,
    ):
        """Check and keep the shared options (``excitation``, ``params``: those checked).

        Raises
        ------
        TypeError
            On a keyword outside :data:`PROBLEM_KEYWORDS` or a space that is not a
            :class:`~seatmoo.design.DesignSpace`.
        ValueError
            As :func:`check_problem_inputs`; on a ``max_stroke`` outside
            ``(0, MAX_PLAUSIBLE_STROKE]`` (with the metre value of a length given in
            millimetres), an unknown failure mode, body or objective.
        """
        from seatmoo.body import resolve_body
        from seatmoo.levelling import Levelling
        from seatmoo.metrics import check_objectives

        unknown = sorted(set(kwargs) - set(PROBLEM_KEYWORDS))
        if unknown:
            raise TypeError(
                f"unexpected keyword arguments {unknown}; pymoo keywords accepted: "
                f"{list(PROBLEM_KEYWORDS)}"
            )
        space = DesignSpace.paper() if space is None else space
        if not isinstance(space, DesignSpace):
            raise TypeError(
                f"space must be a seatmoo.design.DesignSpace, got {type(space).__name__}"
            )
        if max_stroke is not None:
            max_stroke = float(max_stroke)
            if not (np.isfinite(max_stroke) and 0 < max_stroke <= MAX_PLAUSIBLE_STROKE):
                raise ValueError(
                    f"max_stroke must be a length in metres in (0, {MAX_PLAUSIBLE_STROKE:g}] m, "
                    f"got {max_stroke:g} m (for {max_stroke:g} mm give "
                    f"max_stroke={max_stroke / 1e3:g})"
                )
        if failures not in FAILURE_MODES:
            raise ValueError(f"failures must be one of {FAILURE_MODES}, got {failures!r}")
        resolve_body(body)  # refuses an unknown body before any evaluation
        self.space = space
        self.body = body
        self.failures = failures
        self.objectives = check_objectives(objectives, body=body)
        self.warmup, self.n_jobs = check_problem_inputs(
            excitation, params, space, weighting, warmup, n_jobs
        )
        self.weighting = weighting
        self.max_stroke = max_stroke
        self.levelling = Levelling.coerce(levelling)
        self.last_table = None

    def _init_problem(self, kwargs, n_extra_constr=0, xl=None, xu=None):
        """pymoo's part: the variables' bounds ``xl``, ``xu`` (by default the four of
        :attr:`space`), the objectives, the constraints."""
        n_constr = (self.failures == "constraint") + (self.max_stroke is not None)
        xl = self.space.xl if xl is None else np.asarray(xl, dtype=np.float64)
        xu = self.space.xu if xu is None else np.asarray(xu, dtype=np.float64)
        Problem.__init__(
            self,
            n_var=len(xl),
            n_obj=len(self.objectives),
            n_ieq_constr=n_constr + n_extra_constr,
            xl=xl,
            xu=xu,
            vtype=float,
            **kwargs,
        )

    def penalised(self, F, ok):
        """Objectives with the failed rows replaced by :data:`FAILED_VALUES`.

        Parameters
        ----------
        F : ndarray, shape (N, n_obj)
            The objectives, columns in :attr:`objectives` order.
        ok : ndarray of bool, shape (N,)
            Rows simulated successfully.

        Returns
        -------
        ndarray, shape (N, n_obj)
        """
        failed = np.array([FAILED_VALUES[name] for name in self.objectives])
        return np.where(np.asarray(ok)[:, None], F, failed)

    def constraints(self, ok, stroke, extra=()):
        """The constraints ``G`` (feasible when ``<= 0``), or None for none.

        In order: with ``failures="constraint"`` the failure constraint (0 for a row
        simulated successfully, 1 for a failed one); with ``max_stroke``,
        ``stroke - max_stroke``; then each of ``extra``. A failed row's stroke and extra
        values are :data:`FAILED_RS`.

        Parameters
        ----------
        ok : ndarray of bool, shape (N,)
            Rows simulated successfully.
        stroke : ndarray, shape (N,)
            The stroke held to ``max_stroke`` [m] (the worst case over the scenarios of a
            robust problem).
        extra : sequence of ndarray, shape (N,)
            The problem's further constraints, in metres.

        Returns
        -------
        ndarray, shape (N, n_ieq_constr), or None
        """
        ok = np.asarray(ok)
        G = [np.where(ok, 0.0, 1.0)] if self.failures == "constraint" else []
        if self.max_stroke is not None:
            G.append(np.where(ok, stroke, FAILED_RS) - self.max_stroke)
        G.extend(np.where(ok, g, FAILED_RS) for g in extra)
        return np.column_stack(G) if G else None

    def _options_config(self) -> dict:
        """The shared part of :meth:`config`: space, options, objectives, version, body."""
        from seatmoo.body import body_config

        config = {
            "space": self.space.to_dict(),
            "weighting": self.weighting,
            "max_stroke": self.max_stroke,
            "levelling": self.levelling.to_config(),
            "warmup": self.warmup,
            "failures": self.failures,
            "objectives": list(self.objectives),
            "seatmoo_version": package_version(),
        }
        if body_config(self.body) is not None:  # the rigid mass is the neutral default
            config["body"] = body_config(self.body)
        return config


class SeatSuspensionProblem(SeatProblemBase):
    """Minimise SEAT and RS of the passive child-seat suspension.

    Parameters
    ----------
    excitation : Excitation, optional
        Base acceleration; default :func:`seatmoo.presets.paper_excitation`.
    params : SeatParameters, optional
        Model constants; default :func:`seatmoo.presets.paper_parameters`.
    n_jobs : int, optional
        Parallel workers of :func:`simulate` (``-1``: all cores).
    weighting : str, default "Wk"
        Frequency weighting of the SEAT factor.
    space : DesignSpace, optional
        Bounds of the variables (``xl``, ``xu``); the paper's by default.
    max_stroke : float, optional
        Largest admissible stroke [m], at most :data:`MAX_PLAUSIBLE_STROKE`; adds the
        constraint ``RS - max_stroke <= 0``.
    levelling : Levelling or str, optional
        Gravity and levelling of :func:`simulate` (:mod:`seatmoo.levelling`):
        ``"ideal"`` (default, the paper's model), ``"fixed"`` or a
        :class:`seatmoo.levelling.Levelling`.
    warmup : float, default 0.0
        Initial time [s] left out of SEAT and RS.
    failures : {"penalty", "constraint"}, default "penalty"
        How a failed simulation reaches the algorithm: only through its penalty
        objectives (no constraint, so that every pymoo algorithm runs on the default
        problem), or also as a violated failure constraint (the default of
        :func:`seatmoo.nsga.run_nsga2` and of stored NSGA-II runs).
    objectives : sequence of str, default ("seat", "rs")
        Names from :data:`seatmoo.metrics.OBJECTIVES`, the columns of ``F`` in this
        order (an unknown name is refused with the known ones listed); the extra ones
        are streamed by the simulator (:func:`seatmoo.simulation.core.simulate`). Those of
        :data:`seatmoo.metrics.BODY_OBJECTIVES` (the child's body) need a body model.
    body : {"rigid", "child"} or BodyModel, default "rigid"
        The load on the suspension (see :func:`simulate`); with a body model SEAT weights
        the seat-pan acceleration.
    **kwargs
        Passed to :class:`pymoo.core.problem.Problem`; only :data:`PROBLEM_KEYWORDS`
        (the variables, objectives and bounds are fixed by the problem).

    Raises
    ------
    ValueError
        At construction, not at the first evaluation: constants that do not fit the
        design space, an unknown weighting, a warm-up outside the record, a bad
        ``n_jobs`` (:func:`check_problem_inputs`), an unknown objective, failure mode or
        body, a ``max_stroke`` outside ``(0, MAX_PLAUSIBLE_STROKE]``.
    TypeError
        On an unknown keyword or an excitation or constants of the wrong type.

    Notes
    -----
    Objectives ``F = (SEAT [-], RS [m])`` by default, else those named by
    ``objectives``. A design whose simulation failed gets the objectives
    :data:`FAILED_VALUES` (:data:`FAILED_SEAT`, :data:`FAILED_RS`, ...; never NaN), worse
    than those of any simulated design, so it is dominated by every one of them. The
    reference front is known for the default objectives only.

    Constraints ``G`` (feasible when ``<= 0``), in this order: with
    ``failures="constraint"`` the failure constraint, 0 for a design simulated
    successfully and 1 for a failed one; with ``max_stroke``, ``RS - max_stroke``. The
    default problem (``failures="penalty"``, no ``max_stroke``) is unconstrained and runs
    with every multi-objective algorithm of pymoo 0.6 unchanged: NSGA2, NSGA3, UNSGA3,
    SMSEMOA, AGEMOEA, AGEMOEA2, RVEA, SPEA2, CTAEA, MOEAD and DNSGA2. With ``max_stroke``
    the problem is constrained: NSGA2, NSGA3, UNSGA3, SMSEMOA, AGEMOEA, AGEMOEA2, SPEA2
    and CTAEA handle the constraint themselves; RVEA runs but its survival ignores
    constraints, so its result may hold designs over the limit; MOEAD and DNSGA2 refuse
    any constraint. For these three, leave ``max_stroke`` out and apply the limit to the
    result (keep the designs with ``rs <= max_stroke``); pymoo 0.6's
    ``ConstraintsAsPenalty`` wrapper does not help here, it fails on two objectives.

    The table of the last evaluated population is kept as :attr:`last_table`.

    :meth:`pareto_front` (pymoo's) returns the reference front where one is known: on the
    paper preset, the shipped front of the 15^4 grid (:meth:`reference_front`).
    """

    def __init__(
        self,
        excitation: Excitation | None = None,
        params: SeatParameters | None = None,
        *,
        n_jobs: int | None = None,
        weighting: str = "Wk",
        space: DesignSpace | None = None,
        max_stroke: float | None = None,
        levelling=None,
        warmup: float = 0.0,
        failures: str = "penalty",
        objectives=DEFAULT_OBJECTIVES,
        body="rigid",
        **kwargs,
    ):
        from seatmoo.presets import paper_excitation, paper_parameters

        self.excitation = paper_excitation() if excitation is None else excitation
        self.params = paper_parameters() if params is None else params
        if not isinstance(self.excitation, Excitation):
            raise TypeError(
                f"excitation must be a seatmoo Excitation, got {type(self.excitation).__name__}"
            )
        if not isinstance(self.params, SeatParameters):
            raise TypeError(f"params must be a SeatParameters, got {type(self.params).__name__}")
        self._set_options(
            excitation=self.excitation,
            params=self.params,
            space=space,
            weighting=weighting,
            warmup=warmup,
            n_jobs=n_jobs,
            max_stroke=max_stroke,
            failures=failures,
            objectives=objectives,
            body=body,
            levelling=levelling,
            kwargs=kwargs,
        )
        self._init_problem(kwargs)

    def _evaluate(self, X, out, *args, **kwargs):
        table = simulate(
            X,
            self.excitation,
            self.params,
            levelling=self.levelling,
            weighting=self.weighting,
            n_jobs=self.n_jobs,
            warmup=self.warmup,
            space=self.space,
            objectives=self.objectives,
            body=self.body,
        )
        self.last_table = table
        F = table[list(self.objectives)].to_numpy(dtype=np.float64)
        rs = table["rs"].to_numpy(dtype=np.float64)
        ok = (table["status"] == "ok").to_numpy() & np.isfinite(F).all(axis=1) & np.isfinite(rs)
        out["F"] = self.penalised(F, ok)
        G = self.constraints(ok, rs)
        if G is not None:
            out["G"] = G

    def reference_front(self) -> pd.DataFrame | None:
        """The known front of this problem: the paper grid's on the paper preset, else None.

        On the paper preset (its constants, record, design space and Wk weighting, no
        warm-up) this is :func:`paper_grid_front`; with ``max_stroke`` only its designs
        of admissible stroke (still the grid's front under that constraint).

        Returns
        -------
        pandas.DataFrame or None
            As :func:`paper_grid_front`, or None when the problem is not the paper
            preset.
        """
        front = paper_grid_front()
        config = front.attrs["config"]
        s = config["space"]
        from seatmoo.body import resolve_body

        if not (
            self.objectives == DEFAULT_OBJECTIVES
            and resolve_body(self.body) is None
            and self.weighting == config["weighting"]
            and self.warmup == 0.0
            and self.space == DesignSpace(tuple(s["lower"]), tuple(s["upper"]), s["levels"])
            and self.params == SeatParameters.from_dict(config["params"])
            and self.excitation == Excitation.from_spec(config["excitation"])
        ):
            return None
        if self.max_stroke is not None:
            front = front[front["rs"] <= self.max_stroke].reset_index(drop=True)
        return front

    def _calc_pareto_front(self, *args, **kwargs):
        front = self.reference_front()
        return None if front is None else front[["seat", "rs"]].to_numpy(dtype=np.float64)

    def _calc_pareto_set(self, *args, **kwargs):
        front = self.reference_front()
        return None if front is None else front[list(self.space.names)].to_numpy(np.float64)

    def config(self) -> dict:
        """JSON-serialisable record of the problem: constants, excitation, space, options."""
        return {
            "params": self.params.to_dict(),
            "excitation": self.excitation.to_spec(),
            **self._options_config(),
        }
