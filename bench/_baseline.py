"""Running a command of an older tree beside this one, for the benchmarks that compare before and after.

``source`` unpacks a commit's ``src/`` with ``git archive`` (the repository is untouched), ``run``
times a Python command with that ``src/`` first on the path, ``alternate`` runs a benchmark script's
``--json`` measurement on this tree and an older one in turn, ``startup`` gives the warm medians of
``hcrgear --help`` and ``hcrgear geometry``.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from io import BytesIO
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def source(commit: str, folder: Path) -> Path:
    """The ``src/`` of ``commit`` unpacked in ``folder`` (``git archive``: the repository is untouched)."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", "--format=tar", commit, "src"], check=True,
                             capture_output=True).stdout
    with tarfile.open(fileobj=BytesIO(archive)) as tar:
        tar.extractall(folder, filter="data")
    return folder / "src"


def run(src: Path, args: list[str], cwd: Path) -> tuple[float, str]:
    """Wall seconds and standard output of ``python args`` with ``src`` on the path."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    start = time.perf_counter()
    done = subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, check=True)
    return time.perf_counter() - start, done.stdout


def alternate(script: str, before: str, rounds: int = 2) -> dict[str, list[dict]]:
    """``python script --json`` (its last line: a JSON object) on this tree's ``src/`` and on the ``src/``
    of ``before``, each in its own process and numba cache, in turn ``rounds`` times; the results per
    tree (labels ``"this tree"`` and ``before``)."""
    with tempfile.TemporaryDirectory(prefix="hcrgear-bench-") as tmp:
        trees = {"this tree": ROOT / "src", before: source(before, Path(tmp))}
        results = {label: [] for label in trees}
        for _ in range(rounds):
            for label, src in trees.items():
                results[label].append(json.loads(run(src, [script, "--json"], ROOT)[1].splitlines()[-1]))
    return results


def startup(src: Path, cwd: Path, repeat: int) -> dict[str, float]:
    """Median wall seconds of ``hcrgear --help`` and ``hcrgear geometry`` over ``repeat`` warm runs."""
    out = {}
    for name, args in (("help", ["-m", "hcrgear", "--help"]), ("geometry", ["-m", "hcrgear", "geometry"])):
        run(src, args, cwd)  # warm: bytecode and the OS's file cache
        out[name] = statistics.median(run(src, args, cwd)[0] for _ in range(repeat))
    return out
