"""The kernels compiled ahead in a second process on the first study (hcrgear.study.warmup)."""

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
    """One process per part, and every one of them succeeds."""
    monkeypatch.setattr(warmup, "kernels_cached", lambda: False)
    processes = warmup.start()
    warmup.finish(processes)
    assert len(processes) == len(warmup.PARTS)
    assert [process.returncode for process in processes] == [0] * len(warmup.PARTS)
