"""Controlled dampers for the child seat: semi-active and active, in place of the orifice.

- :mod:`seatmoo.control.controllers`: the controllers (:class:`Skyhook`,
  :class:`Groundhook`, :class:`Hybrid`, :class:`SkyhookADD`, :class:`MRDamper`,
  :class:`ActiveLQR`, :class:`OrificeValve`), frozen dataclasses checked on
  construction; pass one to :func:`seatmoo.simulation.simulate` as ``control=``;
- :mod:`seatmoo.control.laws`: their laws, compiled once and used by the integrator, the
  reference solver and the force loops;
- :mod:`seatmoo.control.problem`: :class:`SemiActiveSeatProblem`, the passive variables
  the controlled seat keeps plus the controller's, and :func:`semi_active_grid`, its
  full factorial.
"""

import importlib

from seatmoo.control.controllers import (
    DEFAULT_F_HP,
    DEFAULT_MR_SCALE,
    DEFAULT_TAU,
    MODES,
    ActiveLQR,
    Controller,
    Groundhook,
    Hybrid,
    MRDamper,
    OrificeValve,
    Skyhook,
    SkyhookADD,
    mr_force_loop,
)

# the problem needs the simulation: imported on first use of its names
_LAZY = {
    "SemiActiveSeatProblem": "seatmoo.control.problem",
    "CONTROL_BOUNDS": "seatmoo.control.problem",
    "semi_active_grid": "seatmoo.control.problem",
    "passive_start": "seatmoo.control.problem",
}


def __getattr__(name):
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'seatmoo.control' has no attribute {name!r}")


__all__ = [
    "Controller",
    "Skyhook",
    "Groundhook",
    "Hybrid",
    "SkyhookADD",
    "MRDamper",
    "ActiveLQR",
    "OrificeValve",
    "DEFAULT_TAU",
    "DEFAULT_F_HP",
    "DEFAULT_MR_SCALE",
    "MODES",
    "mr_force_loop",
    *_LAZY,
]
