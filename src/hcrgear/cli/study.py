"""``hcrgear study``: the seed's study end to end (geometry, wear, stiffness loss, Table 2, report)."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from ..errors import ParameterError
from .common import (
    ConfigOption,
    ForceOption,
    JsonOption,
    NoCacheOption,
    STUDY_FLAGS,
    WORN_PAIR_FLAGS,
    app,
    config_overrides,
    console,
    emit_json,
    flag_group,
    resolve,
    table,
)
from .simulate import DYNAMIC_FLAGS

STUDY_DYNAMIC_FLAGS = {k: DYNAMIC_FLAGS[k] for k in ("damping_ratio", "half_backlash", "excitation_amplitude",
                                                    "excitation_phase_deg", "steps_per_period",
                                                    "characteristic_length_um", "mesh_model")}
"""The ``[dynamics]`` entries the study reads (frequency, load and records come from ``[study]``)."""

PATTERN_TEXT = (
    "The seed's pattern (its Table 2) as five conditions at one frequency: "
    "L0 light load, no wear: periodic or quasi-periodic; L1 light load, 2e6 cycles: chaotic; "
    "L2 light load, 6e6 cycles: periodic or quasi-periodic; L3 light load, 1e7 cycles: chaotic; "
    "H heavy load: the same period-n motion in every wear state. "
    "'full pattern' lists the frequencies where all five hold; 'relaxed' those where only the seed's "
    "qualitative claim holds (at light load the motion changes with wear and is chaotic in a worn "
    "state; H at heavy load)."
)


def _ranges(ranges) -> str:
    return ", ".join(f"{lo:.3g}-{hi:.3g}" if lo != hi else f"{lo:.3g}" for lo, hi in ranges) or "nowhere"


def print_summary(table_data: dict, report_path: Path) -> None:
    """The console summary: contact ratio, stiffness loss per wear state, Table 2 and the pattern."""
    from ..study import step_check_text

    console.print(f"contact ratio eps = {table_data['contact_ratio']:.4f}")
    console.print(table("Mean mesh stiffness per wear state", ["wear cycles N", "mean K (N/m)", "loss (%)"],
                        [[f"{s['cycles']:.3g}", f"{s['mean_stiffness_N_per_m']:.6g}",
                          f"{s['stiffness_loss_percent']:.3f}"] for s in table_data["wear_states"]]))
    op = table_data["operating_point"]
    speed = f" ({op['speed_rpm']:.5g} rpm)" if "speed_rpm" in op else ""
    console.print(table(f"Table 2 ({table_data.get('mesh_model', 'seed')} mesh model): verdict at "
                        f"omega_h/omega_n = {op['frequency']:.4g}{speed}",
                        ["load Fm", "torque (N m)", "cycles N", "verdict", "lambda1 (1/tau)", "lambda1, 2x steps",
                         "step check", "map verdict"],
                        [[f"{c['load']:g}", f"{c.get('torque_nm', float('nan')):.4g}", f"{c['cycles']:.3g}",
                          c["verdict"], f"{c['lyapunov_steps']:+.2e}", f"{c['lyapunov_double_steps']:+.2e}", step_check_text(c),
                          c["map_verdict"]] for c in table_data["table2"]]))
    models = table_data.get("models", {})
    if len(models) > 1:
        names = list(models)
        rows = [[f"{c['load']:g}", f"{c['cycles']:.3g}", *[models[m]["table2"][i]["verdict"] for m in names]]
                for i, c in enumerate(models[names[0]]["table2"])]
        rows.append(["operating wh", "", *[f"{models[m]['operating_point']['frequency']:.4g}" for m in names]])
        rows.append(["pattern", "", *["holds" if models[m]["pattern"]["holds_at_operating_point"] else "does not hold"
                                      for m in names]])
        rows.append(["full pattern on the map", "", *[_ranges(models[m]["pattern"]["strict_ranges"]) for m in names]])
        rows.append(["relaxed on the map", "", *[_ranges(models[m]["pattern"]["relaxed_ranges"]) for m in names]])
        console.print(table("Mesh models side by side (each at its own operating point)",
                            ["load Fm", "cycles N", *[f"{m} verdict" for m in names]], rows))
    loaded = [[f"{s['cycles']:.3g}", f"{e['torque_nm']:.4g}", f"{e['contact_stiffness_N_per_m']['mean']:.5g}",
               f"{e['pairs_in_contact_mean']:.3f}", f"{e['transmission_error_um']['peak_to_peak']:.4g}"]
              for s in table_data["wear_states"] for e in s.get("loaded", [])]
    if loaded:
        console.print(table("Loaded mesh per wear state and load (quasi-static)",
                            ["cycles N", "torque (N m)", "contact K (N/m)", "pairs in contact", "TE p-p (um)"], loaded))
    p = table_data["pattern"]
    met = op.get("conditions_met_on_map", {})
    console.print(f"seed pattern at the operating point: {'holds' if p['holds_at_operating_point'] else 'does not hold'} "
                  f"({op['score']}/{op['of']} conditions on the map"
                  + (f": {', '.join(c for c, ok in met.items() if ok) or 'none'} met" if met else "") + ")")
    console.print(f"full pattern on the map: {_ranges(p['strict_ranges'])}; relaxed: {_ranges(p['relaxed_ranges'])}")
    console.print(PATTERN_TEXT, style="dim")
    console.print(f"report written to {report_path}")


@app.command("study")
@flag_group(WORN_PAIR_FLAGS, "pair")
@flag_group(STUDY_DYNAMIC_FLAGS, "dynamic")
@flag_group({k: v for k, v in STUDY_FLAGS.items() if k != "frequencies"}, "grid")
def study_command(
    config: Optional[Path] = ConfigOption,
    out: Optional[Path] = typer.Option(None, "--out", help="Output folder (default hcrgear-study)."),
    force: bool = ForceOption,
    json_output: bool = JsonOption,
    quick: bool = typer.Option(False, "--quick", help="Reduced grid (12 frequencies, short records) for a first look."),
    frequencies: Optional[int] = typer.Option(None, "--frequencies", min=3, max=5000, help="Frequencies of the regime map."),
    cycles: List[str] = typer.Option([], "--cycles", help="Wear states in mesh cycles (default 0 2e6 6e6 1e7)."),
    no_cache: bool = NoCacheOption,
    pair: Optional[dict] = None,
    dynamic: Optional[dict] = None,
    grid: Optional[dict] = None,
) -> None:
    """The seed's study: wear states, stiffness loss, the verdict per load and wear state, and a report."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from ..study import QUICK_MONITOR, QUICK_STUDY, QUICK_WEAR
    from .wear import _parse_cycles

    overrides: dict = {}
    if quick:
        overrides = {"study": dict(QUICK_STUDY), "wear": dict(QUICK_WEAR), "monitor": dict(QUICK_MONITOR)}
    if frequencies is not None:
        overrides.setdefault("study", {})["frequencies"] = frequencies
    if cycles:
        overrides.setdefault("wear", {})["cycles"] = _parse_cycles(cycles, [])
    folder = out if out is not None else Path("hcrgear-study")
    if folder.exists() and not folder.is_dir():  # refused before the work, not when writing
        raise ParameterError("--out", str(folder), "a folder for the study's files (this is a file)")
    if out is None and (folder / "study.nc").exists() and not force:
        raise ParameterError("--out", str(folder), f"a new folder: {str(folder)!r} holds an earlier study; name "
                             "another with --out, or pass --force to replace it")
    cfg = resolve(config, overrides, config_overrides(WORN_PAIR_FLAGS, pair), config_overrides(DYNAMIC_FLAGS, dynamic),
                  config_overrides(STUDY_FLAGS, grid))
    from ..gears.geometry import gear_pair
    from ..report import write_outputs
    from ..study import run_studies, summary
    from ..study import warmup
    from ..study.cache import cached_wear_states

    with Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(), console=console,
                  transient=True, disable=json_output) as bar:
        task = bar.add_task("study", total=1.0)

        def progress(stage: str, fraction: float) -> None:
            bar.update(task, completed=fraction, description=stage)

        progress("wear states (calibration of Archard's coefficient, or the calibration cache)", 0.0)
        # first run after an install: the kernels compile beside the calibration; the study's largest
        # batches are the regime map's (its frequencies x 2 loads x the wear states), of fresh starts only
        # where points are judged again on longer records or searched
        items = cfg.study.frequencies * 2 * len(cfg.wear.cycles)
        steps = (cfg.study.transient_periods + cfg.study.record_periods) * cfg.dynamics.steps_per_period
        compiling = warmup.start(items, items if cfg.study.extensions or cfg.study.search != "off" else 0, steps)
        try:
            wear = cached_wear_states(gear_pair(cfg.gears), cfg.gears, cfg.operating, cfg.wear, use_cache=not no_cache)
        finally:
            warmup.finish(compiling)
        result = run_studies(cfg, progress, wear=wear.result, search_folder=folder / "search")
        bar.update(task, description="writing the report", completed=1.0)
        paths = write_outputs(result, folder)
    table_data = summary(result)
    if json_output:
        emit_json({**table_data, "wear_from_cache": wear.hit, "files": {k: str(v) for k, v in paths.items()}})
        return
    print_summary(table_data, paths["report"])
