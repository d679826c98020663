"""Semi-active and active child seats against the optimised passive seat (issue #24).

    python studies/semi_active.py [--pop 24] [--gen 12] [--n-jobs 1] [--robust]

On the paper preset (its 60 s record, its 20 kg seat, the Wk weighting):

* the passive front is the paper grid's (15^4 designs, shipped with the package:
  :func:`seatmoo.problem.paper_grid_front`);
* the fronts of the continuous skyhook, the hybrid, the MR damper (skyhook voltage), the
  active LQR seat and the orifice valve, each by NSGA-II on :class:`seatmoo.control.problem
  .SemiActiveSeatProblem` (the passive ``d_s, delta, F_c`` and the controller's own
  variables), SEAT and RS minimised; the valve's search starts from the passive front
  itself (a valve with one orifice is the passive damper);
* their hypervolumes on one reference point, SEAT at the paper's strokes 36.8 mm and
  40 mm (the best design of each front within the stroke) with the damper's power;
* the skyhook's sensitivity to its actuator lag (the selected 40 mm design with lags
  of 0 to 100 ms);
* the transmissibility of the selected 40 mm designs on cosine records, 0.5-10 Hz;
* a low-friction seat (``F_c = 2 N``, below the paper's 12 N bound) at the springs of
  the passive front: the passive orifice against the skyhook and the valve on grids, to
  show what the friction leaves to the damper;
* with ``--robust``: the passive and the skyhook fronts over the ECE R44 group I children
  (3 masses, one record), mean SEAT and worst RS, on 20 s of the paper's spectrum.

Writes output/semi_active/: ``summary.csv`` (the table), ``lag.csv``, ``fronts.png``,
``transmissibility.png`` and ``fronts_<system>.csv``; prints the tables and the run time.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from pymoo.algorithms.moo.nsga2 import NSGA2  # noqa: E402
from pymoo.core.callback import Callback  # noqa: E402
from pymoo.indicators.hv import HV  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402

import seatmoo  # noqa: E402
from seatmoo.control import ActiveLQR, Hybrid, MRDamper, OrificeValve, Skyhook  # noqa: E402
from seatmoo.control.problem import SemiActiveSeatProblem, passive_start  # noqa: E402
from seatmoo.design import VARIABLES, DesignSpace  # noqa: E402
from seatmoo.excitation import Excitation  # noqa: E402
from seatmoo.presets import paper_excitation, paper_parameters  # noqa: E402
from seatmoo.problem import paper_grid_front  # noqa: E402
from seatmoo.results import non_dominated  # noqa: E402
from seatmoo.simulation import simulate_batch  # noqa: E402

OUT = Path("output/semi_active")
#: The paper's strokes [m]: its selected design's 36.8 mm and the 40 mm budget.
STROKES = (0.0368, 0.040)
#: Hypervolume reference point (SEAT [-], RS [m]): beyond every front's worst point.
HV_REF = (1.2, 0.08)
SYSTEMS = {
    "skyhook": Skyhook(),
    "hybrid": Hybrid(),
    "MR": MRDamper(),
    "active": ActiveLQR(),
    "valve": OrificeValve(),
}
#: Bounds of the controllers' variables where the study narrows the defaults
#: (:data:`seatmoo.control.problem.CONTROL_BOUNDS`): the LQR weights where the seat is
#: neither held rigid (large q_r) nor left to the stroke limit (q_r, q_v near 0).
BOUNDS = {"active": {"q_r": (0.0, 2e4), "q_v": (0.0, 2e3)}}
LAGS = (0.0, 0.002, 1 / 190, 0.01, 0.02, 0.05, 0.1)  # [s]
FREQS = np.round(np.geomspace(0.5, 10.0, 12), 1)


def best_within(front, stroke):
    """The front's design of least SEAT with RS <= stroke (None if there is none)."""
    ok = front[front["rs"] <= stroke * (1 + 1e-12)]
    return None if ok.empty else ok.loc[ok["seat"].idxmin()]


def hypervolume(front):
    F = front[["seat", "rs"]].to_numpy(dtype=float)
    F = F[np.isfinite(F).all(axis=1) & (F < np.array(HV_REF)).all(axis=1)]
    return float(HV(ref_point=np.array(HV_REF))(F)) if len(F) else 0.0


class _Keep(Callback):
    """Every population and offspring of a run, as (X, F, feasible)."""

    def __init__(self):
        super().__init__()
        self.parts = []

    def notify(self, algorithm):
        for pop in (algorithm.pop, algorithm.off):
            if pop is not None and len(pop):
                self.parts.append(pop.get("X", "F", "feas"))


def initial_population(problem, passive, n, rng):
    """Half the passive front's designs of 25-50 mm (their d_s, delta, F_c), half random.

    The passive part starts the search where the passive optimum is (NSGA-II from a
    random population of six or seven variables would spend its budget finding the
    spring again); the controller's variables of those designs are log-uniform over three
    decades of their range above the lower bound (a light damper is as likely as a stiff
    one: on the paper preset the friction does most of the damping), those of the others
    uniform.
    """
    lo, span = problem.xl, problem.xu - problem.xl
    X = lo + rng.random((n, problem.n_var)) * span
    near = passive[(passive.rs > 0.025) & (passive.rs < 0.05)]
    pick = near.iloc[np.linspace(0, len(near) - 1, n // 2).round().astype(int)]
    X[: n // 2, :3] = pick[["d_s", "delta", "F_c"]].to_numpy()
    frac = 10.0 ** (-3.0 * rng.random((n // 2, problem.n_var - 3)))
    X[: n // 2, 3:] = lo[3:] + frac * span[3:]
    return X


def initial_population_valve(problem, passive, n, rng):
    """Every distinct point of the passive front as a valve with one orifice
    (:func:`seatmoo.control.problem.passive_start`), then ``n`` designs of
    :func:`initial_population`: the search's front holds the passive front."""
    seeds = passive.drop_duplicates(["seat", "rs"])
    return np.vstack([passive_start(problem, seeds), initial_population(problem, passive, n, rng)])


def initial_population_passive(passive, n, problem):
    """The passive problem's start: the front's designs of 25-50 mm, then random ones."""
    rng = np.random.default_rng(0)
    X = problem.xl + rng.random((n, 4)) * (problem.xu - problem.xl)
    near = passive[(passive.rs > 0.025) & (passive.rs < 0.05)]
    pick = near.iloc[np.linspace(0, len(near) - 1, n // 2).round().astype(int)]
    X[: n // 2] = pick[list(VARIABLES)].to_numpy()
    return X


def passive_nsga2(problem, passive, args):
    """NSGA-II on a passive problem (nominal or robust) from the passive front's start."""
    X0 = initial_population_passive(passive, args.pop, problem)
    keep = _Keep()
    minimize(problem, NSGA2(pop_size=args.pop, sampling=X0), ("n_gen", args.gen),
             seed=args.seed, callback=keep)  # fmt: skip
    X = np.vstack([p[0] for p in keep.parts])
    F = np.vstack([p[1] for p in keep.parts])
    ok = np.concatenate([p[2] for p in keep.parts]).ravel().astype(bool)
    ev = pd.DataFrame(X[ok], columns=list(VARIABLES))
    ev[["seat", "rs"]] = F[ok]
    return non_dominated(ev.drop_duplicates(), ["seat", "rs"]).reset_index(drop=True)


def run_front(name, control, args, passive, **problem_kw):
    """NSGA-II on the controlled seat; the front of every design it evaluated."""
    problem = SemiActiveSeatProblem(
        control, objectives=("seat", "rs"), n_jobs=args.n_jobs, failures="constraint",
        **problem_kw,
    )  # fmt: skip
    t = time.perf_counter()
    start = initial_population_valve if name.startswith("valve") else initial_population
    X0 = start(problem, passive, args.pop, np.random.default_rng(args.seed))
    keep = _Keep()
    minimize(problem, NSGA2(pop_size=args.pop, sampling=X0), ("n_gen", args.gen),
             seed=args.seed, callback=keep)  # fmt: skip
    X = np.vstack([p[0] for p in keep.parts])
    F = np.vstack([p[1] for p in keep.parts])
    ok = np.concatenate([p[2] for p in keep.parts]).ravel().astype(bool)
    table = pd.DataFrame(X[ok], columns=list(problem.variables))
    table[["seat", "rs"]] = F[ok]
    table = table.drop_duplicates()
    front = non_dominated(table, ["seat", "rs"])
    n = len(X0) + args.pop * (args.gen - 1)
    print(f"  {name}: {n} designs in {time.perf_counter() - t:.0f} s", flush=True)
    return problem, front.reset_index(drop=True)


def controlled_row(problem, row):
    """Simulate one front row through its problem: the table row with the power."""
    X = row[list(problem.variables)].to_numpy(dtype=float)[None]
    return problem.simulate(X).iloc[0], problem.designs(X)[1][0]


def cosine_record(f, fs=200.0, duration=24.0, rms=0.25):
    """A cosine base acceleration of r.m.s. ``rms`` [m/s^2].

    0.25 m/s^2: a quarter of the paper record's r.m.s., whose 0.5-10 Hz band holds about
    that much in any octave; at 0.5 Hz a base motion of 36 mm amplitude.
    """
    t = np.arange(int(round(duration * fs)) + 1) / fs
    a = rms * math.sqrt(2) * np.cos(2 * math.pi * f * t)
    return Excitation.from_array(a, fs, name=f"cosine {f:g} Hz")


def transmissibility(design, control, params):
    """SEAT on cosine records (the steady-state |T| of the weighted acceleration).

    All frequencies in one batch; whole periods (multiples of 0.1 Hz) over the last
    12 s after 12 s of warm-up.
    """
    records = [cosine_record(f) for f in FREQS]
    n = len(records)
    X = np.repeat(np.atleast_2d(design), n, axis=0)
    rows = simulate_batch(
        X, records, params, record_index=np.arange(n), warmup=12.0,
        control=None if control is None else [control] * n,
    )  # fmt: skip
    return np.where(rows.status == "ok", rows.seat, np.nan)


def low_friction(passive, params, record, n_jobs, F_c=2.0):
    """Passive orifice vs skyhook and valve at 2 N of friction, on the passive front's springs.

    Five springs (``d_s, delta`` of the passive front's designs of 30-45 mm); for each,
    16 orifices (1-5 mm), 5 x 3 x 3 skyhook settings (c_sky 0-800, c_min 0-20, c_max
    100-1500 N s/m) and the valve on every pair of those orifices (``d_o`` open,
    ``d_hard`` closed: the pairs of one orifice are the passive seat). The table holds
    every design with ``system``, SEAT, RS and the controlled damper's power (NaN for the
    passive seat).
    """
    space = DesignSpace((0.5e-3, -15e-3, 0.5e-3, 1.0), (3e-3, 5e-3, 5e-3, 50.0))
    near = passive[(passive.rs > 0.030) & (passive.rs < 0.045)]
    springs = near.iloc[np.linspace(0, len(near) - 1, 5).round().astype(int)]
    rows = []
    for _, s in springs.iterrows():
        d_o = np.linspace(1e-3, 5e-3, 16)
        X = np.column_stack([np.full(16, s.d_s), np.full(16, s.delta), d_o, np.full(16, F_c)])
        t = seatmoo.simulate(X, record, params, space=space, n_jobs=n_jobs)
        t["system"], t["power"] = "passive", np.nan
        rows.append(t)
        ctrls = [
            Skyhook(c_sky=a, c_min=b, c_max=c)
            for a in (0.0, 50.0, 150.0, 400.0, 800.0)
            for b in (0.0, 5.0, 20.0)
            for c in (100.0, 400.0, 1500.0)
        ]
        Xc = np.repeat(X[:1], len(ctrls), axis=0)
        t = seatmoo.simulate(Xc, record, params, space=space, n_jobs=n_jobs, control=ctrls)
        t["system"] = "skyhook"
        rows.append(t)
        # the valve on the same orifices, open and closed: its diagonal is the passive seat
        valves = [OrificeValve(d_soft=a, d_hard=b) for a in d_o for b in d_o]
        Xv = np.repeat(X[:1], len(valves), axis=0)
        t = seatmoo.simulate(Xv, record, params, space=space, n_jobs=n_jobs, control=valves)
        t["system"] = "valve"
        t["d_o"] = [v.d_soft for v in valves]
        t["d_hard"] = [v.d_hard for v in valves]
        rows.append(t)
    table = pd.concat(rows, ignore_index=True)
    return table[table.status == "ok"][["system", *VARIABLES, "d_hard", "seat", "rs", "power"]]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pop", type=int, default=24, help="NSGA-II population")
    ap.add_argument("--gen", type=int, default=12, help="NSGA-II generations")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--n-jobs", type=int, default=1)
    ap.add_argument("--robust", action="store_true", help="also the R44-I scenario set")
    ap.add_argument("--systems", nargs="*", default=list(SYSTEMS), choices=list(SYSTEMS))
    ap.add_argument("--out", type=Path, default=OUT, help="output folder")
    args = ap.parse_args(argv)
    out = args.out
    t0 = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    params, record = paper_parameters(), paper_excitation()
    fronts = {"passive": paper_grid_front()}
    problems = {}
    print(f"NSGA-II pop {args.pop} x {args.gen} generations, seed {args.seed}")
    # the passive seat by the same search (same budget, same start): the fair reference
    # for the NSGA-II fronts, the grid's front being of 15^4 designs
    from seatmoo.problem import SeatSuspensionProblem

    fronts["passive NSGA-II"] = passive_nsga2(
        SeatSuspensionProblem(record, params, n_jobs=args.n_jobs, failures="constraint"),
        fronts["passive"], args,
    )  # fmt: skip
    for name in args.systems:
        problems[name], fronts[name] = run_front(
            name, SYSTEMS[name], args, fronts["passive"], bounds=BOUNDS.get(name)
        )
    for name, front in fronts.items():
        front.to_csv(out / f"fronts_{name.replace(' ', '_')}.csv", index=False)

    # --- the table: hypervolume, SEAT at the paper's strokes, power
    rows, selected = [], {}
    for name, front in fronts.items():
        row = {"system": name, "n_front": len(front), "hypervolume": hypervolume(front)}
        for stroke in STROKES:
            mm = f"{stroke * 1e3:.1f}"
            best = best_within(front, stroke)
            row[f"seat@{mm}"] = np.nan if best is None else best["seat"]
            row[f"rs@{mm} [mm]"] = np.nan if best is None else best["rs"] * 1e3
            if best is not None and name in problems:
                sim, control = controlled_row(problems[name], best)
                row[f"power@{mm} [W]"] = sim["power"]
                row[f"supplied@{mm} [W]"] = sim["power_supplied"]
                selected.setdefault(stroke, {})[name] = (best, control)
            elif best is not None:
                selected.setdefault(stroke, {})[name] = (best, None)
        rows.append(row)
    summary = pd.DataFrame(rows)
    p = summary.set_index("system")
    for stroke in STROKES:
        mm = f"{stroke * 1e3:.1f}"
        ratio = summary[f"seat@{mm}"] / p.loc["passive", f"seat@{mm}"]
        summary[f"gain@{mm} [%]"] = (1 - ratio) * 100
    summary.to_csv(out / "summary.csv", index=False)
    with pd.option_context("display.width", 200, "display.max_columns", 30):
        print(summary.round(4).to_string(index=False))

    # --- the skyhook's actuator lag, at its 40 mm design
    lag_rows = []
    if "skyhook" in selected.get(STROKES[1], {}):
        best, control = selected[STROKES[1]]["skyhook"]
        X = problems["skyhook"].designs(best[list(problems["skyhook"].variables)].to_numpy(
            dtype=float)[None])[0]  # fmt: skip
        for tau in LAGS:
            r = seatmoo.simulate(X, record, params, control=control.replace(tau=tau)).iloc[0]
            lag_rows.append({"tau [ms]": tau * 1e3, "seat": r.seat, "rs [mm]": r.rs * 1e3,
                             "power [W]": r.power})  # fmt: skip
        lag = pd.DataFrame(lag_rows)
        lag.to_csv(out / "lag.csv", index=False)
        print("skyhook's 40 mm design against its actuator lag:")
        print(lag.round(4).to_string(index=False))

    # --- a low-friction seat: the passive orifice against the skyhook, on grids
    low = low_friction(fronts["passive"], params, record, args.n_jobs)
    low.to_csv(out / "low_friction.csv", index=False)
    print("low friction (F_c = 2 N), best SEAT within the stroke:")
    for name, g in low.groupby("system"):
        cells = []
        for stroke in STROKES:
            best = best_within(g, stroke)
            cells.append(f"SEAT@{stroke * 1e3:.1f} mm " + ("-" if best is None else
                         f"{best['seat']:.4f} ({best['power']:.4f} W)"))  # fmt: skip
        print(
            f"  {name}: HV {hypervolume(non_dominated(g, ['seat', 'rs'])):.4f}, "
            + ", ".join(cells)
        )

    # --- the robust set
    if args.robust:
        from seatmoo.excitation import band_limited_noise
        from seatmoo.presets import PAPER_RMS
        from seatmoo.robust import RobustSeatProblem
        from seatmoo.robust.scenarios import ScenarioSet

        # 20 s of the paper's spectrum (a seed axis needs a record it can regenerate)
        short = band_limited_noise(20.0, record.fs, (0.5, 10.0), rms=PAPER_RMS, seed=1)
        sset = ScenarioSet.for_group("R44-I", 3, seeds=[1], excitation=short)

        rp = RobustSeatProblem(sset, n_jobs=args.n_jobs, failures="constraint")
        robust = {"passive": passive_nsga2(rp, fronts["passive"], args)}
        _, robust["skyhook"] = run_front(
            "skyhook (R44-I)", Skyhook(), args, fronts["passive"], scenarios=sset
        )
        print("R44-I (mean SEAT, worst RS over 3 children, 20 s):")
        for name, front in robust.items():
            front.to_csv(out / f"robust_{name}.csv", index=False)
            cells = [f"HV {hypervolume(front):.4f}"]
            for stroke in STROKES:
                best = best_within(front, stroke)
                cells.append(f"SEAT@{stroke * 1e3:.1f} mm " + ("-" if best is None
                             else f"{best['seat']:.4f}"))  # fmt: skip
            print(f"  {name}: " + ", ".join(cells))

    # --- figures
    fig, ax = plt.subplots(figsize=(7, 5), layout="constrained")
    for name, front in fronts.items():
        f = front.sort_values("rs")
        style = {"passive": "-k", "passive NSGA-II": "--k"}.get(name, "-o")
        # the passive grid's front on top: the valve's front lies on it where it holds it
        top = {"zorder": 5, "lw": 1.5} if name == "passive" else {"lw": 1}
        ax.plot(f.rs * 1e3, f.seat, style, ms=3, label=name, **top)
    for stroke in STROKES:
        ax.axvline(stroke * 1e3, color="0.6", ls=":", lw=1)
    ax.set(xlabel="RS [mm]", ylabel="SEAT [-]", title="Fronts on the paper preset",
           xlim=(15, 60), ylim=(0.4, 0.9))  # fmt: skip
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.savefig(out / "fronts.png", dpi=130)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 5), layout="constrained")
    for name, (best, control) in selected.get(STROKES[1], {}).items():
        if name not in problems:
            x = best[list(VARIABLES)].to_numpy(dtype=float)
        else:
            pr = problems[name]
            x = pr.designs(best[list(pr.variables)].to_numpy(dtype=float)[None])[0][0]
        T = transmissibility(x, control, params)
        ax.plot(FREQS, T, {"passive": "-k", "passive NSGA-II": "--k"}.get(name, "-o"), ms=3,
                label=name)  # fmt: skip
    ax.set(xscale="log", xlabel="frequency [Hz]", ylabel="|T| (SEAT on a cosine)",
           title="Selected designs (RS <= 40 mm)")  # fmt: skip
    ax.axhline(1.0, color="0.6", lw=0.8)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.savefig(out / "transmissibility.png", dpi=130)
    plt.close(fig)
    print(f"run time {time.perf_counter() - t0:.0f} s; written to {out}/")


if __name__ == "__main__":
    main()
