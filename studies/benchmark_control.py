"""Cost of a controlled seat per design-second, against the passive seat, in one process.

    python studies/benchmark_control.py [--designs 512] [--repeat 5] [--seed 0]

Random designs of the paper's space on the paper record (60 s at 200 Hz), one thread;
each integrator compiled before timing (a first call); the seats timed in interleaved
rounds. Prints, per controller, its best time, the design-seconds per second, the
ratio of its best time to the passive seat's (the issue's target: at most 1.5 for a
controlled seat; a slow spell of a shared machine only lengthens a round, so the best
times are the least disturbed), and the median and range of the rounds' own ratios
(each controller against the passive seat of its round).

The sample is large on purpose: the passive seat's cost depends on the design (its
orifice and friction set how it moves, a controlled seat ignores the orifice), so that
the ratio of a small sample depends on which designs it drew: three samples of 64
designs, timed interleaved in one process, gave the continuous skyhook 1.12, 1.32 and
1.58 (the passive seat 0.055-0.078 s, the skyhook 0.084-0.088 s).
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
    ap.add_argument("--designs", type=int, default=512)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--seed", type=int, default=0, help="of the random designs")
    args = ap.parse_args(argv)
    if args.designs < 1 or args.repeat < 1:
        ap.error("--designs and --repeat take a positive count")
    e = paper_excitation()
    sp = DesignSpace.paper()
    X = sp.xl + np.random.default_rng(args.seed).random((args.designs, 4)) * (sp.xu - sp.xl)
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
    passive = np.array(times["passive"])
    print(f"{args.designs} designs x {e.duration:g} s, one thread, {args.repeat} rounds")
    print(f"{'seat':24s} {'best [s]':>9s} {'design-s/s':>11s} {'ratio':>6s}  rounds' ratios")
    for name, ts in times.items():
        t = min(ts)
        ratios = np.array(ts) / passive  # each round against its own passive run
        print(
            f"{name:24s} {t:9.3f} {design_seconds / t:11.0f} {t / passive.min():6.2f}"
            f"  {np.median(ratios):.2f} ({ratios.min():.2f}-{ratios.max():.2f})"
        )


if __name__ == "__main__":
    main()
