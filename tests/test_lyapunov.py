"""Tests of Benettin's method: exact identities of the gear model and the Lorenz benchmark."""

import numpy as np
import pytest

from hcrgear.analysis import lyapunov
from hcrgear.analysis.lyapunov import (
    lorenz_exponents,
    lyapunov_batch,
    lyapunov_exponents,
)
from hcrgear.dynamics import DynamicParameters, parameter_sweep
from hcrgear.errors import DivergenceError
from hcrgear.gears.periodic import PeriodicStiffness

SQUARE = PeriodicStiffness.rectangular(1.1, 0.9, 0.25)


@pytest.mark.parametrize("mean_force", [0.04, 0.1, 5.0])
def test_exponents_sum_to_the_trace_of_the_jacobian(mean_force):
    # trace J = -2 xi everywhere, with or without contact loss; only the RK4 map's O(h^4) volume error remains.
    params = DynamicParameters(frequency=1.2, mean_force=mean_force, damping_ratio=0.07)
    spectrum = lyapunov_exponents(SQUARE, params, periods=300)
    assert spectrum.exponents.sum() == pytest.approx(-2 * 0.07, abs=1e-6)
    assert np.allclose(spectrum.per_interval, spectrum.exponents * params.mesh_period)


def test_periodic_response_with_complex_multipliers_has_lambda1_equal_to_minus_xi():
    # Teeth always in contact and away from parametric resonance (2 sqrt(K) / wh = 1.67): the Floquet
    # multipliers are a complex pair of modulus exp(-xi T), so lambda_1 = lambda_2 = -xi.
    params = DynamicParameters(frequency=1.2, mean_force=5.0)
    spectrum = lyapunov_exponents(SQUARE, params, periods=2000)
    assert spectrum.largest == pytest.approx(-0.05, abs=2e-4)
    assert spectrum.exponents[1] == pytest.approx(-0.05, abs=2e-4)


def test_lorenz_largest_exponent():
    spectrum = lorenz_exponents()
    assert spectrum.largest == pytest.approx(0.906, abs=0.01)
    assert abs(spectrum.exponents[1]) < 0.01
    # The RK4 map contracts volume by R(h lambda_3) instead of exp(h lambda_3): with h lambda_3 = -0.146
    # that is an error of (h lambda_3)^5 / 120 / h ~ 1e-4 in the sum.
    assert spectrum.exponents.sum() == pytest.approx(-(10.0 + 1.0 + 8.0 / 3.0), abs=3e-4)


def test_batch_equals_single_runs_bit_for_bit():
    params = parameter_sweep(DynamicParameters(), "frequency", np.linspace(0.8, 2.0, 9))
    stiffness = [PeriodicStiffness.rectangular(1.1, 0.9, 0.2 + 0.01 * i) for i in range(9)]
    batch = lyapunov_batch(stiffness, params, periods=50, steps_per_period=64, transient_periods=10)
    assert batch.exponents.shape == (9, 2)
    for i in (0, 4, 8):
        single = lyapunov_exponents(stiffness[i], params[i], periods=50, steps_per_period=64, transient_periods=10)
        assert np.array_equal(single.exponents, batch.exponents[i])


def test_divergence_is_an_error():
    stiffness = PeriodicStiffness.rectangular(1.8, 0.2, 0.5)
    params = DynamicParameters(frequency=2.0, damping_ratio=0.0, mean_force=0.0)
    with pytest.raises(DivergenceError, match="frequency=2.0"):
        lyapunov_exponents(stiffness, params, periods=2000, transient_periods=0)


@pytest.mark.parametrize("cycles", [2e6, 1e7])
def test_exponents_of_worn_pairs_sum_to_the_trace(cycles):
    # The pairs model's Jacobian [[0, 1], [-dF/dx, -2 xi]] has the trace -2 xi whatever pairs engage.
    from worn_meshes import pair_mesh

    params = parameter_sweep(DynamicParameters(mean_force=0.04, damping_ratio=0.05), "frequency", [0.8, 1.2])
    spectrum = lyapunov_batch(pair_mesh(cycles), params, periods=200, transient_periods=50)
    np.testing.assert_allclose(spectrum.exponents.sum(axis=1), -0.1, rtol=0, atol=1e-6)


def test_lambda1_with_contact_loss_is_converged_at_the_default_steps(seed_pair):
    # Issue 15's case (hcrgear simulate --frequency 0.3 --mean-force 0.04, the unworn Table 1 mesh):
    # period-4 with contact loss. Integrating the kinks inside the steps gave lambda1 = -0.00047 at
    # 128 steps and -0.01835 at 2048; with the kinks located the default steps are within 1e-3.
    from hcrgear.gears.mesh import mesh_stiffness

    mesh = mesh_stiffness(seed_pair)
    stiffness = mesh.excitation(mesh.mean)
    params = DynamicParameters(frequency=0.3, mean_force=0.04)
    lam = {n: lyapunov_exponents(stiffness, params, 400, n, 600).largest for n in (128, 2048)}
    assert abs(lam[128] - lam[2048]) < 1e-3
    assert -0.03 < lam[2048] < -0.01  # a stable periodic motion, well away from the chaos threshold


@pytest.mark.parametrize("model", ["seed", "pairs"])
@pytest.mark.parametrize("mean_force", [0.04, 0.1])
def test_lanes_equal_the_one_item_loop_bit_for_bit(model, mean_force, monkeypatch):
    """A batch with a full block of lanes for every thread (and enough steps) runs in the lanes kernels,
    a small batch item by item in Benettin's loop: the same logs and Poincare sections, bit for bit, on the 1e7 wear state
    (seed: K = sum K_j; pairs: K_j and e_j) at light load (contact loss, kinks crossed every period) and
    at the heavier load, with a part-filled last block and an item that starts on a kink."""
    from numba import get_num_threads
    from worn_meshes import pair_mesh, wear_run

    from hcrgear.dynamics.kernels import MAX_LANES, PAIRS_LANES

    _, result, mean, _ = wear_run()
    mesh = pair_mesh(1e7) if model == "pairs" else result.state(1e7).mesh.excitation(mean)
    n = (PAIRS_LANES if model == "pairs" else MAX_LANES) * get_num_threads() + 7
    params = parameter_sweep(DynamicParameters(mean_force=mean_force), "frequency", np.linspace(0.3, 3.0, n))
    x0 = np.full(n, 0.2)
    x0[3] = params[3].half_backlash  # on the kink x = b at the start
    monkeypatch.setattr(lyapunov, "LANES_MIN_STEPS", 0)  # a short run, in lanes all the same
    lanes = lyapunov_batch(mesh, params, periods=60, transient_periods=20, x0=x0, record_section=True)
    kernel = lyapunov._pairs_lanes(mesh.slots) if model == "pairs" else lyapunov._seed_lanes
    assert kernel.signatures  # the lanes kernel ran
    for first in range(0, n, 8):
        items = slice(first, min(first + 8, n))
        loop = lyapunov_batch(mesh, params[items], periods=60, transient_periods=20, x0=x0[items], record_section=True)
        assert np.array_equal(loop.per_interval, lanes.per_interval[items])
        assert np.array_equal(loop.section, lanes.section[items])
