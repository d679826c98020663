"""Child masses of the seat groups, from the WHO weight-for-age references.

:func:`child_masses` returns the masses [kg] and weights that stand for the children of a
child-seat group: quantiles of the weight distribution of the group's ages, from the WHO
LMS tables shipped with the package (``seatmoo/data/who_weight_for_age_lms.csv``).

How a group's distribution is built
    Ages are spread uniformly over the group's age range in completed months (each month
    of the range weighs the same), boys and girls equally. The weight at one month and
    sex follows the WHO LMS (Box-Cox) distribution: the z-score of a weight ``w`` is
    ``z = ((w/M)^L - 1) / (L S)`` and the quantile of ``z`` is ``w = M (1 + L S z)^(1/L)``.
    The group's distribution is the mixture of these monthly distributions, restricted to
    the group's mass limits (the conditional distribution inside them: a child outside the
    limits does not belong in the seat). Its quantiles are found by root finding on the
    mixture's CDF.

Groups (:data:`GROUPS`)
    ECE R44 defines its groups by mass only; the ages are the usual indications of the
    groups (R44-0+: 0-15 months, below 13 kg; R44-I: 9 months to 4 years, 9-18 kg;
    R44-II: 4 to 7 years, 15-25 kg). UN R129 (i-Size) defines stature bands; their ages
    are the months at which the WHO median length/height (boys and girls averaged) lies
    in the band (WHO Child Growth Standards 2006, length/height-for-age): 40-87 cm at
    0-24 months, 76-105 cm at 13-51 months; no mass limits. The R129 100-150 cm band is
    left out: it reaches 12 years, and WHO publishes weight-for-age up to 10 years only.

References
----------
WHO Multicentre Growth Reference Study Group, WHO Child Growth Standards:
length/height-for-age, weight-for-age, weight-for-length, weight-for-height and body mass
index-for-age, World Health Organization, Geneva, 2006 (weight-for-age tables, birth to 5
years, LMS columns). de Onis, M. et al., Development of a WHO growth reference for
school-aged children and adolescents, Bull. World Health Organ. 85 (2007) 660-667 (WHO
Reference 2007, weight-for-age 5-10 years, LMS columns). UN ECE Regulation No. 44,
revision 04, para. 2.1.1 (mass groups); UN Regulation No. 129 (stature bands).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from importlib import resources

import numpy as np

__all__ = [
    "ChildGroup",
    "GROUPS",
    "MASS_DECIMALS",
    "child_masses",
    "child_mass_quantile",
    "who_weight_for_age",
    "lms_quantile",
]


@dataclass(frozen=True)
class ChildGroup:
    """A child-seat group: its ages and mass limits.

    Parameters
    ----------
    name : str
        Label, e.g. ``"R44-I"``.
    months : tuple of int
        First and last age of the group in completed months, both included.
    mass_limits : tuple of float
        Lower and upper mass limit [kg] of the group (``0`` and ``inf`` for none).
    source : str
        Where the definition comes from.
    """

    name: str
    months: tuple
    mass_limits: tuple
    source: str


#: The preset groups, by name.
GROUPS = {
    g.name: g
    for g in (
        ChildGroup("R44-0+", (0, 15), (0.0, 13.0), "ECE R44/04 group 0+ (< 13 kg), 0-15 months"),
        ChildGroup("R44-I", (9, 47), (9.0, 18.0), "ECE R44/04 group I (9-18 kg), 9 months-4 y"),
        ChildGroup("R44-II", (48, 83), (15.0, 25.0), "ECE R44/04 group II (15-25 kg), 4-7 y"),
        ChildGroup("R129-40-87", (0, 24), (0.0, math.inf), "UN R129 40-87 cm, 0-24 months"),
        ChildGroup("R129-76-105", (13, 51), (0.0, math.inf), "UN R129 76-105 cm, 13-51 months"),
    )
}


@functools.lru_cache(maxsize=1)
def who_weight_for_age():
    """The WHO weight-for-age LMS table shipped with the package.

    Returns
    -------
    pandas.DataFrame
        Columns ``source`` (``"WHO2006"`` for 0-60 months, ``"WHO2007"`` for 61-120),
        ``sex`` (``"male"``, ``"female"``), ``month`` (completed months), ``L`` [-],
        ``M`` [kg] and ``S`` [-].
    """
    import pandas as pd

    with resources.files("seatmoo").joinpath("data/who_weight_for_age_lms.csv").open() as f:
        table = pd.read_csv(f, comment="#")
    return table


def lms_quantile(L, M, S, z):
    """Weight of z-score ``z`` in an LMS distribution, ``M (1 + L S z)^(1/L)`` [kg].

    Parameters
    ----------
    L, M, S : array_like
        Box-Cox power [-], median [kg] and coefficient of variation [-].
    z : array_like
        Standard normal deviate.
    """
    L, M, S, z = (np.asarray(a, dtype=float) for a in (L, M, S, z))
    with np.errstate(divide="ignore", invalid="ignore"):
        power = M * (1.0 + L * S * z) ** (1.0 / np.where(L == 0, 1.0, L))
    return np.where(L == 0, M * np.exp(S * z), power)


def _group(group) -> ChildGroup:
    if isinstance(group, ChildGroup):
        return group
    if group not in GROUPS:
        raise ValueError(f"group must be one of {sorted(GROUPS)}, got {group!r}")
    return GROUPS[group]


def _mixture_cdf(group: ChildGroup):
    """CDF of the group's weight mixture (uniform months, both sexes), unrestricted."""
    from scipy.special import ndtr

    t = who_weight_for_age()
    a0, a1 = group.months
    rows = t[(t["month"] >= a0) & (t["month"] <= a1)]
    if len(rows) != 2 * (a1 - a0 + 1):
        raise ValueError(f"the WHO table does not cover months {a0}-{a1} of {group.name}")
    L, M, S = (rows[c].to_numpy(dtype=float) for c in ("L", "M", "S"))

    def cdf(w):
        w = np.asarray(w, dtype=float)[..., None]
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.where(L == 0, np.log(w / M) / S, ((w / M) ** L - 1.0) / (L * S))
        return ndtr(z).mean(axis=-1)

    return cdf


#: Decimals of the child masses in kg: a milligram. The quantiles' last bits depend on
#: the processor (the vectorised ``log``, power and ``ndtr`` of the mixture's CDF, which
#: the root finder follows to 1e-12 kg), and the masses enter the configurations of the
#: runs and so their ids: rounded, a group's masses and the ids of the runs over them are
#: the same on any processor. Half a milligram moves SEAT and RS by under 5e-8 (the
#: paper record, two designs).
MASS_DECIMALS = 6


def child_mass_quantile(group, p):
    """Quantiles of the child mass of a group.

    Parameters
    ----------
    group : str or ChildGroup
        A name of :data:`GROUPS` (``"R44-0+"``, ``"R44-I"``, ``"R44-II"``,
        ``"R129-40-87"``, ``"R129-76-105"``) or a :class:`ChildGroup`.
    p : array_like
        Probability levels in (0, 1).

    Returns
    -------
    ndarray
        Child masses [kg] (without the seat shell), the ``p``-quantiles of the group's
        distribution (see the module notes), rounded to :data:`MASS_DECIMALS` decimals (a
        milligram).

    Raises
    ------
    ValueError
        On an unknown group or a level outside (0, 1).
    """
    from scipy.optimize import brentq

    g = _group(group)
    p = np.asarray(p, dtype=float)
    if not (np.isfinite(p).all() and (p > 0).all() and (p < 1).all()):
        raise ValueError(f"p must lie strictly between 0 and 1, got {p}")
    cdf = _mixture_cdf(g)
    lo = max(g.mass_limits[0], 0.5)  # 0.5 kg is below any child of the tables
    hi = min(g.mass_limits[1], 150.0)
    c_lo, c_hi = float(cdf(lo)), float(cdf(hi))

    def solve(level):
        target = c_lo + level * (c_hi - c_lo)
        return brentq(lambda w: float(cdf(w)) - target, lo, hi, xtol=1e-12, rtol=1e-14)

    masses = np.vectorize(solve, otypes=[float])(p)
    return np.round(masses, MASS_DECIMALS)


def child_masses(group, n: int = 5, levels=None):
    """Masses [kg] and weights of ``n`` children that stand for a seat group.

    Parameters
    ----------
    group : str or ChildGroup
        A name of :data:`GROUPS` or a :class:`ChildGroup`.
    n : int, default 5
        Number of masses, used when ``levels`` is omitted: the quantiles at the centres
        ``(i - 1/2)/n`` of ``n`` equally probable bands, each of weight ``1/n``.
    levels : array_like, optional
        Probability levels in (0, 1), increasing; each mass then weighs the probability
        of the band between the midpoints to its neighbours (0 and 1 at the ends).

    Returns
    -------
    masses : ndarray
        Child masses [kg], increasing (the seat shell is added by
        :class:`seatmoo.robust.scenarios.ScenarioSet`).
    weights : ndarray
        Their probabilities, summing to 1.

    Raises
    ------
    ValueError
        On an unknown group, ``n < 1``, or levels outside (0, 1) or not increasing.
    """
    if levels is None:
        if isinstance(n, bool) or int(n) != n or n < 1:
            raise ValueError(f"n must be an integer >= 1, got {n!r}")
        n = int(n)
        levels = (np.arange(n) + 0.5) / n
    levels = np.asarray(levels, dtype=float).ravel()
    if levels.size == 0 or np.any(np.diff(levels) <= 0):
        raise ValueError(f"levels must be non-empty and increasing, got {levels}")
    if not np.all((levels > 0.0) & (levels < 1.0)):
        raise ValueError(
            f"levels must lie strictly between 0 and 1 (probabilities: 0 and 1 are the "
            f"lightest and heaviest child, which no quantile has), got {levels}; e.g. "
            "levels=[0.05, 0.5, 0.95]"
        )
    masses = child_mass_quantile(group, levels)
    edges = np.concatenate([[0.0], 0.5 * (levels[1:] + levels[:-1]), [1.0]])
    return masses, np.diff(edges)
