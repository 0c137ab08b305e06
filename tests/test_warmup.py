"""The kernels compiled ahead in child processes on the first study (hcrgear.study.warmup)."""

import os

import pytest

from hcrgear.study import warmup


def test_the_cache_check_reads_the_index_files(tmp_path, monkeypatch):
    monkeypatch.setattr(warmup, "_PACKAGE", tmp_path)
    assert not warmup.kernels_cached()
    for sub, name in warmup.KERNELS[:-1]:
        (tmp_path / sub / "__pycache__").mkdir(parents=True, exist_ok=True)
        (tmp_path / sub / "__pycache__" / f"{name}-71.py311.nbi").write_bytes(b"")
    assert not warmup.kernels_cached()  # one kernel is still missing
    sub, name = warmup.KERNELS[-1]
    (tmp_path / sub / "__pycache__" / f"{name}-62.py311.nbi").write_bytes(b"")
    assert warmup.kernels_cached()
    assert warmup.start() == []  # nothing to compile: no process


def test_the_warm_up_compiles_what_a_study_loads(tmp_path, monkeypatch):
    """After compile_kernels every kernel of a study has its index in numba's cache next to the module."""
    warmup.compile_kernels()
    assert warmup.kernels_cached()


def test_a_started_warm_up_finishes(monkeypatch):
    """One process per group of parts for this machine's cores, and every one of them succeeds."""
    monkeypatch.setattr(warmup, "kernels_cached", lambda: False)
    processes = warmup.start()
    warmup.finish(processes)
    assert len(processes) == len(warmup.groups(os.cpu_count() or 1))
    assert [process.returncode for process in processes] == [0] * len(processes)


@pytest.mark.parametrize("cores", [1, 2, 3, 4, 5, 8])
def test_every_part_is_compiled_once_whatever_the_cores(cores):
    groups = warmup.groups(cores)
    assert sorted(part for group in groups for part in group) == sorted(warmup.PARTS)
    assert len(groups) == min(cores, len(warmup.PARTS)) or (1 < cores < len(warmup.PARTS) and len(groups) == 2)
