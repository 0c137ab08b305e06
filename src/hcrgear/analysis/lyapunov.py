r"""Lyapunov exponents by Benettin's method, for the gear-pair model and for validation on Lorenz.

Method
------
Benettin et al. (1980): integrate the state ``y`` together with ``d`` tangent vectors ``Q`` (the
columns of a d x d matrix) of the variational equation ``Q' = J(y, t) Q``; after every
renormalisation interval orthonormalise ``Q`` by Gram-Schmidt, ``Q = Q_new R``, and accumulate
``log R_kk``. After ``N`` intervals of total time ``t``::

    lambda_k = (1 / t) sum_i log R_kk^(i),     k = 1..d,

the Lyapunov spectrum in decreasing order (Wolf et al. 1985 give the same algorithm). Since
``sum_k log R_kk = log |det Q|``, the sum of the exponents is the mean rate of phase-space volume
change, ``mean(trace J)``, without statistical error.

The tangent vectors are advanced with the state, over the same pieces of every step: the kernels of
:mod:`hcrgear.dynamics.kernels` cut a step at every kink of the mesh force they cross, and on a piece
the branch of the force is fixed, so the variational equation of the piece is linear with the
branch's Jacobian and is integrated by the same RK4 (on a step without a kink this is the exact
derivative of the RK4 map).

No saltation matrix is needed at a kink. For a switching surface ``s(y, tau) = 0`` crossed from the
field ``F-`` into ``F+``, the flow's derivative jumps by the saltation matrix
``S = I + (F+ - F-) grad(s)^T / (grad(s) . F- + ds/dtau)`` (Aizerman & Gantmakher 1958; Leine & Nijmeijer
2004, sec. 3.3). Here ``F = (v, Fm + Ah wh^2 cos(...) - 2 xi v - F_mesh(x, tau))`` and the mesh force
is continuous in ``x``: at the kink ``x = b + e_j`` the pair's force ``K_j (x - b - e_j)`` is 0 on
both sides (and likewise ``K (x + b)`` at ``x = -b``), so ``F+ = F-`` on the surface and ``S = I``
(the crossing is transversal whenever ``grad(s) . F- + ds/dtau = x' - e_j' != 0``; a tangency has
``F+ - F- = 0`` too). Only the Jacobian changes, which the split into pieces accounts for.

For the gear model (``y = (x, v)``, :mod:`hcrgear.dynamics`)::

    J = [[0, 1], [-K(tau) f'(x), -2 xi]],    f'(x) = 1 (|x| > b),  0 (|x| < b),

exact and piecewise constant in ``x`` because the dead zone ``f`` is continuous and piecewise linear
(f' at ``|x| = b`` is a set of measure zero). For the pairs mesh model
(:mod:`hcrgear.dynamics.mesh_models`) ``K f'`` becomes the engaged stiffness ``dF_mesh/dx``: the sum
of the ``K_j`` of the pairs with ``x > b + e_j`` on the drive side, ``K`` on the coast side, 0 in
between; piecewise constant in ``x`` for the same reason. Hence ``lambda_1 + lambda_2 = -2 xi`` exactly for the
flow, and a periodic response with complex Floquet multipliers has ``lambda_1 = lambda_2 = -xi``. (The
RK4 map contracts areas by the determinant of its own Jacobian, ``-2 xi`` per unit time up to
``O(|mu|^5 h^4)`` with mu the eigenvalues of J: about 2e-5 at xi = 0.5, K = 3 and h = T / 128 at
wh = 0.5.) The gear's renormalisation interval is one mesh period, with Gram-Schmidt steps within it
so that strongly contracting periods keep the second exponent; exponents are returned per unit of nondimensional time
``tau = omega_n t`` (multiply by ``omega_n`` for 1/s) and per mesh period (``lambda T``).

The Benettin driver is generic: it takes any compiled *advance* function (state and tangent vectors
over one renormalisation interval), so the same code computes the Lorenz system's exponents
(``lambda_1 = 0.906`` for sigma = 10, rho = 28, beta = 8/3; Sprott 2003, table A.1) as a check.

A batch with a full block of lanes for every thread runs in lanes instead (:func:`_seed_lanes`,
:func:`_pairs_lanes`): the items side by side, as in the batch kernels of
:mod:`hcrgear.dynamics.kernels`, whose vectorised pass over the tabulated step maps advances the
states, each lane's tangent vectors following its step's tangent map, and whose near lanes are cut
at their kinks with their tangent vectors; the renormalisations are those of the loop, lane by lane,
in the same order. Every item's exponents and section are the loop's bit for bit
(``tests/test_lyapunov.py``), at about 3.5 times its speed (``bench/bench_lyapunov.py``).

References
----------
Benettin, G., Galgani, L., Giorgilli, A. & Strelcyn, J.-M. (1980). Lyapunov characteristic exponents
for smooth dynamical systems and for Hamiltonian systems; a method for computing all of them.
Meccanica 15, 9-30.
Wolf, A., Swift, J. B., Swinney, H. L. & Vastano, J. A. (1985). Determining Lyapunov exponents from a
time series. Physica D 16, 285-317.
Sprott, J. C. (2003). Chaos and Time-Series Analysis. Oxford University Press.
Aizerman, M. A. & Gantmakher, F. R. (1958). On the stability of periodic motions. J. Appl. Math.
Mech. 22(6), 1065-1078.
Leine, R. I. & Nijmeijer, H. (2004). Dynamics and Bifurcations of Non-Smooth Mechanical Systems.
Springer.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numba import get_num_threads, njit, prange, types

from ..dynamics.integrate import (
    batch_tables,
    broadcast_items,
    check_counts,
    divergence_error,
    per_item,
    static_equilibria,
)
from ..dynamics.kernels import (
    DIVERGENCE_BOUND,
    MAX_LANES,
    PAIRS_LANES,
    PAIRS_PASS_SLOTS,
    SEED_MAP_ROWS,
    pairs_block,
    pairs_idle,
    pairs_lane_pass,
    pairs_load,
    pairs_pieces,
    pairs_retire,
    pairs_step,
    pairs_step_inlined,
    run_shares,
    seed_frozen,
    seed_maps,
    seed_pieces,
    seed_step,
    table_slots,
)
from ..dynamics.parameters import DynamicParameters
from ..errors import DivergenceError, ParameterError
from ..gears.periodic import PairMesh, PeriodicStiffness

_ADVANCE = types.void(types.float64[::1], types.float64[:, ::1], types.float64[:, ::1], types.float64[::1],
                      types.float64[::1], types.boolean, types.float64[:, :, ::1], types.int64[:, ::1])
"""advance(state, tangent, table, coefficients, logs, accumulate, maps, keys): one renormalisation
interval, in place; an advance that renormalises within the interval adds its log norms to ``logs``
(if ``accumulate``). ``maps, keys``: the pairs model's step-map cache
(:func:`hcrgear.dynamics.kernels.pairs_frozen`), kept by :func:`_benettin` over the whole run (the
other advances leave it alone)."""


@dataclass(frozen=True, eq=False)
class LyapunovSpectrum:
    """Lyapunov exponents, largest first (for a batch: one row per item).

    Attributes
    ----------
    exponents : ndarray, shape (..., d)
        Per unit of time (nondimensional tau for the gear; multiply by omega_n for 1/s).
    per_interval : ndarray, shape (..., d)
        Per renormalisation interval (per mesh period for the gear): ``exponents * interval``.
    time : float or ndarray
        The averaging time (after the transient), per item for a batch.
    renormalisations : int
        Gram-Schmidt renormalisations averaged over.
    section : ndarray, shape (n_items, periods, 2), or None
        The Poincare section of each item's trajectory (the state at the start of every averaged mesh
        period), when asked for (:func:`lyapunov_batch` ``record_section``).
    """

    exponents: np.ndarray
    per_interval: np.ndarray
    time: float | np.ndarray
    renormalisations: int
    section: np.ndarray | None = None

    @property
    def largest(self) -> float | np.ndarray:
        """The largest exponent lambda_1 (per unit of time): a float for one run, an array for a batch."""
        largest = self.exponents[..., 0]
        return float(largest) if largest.ndim == 0 else largest


@njit(cache=True, fastmath=False)
def _gram_schmidt(tangent, logs, accumulate):
    """Modified Gram-Schmidt on the columns of ``tangent``; adds log of the norms to ``logs``."""
    d = tangent.shape[0]
    for k in range(d):
        for i in range(k):
            projection = 0.0
            for r in range(d):
                projection += tangent[r, i] * tangent[r, k]
            for r in range(d):
                tangent[r, k] -= projection * tangent[r, i]
        norm = 0.0
        for r in range(d):
            norm += tangent[r, k] * tangent[r, k]
        norm = math.sqrt(norm)
        for r in range(d):
            tangent[r, k] /= norm
        if accumulate:
            logs[k] += math.log(norm)


@njit(
    types.int64(types.FunctionType(_ADVANCE), types.float64[::1], types.float64[:, ::1], types.float64[:, ::1],
                types.float64[::1], types.int64, types.int64, types.float64, types.float64[::1],
                types.float64[:, ::1]),
    cache=True,
    fastmath=False,
)
def _benettin(advance, state, tangent, table, coefficients, transient, intervals, bound, logs, section):
    """Benettin's loop; returns the interval where the state diverged, or -1.

    The transient intervals renormalise without accumulating, which also aligns the tangent vectors
    with the Lyapunov directions before the average starts. ``section`` (shape (intervals, d), or
    (0, d) for none) gets the state at the start of every averaged interval: for the gear, the
    Poincare section of the trajectory, the same numbers as the batch kernel's (the state advances
    by the same steps; the tangent vectors never feed back into it).
    """
    record = section.shape[0] > 0
    maps = np.empty((6, table.shape[1], 1))
    keys = np.full((table.shape[1], 1), -1, dtype=np.int64)
    for i in range(transient + intervals):
        if record and i >= transient:
            for r in range(state.shape[0]):
                section[i - transient, r] = state[r]
        advance(state, tangent, table, coefficients, logs, i >= transient, maps, keys)
        for r in range(state.shape[0]):
            if not abs(state[r]) < bound:
                return i
        _gram_schmidt(tangent, logs, i >= transient)
    return -1


_RESCALE_STEPS = 8
"""RK4 steps between the Gram-Schmidt steps within a mesh period (see :func:`_rescale`)."""


@njit(cache=True, fastmath=False, inline="always")
def _rescale(tangent, growth):
    """Gram-Schmidt on the two columns within an interval, their norms multiplied into ``growth``.

    Over a long mesh period (low frequency, high damping: ``2 xi T`` beyond ~35) the tangent vectors
    become parallel to machine precision and a single Gram-Schmidt at the end loses the second
    exponent (or divides by a zero norm); orthonormalising every ``_RESCALE_STEPS`` steps keeps both
    (a stable RK4 step changes the ratio of the two norms by a factor of a few at most, and in exact
    arithmetic the accumulated R diagonal is the same).
    """
    for k in range(2):
        if k == 1:
            projection = tangent[0, 0] * tangent[0, 1] + tangent[1, 0] * tangent[1, 1]
            tangent[0, 1] -= projection * tangent[0, 0]
            tangent[1, 1] -= projection * tangent[1, 0]
        norm = math.sqrt(tangent[0, k] * tangent[0, k] + tangent[1, k] * tangent[1, k])
        tangent[0, k] /= norm
        tangent[1, k] /= norm
        growth[k] *= norm


@njit(cache=True, fastmath=False, inline="always")
def _within_period(j, tangent, growth, logs, accumulate):
    """The Gram-Schmidt steps within a mesh period (every ``_RESCALE_STEPS`` steps)."""
    if j % _RESCALE_STEPS == _RESCALE_STEPS - 1:
        _rescale(tangent, growth)
        for k in range(2):  # a log only when the product would leave the floating-point range
            if not 1e-150 < growth[k] < 1e150:
                if accumulate:
                    logs[k] += math.log(growth[k])
                growth[k] = 1.0


@njit(cache=True, fastmath=False, inline="always")
def _end_of_period(tangent, growth, logs, accumulate):
    _rescale(tangent, growth)
    if accumulate:
        for k in range(2):
            logs[k] += math.log(growth[k])


@njit(_ADVANCE, cache=True, fastmath=False)
def _gear_advance(state, tangent, table, coefficients, logs, accumulate, maps, keys):
    """One mesh period of the seed model with its two tangent vectors (table: dynamics.step_table)."""
    c, b = coefficients[0], coefficients[1]
    x, v = state[0], state[1]
    growth = np.ones(2)
    for j in range(table.shape[1]):
        x, v = seed_step(x, v, table[0, j], table[1, j], table[2, j], table[3, j], table[4, j], table[5, j],
                         table[6, j], c, b, tangent, True)
        _within_period(j, tangent, growth, logs, accumulate)
    state[0], state[1] = x, v
    _end_of_period(tangent, growth, logs, accumulate)


@functools.cache
def _pairs_advance(slots: int):
    """One mesh period of the pairs mesh model with its two tangent vectors, for ``slots`` pair slots
    (table: :func:`hcrgear.dynamics.kernels.pair_step_table`), made (and compiled, or loaded from
    numba's cache) for the slot counts that are used: with the slot count a constant, the step and its
    cut at the kinks are inlined and their loops over the slots unroll. The step maps are kept in
    ``maps, keys`` from one period to the next, as the batch kernel keeps them (each map is computed by
    the same call, so the state is the batch kernel's bit for bit)."""

    @njit(_ADVANCE, cache=True, fastmath=False)
    def advance(state, tangent, table, coefficients, logs, accumulate, maps, keys):
        c, b = coefficients[0], coefficients[1]
        buf = table.reshape((table.shape[0], table.shape[1], 1))
        x, v = state[0], state[1]
        growth = np.ones(2)
        for j in range(table.shape[1]):
            x, v = pairs_step_inlined(x, v, c, b, buf, j, 0, slots, maps, keys, tangent, True)
            _within_period(j, tangent, growth, logs, accumulate)
        state[0], state[1] = x, v
        _end_of_period(tangent, growth, logs, accumulate)

    return advance


@njit(cache=True, fastmath=False, inline="always")
def _rescale_lane(t, g, l):
    """:func:`_rescale` of lane ``l`` (``t[0:4, l]``: ``Q00, Q01, Q10, Q11``; ``g[0:2, l]`` its growth), the
    same operations in the same order."""
    norm = math.sqrt(t[0, l] * t[0, l] + t[2, l] * t[2, l])
    t[0, l] /= norm
    t[2, l] /= norm
    g[0, l] *= norm
    projection = t[0, l] * t[1, l] + t[2, l] * t[3, l]
    t[1, l] -= projection * t[0, l]
    t[3, l] -= projection * t[2, l]
    norm = math.sqrt(t[1, l] * t[1, l] + t[3, l] * t[3, l])
    t[1, l] /= norm
    t[3, l] /= norm
    g[1, l] *= norm


@njit(cache=True, fastmath=False, inline="always")
def _gram_schmidt_lane(t, logs, l, accumulate):
    """:func:`_gram_schmidt` of lane ``l`` (``d = 2``, ``t`` as :func:`_rescale_lane`), the same
    operations in the same order; its log norms added to ``logs[0:2, l]``."""
    norm = math.sqrt((0.0 + t[0, l] * t[0, l]) + t[2, l] * t[2, l])
    t[0, l] /= norm
    t[2, l] /= norm
    if accumulate:
        logs[0, l] += math.log(norm)
    projection = (0.0 + t[0, l] * t[1, l]) + t[2, l] * t[3, l]
    t[1, l] -= projection * t[0, l]
    t[3, l] -= projection * t[2, l]
    norm = math.sqrt((0.0 + t[1, l] * t[1, l]) + t[3, l] * t[3, l])
    t[1, l] /= norm
    t[3, l] /= norm
    if accumulate:
        logs[1, l] += math.log(norm)


@njit(cache=True, fastmath=False, inline="always")
def _far_tangents(t, a, flags, lanes):
    """The tangent vectors of every lane with ``flags[l] == 0`` (far from every kink) through its step's
    tangent map ``a[0:4, l]`` (:func:`hcrgear.dynamics.kernels.tangent_map`'s operations); the others
    are left for their cut."""
    for l in range(lanes):
        far = flags[l] == 0.0
        q00, q01, q10, q11 = t[0, l], t[1, l], t[2, l], t[3, l]
        a00, a01, a10, a11 = a[0, l], a[1, l], a[2, l], a[3, l]
        t[0, l] = a00 * q00 + a01 * q10 if far else q00
        t[2, l] = a10 * q00 + a11 * q10 if far else q10
        t[1, l] = a00 * q01 + a01 * q11 if far else q01
        t[3, l] = a10 * q01 + a11 * q11 if far else q11


@njit(cache=True, fastmath=False, inline="always")
def _within_period_lanes(j, t, g, logs, lanes, accumulate):
    """:func:`_within_period` of every lane."""
    if j % _RESCALE_STEPS == _RESCALE_STEPS - 1:
        for l in range(lanes):
            _rescale_lane(t, g, l)
            for k in range(2):
                if not 1e-150 < g[k, l] < 1e150:
                    if accumulate:
                        logs[k, l] += math.log(g[k, l])
                    g[k, l] = 1.0


@njit(cache=True, fastmath=False, inline="always")
def _end_of_period_lanes(t, g, logs, lanes, accumulate):
    """:func:`_end_of_period` of every lane."""
    for l in range(lanes):
        _rescale_lane(t, g, l)
        if accumulate:
            logs[0, l] += math.log(g[0, l])
            logs[1, l] += math.log(g[1, l])


@njit(cache=True, fastmath=False, inline="always")
def _tangent_block(lanes):
    """The tangent work arrays of a block: every lane's step tangent map ``a`` (4 rows), its tangent
    vectors ``t`` (``Q00, Q01, Q10, Q11``; the identity), their growth ``g`` within a period and the
    accumulated logs ``lg`` (2 rows each), and a 2 x 2 ``tangent`` for a lane's cut."""
    t = np.zeros((4, lanes))
    t[0, :] = 1.0
    t[3, :] = 1.0
    return np.zeros((4, lanes)), t, np.ones((2, lanes)), np.zeros((2, lanes)), np.empty((2, 2))


@njit(cache=True, fastmath=False, inline="always")
def _record_sections(sections, items, x_, v_, k, lanes):
    """Every busy lane's state into its item's section at averaged interval ``k``."""
    for l in range(lanes):
        if items[l] >= 0:
            sections[items[l], k, 0] = x_[l]
            sections[items[l], k, 1] = v_[l]


@njit(cache=True, fastmath=False, inline="always")
def _close_interval(t, lg, items, x_, v_, bound, status, i, lanes, accumulate):
    """The end of interval ``i`` (after :func:`_end_of_period_lanes`): every busy lane whose state left
    ``bound`` gets ``status = i`` and leaves its item (the lane to be retired by the caller: returns the
    bits of those lanes); then Gram-Schmidt on every lane (:func:`_gram_schmidt_lane`)."""
    retired = 0
    for l in range(lanes):
        if items[l] >= 0 and not (abs(x_[l]) < bound and abs(v_[l]) < bound):
            status[items[l]] = i
            items[l] = -1
            t[0, l], t[1, l], t[2, l], t[3, l] = 1.0, 0.0, 0.0, 1.0
            retired |= 1 << l
    for l in range(lanes):
        _gram_schmidt_lane(t, lg, l, accumulate)
    return retired


@njit(cache=True, fastmath=False, inline="always")
def _store_logs(logs, items, lg, lanes):
    """Every busy lane's accumulated logs into its item's row of ``logs``."""
    for l in range(lanes):
        if items[l] >= 0:
            logs[items[l], 0] = lg[0, l]
            logs[items[l], 1] = lg[1, l]


@njit(cache=True, fastmath=False, inline="always")
def _cut_lane(t, l, tangent, into):
    """Lane ``l``'s tangent vectors into the 2 x 2 ``tangent`` of a cut (``into``), or back."""
    if into:
        tangent[0, 0], tangent[0, 1], tangent[1, 0], tangent[1, 1] = t[0, l], t[1, l], t[2, l], t[3, l]
    else:
        t[0, l], t[1, l], t[2, l], t[3, l] = tangent[0, 0], tangent[0, 1], tangent[1, 0], tangent[1, 1]


@njit(cache=True, fastmath=False, nogil=True)
def _seed_lanes(tables, coefficients, states, transient, intervals, bound, logs, status, sections, first, stride):
    """Benettin's loop of :func:`_benettin_batch` for the seed model, the items side by side in blocks of
    :data:`~hcrgear.dynamics.kernels.MAX_LANES` lanes: the seed batch kernel's pass
    (:func:`hcrgear.dynamics.kernels.rk4_lanes`: the tabulated step maps of every branch,
    :func:`~hcrgear.dynamics.kernels.seed_frozen` over the lanes, the near lanes cut by
    :func:`~hcrgear.dynamics.kernels.seed_pieces`) with the two tangent vectors of every lane, and the
    renormalisations of :func:`_gear_advance` and :func:`_benettin` lane by lane in the same order;
    each item's state, section and logs are those of :func:`_benettin` with :func:`_gear_advance` bit
    for bit. The blocks ``first, first + stride, ...`` run here (as :func:`_pairs_lanes`)."""
    lanes = MAX_LANES
    n_items, _, n = tables.shape
    record = sections.shape[1] > 0
    for blk in range(first, (n_items + lanes - 1) // lanes, stride):
        hs = np.zeros((n, lanes))
        maps = np.zeros((SEED_MAP_ROWS, n, lanes))
        idle = np.zeros((tables.shape[1], n))
        cb = np.zeros(lanes)
        bb = np.ones(lanes)
        x_ = np.zeros(lanes)
        v_ = np.zeros(lanes)
        xs = np.zeros(lanes)
        vs = np.zeros(lanes)
        flags = np.zeros(lanes)
        a_, t_, g_, lg, tangent = _tangent_block(lanes)
        items = np.full(lanes, -1)
        for l in range(lanes):
            item = blk * lanes + l
            if item < n_items:
                items[l] = item
                for j in range(n):
                    hs[j, l] = tables[item, 0, j]
                cb[l], bb[l] = coefficients[item, 0], coefficients[item, 1]
                seed_maps(tables[item], cb[l], bb[l], maps, l)
                x_[l], v_[l] = states[item, 0], states[item, 1]
            else:
                seed_maps(idle, 0.0, 0.0, maps, l)
        for i in range(transient + intervals):
            accumulate = i >= transient
            if record and accumulate:
                _record_sections(sections, items, x_, v_, i - transient, lanes)
            g_[:, :] = 1.0
            for j in range(n):
                n_near = 0
                for l in range(lanes):
                    xl, vl = x_[l], v_[l]
                    xs[l], vs[l] = xl, vl
                    x1, v1, near, a00, a01, a10, a11 = seed_frozen(xl, vl, hs[j, l], maps, j, l, bb[l])
                    x_[l], v_[l] = x1, v1
                    a_[0, l], a_[1, l], a_[2, l], a_[3, l] = a00, a01, a10, a11
                    flags[l] = 1.0 if near else 0.0
                    n_near += near
                _far_tangents(t_, a_, flags, lanes)
                if n_near:
                    for l in range(lanes):
                        if flags[l] != 0.0:
                            _cut_lane(t_, l, tangent, True)
                            r = tables[items[l], :, j]
                            x_[l], v_[l] = seed_pieces(xs[l], vs[l], x_[l], v_[l], a_[0, l], a_[1, l], a_[2, l], a_[3, l],
                                                       r[0], r[1], r[2], r[3], r[4], r[5], r[6], cb[l], bb[l], tangent,
                                                       True)
                            _cut_lane(t_, l, tangent, False)
                _within_period_lanes(j, t_, g_, lg, lanes, accumulate)
            _end_of_period_lanes(t_, g_, lg, lanes, accumulate)
            retired = _close_interval(t_, lg, items, x_, v_, bound, status, i, lanes, accumulate)
            for l in range(lanes):
                if retired & (1 << l):
                    hs[:, l] = 0.0
                    seed_maps(idle, 0.0, 0.0, maps, l)
                    bb[l] = 1.0
                    x_[l], v_[l] = 0.0, 0.0
        _store_logs(logs, items, lg, lanes)


@functools.cache
def _pairs_lanes(slots: int):
    """Benettin's loop of :func:`_benettin_batch` for the pairs model with ``slots`` pair slots, the items
    side by side in blocks of :data:`~hcrgear.dynamics.kernels.PAIRS_LANES` lanes: the block kernel of
    the pairs batch (:func:`hcrgear.dynamics.kernels.pairs_lanes`: every branch's step map tabulated at
    item load, one vectorised pass per step, :func:`~hcrgear.dynamics.kernels.pairs_lane_pass`) with
    the two tangent vectors of every lane advanced by the step's tangent map, the near lanes cut at
    their kinks with their tangents (:func:`~hcrgear.dynamics.kernels.pairs_pieces`, called: inlined
    it compiled in 59 s instead of 37 s on a fresh cache, at the same speed), and the
    renormalisations of :func:`_pairs_advance` and :func:`_benettin`, lane by lane, in the same
    order. Each item's state, section and logs are then those of :func:`_benettin` with
    :func:`_pairs_advance` bit for bit (the sign of a zero aside). The blocks ``first, first + stride,
    ...`` run here; the kernel releases the GIL (:func:`lyapunov_batch` runs one share per thread).
    """
    lanes = PAIRS_LANES

    @njit(cache=True, fastmath=False, nogil=True)
    def kernel(tables, coefficients, states, transient, intervals, bound, logs, status, sections, first, stride):
        n_items, rows, n = tables.shape
        record = sections.shape[1] > 0
        for blk in range(first, (n_items + lanes - 1) // lanes, stride):
            buf, steps, maps, keys, cb, bb, x_, v_, xs, vs, flags = pairs_block(lanes, n, rows, slots)
            a_, t_, g_, lg, tangent = _tangent_block(lanes)
            items = np.full(lanes, -1)
            for l in range(lanes):
                item = blk * lanes + l
                if item < n_items:
                    items[l] = item
                    pairs_load(tables, item, coefficients[item, 0], coefficients[item, 1], buf, steps, cb, bb, l, slots)
                    x_[l], v_[l] = states[item, 0], states[item, 1]
                else:
                    pairs_idle(buf, steps, l, slots)
            for i in range(transient + intervals):
                accumulate = i >= transient
                if record and accumulate:
                    _record_sections(sections, items, x_, v_, i - transient, lanes)
                g_[:, :] = 1.0
                for j in range(n):
                    n_near = pairs_lane_pass(steps, j, lanes, slots, x_, v_, bb, xs, vs, flags, a_, True)
                    _far_tangents(t_, a_, flags, lanes)
                    if n_near:
                        for l in range(lanes):
                            if flags[l] != 0.0:
                                _cut_lane(t_, l, tangent, True)
                                if flags[l] > 0.0:
                                    x_[l], v_[l] = pairs_pieces(xs[l], vs[l], x_[l], v_[l], a_[0, l], a_[1, l], a_[2, l],
                                                                a_[3, l], cb[l], bb[l], buf, j, l, slots, tangent, True,
                                                                int(flags[l]))
                                else:
                                    x_[l], v_[l] = pairs_step(xs[l], vs[l], cb[l], bb[l], buf, j, l, slots, maps, keys,
                                                              tangent, True)
                                _cut_lane(t_, l, tangent, False)
                    _within_period_lanes(j, t_, g_, lg, lanes, accumulate)
                _end_of_period_lanes(t_, g_, lg, lanes, accumulate)
                retired = _close_interval(t_, lg, items, x_, v_, bound, status, i, lanes, accumulate)
                for l in range(lanes):
                    if retired & (1 << l):
                        pairs_retire(buf, steps, keys, bb, x_, v_, l, slots)
            _store_logs(logs, items, lg, lanes)

    return kernel


@njit(cache=True, fastmath=False, inline="always")
def _lorenz_rates(y0, y1, y2, sigma, rho, beta):
    return sigma * (y1 - y0), y0 * (rho - y2) - y1, y0 * y1 - beta * y2


@njit(_ADVANCE, cache=True, fastmath=False)
def _lorenz_advance(state, tangent, table, coefficients, logs, accumulate, maps, keys):
    """RK4 steps of lengths ``table[0]`` of the Lorenz system with its three tangent vectors."""
    sigma, rho, beta = coefficients[0], coefficients[1], coefficients[2]
    stage = np.empty((4, 3))
    rate = np.empty((4, 3))
    tangent_stage = np.empty(3)
    tangent_rate = np.empty((4, 3))
    for j in range(table.shape[1]):
        h = table[0, j]
        weights = (0.0, 0.5 * h, 0.5 * h, h)
        for s in range(4):
            for r in range(3):
                stage[s, r] = state[r] + (weights[s] * rate[s - 1, r] if s > 0 else 0.0)
            rate[s, 0], rate[s, 1], rate[s, 2] = _lorenz_rates(stage[s, 0], stage[s, 1], stage[s, 2], sigma, rho, beta)
        for k in range(3):
            e = tangent_stage
            d = tangent_rate
            for s in range(4):
                for r in range(3):
                    e[r] = tangent[r, k] + (weights[s] * d[s - 1, r] if s > 0 else 0.0)
                x, y, z = stage[s, 0], stage[s, 1], stage[s, 2]
                d[s, 0] = sigma * (e[1] - e[0])
                d[s, 1] = (rho - z) * e[0] - e[1] - x * e[2]
                d[s, 2] = y * e[0] + x * e[1] - beta * e[2]
            for r in range(3):
                tangent[r, k] += h / 6.0 * (d[0, r] + 2.0 * (d[1, r] + d[2, r]) + d[3, r])
        for r in range(3):
            state[r] += h / 6.0 * (rate[0, r] + 2.0 * (rate[1, r] + rate[2, r]) + rate[3, r])


@njit(
    types.void(types.FunctionType(_ADVANCE), types.float64[:, :, ::1], types.float64[:, ::1], types.float64[:, ::1],
               types.int64, types.int64, types.float64, types.float64[:, ::1], types.int64[::1],
               types.float64[:, :, ::1]),
    cache=True,
    fastmath=False,
    parallel=True,
)
def _benettin_batch(advance, tables, coefficients, states, transient, intervals, bound, logs, status, sections):
    """Benettin's loop for many items in parallel (each exactly as a single-item call); ``sections[i]``
    as :func:`_benettin`'s ``section`` (``sections`` of shape (n, 0, d) for none)."""
    d = states.shape[1]
    for i in prange(tables.shape[0]):
        status[i] = _benettin(advance, states[i], np.eye(d), tables[i], coefficients[i], transient, intervals,
                              bound, logs[i], sections[i])


def _spectrum(logs: np.ndarray, interval: np.ndarray, renormalisations: int) -> LyapunovSpectrum:
    """Exponents from the accumulated logs; ``interval`` has one entry per row of ``logs``."""
    per_interval = logs / renormalisations
    time = interval * renormalisations
    return LyapunovSpectrum(exponents=per_interval / np.expand_dims(interval, -1), per_interval=per_interval,
                            time=time if time.ndim else float(time), renormalisations=renormalisations)


LANES_MIN_STEPS = 10_000_000
"""Item-steps (items x periods x steps per period) from which a batch runs in lanes
(:func:`lanes_used`): the one-item loop takes about 0.5 s of CPU for them, the lanes kernels a quarter
of that, and compiling the lanes kernels on a fresh cache 7 s (seed) and 37 s (pairs) once."""


def lanes_used(n_items: int, periods: int, steps_per_period: int, slots: int) -> bool:
    """Whether :func:`lyapunov_batch` runs ``n_items`` items of ``periods`` mesh periods (transient
    included) in lanes (:func:`_seed_lanes`, :func:`_pairs_lanes`; ``slots``: the pairs model's slot
    count, 0 for the seed model): with a full block of lanes for every thread and at least
    :data:`LANES_MIN_STEPS` item-steps. Either way the exponents are the same bit for bit."""
    lanes = PAIRS_LANES if slots else MAX_LANES
    return (slots <= PAIRS_PASS_SLOTS and n_items >= lanes * get_num_threads()
            and n_items * periods * steps_per_period >= LANES_MIN_STEPS)


def lyapunov_batch(
    stiffness: PeriodicStiffness | PairMesh | Sequence[PeriodicStiffness] | Sequence[PairMesh],
    params: DynamicParameters | Sequence[DynamicParameters],
    periods: int,
    steps_per_period: int = 128,
    transient_periods: int = 100,
    x0=None,
    v0=0.0,
    record_section: bool = False,
) -> LyapunovSpectrum:
    """Both Lyapunov exponents of the gear model for many parameter sets, in parallel.

    Each item runs Benettin's method (module docstring) from its own initial state: to follow the
    attractors of a continuation (``simulate_batch(..., continuation=True)``), pass its
    ``final_state`` columns as ``x0``, ``v0``.

    Parameters
    ----------
    stiffness, params
        As in :func:`hcrgear.dynamics.simulate_batch`: the type of the mesh selects the mesh model
        (:mod:`hcrgear.dynamics.mesh_models`).
    periods : int
        Mesh periods averaged over (one renormalisation per period).
    steps_per_period : int
        RK4 steps per mesh period.
    transient_periods : int
        Mesh periods discarded first (state and tangent vectors settle).
    x0, v0 : float or array of shape (n_items,)
        Initial states; ``x0`` defaults to the static equilibrium.
    record_section : bool
        Also keep the Poincare section of every trajectory (``section``): bit for bit
        :func:`hcrgear.dynamics.simulate_batch`'s ``poincare`` from the same starts, so a sweep from fresh
        starts needs no second integration (:func:`hcrgear.analysis.bifurcation.bifurcation_diagram`).

    Returns
    -------
    LyapunovSpectrum
        ``exponents`` of shape (n_items, 2), per unit of tau; ``per_interval`` per mesh period.
    """
    check_counts(periods, steps_per_period, transient_periods)
    stiffness_list, params_list = broadcast_items(stiffness, params)
    n_items = len(params_list)
    if x0 is None:
        x0 = static_equilibria(stiffness_list, params_list)
    states = np.column_stack([per_item("x0", x0, n_items), per_item("v0", v0, n_items)])
    tables = batch_tables(stiffness_list, params_list, steps_per_period)
    coefficients = np.array([[2.0 * p.damping_ratio, p.half_backlash] for p in params_list])
    logs = np.zeros((n_items, 2))
    status = np.full(n_items, -1, dtype=np.int64)
    slots = table_slots(tables)
    sections = np.empty((n_items, periods if record_section else 0, 2))
    if lanes_used(n_items, transient_periods + periods, steps_per_period, slots):
        run_shares(_pairs_lanes(slots) if slots else _seed_lanes,
                   (tables, coefficients, states, transient_periods, periods, DIVERGENCE_BOUND, logs, status, sections))
    else:
        advance = _pairs_advance(slots) if slots else _gear_advance
        _benettin_batch(advance, tables, coefficients, states, transient_periods, periods, DIVERGENCE_BOUND, logs,
                        status, sections)
    diverged = np.flatnonzero(status >= 0)
    if diverged.size:
        first = int(diverged[0])
        raise divergence_error(params_list[first], int(status[first]), transient_periods)
    spectrum = _spectrum(logs, np.array([p.mesh_period for p in params_list]), periods)
    return replace(spectrum, section=sections) if record_section else spectrum


def lyapunov_exponents(
    stiffness: PeriodicStiffness | PairMesh,
    params: DynamicParameters,
    periods: int,
    steps_per_period: int = 128,
    transient_periods: int = 100,
    x0: float | None = None,
    v0: float = 0.0,
) -> LyapunovSpectrum:
    """Both Lyapunov exponents ``lambda_1 >= lambda_2`` of one gear response (Benettin's method).

    The same trajectory as :func:`hcrgear.dynamics.simulate` with the same arguments; see
    :func:`lyapunov_batch` for the parameters. ``lambda_1 > 0`` indicates chaos; a stable period-n
    response has ``lambda_1 < 0``; ``lambda_1 + lambda_2 = -2 xi`` always.

    Returns
    -------
    LyapunovSpectrum
        ``exponents`` of shape (2,) per unit of tau; ``per_interval`` per mesh period.
    """
    batch = lyapunov_batch(stiffness, params, periods, steps_per_period, transient_periods,
                           x0=None if x0 is None else [x0], v0=[v0])
    return LyapunovSpectrum(exponents=batch.exponents[0], per_interval=batch.per_interval[0],
                            time=float(batch.time[0]), renormalisations=periods)


def lorenz_exponents(
    sigma: float = 10.0,
    rho: float = 28.0,
    beta: float = 8.0 / 3.0,
    time: float = 5000.0,
    transient: float = 50.0,
    step: float = 0.01,
    steps_per_renormalisation: int = 10,
    initial_state: tuple[float, float, float] = (1.0, 1.0, 1.0),
) -> LyapunovSpectrum:
    """The Lyapunov spectrum of the Lorenz system, by the same Benettin driver (a validation case).

    ``y' = (sigma (y - x), x (rho - z) - y, x y - beta z)``; for the classical parameters
    ``lambda = (0.906, 0, -14.57)`` (Sprott 2003), ``sum lambda = -(sigma + 1 + beta)``.
    """
    for name, value in (("time", time), ("step", step)):
        if not (math.isfinite(value) and value > 0.0):
            raise ParameterError(name, value, "a positive number")
    interval = step * steps_per_renormalisation
    renormalisations = int(round(time / interval))
    table = np.full((1, steps_per_renormalisation), float(step))
    state = np.array(initial_state, dtype=float)
    logs = np.zeros(3)
    diverged = _benettin(_lorenz_advance, state, np.eye(3), table, np.array([sigma, rho, beta], dtype=float),
                         int(round(transient / interval)), renormalisations, DIVERGENCE_BOUND, logs, np.empty((0, 3)))
    if diverged >= 0:
        raise DivergenceError(f"the Lorenz solution diverged in renormalisation interval {diverged}")
    return _spectrum(logs, np.array(interval), renormalisations)
