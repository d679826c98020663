"""The eigenvalue bounds behind the substep counts, against the linearisations' eigenvalues."""

import numpy as np
import pytest

from seatmoo._stiffness import coupled_eigenvalue_bound

# Draws of slopes and masses spanning the grid's designs and beyond: friction slopes at
# rest up to 1e5 N s/m (F_c / V_coul), stroke stiffnesses up to 1e6 N/m (bumpers), the
# body mode of the child models (4-12 Hz, damping ratios 0.05-1).
DRAWS = 4000


def _linearisation(s, k, m_r, m_1, w2, d):
    """State matrix of the pan (mass m_r) and the body mode (m_1) on the suspension.

    Absolute coordinates of the two masses over a still base: the suspension acts on the
    pan with the velocity slope ``s`` [N s/m] (either sign: the Stribeck law falls) and
    the position slope ``k`` [N/m]; the mode's spring ``m_1 w2`` and damper ``m_1 d``
    join the masses.
    """
    k_1, c_1 = m_1 * w2, m_1 * d
    M = np.diag([m_r, m_1])
    C = np.array([[s + c_1, -c_1], [-c_1, c_1]])
    K = np.array([[k + k_1, -k_1], [-k_1, k_1]])
    Minv = np.linalg.inv(M)
    return np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ C]])


def _draw(rng):
    m_r = rng.uniform(2.0, 40.0)
    m_1 = rng.uniform(0.05, 30.0)
    f = rng.uniform(4.0, 12.0)
    zeta = rng.uniform(0.05, 1.0)
    w2 = (2 * np.pi * f) ** 2
    d = 2 * zeta * 2 * np.pi * f
    s_v = 10 ** rng.uniform(0.0, 5.0)
    s_r = 10 ** rng.uniform(2.0, 6.0)
    return s_v, s_r, m_r, m_1, w2, d


def test_coupled_bound_holds_for_every_slope_up_to_the_largest():
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(DRAWS):
        s_v, s_r, m_r, m_1, w2, d = _draw(rng)
        bound = coupled_eigenvalue_bound(s_v, s_r, m_r, m_1, w2, d)
        # the linearisation at any point of the visited range: slopes within the maxima
        s = rng.uniform(-s_v, s_v)
        k = rng.uniform(0.0, s_r)
        lam = np.abs(np.linalg.eigvals(_linearisation(s, k, m_r, m_1, w2, d))).max()
        worst = max(worst, lam / bound)
    # the bound is proven (module notes of seatmoo._stiffness); 1e-9 covers the
    # eigenvalue solver's rounding on matrices with entries up to 1e5
    assert worst <= 1.0 + 1e-9
    # and it is not loose: over the draws it comes within 20 % of an eigenvalue
    assert worst > 0.8


@pytest.mark.parametrize(
    ("s_v", "s_r", "expected"),
    [
        (4000.0, 0.0, 4000.0 / 8.0),  # friction at rest alone: lambda = -s_v / m, real
        (0.0, 8.0 * 900.0, 30.0),  # a spring alone: lambda = +-i sqrt(k / m)
    ],
)
def test_coupled_bound_is_attained_without_a_body_mode(s_v, s_r, expected):
    # m_1 = 0 and a mode far slower than the suspension (omega^2 = 1e-12, 2 zeta omega =
    # 1e-12): the rigid mass's own eigenvalue, which the bound meets to the mode's 1e-6
    # (closed forms of m r'' + c r' + k r = 0)
    bound = coupled_eigenvalue_bound(s_v, s_r, 8.0, 0.0, 1e-12, 1e-12)
    assert bound == pytest.approx(expected, rel=1e-7)


def test_coupled_bound_is_the_damping_part_plus_the_stiffness_part():
    rng = np.random.default_rng(3)
    for _ in range(200):
        s_v, s_r, m_r, m_1, w2, d = _draw(rng)
        bound = coupled_eigenvalue_bound(s_v, s_r, m_r, m_1, w2, d)
        damping = coupled_eigenvalue_bound(s_v, 0.0, m_r, m_1, 0.0, d)
        stiffness = coupled_eigenvalue_bound(0.0, s_r, m_r, m_1, w2, 0.0)
        # ||C~|| + sqrt(||K~||): each part alone is the linearisation's largest |lambda|
        # when the other vanishes (K = 0: lambda = -eig(C~); C = 0: lambda = +-i
        # sqrt(eig(K~))), to the eigenvalue solver's rounding
        assert bound == pytest.approx(damping + stiffness, rel=1e-12)
        for s, k, part in ((s_v, 0.0, damping), (0.0, s_r, stiffness)):
            dd, ww = (d, 0.0) if k == 0.0 else (0.0, w2)
            A = _linearisation(s, k, m_r, m_1, ww, dd)
            lam = np.abs(np.linalg.eigvals(A)).max()
            assert lam == pytest.approx(part, rel=1e-9)
