"""Catheter benchmark: run time per drop against drop-volume error, over resolution and time-step factor
(issue 4; the ambient-model comparison is still to add). The grown and preview rows are drops grown by injection
from a pre-fill to detachment; the falling-prefill rows are pre-filled drops that fall at once, which measure the
cost of a drop, not its volume.

Each run is a shipped catheter case with overrides, stopped after its first drops. The volume error is taken
against the finest run of the same case file (first drops) and against the experiment (1.80e-8 m^3, the mean
of the drops, 3D only; a planar 2D drop has no experimental counterpart, docs/catheter.md). Runs are saved one by one, so an interrupted
benchmark keeps what it measured.

Writes docs/benchmarks/catheter.json and docs/benchmarks/catheter.png.
Usage: python benchmarks/catheter.py [--only NAME ...] [--list] [--keep DIR [--resume]]
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import cases  # noqa: E402
from engine.spec import load_case  # noqa: E402
from named_runs import measure_named_runs, write_runs  # noqa: E402

EXPERIMENT_VOLUME_M3, EXPERIMENT_INTERVAL_S = 1.80e-8, 10.48
OUT = ROOT / "docs" / "benchmarks" / "catheter.json"

FALLING_PREFILL = [f"{key}={value}" for key, value in cases.FALLING_PREFILL.items()]
# name: (case file, overrides)
RUNS = {
    "3d-preview-l0-1.67e-4-c2-0.1": ("catheter_preview_3d.yaml", []),
    "3d-preview-l0-1.67e-4-c2-0.05": ("catheter_preview_3d.yaml", ["numerics.time_step.viscous_capillary=0.05"]),
    "3d-preview-l0-1.25e-4-c2-0.1": ("catheter_preview_3d.yaml", ["numerics.l0=1.25e-4"]),
    # the quick preview as it was until its drop grew: a pre-fill above the critical volume falling off at once
    "3d-falling-prefill-l0-1.67e-4-c2-0.1": ("catheter_preview_3d.yaml", FALLING_PREFILL),
    "3d-falling-prefill-l0-1.67e-4-c2-0.05": ("catheter_preview_3d.yaml", FALLING_PREFILL + [
        "numerics.time_step.viscous_capillary=0.05"]),
    "3d-l0-1.67e-4-c2-0.1": ("catheter_coarse_3d.yaml", []),
    "3d-l0-1.67e-4-c2-0.05": ("catheter_coarse_3d.yaml", ["numerics.time_step.viscous_capillary=0.05"]),
    "3d-l0-1.25e-4-c2-0.1": ("catheter_coarse_3d.yaml", ["numerics.l0=1.25e-4"]),
    "3d-grown-l0-1.67e-4-c2-0.1": ("catheter_grown_3d.yaml", []),
    "3d-grown-l0-1.67e-4-half-step": ("catheter_grown_3d.yaml", [      # every time-step factor halved
        "numerics.time_step.cfl=0.1", "numerics.time_step.acceleration=0.125", "numerics.time_step.capillary=0.125",
        "numerics.time_step.viscous_capillary=0.05"]),
    # 2.1 hours here (a collar takes the flow after each drop; 230-310 s per simulated second after the first),
    # measured in parts (--keep DIR --resume; docs/catheter.md)
    "3d-grown-l0-1.67e-4-c2-0.1-three-drops": ("catheter_grown_3d.yaml",
                                               ["stop_after_drops=3", "numerics.end_time=60"]),
    "2d-l0-1.25e-4-c2-0.1": ("catheter_planar_2d.yaml", []),
    "2d-l0-1e-4-c2-0.1": ("catheter_planar_2d.yaml", ["numerics.l0=1e-4"]),
}


def measure(name, case_file, overrides, folder):
    case = load_case(ROOT / "cases" / case_file, overrides)
    outcome, wall = folder.run(case, name)
    summary, metrics = outcome.summary, outcome.summary["metrics"]
    drops = len(metrics["drops"])
    return {
        "name": name, "case": case_file, "overrides": overrides, "status": outcome.status, "reason": outcome.reason,
        "dim": case.numerics.dimension, "l0": case.numerics.l0, "ambient": case.ambient_model,
        "viscous_capillary": case.numerics.time_step.viscous_capillary,
        "time_step": case.numerics.time_step.model_dump(), "particles": summary["particles"],
        "steps": summary["steps"], "sim_time_s": summary["sim_time_s"], "wall_time_s": wall, "drops": drops,
        "steps_per_drop": summary["steps"] / drops if drops else None,
        "wall_time_per_drop_s": wall / drops if drops else None,
        "mean_drop_volume_m3": metrics["mean_drop_volume_m3"], "mean_drop_interval_s": metrics["mean_drop_interval_s"],
        "drop_events": metrics["drops"],      # every detachment: time, volume, interval, tube contact angle
        "prefill_volume_m3": case.prefill_volume,
        # the first drop fell before injection had added 5 % to the pre-fill: it is the pre-fill falling off
        "drop_is_prefill": bool(drops) and case.flow_rate() * metrics["drops"][0]["time_s"] < 0.05 * case.prefill_volume,
        "mass_balance_error_rel": metrics["mass_balance_error_rel"],
        "ms_per_step": None if summary["timing_s"] is None else
        {k: 1e3 * v / max(1, summary["steps"]) for k, v in summary["timing_s"].items()},
        "parts": summary["parts"],      # the build and wall time of each invocation
    }


# the time-step factors, finest first when compared in this order (the capillary limit sets these runs' step)
STEP_FACTORS = ("capillary", "viscous_capillary", "cfl", "acceleration", "viscous")


def add_errors(runs):
    """Volume errors of the completed runs whose drops grew (a drop that is the whole pre-fill falling off, the
    falling-prefill rows', measures the cost of a drop, not its volume). Against the finest run of the same case file
    (smallest spacing, then smallest time-step factors as asked for: the mean step a run reaches says how long it
    ran, since the step shortens after the first drop), the first drops are compared, the one drop every run
    has; against the experiment (3D), the mean of the run's drops, as the experiment's 1.80e-8 m^3 is."""
    done = [r for r in runs
            if r["status"] == "completed" and r["mean_drop_volume_m3"] and not r.get("drop_is_prefill")]
    for case_file in {r["case"] for r in done}:
        same = [r for r in done if r["case"] == case_file]
        finest = min(same, key=lambda r: (r["l0"], *(r["time_step"][k] for k in STEP_FACTORS)))
        for r in same:
            r["reference_run"] = finest["name"]
            r["volume_error_vs_finest"] = r["drop_events"][0]["volume_m3"] / finest["drop_events"][0]["volume_m3"] - 1
            if r["dim"] == 3:
                r["volume_error_vs_experiment"] = r["mean_drop_volume_m3"] / EXPERIMENT_VOLUME_M3 - 1.0


def plot(runs, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, key, title in ((axes[0], "volume_error_vs_finest", "against the finest run of the same case"),
                           (axes[1], "volume_error_vs_experiment", "against the experiment (3D)")):
        shown = [r for r in runs if r.get(key) is not None and r["wall_time_per_drop_s"]]
        for r in shown:
            ax.scatter(r["wall_time_per_drop_s"], abs(r[key]) * 100, marker="o" if r["dim"] == 3 else "s")
            ax.annotate(r["name"], (r["wall_time_per_drop_s"], abs(r[key]) * 100), fontsize=7)
        if not shown:
            ax.text(0.5, 0.5, f"no drop has grown to detachment yet\n({len(runs)} run(s) measured: "
                    f"docs/benchmarks/catheter.json)", ha="center", va="center", transform=ax.transAxes)
        elif max(r["wall_time_per_drop_s"] for r in shown) > 10 * min(r["wall_time_per_drop_s"] for r in shown):
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())     # decades only: no crowded labels
        ax.set_xlabel("wall time per drop (s, 2 cores)")
        ax.set_ylabel("|drop volume error| (%)")
        ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def save(rows):
    add_errors(rows)
    write_runs(OUT, rows, experiment={"volume_m3": EXPERIMENT_VOLUME_M3, "interval_s": EXPERIMENT_INTERVAL_S})


def main():
    measure_named_runs(
        __doc__.splitlines()[0], list(RUNS), lambda name: f"{RUNS[name][0]} {' '.join(RUNS[name][1])}",
        lambda name, folder: measure(name, *RUNS[name], folder),
        lambda r: (f"{r['status']} {r['reason']}: {r['drops']} drops, volume {r['mean_drop_volume_m3']}, "
                   f"{r['wall_time_s']:.0f} s wall, {r['steps']} steps"),
        OUT, plot, save)


if __name__ == "__main__":
    main()
