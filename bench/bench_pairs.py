"""The pairs batch kernel against the seed batch kernel on the same worn mesh, in the same run.

Run::

    PYTHONPATH=src python bench/bench_pairs.py                  # this tree
    PYTHONPATH=src python bench/bench_pairs.py --before b37eabd # and an older tree, alternately

The Table 1 pair worn for 1e7 cycles at 200 N m (k_w = 2.83e-17 m^2/N, the contact-basis calibration
of the defaults, 8 increments), a frequency sweep of 200 values x (200 transient + 300 recorded)
periods x 128 steps, fresh starts, both models on the same wear state (``seed``: K = sum K_j;
``pairs``: K_j and e_j per slot). The runs alternate (seed, pairs, seed, pairs, ...) so that the load
of a shared machine falls on both alike; the best of each is kept. Target (issue 10): pairs >= 50 % of
the seed's trajectory-steps per second.

``--before REV`` also runs the same measurement on the ``src/`` of ``REV`` (``git archive`` into a
temporary folder, its own process and numba cache, compiled before timing), the two processes
alternating twice; each tree's best is kept, and the pairs kernel of this tree is compared with the
older one's.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from _baseline import alternate

STEPS, TRANSIENT, PERIODS, VALUES = 128, 200, 300, 200


def meshes():
    from hcrgear.config import GearPairConfig
    from hcrgear.dynamics.units import minimum_backlash
    from hcrgear.gears.geometry import gear_pair
    from hcrgear.wear import normal_load, wear_history

    pair = gear_pair(GearPairConfig())
    result = wear_history(pair, normal_load(pair, 200.0), 2.83e-17, [1e7], increments=8)
    mean = result.unworn.mesh.mean
    worn = result.state(1e7).mesh
    pairs = worn.pair_mesh(mean, minimum_backlash(pair.centre_distance, pair.driving.module))
    return worn.excitation(mean), pairs


def measure() -> dict:
    """Best wall seconds of the seed and the pairs batch (3 alternated runs each), and the slot count."""
    from hcrgear.dynamics import DynamicParameters, parameter_sweep, simulate_batch

    seed, pairs = meshes()
    sweep = parameter_sweep(DynamicParameters(mean_force=0.04), "frequency", np.linspace(0.3, 3.0, VALUES))
    for mesh in (seed, pairs):  # compile (or load the cache)
        simulate_batch(mesh, sweep[:40], 2, STEPS, 1)
    best = {"seed": np.inf, "pairs": np.inf}
    for _ in range(3):
        for name, mesh in (("seed", seed), ("pairs", pairs)):
            start = time.perf_counter()
            simulate_batch(mesh, sweep, PERIODS, STEPS, TRANSIENT)
            best[name] = min(best[name], time.perf_counter() - start)
    return {**best, "slots": pairs.slots}


def report(label: str, best: dict) -> None:
    steps = VALUES * (TRANSIENT + PERIODS) * STEPS
    print(label)
    for name in ("seed", "pairs"):
        print(f"  {name:<6} {best[name]:8.3f} s  {steps / best[name] / 1e6:7.1f} M trajectory-steps/s")
    print(f"  pairs / seed rate: {best['seed'] / best['pairs']:.2f} (target >= 0.50), slots: {best['slots']}")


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
    best = {label: {key: min(r[key] for r in runs) for key in runs[0]} for label, runs in rounds.items()}
    for label, result in best.items():
        report(label, result)
    print(f"pairs batch, this tree / {args.before}: {best[args.before]['pairs'] / best['this tree']['pairs']:.2f}x "
          f"as fast; seed batch {best[args.before]['seed'] / best['this tree']['seed']:.2f}x")


if __name__ == "__main__":
    main()
