"""Compile the numba kernels ahead, in a second process, while the first study calibrates the wear.

The kernels are compiled on first use and kept in numba's cache (``cache=True``: index files
``*.nbi`` in the ``__pycache__`` folders next to the installed modules, or a per-user folder where
those are not writable). The first ``hcrgear study`` after an install would compile them one after
the other, in the middle of its run (about 30 s of CPU on the 2-core machine). :func:`start` runs
:func:`compile_kernels` in a child process instead, so that the compilation overlaps the geometry and
the wear calibration (one core each), and :func:`finish` waits for it before the dynamics start: the
study then loads the compiled kernels from the cache. Nothing is started when the cache already
holds them (:func:`kernels_cached`).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent.parent
KERNELS = (("dynamics", "kernels.rk4_lanes"), ("dynamics", "kernels.rk4_trajectory"),
           ("dynamics", "kernels._pairs_lanes_stepwise"), ("dynamics", "kernels.pairs_trajectory"),
           ("analysis", "lyapunov._benettin_batch"), ("analysis", "lyapunov._benettin"),
           ("analysis", "lyapunov._pairs_advance.locals.advance"), ("analysis", "poincare._leaders"))
"""(subpackage, module.function) of the kernels a study compiles (their cache index files are checked)."""


def kernels_cached() -> bool:
    """Whether numba's cache next to the modules holds an index of every kernel of :data:`KERNELS`."""
    return all(any((_PACKAGE / sub / "__pycache__").glob(f"{name}-*.nbi")) for sub, name in KERNELS)


def compile_kernels() -> None:
    """Compile (or load) every kernel a study uses, by running each path of the study on a tiny input.

    For each mesh model, a continued bifurcation diagram (the batched RK4 lanes and the batched
    Lyapunov exponents) and one verdict (the single-trajectory RK4, the Benettin exponents, the
    Poincare clusters) with 100 mesh periods of 16 steps: the types are those of the study, so that the
    compiled signatures are the ones it loads. The pair mesh has three slots, the slot count of every
    pair with a contact ratio between 2 and 3 (the high-contact-ratio pairs hcrgear is for): the pairs
    model's Lyapunov periods are compiled per slot count.
    """
    from ..analysis.bifurcation import bifurcation_diagram
    from ..analysis.verdict import classify
    from ..dynamics import DynamicParameters
    from ..gears.periodic import PairMesh, PeriodicStiffness

    seed = PeriodicStiffness.constant(1.0)
    pairs = PairMesh(stiffness=(PeriodicStiffness.constant(1.0 / 3.0),) * 3,
                     separation=(PeriodicStiffness.constant(0.0),) * 3)
    base = DynamicParameters()
    for stiffness in (seed, pairs):
        bifurcation_diagram(stiffness, base, "frequency", [0.9, 1.1], periods=100, transient_periods=0,
                            steps_per_period=16, continuation=True)
        classify(stiffness, base, periods=100, transient_periods=0, max_periods=100, steps_per_period=16)


def start() -> subprocess.Popen | None:
    """Start :func:`compile_kernels` in a child process unless the kernels are cached; the process or None."""
    if kernels_cached():
        return None
    code = "from hcrgear.study.warmup import compile_kernels; compile_kernels()"
    return subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def finish(process: subprocess.Popen | None) -> None:
    """Wait for the compiling process (a failure there only means the study compiles for itself)."""
    if process is not None:
        process.wait()


__all__ = ["KERNELS", "compile_kernels", "finish", "kernels_cached", "start"]
