r"""The numba RK4 kernels of the gear-pair equation, with every kink of the mesh force located.

Tables
------
The right-hand side is tabulated once per mesh period at the start, middle and end of every step
(:func:`step_table` for the seed mesh model, :func:`pair_step_table` for the pairs model;
:func:`mesh_table` picks one), on a step grid whose nodes include every jump of the stiffness. Inside
a step the kernels read a value ``y`` at the step fraction ``s`` from the quadratic through the three
tabulated values (:func:`quad`; exact at ``s = 0, 1/2, 1``).

Kinks
-----
Both mesh forces (:mod:`hcrgear.dynamics.mesh_models`) are continuous and piecewise linear in ``x``:
on a *branch* (seed: ``x > b``, ``|x| < b`` or ``x < -b``; pairs: the coast side ``x < -b``, or the
set of engaged pairs ``x > b + e_j``) the force is ``k(tau) (x - d) - g(tau)`` with

* seed: ``k = K``, ``d = +-b``, ``g = 0`` in contact; ``k = 0`` in the dead zone;
* pairs: coast ``k = K``, ``d = -b``, ``g = 0``; drive ``k = K - sum_{j not engaged} K_j``,
  ``d = b``, ``g = sum_{j engaged} K_j e_j``; no pair engaged ``k = g = 0``.

A classical RK4 step across a kink integrates a right-hand side whose derivative jumps, and its local
error drops to O(h^2) (the kernel was of erratic second order with contact loss before; Hairer et
al. 1993, sec. II.6). Each step is therefore taken in three moves:

1. the branch at the start of the step is read from the state (a state exactly on a kink takes the
   branch it moves into), and one RK4 step is taken with that branch *frozen*: the smooth extension of
   the force beyond its kink, which is the exact right-hand side until the first crossing;
2. the step's own dense output, the cubic Hermite interpolant ``X(s)`` of the frozen step's end
   states and slopes (error O(h^4) against the frozen solution, Hairer et al. 1993, sec. II.6), gives
   every kink function ``z(s) = X(s) - L(s)`` (``L = -b``, ``b`` or ``b + e_j(s)``, quadratic in
   ``s``; the Hermite cubic reproduces it exactly) as a cubic in ``s``. A cheap bound tells almost
   every step that no ``z`` changes sign: ``z`` departs from its chord by at most
   ``(|m0 - dz| + |m1 - dz|) / 4`` (``m`` its end slopes, ``dz`` its change), so a step whose ``z``
   stays farther than that from 0 at both ends is accepted as it is;
3. otherwise the first root of the cubics in the step (found on the cubic's monotone pieces by a
   bracketed Newton iteration, to rounding) is the crossing: the step is cut there, the part before
   it integrated again by RK4 with the old branch, the branch switched, and the rest of the step
   integrated (and searched again, for a second crossing in the same step) with the new branch.

Every piece then has a smooth right-hand side, and the kernels keep RK4's fourth order with contact
loss: the crossing is located to O(h^4), and a crossing time off by ``delta`` costs only
``O(k |z'| delta^2)`` because the two branches agree at the kink. Hermite interpolation was chosen
over RK4's own continuous extension (third order, Hairer et al. 1993, sec. II.6) because it is the
more accurate of the two with the data at hand (the end slopes are the exact right-hand side), costs
no further evaluation, and gives a cubic whose roots and extrema are closed-form. A crossing of
the stiffness jumps needs nothing: they are grid nodes.

Step maps
---------
On a frozen branch the equation is linear, and an RK4 step of a linear equation is an affine map of
the state, ``(x1, v1) = A (x, v) + p`` (:func:`step_map`; Hairer et al. 1993, sec. II.1), whose linear
part ``A`` is also the RK4 step of the tangent equation. Every frozen step and piece is computed so;
the seed model's kernels tabulate the maps of every step and branch once per call
(:func:`seed_maps`: ten numbers per step for the branches -1, 0, +1), so that a step is two
multiply-adds per component plus the kink test, with no jump on the branch (the three candidates are
loaded and one selected). Algebraically this is the classical RK4 step; the rounding differs from the
stage-by-stage form in the last bits only.

The branch is a function of the state at the start of every step (no hidden kernel state), so a run
cut in two is the same run bit for bit, and the batch lanes equal the single trajectory bit for bit.

The pairs kernels write ``k = K - sum_{j not engaged} K_j`` with ``K`` tabulated exactly as the seed
model tabulates its stiffness: with every ``e_j = 0`` each term beyond the seed's is an exact zero,
every kink function is the seed's, and the pairs kernels reproduce the seed's bit for bit. Their cheap
bound of a kink ``x = b + e_j(s)`` is that of ``X`` plus that of ``b + e_j`` (the bound is linear in the
slopes and the change; :func:`pairs_frozen`), so one bound of ``X`` serves every kink of a step, and
only the kinks it does not clear are searched for a root.

Tangent vectors (:mod:`hcrgear.analysis.lyapunov`) are advanced with the same pieces, by RK4 on the
variational equation ``Q' = [[0, 1], [-k(tau), -2 xi]] Q`` of each piece's branch: the piece's ``A``.

References
----------
Hairer, E., Norsett, S. P. & Wanner, G. (1993). Solving Ordinary Differential Equations I, 2nd ed.
Springer (RK4, sec. II.1; dense output and discontinuities, sec. II.6).
"""

from __future__ import annotations

import functools
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numba import get_num_threads, njit, prange

from ..gears.periodic import PairMesh, StepGrid
from .parameters import DynamicParameters


DIVERGENCE_BOUND = 1e6
"""|x| or |v| beyond this (in units of l and l omega_n) is taken as a diverged solution."""

MAX_LANES = 32
"""Trajectories integrated side by side in one loop of the batch kernel (SIMD width x latency)."""

MAX_CROSSINGS = 8
"""Kink crossings located within one step at most; a step with more (a tangency that chatters in
floating point) keeps its last branch for the rest of the step."""

_ROWS = 7
"""Rows of a step table: step length h, K at start/mid/end, forcing at start/mid/end."""

_SLOT_ROWS = 6
"""Rows per pair slot in a pairs step table: K_j at start/mid/end, e_j at start/mid/end."""

OUT_OF_CONTACT = 2.0 * DIVERGENCE_BOUND
"""The separation tabulated for a slot out of contact over a step: a gap no bounded state closes."""

_IDLE = DIVERGENCE_BOUND
"""A tabulated separation at or beyond this marks a slot out of contact (no kink to look for)."""


def step_table(grid: StepGrid, params: DynamicParameters) -> np.ndarray:
    """The per-step values an RK4 step needs over one mesh period.

    Returns
    -------
    ndarray, shape (7, n)
        Rows: step length ``h = (phi_{j+1} - phi_j) T``; ``K`` at the start, middle and end of the
        step; the force ``Fm + Ah wh^2 cos(2 pi phi + psi)`` at the start, middle and end.
    """
    nodes = grid.nodes
    mid = 0.5 * (nodes[:-1] + nodes[1:])
    amplitude = params.excitation_amplitude * params.frequency**2

    def force(phase: np.ndarray) -> np.ndarray:
        return params.mean_force + amplitude * np.cos(2.0 * np.pi * phase + params.excitation_phase)

    table = np.empty((_ROWS, nodes.size - 1))
    table[0] = np.diff(nodes) * params.mesh_period
    table[1], table[2], table[3] = grid.k_start, grid.k_mid, grid.k_end
    table[4], table[5], table[6] = force(nodes[:-1]), force(mid), force(nodes[1:])
    return table


def pair_step_table(mesh: PairMesh, params: DynamicParameters, steps_per_period: int) -> np.ndarray:
    """The per-step values of the pairs model over one mesh period.

    Returns
    -------
    ndarray, shape (7 + 6 S, n)
        The seed's rows of :func:`step_table` for ``K = sum_j K_j`` (``mesh.total()``), then per slot
        ``j``: ``K_j`` at the start, middle and end of every step, and ``e_j`` there. A slot out of
        contact over a step (``K_j = 0`` at all three) gets the separation :data:`OUT_OF_CONTACT`.
    """
    table = [step_table(mesh.total().step_grid(steps_per_period), params)]
    for k, e in zip(mesh.stiffness, mesh.separation):
        kg, eg = k.step_grid(steps_per_period), e.step_grid(steps_per_period)
        idle = (kg.k_start == 0.0) & (kg.k_mid == 0.0) & (kg.k_end == 0.0)
        table.append(np.stack([kg.k_start, kg.k_mid, kg.k_end]
                              + [np.where(idle, OUT_OF_CONTACT, g) for g in (eg.k_start, eg.k_mid, eg.k_end)]))
    return np.concatenate(table)


def mesh_table(mesh, params: DynamicParameters, steps_per_period: int) -> np.ndarray:
    """The step table of either mesh model (:func:`step_table` or :func:`pair_step_table`)."""
    if isinstance(mesh, PairMesh):
        return pair_step_table(mesh, params, steps_per_period)
    return step_table(mesh.step_grid(steps_per_period), params)


def table_slots(table: np.ndarray) -> int:
    """Pair slots of a step table (0: the seed model's table)."""
    return (table.shape[-2] - _ROWS) // _SLOT_ROWS


# ---------------------------------------------------------------------------------------------------
# Pieces with a frozen branch
# ---------------------------------------------------------------------------------------------------

@njit(cache=True, fastmath=False, inline="always")
def quad(y0, ym, y1, s):
    """The quadratic through ``(0, y0), (1/2, ym), (1, y1)`` at ``s`` (the tabulated values at 0, 1/2, 1)."""
    if s == 0.0:
        return y0
    if s == 1.0:
        return y1
    if s == 0.5:
        return ym
    return y0 + s * ((4.0 * ym - 3.0 * y0 - y1) + s * (2.0 * (y0 + y1) - 4.0 * ym))


@njit(cache=True, fastmath=False, inline="always")
def quad_slope(y0, ym, y1, s):
    """``d/ds`` of :func:`quad`."""
    return (4.0 * ym - 3.0 * y0 - y1) + 2.0 * s * (2.0 * (y0 + y1) - 4.0 * ym)


@njit(cache=True, fastmath=False, inline="always")
def linear_rk4(y, v, h, c, k1, k2, k4, f1, f2, f4):
    """One classical RK4 step of ``y'' = f - c y' - k y`` with ``k, f`` given at the start (1), middle
    (2) and end (4) of the step."""
    hh = 0.5 * h
    a1 = f1 - c * v - k1 * y
    y2 = y + hh * v
    v2 = v + hh * a1
    a2 = f2 - c * v2 - k2 * y2
    y3 = y + hh * v2
    v3 = v + hh * a2
    a3 = f2 - c * v3 - k2 * y3
    y4 = y + h * v3
    v4 = v + h * a3
    a4 = f4 - c * v4 - k4 * y4
    h6 = h / 6.0
    return y + h6 * (v + 2.0 * (v2 + v3) + v4), v + h6 * (a1 + 2.0 * (a2 + a3) + a4)


@njit(cache=True, fastmath=False, inline="always")
def step_map(h, c, d, k1, k2, k4, f1, f2, f4):
    """The RK4 step of one frozen branch, ``x'' = f - c x' - k (x - d)``, as the affine map it is.

    RK4 applied to a linear equation is an affine map of the state (Hairer et al. 1993, sec. II.1):
    ``x1 = a00 x + a01 v + p0``, ``v1 = a10 x + a11 v + p1``. Its linear part ``A`` is the RK4 step of
    the variational equation (the tangent map); the columns of ``A`` and the forced response ``q``
    are RK4 steps of ``y = x - d`` from ``(1, 0)`` and ``(0, 1)`` unforced and from ``(0, 0)``
    forced, and ``p = q + (I - A) (d, 0)``. Returns ``(a00, a01, a10, a11, p0, p1)``.
    """
    a00, a10 = linear_rk4(1.0, 0.0, h, c, k1, k2, k4, 0.0, 0.0, 0.0)
    a01, a11 = linear_rk4(0.0, 1.0, h, c, k1, k2, k4, 0.0, 0.0, 0.0)
    q0, q1 = linear_rk4(0.0, 0.0, h, c, k1, k2, k4, f1, f2, f4)
    return a00, a01, a10, a11, q0 + (d - a00 * d), q1 - a10 * d


@njit(cache=True, fastmath=False, inline="always")
def apply_map(x, v, a00, a01, a10, a11, p0, p1):
    """The state after a step of :func:`step_map`."""
    return a00 * x + a01 * v + p0, a10 * x + a11 * v + p1


@njit(cache=True, fastmath=False, inline="always")
def frozen_rk4(x, v, h, c, d, k1, k2, k4, g1, g2, g4, f1, f2, f4):
    """One classical RK4 step of ``x'' = f - c x' - (k (x - d) - g)`` with ``k, g, f`` given at the
    start (1), middle (2) and end (4) of the step: one branch of the mesh force, frozen. Returns the
    state and the step's map (:func:`step_map`)."""
    a00, a01, a10, a11, p0, p1 = step_map(h, c, d, k1, k2, k4, f1 + g1, f2 + g2, f4 + g4)
    x1, v1 = apply_map(x, v, a00, a01, a10, a11, p0, p1)
    return x1, v1, a00, a01, a10, a11


@njit(cache=True, fastmath=False, inline="always")
def tangent_map(tangent, a00, a01, a10, a11):
    """Both columns of ``tangent`` through a step's tangent map (the linear part of :func:`step_map`)."""
    for col in range(2):
        dx, dv = tangent[0, col], tangent[1, col]
        tangent[0, col] = a00 * dx + a01 * dv
        tangent[1, col] = a10 * dx + a11 * dv


@njit(cache=True, fastmath=False, inline="always")
def near_kink(w0, w1, m0, m1, dz):
    """Whether a kink function with side distances ``w0, w1`` (>= 0 on the branch's side), end slopes
    ``m0, m1`` and change ``dz`` over the step may change sign: its Hermite cubic leaves the chord by
    at most ``(|m0 - dz| + |m1 - dz|) / 4``."""
    return min(w0, w1) <= 0.25 * (abs(m0 - dz) + abs(m1 - dz))


@njit(cache=True, fastmath=False, inline="always")
def _cubic(c0, c1, c2, c3, u):
    return c0 + u * (c1 + u * (c2 + u * c3))


@njit(cache=True, fastmath=False, inline="always")
def _newton(w0, c1, c2, c3, lo, hi, wlo, whi):
    """The root of the cubic ``w0 + c1 u + c2 u^2 + c3 u^3`` in its monotone bracket [lo, hi]
    (``wlo >= 0 > whi``): Newton's iteration kept inside the bracket (bisection where it leaves it),
    from the secant, to rounding."""
    u = lo + (hi - lo) * (wlo / (wlo - whi))
    for _ in range(64):
        w = _cubic(w0, c1, c2, c3, u)
        if w == 0.0:
            return u
        if w > 0.0:
            lo = u
        else:
            hi = u
        slope = c1 + u * (2.0 * c2 + 3.0 * c3 * u)
        nxt = u - w / slope if slope != 0.0 else 0.5 * (lo + hi)
        if not lo < nxt < hi:
            nxt = 0.5 * (lo + hi)
        if nxt == u or hi - lo <= 4e-16:
            return nxt
        u = nxt
    return u


@njit(cache=True, fastmath=False)
def first_root(z0, m0, z1, m1, sigma):
    """The first ``u`` in [0, 1] where the Hermite cubic ``z`` (``z(0) = z0``, ``z'(0) = m0``, ``z(1) = z1``,
    ``z'(1) = m1``) leaves the side ``sigma`` (+1: ``z > 0``), or -1 if it stays there.

    The start counts as on the side (a piece starts on its branch). The cubic's extrema split [0, 1]
    into monotone pieces; the first piece that ends off the side holds the root (:func:`_newton`).
    No array is allocated: this runs at every step near a kink.
    """
    w0 = max(sigma * z0, 0.0)
    w1 = sigma * z1
    p0 = sigma * m0
    p1 = sigma * m1
    d = w1 - w0
    if w1 > 0.0 and not near_kink(w0, w1, p0, p1, d):
        return -1.0
    c1, c2, c3 = p0, 3.0 * d - 2.0 * p0 - p1, p0 + p1 - 2.0 * d
    # w = w0 + u r(u) with r(u) = p0 (1 - u) + d u - c3 u (1 - u) >= min(p0, d) - max(c3, 0) / 4: no root
    # if that is positive (a piece that starts on the kink it has just crossed and moves away from it)
    if min(p0, d) > 0.25 * max(c3, 0.0):
        return -1.0
    # extrema e1 <= e2: roots of c1 + 2 c2 u + 3 c3 u^2 in (0, 1), in increasing order (1: none)
    e1, e2 = 1.0, 1.0
    qa, qb, qc = 3.0 * c3, 2.0 * c2, c1
    if qa == 0.0:
        if qb != 0.0:
            u = -qc / qb
            if 0.0 < u < 1.0:
                e1 = u
    else:
        disc = qb * qb - 4.0 * qa * qc
        if disc > 0.0:
            root = math.sqrt(disc)
            q = -0.5 * (qb + (root if qb >= 0.0 else -root))
            r1, r2 = q / qa, qc / q
            lo, hi = min(r1, r2), max(r1, r2)
            inner = 0.0 < hi < 1.0 and hi != lo
            if 0.0 < lo < 1.0:
                e1 = lo
                if inner:
                    e2 = hi
            elif inner:
                e1 = hi
    lo, wlo = 0.0, w0
    for hi in (e1, e2, 1.0):
        whi = w1 if hi == 1.0 else _cubic(w0, c1, c2, c3, hi)
        if whi < 0.0:
            return _newton(w0, c1, c2, c3, lo, hi, wlo, whi)
        if hi == 1.0:
            return -1.0
        lo, wlo = hi, whi
    return -1.0


# ---------------------------------------------------------------------------------------------------
# The seed model: K f(x)
# ---------------------------------------------------------------------------------------------------

@njit(cache=True, fastmath=False, inline="always")
def seed_branch(x, v, b):
    """+1 (``x > b``), -1 (``x < -b``) or 0 (dead zone); on a kink the branch the state moves into."""
    if x > b or (x == b and v > 0.0):
        return 1.0
    if x < -b or (x == -b and v < 0.0):
        return -1.0
    return 0.0


@njit(cache=True, fastmath=False, inline="always")
def seed_distance(x, r, b):
    """Distance of ``x`` to the kinks of branch ``r`` (>= 0 on the branch)."""
    return b - abs(x) if r == 0.0 else r * x - b


@njit(cache=True, fastmath=False)
def seed_pieces(x0, v0, x1, v1, t00, t01, t10, t11, h, ks, km, ke, fs, fm, fe, c, b, tangent, with_tangent):
    """A step in which a kink may be crossed: cut at every crossing (module docstring, move 3).

    ``(x1, v1)`` is the frozen step from ``(x0, v0)`` and ``t..`` its tangent map; returns the state
    at the end of the step, and advances ``tangent`` over the pieces when ``with_tangent``.
    """
    r = seed_branch(x0, v0, b)
    sa, xa, va = 0.0, x0, v0
    for crossing in range(MAX_CROSSINGS + 1):
        hp = (1.0 - sa) * h
        u, level = -1.0, 0.0
        if crossing < MAX_CROSSINGS:
            for side in (1.0, -1.0):  # the kinks at +b and -b
                if r == 0.0 or r == side:
                    sigma = -side if r == 0.0 else side
                    ui = first_root(xa - side * b, hp * va, x1 - side * b, hp * v1, sigma)
                    if ui >= 0.0 and (u < 0.0 or ui < u):
                        u, level = ui, side
        if u < 0.0:
            if with_tangent:
                tangent_map(tangent, t00, t01, t10, t11)
            return x1, v1
        s = sa + u * (1.0 - sa)
        on = 0.0 if r == 0.0 else 1.0
        if s > sa:
            sm = 0.5 * (sa + s)
            xa, va, p00, p01, p10, p11 = frozen_rk4(
                xa, va, (s - sa) * h, c, r * b, on * quad(ks, km, ke, sa), on * quad(ks, km, ke, sm),
                on * quad(ks, km, ke, s), 0.0, 0.0, 0.0, quad(fs, fm, fe, sa), quad(fs, fm, fe, sm), quad(fs, fm, fe, s))
            if with_tangent:
                tangent_map(tangent, p00, p01, p10, p11)
        r = level if r == 0.0 else 0.0
        sa = s
        if sa >= 1.0:
            return xa, va
        on = 0.0 if r == 0.0 else 1.0
        sm = 0.5 * (sa + 1.0)
        x1, v1, t00, t01, t10, t11 = frozen_rk4(
            xa, va, (1.0 - sa) * h, c, r * b, on * quad(ks, km, ke, sa), on * quad(ks, km, ke, sm), on * ke,
            0.0, 0.0, 0.0, quad(fs, fm, fe, sa), quad(fs, fm, fe, sm), fe)
    return x1, v1


SEED_MAP_ROWS = 10
"""Rows of a seed step-map table (:func:`seed_maps`): the linear part ``A`` (4 rows) and forced
response ``q`` (2) of the contact branches, which share them (they differ only in ``d = +-b``), then
the dead zone's ``a01, a11`` and ``q`` (4; its ``a00 = 1``, ``a10 = 0``)."""


@njit(cache=True, fastmath=False)
def seed_maps(table, c, b, out, l):
    """The seed model's step maps of every step into ``out[:, :, l]``: the numbers :func:`step_map`
    computes before the offset ``d`` enters. The contact branches ``x > b`` and ``x < -b`` have the
    same stiffness and forcing, so the same ``A`` and ``q``; the dead zone (``k = 0``) has
    ``a00 = 1``, ``a10 = 0`` exactly. Ten numbers per step instead of eighteen: the batch lanes read
    them at every step."""
    for j in range(table.shape[1]):
        h, f1, f2, f4 = table[0, j], table[4, j], table[5, j], table[6, j]
        k1, k2, k4 = table[1, j], table[2, j], table[3, j]
        out[0, j, l], out[2, j, l] = linear_rk4(1.0, 0.0, h, c, k1, k2, k4, 0.0, 0.0, 0.0)
        out[1, j, l], out[3, j, l] = linear_rk4(0.0, 1.0, h, c, k1, k2, k4, 0.0, 0.0, 0.0)
        out[4, j, l], out[5, j, l] = linear_rk4(0.0, 0.0, h, c, k1, k2, k4, f1, f2, f4)
        out[6, j, l], out[7, j, l] = linear_rk4(0.0, 1.0, h, c, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        out[8, j, l], out[9, j, l] = linear_rk4(0.0, 0.0, h, c, 0.0, 0.0, 0.0, f1, f2, f4)


@njit(cache=True, fastmath=False, inline="always")
def seed_frozen(x, v, h, maps, j, l, b):
    """Move 1 of a step of the seed model: the frozen step (from the tabulated step maps of
    :func:`seed_maps`), whether a kink may lie in it, and its tangent map. The same numbers as
    :func:`seed_step`'s frozen step (the offset ``d`` enters as in :func:`step_map`), and the same
    test. The branch is found with ``&``/``|`` (no short circuit), and the steps of both the contact
    and the dead-zone map are computed and one selected: a loop over lanes has no jump and
    vectorises (a selection between two loaded map numbers would become a gather)."""
    up = (x > b) | ((x == b) & (v > 0.0))
    down = (x < -b) | ((x == -b) & (v < 0.0))
    contact = up | down
    c00, c01, c10, c11 = maps[0, j, l], maps[1, j, l], maps[2, j, l], maps[3, j, l]
    z01, z11 = maps[6, j, l], maps[7, j, l]
    d = b if up else -b
    xc, vc = apply_map(x, v, c00, c01, c10, c11, maps[4, j, l] + (d - c00 * d), maps[5, j, l] - c10 * d)
    xz, vz = apply_map(x, v, 1.0, z01, 0.0, z11, maps[8, j, l] + (0.0 - 1.0 * 0.0), maps[9, j, l] - 0.0 * 0.0)
    x1 = xc if contact else xz
    v1 = vc if contact else vz
    dx = x1 - x
    bound = 0.25 * (abs(h * v - dx) + abs(h * v1 - dx))
    w_up, w_down, w_dead = min(x, x1) - b, -b - max(x, x1), b - max(abs(x), abs(x1))
    w = w_up if up else (w_down if down else w_dead)
    a00, a01 = (c00, c01) if contact else (1.0, z01)
    a10, a11 = (c10, c11) if contact else (0.0, z11)
    return x1, v1, w <= bound, a00, a01, a10, a11


@njit(cache=True, fastmath=False)
def seed_step(x, v, h, ks, km, ke, fs, fm, fe, c, b, tangent, with_tangent):
    """One step of the seed model with its kinks located (module docstring), its maps computed here."""
    r = seed_branch(x, v, b)
    on = 0.0 if r == 0.0 else 1.0
    x1, v1, a00, a01, a10, a11 = frozen_rk4(x, v, h, c, r * b, on * ks, on * km, on * ke, 0.0, 0.0, 0.0,
                                            fs, fm, fe)
    dx = x1 - x
    if near_kink(seed_distance(x, r, b), seed_distance(x1, r, b), h * v, h * v1, dx):
        return seed_pieces(x, v, x1, v1, a00, a01, a10, a11, h, ks, km, ke, fs, fm, fe, c, b, tangent,
                           with_tangent)
    if with_tangent:
        tangent_map(tangent, a00, a01, a10, a11)
    return x1, v1


@njit(cache=True, fastmath=False)
def _seed_period(x, v, table, maps, c, b, unused):
    """One mesh period of the seed model from its tabulated step maps."""
    for j in range(table.shape[1]):
        h = table[0, j]
        x1, v1, near, a00, a01, a10, a11 = seed_frozen(x, v, h, maps, j, 0, b)
        if near:
            x1, v1 = seed_pieces(x, v, x1, v1, a00, a01, a10, a11, h, table[1, j], table[2, j], table[3, j],
                                 table[4, j], table[5, j], table[6, j], c, b, unused, False)
        x, v = x1, v1
    return x, v


@njit(cache=True, fastmath=False, nogil=True)
def rk4_trajectory(table, c, b, x, v, transient, periods, record_all, bound, out_x, out_v):
    """Integrate one trajectory of the seed model; returns (x, v, period of divergence or -1).

    ``out_x``/``out_v`` get every step of the recorded periods plus the final state when
    ``record_all``, else the state at the start of every recorded period. The steps read their
    maps from a table made once (:func:`seed_maps`); recording every step is a separate loop, so the
    Poincare-only loop does nothing but step.
    """
    n = table.shape[1]
    maps = np.empty((SEED_MAP_ROWS, n, 1))
    seed_maps(table, c, b, maps, 0)
    unused = np.empty((2, 2))
    k = 0
    for p in range(transient + periods):
        if p >= transient and not record_all:
            out_x[p - transient] = x
            out_v[p - transient] = v
        if record_all and p >= transient:
            for j in range(n):
                out_x[k] = x
                out_v[k] = v
                k += 1
                h = table[0, j]
                x1, v1, near, a00, a01, a10, a11 = seed_frozen(x, v, h, maps, j, 0, b)
                if near:
                    x1, v1 = seed_pieces(x, v, x1, v1, a00, a01, a10, a11, h, table[1, j], table[2, j],
                                         table[3, j], table[4, j], table[5, j], table[6, j], c, b, unused, False)
                x, v = x1, v1
        else:
            x, v = _seed_period(x, v, table, maps, c, b, unused)
        if not (abs(x) < bound and abs(v) < bound):
            return x, v, p
    if record_all:
        out_x[k] = x
        out_v[k] = v
    return x, v, -1


# ---------------------------------------------------------------------------------------------------
# The pairs model: sum_j K_j g_j(x)
# ---------------------------------------------------------------------------------------------------

@njit(cache=True, fastmath=False, inline="always")
def pairs_branch(x, v, h, b, buf, j, l, slots):
    """The branch at the start of step ``j``: (coast, engaged-pairs bit mask); a state on a kink takes
    the branch it moves into (``buf[row, step, lane]`` a pairs table)."""
    if x < -b or (x == -b and v < 0.0):
        return True, 0
    mask = 0
    for s in range(slots):
        r = _ROWS + _SLOT_ROWS * s + 3
        e0, em, e1 = buf[r, j, l], buf[r + 1, j, l], buf[r + 2, j, l]
        if e0 < _IDLE:
            z = x - (b + e0)
            if z > 0.0 or (z == 0.0 and h * v - quad_slope(e0, em, e1, 0.0) > 0.0):
                mask |= 1 << s
    return False, mask


@njit(cache=True, fastmath=False, inline="always")
def pairs_coefficients(buf, j, l, slots, coast, mask, s):
    """``(k, g)`` of the branch at step fraction ``s`` (module docstring)."""
    k = quad(buf[1, j, l], buf[2, j, l], buf[3, j, l], s)
    if coast:
        return k, 0.0
    if mask == 0:
        return 0.0, 0.0
    missing, g = 0.0, 0.0
    for i in range(slots):
        r = _ROWS + _SLOT_ROWS * i
        kj = quad(buf[r, j, l], buf[r + 1, j, l], buf[r + 2, j, l], s)
        if mask & (1 << i):
            g += kj * quad(buf[r + 3, j, l], buf[r + 4, j, l], buf[r + 5, j, l], s)
        else:
            missing += kj
    return k - missing, g


@njit(cache=True, fastmath=False, inline="always")
def pairs_offset(coast, mask, b):
    return -b if coast else (0.0 if mask == 0 else b)


@njit(cache=True, fastmath=False, inline="always")
def pairs_map(sa, sb, h, c, b, buf, j, l, slots, coast, mask):
    """The step map (:func:`step_map`) of the step fraction [sa, sb] with a frozen branch."""
    sm = 0.5 * (sa + sb)
    k1, g1 = pairs_coefficients(buf, j, l, slots, coast, mask, sa)
    k2, g2 = pairs_coefficients(buf, j, l, slots, coast, mask, sm)
    k4, g4 = pairs_coefficients(buf, j, l, slots, coast, mask, sb)
    f1 = quad(buf[4, j, l], buf[5, j, l], buf[6, j, l], sa)
    f2 = quad(buf[4, j, l], buf[5, j, l], buf[6, j, l], sm)
    f4 = quad(buf[4, j, l], buf[5, j, l], buf[6, j, l], sb)
    return step_map((sb - sa) * h, c, pairs_offset(coast, mask, b), k1, k2, k4, f1 + g1, f2 + g2, f4 + g4)


@njit(cache=True, fastmath=False, inline="always")
def pairs_piece(x, v, sa, sb, h, c, b, buf, j, l, slots, coast, mask):
    """RK4 over the step fraction [sa, sb] with a frozen branch; returns the state and the piece's
    tangent map (as :func:`frozen_rk4`)."""
    a00, a01, a10, a11, p0, p1 = pairs_map(sa, sb, h, c, b, buf, j, l, slots, coast, mask)
    x1, v1 = apply_map(x, v, a00, a01, a10, a11, p0, p1)
    return x1, v1, a00, a01, a10, a11


@njit(cache=True, fastmath=False)
def pairs_pieces(x0, v0, x1, v1, t00, t01, t10, t11, c, b, buf, j, l, slots, tangent, with_tangent, near):
    """:func:`seed_pieces` for the pairs model: kinks at ``x = -b`` and every ``x = b + e_j(s)``.

    ``near`` (:func:`pairs_frozen`) has the bits of the kinks the frozen step may cross; the first
    search looks for roots of those only (a kink whose test passed has no root in the step: skipping
    it changes no number), the searches after a crossing at every kink of the new branch.
    """
    h = buf[0, j, l]
    coast, mask = pairs_branch(x0, v0, h, b, buf, j, l, slots)
    sa, xa, va = 0.0, x0, v0
    search = near
    for crossing in range(MAX_CROSSINGS + 1):
        hp = (1.0 - sa) * h
        span = 1.0 - sa
        u, flips, flip_coast = -1.0, 0, False
        if crossing < MAX_CROSSINGS:
            if (coast or mask == 0) and search & (1 << slots):  # the coast kink x = -b
                sigma = -1.0 if coast else 1.0
                u = first_root(xa + b, hp * va, x1 + b, hp * v1, sigma)
                flip_coast = u >= 0.0
            if not coast:
                for i in range(slots):
                    r = _ROWS + _SLOT_ROWS * i + 3
                    e0, em, e1 = buf[r, j, l], buf[r + 1, j, l], buf[r + 2, j, l]
                    if e0 < _IDLE and search & (1 << i):
                        sigma = 1.0 if mask & (1 << i) else -1.0
                        ui = first_root(xa - (b + quad(e0, em, e1, sa)), hp * va - span * quad_slope(e0, em, e1, sa),
                                        x1 - (b + e1), hp * v1 - span * quad_slope(e0, em, e1, 1.0), sigma)
                        if ui >= 0.0:
                            if u < 0.0 or ui < u:
                                u, flips, flip_coast = ui, 1 << i, False
                            elif ui == u:
                                flips |= 1 << i
        search = -1
        if u < 0.0:
            if with_tangent:
                tangent_map(tangent, t00, t01, t10, t11)
            return x1, v1
        s = sa + u * span
        if s > sa:
            xa, va, p00, p01, p10, p11 = pairs_piece(xa, va, sa, s, h, c, b, buf, j, l, slots, coast, mask)
            if with_tangent:
                tangent_map(tangent, p00, p01, p10, p11)
        if flip_coast:
            coast = not coast
        mask ^= flips
        sa = s
        if sa >= 1.0:
            return xa, va
        x1, v1, t00, t01, t10, t11 = pairs_piece(xa, va, sa, 1.0, h, c, b, buf, j, l, slots, coast, mask)
    return x1, v1


@njit(cache=True, fastmath=False, inline="always")
def pairs_band(e0, em, e1):
    """How far the quadratic ``b + e_j(s)`` through the tabulated ``e0, em, e1`` may leave its chord over
    the step: the bound of :func:`near_kink`, ``(|e'(0) - de| + |e'(1) - de|) / 4`` with ``de = e1 - e0``
    (zero for a constant separation)."""
    de = e1 - e0
    return 0.25 * (abs(quad_slope(e0, em, e1, 0.0) - de) + abs(quad_slope(e0, em, e1, 1.0) - de))


@njit(cache=True, fastmath=False, inline="always")
def pairs_frozen(x, v, c, b, buf, j, l, slots, maps, keys):
    """Move 1 of a step of the pairs model: the frozen step, the kinks it may cross, and its tangent
    map.

    The kink function of slot ``i`` is ``z = X - (b + e_i)``, and the bound of :func:`near_kink` is
    linear in the end slopes and the change of what it bounds, so ``z`` leaves its chord by at most
    the bound of ``X`` (the state's Hermite cubic; :func:`near_kink`) plus that of ``b + e_i``
    (:func:`pairs_band`). A kink is near when its function comes that close to 0 at either end; with
    every ``e_i`` constant (and with every ``e_i = 0``: the seed's) this is :func:`near_kink`'s test
    of each kink. Returns the bits of the near kinks (``1 << i`` for slot ``i``, ``1 << slots`` for
    the coast kink ``x = -b``; 0: none).

    The step map of the branch is kept in ``maps[:, j, l]`` with its branch ``keys[j, l]``
    (``2 mask + coast``; -1: none yet) and computed again only when the branch at step ``j`` differs
    from the one kept: a trajectory meets few branches at a step, so almost every step reads its map.
    """
    h = buf[0, j, l]
    coast, mask = pairs_branch(x, v, h, b, buf, j, l, slots)
    key = 2 * mask + (1 if coast else 0)
    if keys[j, l] != key:
        m = pairs_map(0.0, 1.0, h, c, b, buf, j, l, slots, coast, mask)
        for q in range(6):
            maps[q, j, l] = m[q]
        keys[j, l] = key
    a00, a01, a10, a11 = maps[0, j, l], maps[1, j, l], maps[2, j, l], maps[3, j, l]
    x1, v1 = apply_map(x, v, a00, a01, a10, a11, maps[4, j, l], maps[5, j, l])
    m0, m1, dx = h * v, h * v1, x1 - x
    bound = 0.25 * (abs(m0 - dx) + abs(m1 - dx))
    near = 0
    if coast or mask == 0:
        sigma = -1.0 if coast else 1.0
        if not (sigma * (x + b) > bound and sigma * (x1 + b) > bound):
            near |= 1 << slots
    if not coast:
        for i in range(slots):
            r = _ROWS + _SLOT_ROWS * i + 3
            e0, em, e1 = buf[r, j, l], buf[r + 1, j, l], buf[r + 2, j, l]
            if e0 < _IDLE:
                sigma = 1.0 if mask & (1 << i) else -1.0
                band = bound + pairs_band(e0, em, e1)
                if not (sigma * (x - (b + e0)) > band and sigma * (x1 - (b + e1)) > band):
                    near |= 1 << i
    return x1, v1, near, a00, a01, a10, a11


@njit(cache=True, fastmath=False, inline="always")
def pairs_step(x, v, c, b, buf, j, l, slots, maps, keys, tangent, with_tangent):
    """One step of the pairs model with its kinks located (module docstring); ``maps, keys`` as
    :func:`pairs_frozen`."""
    x1, v1, near, a00, a01, a10, a11 = pairs_frozen(x, v, c, b, buf, j, l, slots, maps, keys)
    if near:
        return pairs_pieces(x, v, x1, v1, a00, a01, a10, a11, c, b, buf, j, l, slots, tangent, with_tangent,
                            near)
    if with_tangent:
        tangent_map(tangent, a00, a01, a10, a11)
    return x1, v1


pairs_pieces_inline = njit(cache=True, fastmath=False, inline="always")(pairs_pieces.py_func)


@njit(cache=True, fastmath=False, inline="always")
def pairs_step_inlined(x, v, c, b, buf, j, l, slots, maps, keys, tangent, with_tangent):
    """:func:`pairs_step` with :func:`pairs_pieces` inlined as well: for the kernels whose slot count is
    a constant (:func:`_pairs_tabulated`, the per-slot Lyapunov periods), where the cut's loops over
    the slots then unroll; the same numbers."""
    x1, v1, near, a00, a01, a10, a11 = pairs_frozen(x, v, c, b, buf, j, l, slots, maps, keys)
    if near:
        return pairs_pieces_inline(x, v, x1, v1, a00, a01, a10, a11, c, b, buf, j, l, slots, tangent,
                                    with_tangent, near)
    if with_tangent:
        tangent_map(tangent, a00, a01, a10, a11)
    return x1, v1


@njit(cache=True, fastmath=False, nogil=True)
def pairs_trajectory(table, c, b, x, v, transient, periods, record_all, bound, out_x, out_v):
    """:func:`rk4_trajectory` for the pairs model (``table`` from :func:`pair_step_table`)."""
    n = table.shape[1]
    slots = (table.shape[0] - _ROWS) // _SLOT_ROWS
    buf = table.reshape((table.shape[0], n, 1))
    maps = np.empty((6, n, 1))
    keys = np.full((n, 1), -1, dtype=np.int64)
    unused = np.empty((2, 2))
    k = 0
    for p in range(transient + periods):
        if p >= transient and not record_all:
            out_x[p - transient] = x
            out_v[p - transient] = v
        for j in range(n):
            if record_all and p >= transient:
                out_x[k] = x
                out_v[k] = v
                k += 1
            x, v = pairs_step(x, v, c, b, buf, j, 0, slots, maps, keys, unused, False)
        if not (abs(x) < bound and abs(v) < bound):
            return x, v, p
    if record_all:
        out_x[k] = x
        out_v[k] = v
    return x, v, -1


# ---------------------------------------------------------------------------------------------------
# Pairs batch lanes: every branch a step can take, tabulated at item load
# ---------------------------------------------------------------------------------------------------

_LANE_SLOT_ROWS = 3
"""Rows per pair slot in a lane step table: ``b + e_j`` at the start and end of the step, and the bound
of :func:`pairs_band`."""

PAIRS_PASS_SLOTS = 6
"""The largest slot count with a vectorised lane pass (:func:`pairs_lanes`); more slots step each lane
with :func:`pairs_step`."""

PAIRS_LANES = 16
"""Lanes of a block of the pairs batch kernel (:func:`_pairs_tabulated`), a constant of its
vectorised pass. Its lane step tables take ``8 n (7 + 9 S) PAIRS_LANES`` bytes (0.57 MB at 3 slots and
130 steps), within the L2 cache of a core."""


@njit(cache=True)
def pairs_lane_rows(slots):
    """Rows of a lane step table of ``slots`` pair slots (:func:`pairs_lane_table`)."""
    return 7 + 6 * slots + _LANE_SLOT_ROWS * slots


@njit(cache=True, fastmath=False)
def pairs_lane_table(buf, c, b, slots, out, l):
    """Everything the vectorised pass of :func:`pairs_lanes` reads at a step, for lane ``l``
    (``buf[:, :, l]`` its pairs step table, :func:`pair_step_table`) into ``out[j, row * lanes + l]``
    (``lanes = buf.shape[2]``; the layout :func:`_pairs_tabulated` reads).

    Away from a tie (``x = b + e_j(0)`` for an engaged-or-not slot, or ``x = -b``) the engaged slots
    at the start of a step are ``{j : x > b + e_j(0)}`` (:func:`pairs_branch`): the first ``m`` slots
    in the order of their thresholds ``b + e_j(0)``, for the count ``m`` of thresholds below ``x``. A
    step therefore takes one of ``slots + 2`` branches (coast, or ``m = 0 .. slots`` engaged), and
    their step maps (:func:`pairs_map`, the same numbers :func:`pairs_step` computes) are tabulated
    here, each number once:

    * row 0: ``h``;
    * rows 1-4: ``a01, a11, p0, p1`` of no slot engaged (``k = 0``: ``a00 = 1``, ``a10 = 0`` exactly,
      as the seed's dead zone, :func:`seed_maps`);
    * rows ``6 m - 1`` to ``6 m + 4``: the six numbers of ``m = 1 .. slots - 1`` engaged;
    * rows ``6 slots - 1`` to ``6 slots + 6``: ``A`` (four numbers) shared by the coast branch and every
      slot engaged (both have ``k = K``: no ``K_j`` is missing; they differ in ``d`` and ``g`` only, as
      the seed's contact branches), then ``p`` of every slot engaged, then ``p`` of the coast branch;
    * per slot ``i`` at ``6 slots + 7 + 3 i``: ``b + e_i(0)``, ``b + e_i(1)`` and :func:`pairs_band`.

    A slot out of contact (:data:`OUT_OF_CONTACT`) gets infinite thresholds and a zero band: it never
    engages and is never near. The maps of counts beyond the slots in contact cannot be taken and hold
    the last one's.
    """
    n, lanes = buf.shape[1], buf.shape[2]
    order = np.empty(slots, dtype=np.int64)
    thresholds = np.empty(slots)
    shared = 6 * slots - 1
    for j in range(n):
        h = buf[0, j, l]
        out[j, l] = h
        active = 0
        for i in range(slots):
            r = _ROWS + _SLOT_ROWS * i + 3
            e0, em, e1 = buf[r, j, l], buf[r + 1, j, l], buf[r + 2, j, l]
            q = (6 * slots + 7 + _LANE_SLOT_ROWS * i) * lanes + l
            if e0 < _IDLE:
                active += 1
                thresholds[i] = b + e0
                out[j, q], out[j, q + lanes] = b + e0, b + e1
                out[j, q + 2 * lanes] = pairs_band(e0, em, e1)
            else:
                thresholds[i] = np.inf
                out[j, q], out[j, q + lanes], out[j, q + 2 * lanes] = np.inf, np.inf, 0.0
        for i in range(slots):  # insertion sort of the slots by threshold
            k = i
            while k > 0 and thresholds[order[k - 1]] > thresholds[i]:
                order[k] = order[k - 1]
                k -= 1
            order[k] = i
        mask = 0
        for m in range(slots + 1):
            if 0 < m <= active:
                mask |= 1 << order[m - 1]
            a = pairs_map(0.0, 1.0, h, c, b, buf, j, l, slots, False, mask)
            if m == 0:
                out[j, lanes + l], out[j, 2 * lanes + l] = a[1], a[3]
                out[j, 3 * lanes + l], out[j, 4 * lanes + l] = a[4], a[5]
            elif m < slots:
                for q in range(6):
                    out[j, (6 * m - 1 + q) * lanes + l] = a[q]
            else:
                out[j, (shared + 4) * lanes + l], out[j, (shared + 5) * lanes + l] = a[4], a[5]
        a = pairs_map(0.0, 1.0, h, c, b, buf, j, l, slots, True, 0)
        for q in range(4):
            out[j, (shared + q) * lanes + l] = a[q]
        out[j, (shared + 6) * lanes + l], out[j, (shared + 7) * lanes + l] = a[4], a[5]


# ---------------------------------------------------------------------------------------------------
# Batch lanes
# ---------------------------------------------------------------------------------------------------

@njit(cache=True, fastmath=False, parallel=True)
def rk4_lanes(tables, c, b, x0, v0, schedule, continuation, width, transient, periods, bound, poincare, final,
              status):
    """Integrate many trajectories, ``width`` of them side by side in every inner loop.

    ``schedule[lane, stage]`` is the item a lane integrates at each stage (-1: idle). Under
    ``continuation`` a lane's next item starts from the final state of its previous one, so a lane is
    a continuation chain; otherwise every item starts from its own initial state. Lanes are grouped
    in blocks of ``width``; the blocks run in parallel. Within a block every step is two loops over
    the lanes: the frozen steps (move 1 of the module docstring, one vectorisable loop over contiguous
    buffers), then the few lanes near a kink cut their step (:func:`seed_pieces`, reading the lane's
    step-table column at the step from one cache line); each lane is the
    single trajectory of :func:`rk4_trajectory` bit for bit. A block of one lane (one continuation
    chain) runs the single trajectory's loop (:func:`_seed_period`) instead.
    """
    n_lanes, n_stages = schedule.shape
    n = tables.shape[2]
    n_blocks = (n_lanes + width - 1) // width
    for blk in prange(n_blocks):
        hs = np.zeros((n, width))  # the step lengths, contiguous over the lanes for the frozen pass
        rows = np.zeros((width, n, _ROWS + 1))  # a lane's step-table column, padded to 8 doubles: one cache line
        maps = np.zeros((SEED_MAP_ROWS, n, width))
        idle = np.zeros((_ROWS, n))
        cb = np.zeros(width)
        bb = np.zeros(width)
        x = np.zeros(width)
        v = np.zeros(width)
        xs = np.zeros(width)
        vs = np.zeros(width)
        near = np.zeros(width, dtype=np.bool_)
        unused = np.empty((2, 2))
        items = np.full(width, -1)
        for s in range(n_stages):
            for l in range(width):
                lane = blk * width + l
                item = schedule[lane, s] if lane < n_lanes else -1
                items[l] = item
                if item >= 0:
                    for j in range(n):
                        hs[j, l] = tables[item, 0, j]
                        for r in range(_ROWS):
                            rows[l, j, r] = tables[item, r, j]
                    cb[l] = c[item]
                    bb[l] = b[item]
                    seed_maps(tables[item], c[item], b[item], maps, l)
                    if s == 0 or not continuation:
                        x[l] = x0[item]
                        v[l] = v0[item]
                else:
                    # An idle lane takes zero-length steps (identity maps): its state stays finite and unchanged,
                    # in the middle of a dead zone of half-width 1 (never near a kink, so never cut).
                    hs[:, l] = 0.0
                    rows[l] = 0.0
                    seed_maps(idle, 0.0, 0.0, maps, l)
                    bb[l] = 1.0
                    x[l] = 0.0
                    v[l] = 0.0
            for p in range(transient + periods):
                if p >= transient:
                    for l in range(width):
                        if items[l] >= 0:
                            poincare[items[l], p - transient, 0] = x[l]
                            poincare[items[l], p - transient, 1] = v[l]
                if width == 1:  # one chain: the single trajectory's loop
                    if items[0] >= 0:
                        x[0], v[0] = _seed_period(x[0], v[0], tables[items[0]], maps, cb[0], bb[0], unused)
                else:
                    for j in range(n):
                        n_near = 0
                        for l in range(width):
                            xl, vl = x[l], v[l]
                            xs[l], vs[l] = xl, vl
                            x1, v1, near_l, _, _, _, _ = seed_frozen(xl, vl, hs[j, l], maps, j, l, bb[l])
                            x[l], v[l] = x1, v1
                            near[l] = near_l
                            n_near += near_l
                        if n_near:
                            for l in range(width):
                                if near[l]:
                                    t = rows[l, j]
                                    x[l], v[l] = seed_pieces(xs[l], vs[l], x[l], v[l], 1.0, 0.0, 0.0, 1.0, t[0], t[1],
                                                             t[2], t[3], t[4], t[5], t[6], cb[l], bb[l], unused, False)
                for l in range(width):
                    if items[l] >= 0 and not (abs(x[l]) < bound and abs(v[l]) < bound):
                        status[items[l]] = p
                        items[l] = -1
                        hs[:, l] = 0.0
                        rows[l] = 0.0
                        seed_maps(idle, 0.0, 0.0, maps, l)
                        bb[l] = 1.0
                        x[l] = 0.0
                        v[l] = 0.0
            for l in range(width):
                if items[l] >= 0:
                    final[items[l], 0] = x[l]
                    final[items[l], 1] = v[l]


@njit(cache=True, fastmath=False, parallel=True)
def _pairs_lanes_stepwise(tables, c, b, x0, v0, schedule, continuation, width, transient, periods, bound, poincare,
                          final, status):
    """:func:`pairs_lanes` with every lane stepped by :func:`pairs_step` (one chain, or more slots than
    :data:`PAIRS_PASS_SLOTS`)."""
    n_lanes, n_stages = schedule.shape
    rows, n = tables.shape[1], tables.shape[2]
    slots = (rows - _ROWS) // _SLOT_ROWS
    n_blocks = (n_lanes + width - 1) // width
    for blk in prange(n_blocks):
        buf = np.zeros((rows, n, width))
        maps = np.zeros((6, n, width))
        keys = np.full((n, width), -1, dtype=np.int64)
        cb = np.zeros(width)
        bb = np.zeros(width)
        x = np.zeros(width)
        v = np.zeros(width)
        unused = np.empty((2, 2))
        items = np.full(width, -1)
        for s in range(n_stages):
            for l in range(width):
                lane = blk * width + l
                item = schedule[lane, s] if lane < n_lanes else -1
                items[l] = item
                if item >= 0:
                    for r in range(rows):
                        for j in range(n):
                            buf[r, j, l] = tables[item, r, j]
                    cb[l] = c[item]
                    keys[:, l] = -1
                    bb[l] = b[item]
                    if s == 0 or not continuation:
                        x[l] = x0[item]
                        v[l] = v0[item]
                else:
                    buf[:, :, l] = 0.0
                    for r in range(_ROWS + 3, rows, _SLOT_ROWS):
                        buf[r:r + 3, :, l] = OUT_OF_CONTACT
                    keys[:, l] = -1
                    x[l] = 0.0
                    v[l] = 0.0
            for p in range(transient + periods):
                if p >= transient:
                    for l in range(width):
                        if items[l] >= 0:
                            poincare[items[l], p - transient, 0] = x[l]
                            poincare[items[l], p - transient, 1] = v[l]
                for j in range(n):
                    for l in range(width):
                        x[l], v[l] = pairs_step(x[l], v[l], cb[l], bb[l], buf, j, l, slots, maps, keys, unused, False)
                for l in range(width):
                    if items[l] >= 0 and not (abs(x[l]) < bound and abs(v[l]) < bound):
                        status[items[l]] = p
                        items[l] = -1
                        buf[:, :, l] = 0.0
                        for r in range(_ROWS + 3, rows, _SLOT_ROWS):
                            buf[r:r + 3, :, l] = OUT_OF_CONTACT
                        keys[:, l] = -1
                        x[l] = 0.0
                        v[l] = 0.0
            for l in range(width):
                if items[l] >= 0:
                    final[items[l], 0] = x[l]
                    final[items[l], 1] = v[l]


@njit(cache=True, fastmath=False)
def pairs_idle(buf, steps, l, slots):
    """Lane ``l`` idle: zero-length steps out of contact (identity maps; its state stays finite)."""
    buf[:, :, l] = 0.0
    for r in range(_ROWS + 3, buf.shape[0], _SLOT_ROWS):
        buf[r:r + 3, :, l] = OUT_OF_CONTACT
    pairs_lane_table(buf, 0.0, 1.0, slots, steps, l)


@njit(cache=True, fastmath=False, inline="always")
def pairs_lane_pass(steps, j, lanes, slots, x_, v_, bb, xs, vs, flags, a_, with_map):
    """Step ``j`` of the vectorised pass of :func:`_pairs_tabulated` over the ``lanes`` lanes of a block
    (``lanes`` and ``slots`` constants of the caller, ``steps`` the block's lane step tables of
    :func:`pairs_lane_table`); returns the count of lanes that are near a kink or on a tie.

    Every lane's frozen step is written over ``x_, v_``, its start into ``xs, vs``, and ``flags`` set
    (:func:`_pairs_tabulated`). With ``with_map`` (a constant) the step's tangent map ``A`` of every
    lane goes into ``a_[0:4, l]`` (``a00, a01, a10, a11``), as the weighted sum of every branch's with
    weight 1 for the lane's (exact, the sign of a zero aside; a selection of loaded numbers would be a
    gather): for the tangent vectors of :mod:`hcrgear.analysis.lyapunov`.
    """
    base = 6 * slots + 7
    shared = 6 * slots - 1
    sr = _LANE_SLOT_ROWS
    coast_bit = float(1 << slots)
    n_near = 0
    for l in range(lanes):
        x, v, bl = x_[l], v_[l], bb[l]
        h = steps[j, l]
        coast = (x < -bl) | ((x == -bl) & (v < 0.0))
        count = 0.0
        tie = not (abs(x) < np.inf)
        for i in range(slots):
            t0 = steps[j, (base + sr * i) * lanes + l]
            count += 1.0 if x > t0 else 0.0
            tie = tie | (x == t0)
        # every branch's step, then the lane's one selected (a selection of the loaded map
        # numbers would be a gather, and the pass would not vectorise)
        r = lanes + l
        x1, v1 = apply_map(x, v, 1.0, steps[j, r], 0.0, steps[j, r + lanes], steps[j, r + 2 * lanes],
                           steps[j, r + 3 * lanes])
        for m in range(1, slots):
            r = (6 * m - 1) * lanes + l
            xm, vm = apply_map(x, v, steps[j, r], steps[j, r + lanes], steps[j, r + 2 * lanes],
                               steps[j, r + 3 * lanes], steps[j, r + 4 * lanes], steps[j, r + 5 * lanes])
            x1 = xm if count == m else x1
            v1 = vm if count == m else v1
        r = shared * lanes + l
        ax = steps[j, r] * x + steps[j, r + lanes] * v
        av = steps[j, r + 2 * lanes] * x + steps[j, r + 3 * lanes] * v
        x1 = ax + steps[j, r + 4 * lanes] if count == slots else x1
        v1 = av + steps[j, r + 5 * lanes] if count == slots else v1
        x1 = ax + steps[j, r + 6 * lanes] if coast else x1
        v1 = av + steps[j, r + 7 * lanes] if coast else v1
        if with_map:  # the step's tangent map: the weighted sum of the candidates (weight 1: the branch's)
            w = 0.0 if coast else (1.0 if count == 0.0 else 0.0)
            a00, a01, a10, a11 = w, w * steps[j, lanes + l], 0.0, w * steps[j, 2 * lanes + l]
            for m in range(1, slots):
                w = 0.0 if coast else (1.0 if count == m else 0.0)
                r = (6 * m - 1) * lanes + l
                a00 += w * steps[j, r]
                a01 += w * steps[j, r + lanes]
                a10 += w * steps[j, r + 2 * lanes]
                a11 += w * steps[j, r + 3 * lanes]
            w = 1.0 if coast or count == slots else 0.0
            r = shared * lanes + l
            a_[0, l] = a00 + w * steps[j, r]
            a_[1, l] = a01 + w * steps[j, r + lanes]
            a_[2, l] = a10 + w * steps[j, r + 2 * lanes]
            a_[3, l] = a11 + w * steps[j, r + 3 * lanes]
        m0, m1, dx = h * v, h * v1, x1 - x
        reach = 0.25 * (abs(m0 - dx) + abs(m1 - dx))
        sigma = -1.0 if coast else 1.0
        far = (sigma * (x + bl) > reach) & (sigma * (x1 + bl) > reach)
        bits = 0.0 if far or not (coast | (count == 0.0)) else coast_bit
        for i in range(slots):
            q = (base + sr * i) * lanes + l
            t0, t1, band = steps[j, q], steps[j, q + lanes], reach + steps[j, q + 2 * lanes]
            sigma = 1.0 if x > t0 else -1.0
            far = (sigma * (x - t0) > band) & (sigma * (x1 - t1) > band)
            bits += 0.0 if far or coast else float(1 << i)
        x_[l], v_[l], xs[l], vs[l] = x1, v1, x, v
        flags[l] = -1.0 if tie else bits
        n_near += (bits != 0.0) | tie
    return n_near


@njit(cache=True, fastmath=False, inline="always")
def pairs_block(lanes, n, rows, slots):
    """The work arrays of a block of ``lanes`` pairs lanes over ``n`` steps of a ``rows``-row step table:
    ``buf[row, step, lane]`` (a lane's step column contiguous: the near lanes read it whole), the lane
    step tables ``steps`` (:func:`pairs_lane_table`), the step-map cache ``maps, keys``
    (:func:`pairs_frozen`), and per lane ``c``, ``b`` (1: an idle lane's dead zone), the state ``x, v``,
    the frozen step's start ``xs, vs`` and ``flags`` (:func:`pairs_lane_pass`)."""
    buf = np.zeros((lanes, n, rows)).transpose((2, 1, 0))
    steps = np.zeros((n, pairs_lane_rows(slots) * lanes))
    maps = np.zeros((6, n, lanes))
    keys = np.full((n, lanes), -1, dtype=np.int64)
    return (buf, steps, maps, keys, np.zeros(lanes), np.ones(lanes), np.zeros(lanes), np.zeros(lanes),
            np.zeros(lanes), np.zeros(lanes), np.zeros(lanes))


@njit(cache=True, fastmath=False, inline="always")
def pairs_load(tables, item, c, b, buf, steps, cb, bb, l, slots):
    """Item ``item`` (its step table ``tables[item]``, damping ``c`` and half backlash ``b``) into lane
    ``l`` of a block (:func:`pairs_block`), with its lane step table."""
    for r in range(tables.shape[1]):
        for j in range(tables.shape[2]):
            buf[r, j, l] = tables[item, r, j]
    cb[l] = c
    bb[l] = b
    pairs_lane_table(buf, c, b, slots, steps, l)


@njit(cache=True, fastmath=False, inline="always")
def pairs_retire(buf, steps, keys, bb, x_, v_, l, slots):
    """Lane ``l`` idle from now on (its item diverged or is done): at rest in its dead zone."""
    bb[l] = 1.0
    pairs_idle(buf, steps, l, slots)
    keys[:, l] = -1
    x_[l] = 0.0
    v_[l] = 0.0


@functools.cache
def _pairs_tabulated(slots: int):
    """The block kernel of :func:`pairs_lanes` for ``slots`` pair slots (1 to :data:`PAIRS_PASS_SLOTS`),
    made (and compiled, or loaded from numba's cache) for the slot counts that are used only.

    The lanes run in blocks of :data:`PAIRS_LANES` (the blocks ``first, first + stride, ...``: the
    kernel releases the GIL, and :func:`pairs_lanes` runs one share in each thread); every step is one
    vectorised pass over the lanes of a block (:func:`pairs_lane_pass`, inlined), then the few near
    lanes are cut at their kinks by :func:`pairs_pieces`, inlined (or, on a tie, redone by
    :func:`pairs_step`). An idle lane sits at rest in its dead zone (``b = 1``), far from every kink.

    Inlined into the kernel, with the slot count a constant, the pass and the cut take half the time
    they take as calls (the near lanes' calls of :func:`pairs_pieces` were half the batch's time).
    Numba's parallel loop would compile this kernel in twice the time (about 150 s against 75 s on
    a cold cache, on the 2-core machine), hence the threads.

    The pass reads the lane step tables of :func:`pairs_lane_table`, made at item load. The slot count
    and the lane count are constants here: the loops over the slots unroll, the loop over the lanes is
    innermost, and every row of the lane step table ``steps[j, row * lanes + l]`` is a constant offset
    from the others (LLVM then checks one table against the lane arrays, not each row: with a row
    stride known only at run time it gives up vectorising).

    For every lane the pass counts the thresholds below ``x``; the branch is that count's, or the coast
    branch (:func:`pairs_lane_table`). It applies every branch's tabulated map to the state and selects
    the step of the lane's branch (no jump: selecting the loaded map numbers instead would make LLVM
    gather them, and the pass would not vectorise), then runs :func:`pairs_frozen`'s kink tests with
    the same numbers. The frozen step's end is written over ``x, v``, the start into ``xs, vs``, and
    ``flags`` set: 0 where the lane is far from every kink (its new state is then :func:`pairs_step`'s
    bit for bit: same branch, map, arithmetic and tests), the bits of the near kinks
    (:func:`pairs_frozen`) where it is near one (:func:`pairs_pieces` from the frozen step, as
    :func:`pairs_step`), -1 where the step must be
    redone by :func:`pairs_step` from its start: a state on a tie (``x = b + e_j(0)``, where
    :func:`pairs_branch` may engage the slot and the branch need not be a count's; such a lane has a
    zero side distance and is always near) or not finite.
    """
    lanes = PAIRS_LANES

    @njit(cache=True, fastmath=False, nogil=True)
    def kernel(tables, c, b, x0, v0, schedule, continuation, transient, periods, bound, poincare, final, status,
               first, stride):
        n_lanes, n_stages = schedule.shape
        rows, n = tables.shape[1], tables.shape[2]
        n_blocks = (n_lanes + lanes - 1) // lanes
        for blk in range(first, n_blocks, stride):
            buf, steps, maps, keys, cb, bb, x_, v_, xs, vs, flags = pairs_block(lanes, n, rows, slots)
            unused = np.empty((2, 2))
            items = np.full(lanes, -1)
            for s in range(n_stages):
                for l in range(lanes):
                    lane = blk * lanes + l
                    item = schedule[lane, s] if lane < n_lanes else -1
                    items[l] = item
                    keys[:, l] = -1
                    if item >= 0:
                        pairs_load(tables, item, c[item], b[item], buf, steps, cb, bb, l, slots)
                        if s == 0 or not continuation:
                            x_[l] = x0[item]
                            v_[l] = v0[item]
                    else:
                        bb[l] = 1.0
                        pairs_idle(buf, steps, l, slots)
                        x_[l] = 0.0
                        v_[l] = 0.0
                for p in range(transient + periods):
                    if p >= transient:
                        for l in range(lanes):
                            if items[l] >= 0:
                                poincare[items[l], p - transient, 0] = x_[l]
                                poincare[items[l], p - transient, 1] = v_[l]
                    for j in range(n):
                        n_near = pairs_lane_pass(steps, j, lanes, slots, x_, v_, bb, xs, vs, flags, unused, False)
                        if n_near:
                            for l in range(lanes):
                                if flags[l] > 0.0:
                                    x_[l], v_[l] = pairs_pieces_inline(xs[l], vs[l], x_[l], v_[l], 1.0, 0.0, 0.0, 1.0,
                                                                        cb[l], bb[l], buf, j, l, slots, unused, False,
                                                                        int(flags[l]))
                                elif flags[l] < 0.0:
                                    x_[l], v_[l] = pairs_step(xs[l], vs[l], cb[l], bb[l], buf, j, l, slots, maps, keys,
                                                              unused, False)
                    for l in range(lanes):
                        if items[l] >= 0 and not (abs(x_[l]) < bound and abs(v_[l]) < bound):
                            status[items[l]] = p
                            items[l] = -1
                            pairs_retire(buf, steps, keys, bb, x_, v_, l, slots)
                for l in range(lanes):
                    if items[l] >= 0:
                        final[items[l], 0] = x_[l]
                        final[items[l], 1] = v_[l]

    return kernel


def run_shares(kernel, args: tuple) -> None:
    """``kernel(*args, first, stride)`` in one Python thread per numba thread, each thread running the
    blocks ``first, first + stride, ...`` (a ``nogil`` block kernel whose shares touch disjoint items)."""
    threads = get_num_threads()
    with ThreadPoolExecutor(threads) as pool:
        list(pool.map(lambda first: kernel(*args, first, threads), range(threads)))


def pairs_lanes(tables, c, b, x0, v0, schedule, continuation, width, transient, periods, bound, poincare, final,
                status) -> None:
    """:func:`rk4_lanes` for the pairs model (``tables[item]`` from :func:`pair_step_table`).

    With enough lanes to give every thread a full block of :data:`PAIRS_LANES` and at most
    :data:`PAIRS_PASS_SLOTS` slots the lanes run in such blocks (:func:`_pairs_tabulated`: every
    branch's step map tabulated at item load, one vectorised pass per step; the blocks shared among
    numba's number of threads, one share per Python thread); otherwise (a few continuation chains: one
    block would leave the other cores idle) every lane is stepped by :func:`pairs_step` in
    ``width``-lane blocks (:func:`_pairs_lanes_stepwise`). Either way each lane is
    :func:`pairs_trajectory` bit for bit.
    """
    if schedule.shape[0] >= PAIRS_LANES * get_num_threads() and table_slots(tables) <= PAIRS_PASS_SLOTS:
        run_shares(_pairs_tabulated(table_slots(tables)),
                   (tables, c, b, x0, v0, schedule, continuation, transient, periods, bound, poincare, final, status))
    else:
        _pairs_lanes_stepwise(tables, c, b, x0, v0, schedule, continuation, width, transient, periods, bound,
                              poincare, final, status)


def run_lanes(tables, c, b, x0, v0, schedule, continuation, width, transient, periods, bound, poincare, final,
              status) -> None:
    """The batch kernel of the tables' mesh model (:func:`rk4_lanes` or :func:`pairs_lanes`), same arguments."""
    kernel = pairs_lanes if table_slots(tables) else rk4_lanes
    kernel(tables, c, b, x0, v0, schedule, continuation, width, transient, periods, bound, poincare, final, status)
