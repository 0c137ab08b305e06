"""Compile the numba kernels ahead, in child processes, while the first study calibrates the wear.

The kernels are compiled on first use and kept in numba's cache (``cache=True``: index files
``*.nbi`` in the ``__pycache__`` folders next to the installed modules, or a per-user folder where
those are not writable). The first ``hcrgear study`` after an install would compile them one after
the other, in the middle of its run. :func:`start` runs the parts of :func:`compile_kernels`
(:data:`PARTS`) in child processes instead, one per core (:func:`groups`), so that the compilation
overlaps the geometry and the wear calibration and fills every core, and :func:`finish` waits for
them before the dynamics start: the study then loads the compiled kernels from the cache. Nothing is
started when the cache already holds them (:func:`kernels_cached`).

Measured on the 2-core machine, on a fresh cache, each part in its own process one after the other
(CPU seconds): seed 31, pairs-verdict 77, pairs-continuation 33, seed-lanes 7, pairs-batch 69,
pairs-lyapunov 37. Before the lanes kernels joined the warm-up, one process compiled the first three
parts in 149 s and the study compiled the pairs batch kernel itself (64 s).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent.parent
PARTS = ("seed", "pairs-verdict", "pairs-continuation", "seed-lanes", "pairs-batch", "pairs-lyapunov")
"""The parts of :func:`compile_kernels`; the last three serve batches with a full block of lanes for every
thread only (:func:`parts`)."""

KERNELS = {
    "seed": (("dynamics", "kernels.rk4_lanes"), ("dynamics", "kernels.rk4_trajectory"),
             ("analysis", "lyapunov._benettin_batch"), ("analysis", "lyapunov._benettin"),
             ("analysis", "poincare._leaders")),
    "pairs-verdict": (("dynamics", "kernels.pairs_trajectory"), ("analysis", "lyapunov._pairs_advance.locals.advance")),
    "pairs-continuation": (("dynamics", "kernels._pairs_lanes_stepwise"),),
    "seed-lanes": (("analysis", "lyapunov._seed_lanes"),),
    "pairs-batch": (("dynamics", "kernels._pairs_tabulated.locals.kernel"),),
    "pairs-lyapunov": (("analysis", "lyapunov._pairs_lanes.locals.kernel"),),
}
"""(subpackage, module.function) of the kernels each part compiles (their cache index files are checked)."""


def parts(lyapunov_items: int, fresh_items: int = 0, steps: int = 0) -> tuple[str, ...]:
    """The parts a study needs whose largest Lyapunov batch has ``lyapunov_items`` items of ``steps``
    RK4 steps each (periods x steps per period) and whose largest batch of fresh starts
    ``fresh_items`` items: the Lyapunov lanes where :func:`hcrgear.analysis.lyapunov.lanes_used`
    says so, the pairs batch kernel where a batch gives every thread a full block (``hcrgear study
    --quick``: 96 items of 328 x 128 steps, too few for the lanes, and its trajectories in
    continuation chains only: none)."""
    from numba import get_num_threads

    from ..analysis.lyapunov import lanes_used
    from ..dynamics.kernels import PAIRS_LANES

    wanted = {"seed-lanes": lanes_used(lyapunov_items, steps, 1, 0),
              "pairs-batch": fresh_items >= PAIRS_LANES * get_num_threads(),
              "pairs-lyapunov": lanes_used(lyapunov_items, steps, 1, 3)}
    return tuple(part for part in PARTS if wanted.get(part, True))


def kernels_cached(wanted: tuple[str, ...] = PARTS) -> bool:
    """Whether numba's cache next to the modules holds an index of every kernel of the ``wanted`` parts
    (:data:`KERNELS`)."""
    return all(any((_PACKAGE / sub / "__pycache__").glob(f"{name}-*.nbi"))
               for part in wanted for sub, name in KERNELS[part])


def compile_kernels(part: str | None = None) -> None:
    """Compile (or load) every kernel a study uses, by running each path of the study on a tiny input;
    ``part`` (one of :data:`PARTS`) only that path's kernels.

    * ``seed``: the seed model's continued bifurcation diagram (the batched RK4 lanes and the batched
      Lyapunov exponents) and one verdict (the single-trajectory RK4, the Benettin exponents, the
      Poincare clusters), with 100 mesh periods of 16 steps;
    * ``pairs-continuation`` and ``pairs-verdict``: the same for the pairs model;
    * ``seed-lanes``, ``pairs-batch`` and ``pairs-lyapunov``: the seed model's Lyapunov exponents in
      lanes (:func:`hcrgear.analysis.lyapunov.lyapunov_batch`), the pairs model's batch kernel of
      fresh starts (:func:`hcrgear.dynamics.kernels.pairs_lanes`) and its exponents in lanes, each
      with a full block of lanes for every thread (the exponents with just the steps the lanes need).

    The types are those of the study, so that the compiled signatures are the ones it loads. The pair
    mesh has three slots, the slot count of every pair with a contact ratio between 2 and 3 (the
    high-contact-ratio pairs hcrgear is for): the pairs model's Lyapunov periods and batch kernel are
    compiled per slot count.
    """
    import numpy as np
    from numba import get_num_threads

    from ..analysis.bifurcation import bifurcation_diagram
    from ..analysis.lyapunov import LANES_MIN_STEPS, lyapunov_batch
    from ..analysis.verdict import classify
    from ..dynamics import DynamicParameters, parameter_sweep, simulate_batch
    from ..dynamics.kernels import MAX_LANES, PAIRS_LANES
    from ..gears.periodic import PairMesh, PeriodicStiffness

    seed = PeriodicStiffness.constant(1.0)
    pairs = PairMesh(stiffness=(PeriodicStiffness.constant(1.0 / 3.0),) * 3,
                     separation=(PeriodicStiffness.constant(0.0),) * 3)
    base = DynamicParameters()
    for name in PARTS if part is None else (part,):
        stiffness = seed if name == "seed" else pairs
        if name in ("seed", "pairs-continuation"):
            bifurcation_diagram(stiffness, base, "frequency", [0.9, 1.1], periods=100, transient_periods=0,
                                steps_per_period=16, continuation=True)
        if name in ("seed", "pairs-verdict"):
            classify(stiffness, base, periods=100, transient_periods=0, max_periods=100, steps_per_period=16)
        lanes = (MAX_LANES if name == "seed-lanes" else PAIRS_LANES) * get_num_threads()
        sweep = parameter_sweep(base, "frequency", np.linspace(0.9, 1.1, lanes))
        if name == "pairs-batch":
            simulate_batch(pairs, sweep, 2, 16, 1)
        if name in ("seed-lanes", "pairs-lyapunov"):  # just enough steps for the lanes (a fraction of a second)
            periods = -(-LANES_MIN_STEPS // (lanes * 16))
            lyapunov_batch(seed if name == "seed-lanes" else pairs, sweep, periods, 16, 0)


def groups(wanted: tuple[str, ...], cores: int) -> tuple[tuple[str, ...], ...]:
    """The ``wanted`` parts for each compiling process on ``cores`` cores: one process per part when
    there are cores for all, all in one on a single core, else two of about the same cost (the CPU
    seconds of the module docstring): the pairs model's batch and Lyapunov lanes in one, or without
    the batch kernel its verdict and Lyapunov lanes, and the rest in the other. Parts that share
    kernels stay together where they can (a kernel that two processes call is compiled in both)."""
    if cores >= len(wanted):
        return tuple((part,) for part in wanted)
    if cores == 1:
        return (wanted,)
    other = ("pairs-batch", "pairs-lyapunov") if "pairs-batch" in wanted else ("pairs-verdict", "pairs-lyapunov")
    other = tuple(part for part in wanted if part in other)
    return tuple(part for part in wanted if part not in other), other


def start(lyapunov_items: int, fresh_items: int = 0, steps: int = 0) -> list[subprocess.Popen]:
    """Start the :func:`parts` of :func:`compile_kernels` that a study needs (its largest batches, as
    :func:`parts`), in child processes (:func:`groups` for this machine's cores), unless the kernels
    are cached; the processes (none when cached)."""
    wanted = parts(lyapunov_items, fresh_items, steps)
    if kernels_cached(wanted):
        return []
    code = "from hcrgear.study.warmup import compile_kernels\nfor part in {!r}: compile_kernels(part)"
    return [subprocess.Popen([sys.executable, "-c", code.format(group)], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL) for group in groups(wanted, os.cpu_count() or 1)]


def finish(processes: list[subprocess.Popen]) -> None:
    """Wait for the compiling processes (a failure there only means the study compiles for itself)."""
    for process in processes:
        process.wait()


__all__ = ["KERNELS", "PARTS", "compile_kernels", "finish", "groups", "kernels_cached", "parts", "start"]
