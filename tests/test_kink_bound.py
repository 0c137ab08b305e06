"""The cheap kink test of the located RK4 kernels (hcrgear.dynamics.kernels, module docstring, move 2):
a step whose kink function stays farther from 0 than the bound at both ends has no crossing in it.

Checked against the functions themselves, sampled densely: the Hermite cubic of a step (near_kink) and,
for the pairs model, the cubic minus the quadratic separation b + e_j(s) with the bound of X plus
pairs_band (pairs_frozen's rule).
"""

import numpy as np
import pytest

from hcrgear.dynamics.kernels import near_kink, pairs_band, quad

S = np.linspace(0.0, 1.0, 2001)


def hermite(z0, m0, z1, m1, s):
    """The cubic with z(0) = z0, z'(0) = m0, z(1) = z1, z'(1) = m1 (independent of the kernels' form)."""
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * z0 + h10 * m0 + h01 * z1 + h11 * m1


def test_a_quadratic_separation_leaves_its_chord_by_half_its_band():
    """e(s) = e0 + (e1 - e0) s + a s (1 - s) departs from its chord by at most |a| / 4 (at s = 1/2), and
    pairs_band gives |a| / 2: the bound of a cubic applied to a quadratic, twice the true departure."""
    rng = np.random.default_rng(3)
    for e0, em, e1 in rng.normal(size=(200, 3)):
        e = np.array([quad(e0, em, e1, s) for s in S])
        departure = np.max(np.abs(e - (e0 + (e1 - e0) * S)))
        a = 4.0 * em - 2.0 * e0 - 2.0 * e1
        assert departure == pytest.approx(abs(a) / 4.0, rel=1e-9, abs=1e-12)
        assert pairs_band(e0, em, e1) == pytest.approx(2.0 * departure, rel=1e-9, abs=1e-12)


def test_a_step_the_seed_test_clears_has_no_crossing():
    """near_kink false (both side distances beyond the bound) => the cubic keeps its sign on [0, 1]; many
    of the cases are close calls (distances just beyond the bound)."""
    rng = np.random.default_rng(5)
    cleared = 0
    for _ in range(4000):
        m0, m1, dz = rng.normal(size=3)
        bound = 0.25 * (abs(m0 - dz) + abs(m1 - dz))
        z0 = bound * rng.uniform(0.0, 2.0) + 1e-12
        z1 = z0 + dz
        if near_kink(z0, z1, m0, m1, dz):
            continue
        cleared += 1
        assert np.min(hermite(z0, m0, z1, m1, S)) > 0.0
    assert cleared > 500


def test_a_pairs_step_cleared_by_the_bound_of_x_plus_the_band_has_no_crossing():
    """The kink function of slot j, z(s) = X(s) - (b + e_j(s)): X the state's Hermite cubic (end values x,
    x1, end slopes h v, h v1), e_j the tabulated quadratic. A step whose z stays beyond the bound of X
    plus pairs_band at both ends (pairs_frozen) keeps the sign of z over the step."""
    rng = np.random.default_rng(7)
    b = 0.5
    cleared = 0
    for _ in range(4000):
        x, m0, m1, dx = rng.normal(size=4)
        e0, em, e1 = 0.3 * rng.normal(size=3)
        reach = 0.25 * (abs(m0 - dx) + abs(m1 - dx)) + pairs_band(e0, em, e1)
        sigma = rng.choice([-1.0, 1.0])
        x = b + e0 + sigma * reach * rng.uniform(0.5, 2.0)  # around the kink, often just beyond the bound
        x1 = x + dx
        if not (sigma * (x - (b + e0)) > reach and sigma * (x1 - (b + e1)) > reach):
            continue
        cleared += 1
        z = hermite(x, m0, x1, m1, S) - (b + np.array([quad(e0, em, e1, s) for s in S]))
        assert np.min(sigma * z) > 0.0
    assert cleared > 500
