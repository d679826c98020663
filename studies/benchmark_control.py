"""Cost of a controlled seat per design-second, against the passive seat, in one process.

    python studies/benchmark_control.py [--designs 64] [--repeat 5]

Random designs of the paper's space on the paper record (60 s at 200 Hz), one thread;
each integrator compiled before timing (a first call); the seats timed in interleaved
rounds, the best of ``--repeat`` rounds.
Prints, per controller, the wall time, the design-seconds per second and the ratio to
the passive seat's time (the issue's target: at most 1.5 for a controlled seat).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import seatmoo
from seatmoo.control import (
    ActiveLQR,
    Groundhook,
    Hybrid,
    MRDamper,
    OrificeValve,
    Skyhook,
    SkyhookADD,
)
from seatmoo.design import DesignSpace
from seatmoo.presets import paper_excitation

CONTROLLERS = {
    "skyhook (continuous)": Skyhook(),
    "skyhook (on-off)": Skyhook(mode="on-off"),
    "groundhook": Groundhook(),
    "hybrid": Hybrid(),
    "SH-ADD": SkyhookADD(),
    "MR (skyhook voltage)": MRDamper(),
    "active LQR": ActiveLQR(),
    "orifice valve": OrificeValve(),
}


def _time(fn):
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=64)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    e = paper_excitation()
    sp = DesignSpace.paper()
    X = sp.xl + np.random.default_rng(0).random((args.designs, 4)) * (sp.xu - sp.xl)
    design_seconds = args.designs * e.duration
    runs = {"passive": lambda: seatmoo.simulate(X, e, n_jobs=1)}
    for name, control in CONTROLLERS.items():
        runs[name] = lambda c=control: seatmoo.simulate(X, e, n_jobs=1, control=c)
    for run in runs.values():  # compiled (or loaded from the cache) before timing
        run()
    # interleaved: each round times the passive seat and then every controller, so that
    # a slow spell of a shared machine falls on all of them; the best of the rounds
    times = {name: [] for name in runs}
    for _ in range(args.repeat):
        for name, run in runs.items():
            times[name].append(_time(run))
    t_p = min(times["passive"])
    print(f"{args.designs} designs x {e.duration:g} s, one thread, best of {args.repeat} rounds")
    print(f"{'seat':24s} {'time [s]':>9s} {'design-s/s':>11s} {'ratio':>6s}")
    for name, ts in times.items():
        t = min(ts)
        print(f"{name:24s} {t:9.3f} {design_seconds / t:11.0f} {t / t_p:6.2f}")


if __name__ == "__main__":
    main()
