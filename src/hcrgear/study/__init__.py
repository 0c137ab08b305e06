"""Orchestration of the physics: the seed's study (Table 2), parameter sweeps, their patterns.

- :mod:`~hcrgear.study.table2`: the seed's study end to end (:func:`run_study`, :class:`StudyResult`);
- :mod:`~hcrgear.study.pattern`: the Table 2 pattern as conditions on verdicts, the operating point;
- :mod:`~hcrgear.study.summary`: the study's results as plain values and as one Dataset;
- :mod:`~hcrgear.study.monitoring`: condition indicators and detectability per wear state and load;
- :mod:`~hcrgear.study.cache`: the calibration cache (wear states computed once for the same inputs);
- :mod:`~hcrgear.study.warmup`: the numba kernels compiled in child processes on the first study;
- :mod:`~hcrgear.study.sweep`: grids over the dynamic parameters and wear, chunked, resumable, on Dask.

The study holds no physics of its own and writes no result files (:mod:`hcrgear.report` does); the
calibration cache keeps wear states in the user's cache folder.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submodules=["sweep"],
    submod_attrs={
        "table2": ["Cell", "QUICK_MONITOR", "QUICK_STUDY", "QUICK_WEAR", "StudyResult", "run_studies", "run_study"],
        "pattern": ["CONDITIONS", "CONDITION_TEXT", "MOTION_CODES", "SEED_CYCLES", "choose_operating_point",
                    "frequency_ranges", "pattern_conditions"],
        "summary": ["step_check_text", "summary", "to_dataset"],
        "warmup": ["compile_kernels", "kernels_cached"],
        "cache": ["CACHE_ENV", "CachedWear", "cache_folder", "cached_wear_states", "clear_cache", "wear_key"],
    },
)
