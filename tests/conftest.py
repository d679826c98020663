"""Test configuration and helpers shared by the whole suite.

The helpers are plain functions, imported by the test modules with
``from conftest import sine, snapshot, run_cli, bumper_slope`` (the tests folder is on
``sys.path`` under pytest's default import mode).
"""

from pathlib import Path

import numpy as np
from hypothesis import settings

# Property tests draw the same examples on every run (derandomize), so that CI is
# reproducible: a failure found once is found again, and no run fails by chance.
settings.register_profile("seatmoo", derandomize=True, deadline=None, print_blob=True)
settings.load_profile("seatmoo")

# The longest tests first (measured: the site build takes 4-5 min, the 15^4 grid about one),
# so that with pytest-xdist (CI: -n 2) a worker starts them at once while the other works
# through the rest, instead of one worker finishing them alone at the end. Stable: the
# order of the other tests is kept.
LONGEST_FIRST = ("test_site_builds_with_warnings_as_errors", "test_full_grid_reproduces_headline")


def pytest_collection_modifyitems(config, items):
    items.sort(key=lambda item: getattr(item, "originalname", item.name) not in LONGEST_FIRST)


def sine(amplitude, frequency, fs, duration):
    """Sampled sine ``amplitude * sin(2 pi frequency t)``, ``t = k / fs`` over ``duration``."""
    t = np.arange(int(round(duration * fs))) / fs
    return amplitude * np.sin(2.0 * np.pi * frequency * t)


def snapshot(folder):
    """Every file below ``folder`` (path relative to it) with its bytes: proof of no change."""
    folder = Path(folder)
    return {
        p.relative_to(folder): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def run_cli(capsys, *argv):
    """``(exit code, stdout, stderr)`` of ``seatmoo *argv`` run in this process."""
    from seatmoo.cli import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def bumper_slope(x, design, params):
    """|dF_b/dr| at |r| = x [N/m] by a central difference (the law is convex past q_C)."""
    from seatmoo import forces

    eps = 1e-7
    f = forces.bumper(np.array([x - eps, x + eps]), design[1], params)
    return abs(f[1] - f[0]) / (2 * eps)
