"""Lyapunov spectra of many items (``lyapunov_batch``), seed and pairs mesh models, against an older tree.

Run::

    PYTHONPATH=src python bench/bench_lyapunov.py                  # this tree
    PYTHONPATH=src python bench/bench_lyapunov.py --before main    # and an older tree, alternately

The case of ``bench/bench_pairs.py``: the Table 1 pair worn for 1e7 cycles at 200 N m (contact-basis
calibration of the defaults), a frequency sweep of 200 values at Fm 0.04 (worn pairs lose contact),
(100 transient + 300 averaged) periods x 128 steps, fresh starts from the static equilibrium, both
mesh models on the same wear state. The state and its two tangent vectors are integrated; the time is
the best of 3 alternated runs. ``--before REV`` runs the same on the ``src/`` of ``REV`` in its own
process and numba cache (compiled before timing), the two processes alternating twice, and checks that
both trees give the same exponents bit for bit.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from _baseline import alternate
from bench_pairs import VALUES, meshes

STEPS, TRANSIENT, PERIODS = 128, 100, 300


def measure() -> dict:
    """Best wall seconds of each model's spectra (3 alternated runs), and the exponents' checksum."""
    from hcrgear.analysis.lyapunov import lyapunov_batch
    from hcrgear.dynamics import DynamicParameters, parameter_sweep

    models = dict(zip(("seed", "pairs"), meshes()))
    sweep = parameter_sweep(DynamicParameters(mean_force=0.04), "frequency", np.linspace(0.3, 3.0, VALUES))
    for mesh in models.values():  # compile (or load the cache): the measured call, untimed
        lyapunov_batch(mesh, sweep, PERIODS, STEPS, TRANSIENT)
    best, exponents = {name: np.inf for name in models}, {}
    for _ in range(3):
        for name, mesh in models.items():
            start = time.perf_counter()
            spectrum = lyapunov_batch(mesh, sweep, PERIODS, STEPS, TRANSIENT)
            best[name] = min(best[name], time.perf_counter() - start)
            exponents[name] = spectrum.exponents.tolist()
    return {**best, "exponents": exponents}


def report(label: str, best: dict) -> None:
    steps = VALUES * (TRANSIENT + PERIODS) * STEPS
    print(label)
    for name in ("seed", "pairs"):
        print(f"  {name:<6} {best[name]:8.3f} s  {steps / best[name] / 1e6:7.1f} M steps/s (state + 2 tangent vectors)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--before", help="also time the src/ of this commit, alternately with this tree")
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.json:
        print(json.dumps(measure()))
        return
    if not args.before:
        report("this tree", measure())
        return
    rounds = alternate(__file__, args.before)
    best = {label: {key: min(r[key] for r in runs) for key in ("seed", "pairs")} for label, runs in rounds.items()}
    for label, result in best.items():
        report(label, result)
    old, new = best[args.before], best["this tree"]
    same = rounds[args.before][0]["exponents"] == rounds["this tree"][0]["exponents"]
    print(f"this tree / {args.before}: seed {old['seed'] / new['seed']:.2f}x, pairs {old['pairs'] / new['pairs']:.2f}x "
          f"as fast; the same exponents bit for bit: {same}")


if __name__ == "__main__":
    main()
