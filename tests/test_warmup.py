"""The kernels compiled ahead in child processes on the first study (hcrgear.study.warmup)."""

import os

import pytest

from hcrgear.study import warmup


def test_the_cache_check_reads_the_index_files(tmp_path, monkeypatch):
    monkeypatch.setattr(warmup, "_PACKAGE", tmp_path)
    assert not warmup.kernels_cached()
    kernels = [kernel for part in warmup.PARTS for kernel in warmup.KERNELS[part]]
    for sub, name in kernels[:-1]:
        (tmp_path / sub / "__pycache__").mkdir(parents=True, exist_ok=True)
        (tmp_path / sub / "__pycache__" / f"{name}-71.py311.nbi").write_bytes(b"")
    assert not warmup.kernels_cached()  # one kernel is still missing
    assert warmup.kernels_cached(warmup.PARTS[:3])  # but not one the parts without lanes need
    assert warmup.start(12) == []  # small batches: nothing to compile, no process
    sub, name = kernels[-1]
    (tmp_path / sub / "__pycache__" / f"{name}-62.py311.nbi").write_bytes(b"")
    assert warmup.kernels_cached()
    assert warmup.start(1088, 1088, 10**6) == []


def test_the_warm_up_compiles_what_a_study_loads(tmp_path, monkeypatch):
    """After compile_kernels every kernel of a study has its index in numba's cache next to the module."""
    warmup.compile_kernels()
    assert warmup.kernels_cached()


def test_a_started_warm_up_finishes(monkeypatch):
    """One process per group of parts for this machine's cores, and every one of them succeeds."""
    monkeypatch.setattr(warmup, "kernels_cached", lambda wanted: False)
    processes = warmup.start(1088, 1088, 10**6)
    warmup.finish(processes)
    assert len(processes) == len(warmup.groups(warmup.PARTS, os.cpu_count() or 1))
    assert [process.returncode for process in processes] == [0] * len(processes)


def test_the_lanes_kernels_are_compiled_for_large_batches_only():
    from numba import get_num_threads

    from hcrgear.analysis.lyapunov import LANES_MIN_STEPS
    from hcrgear.dynamics.kernels import MAX_LANES, PAIRS_LANES

    threads = get_num_threads()
    long = LANES_MIN_STEPS  # steps per item: any full block is enough work
    assert warmup.parts(12, 12, long) == warmup.PARTS[:3]
    assert warmup.parts(96, 0, 328 * 128) == warmup.PARTS[:3]  # hcrgear study --quick: too little work
    assert warmup.parts(PAIRS_LANES * threads, 0, long) == (*warmup.PARTS[:3], "pairs-lyapunov")
    assert warmup.parts(MAX_LANES * threads, 0, long) == (*warmup.PARTS[:3], "seed-lanes", "pairs-lyapunov")
    assert warmup.parts(MAX_LANES * threads, PAIRS_LANES * threads, long) == warmup.PARTS


@pytest.mark.parametrize("cores", [1, 2, 3, 4, 6, 8])
@pytest.mark.parametrize("items", [(12, 0, 100), (96, 0, 10**6), (1088, 1088, 10**6)])
def test_every_part_is_compiled_once_whatever_the_cores(cores, items):
    wanted = warmup.parts(*items)
    groups = warmup.groups(wanted, cores)
    assert sorted(part for group in groups for part in group) == sorted(wanted)
    assert len(groups) == (len(wanted) if cores >= len(wanted) else min(cores, 2))
