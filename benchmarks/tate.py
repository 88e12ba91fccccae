"""Tate's-law check (issue 4, PHYSICS 6): the volume of a drop grown by injection until it falls, against Tate's
ideal volume 2 pi r sigma/(drho g) and Harkins & Brown's correction, at three tensions.

Each run is cases/tate_check_3d.yaml with the tension and both tube energies scaled by the same factor k (so
Young's angle stays 26 deg) and the flow rate by k^2 (so the growth time against the viscous time mu r/sigma
stays the same), then the k = 1 drop at shorter time steps. The "old-" rows are the first series: ten times the
flow rate, with the surface forces in the viscous solve, and one setting changed at a time at k = 1 (flow rate,
viscosity, wetting, spacing, time step; the half-flow rerun also halves c2) to find what set the volume; a
quasi-static drop would depend on the tension only. Runs are saved one by one, so an interrupted benchmark keeps
what it measured (docs/catheter.md, "Tate's law").

Writes docs/benchmarks/tate.json and docs/benchmarks/tate.png.
Usage: python benchmarks/tate.py [--only NAME ...] [--list] [--keep DIR [--resume]]
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from engine.spec import load_case  # noqa: E402
from named_runs import measure_named_runs  # noqa: E402

CASE = ROOT / "cases" / "tate_check_3d.yaml"
OUT = ROOT / "docs" / "benchmarks" / "tate.json"

# name: (energy factor k, flow-rate factor on top of k^2, end time in s, further overrides). The first three
# make the check, at the case's quasi-static rate (capillary number 0.15) and the current code.
OLD = ["numerics.surface_forces=predictor"]     # the default when the "old-" rows were measured
RUNS = {
    "k-1": (1.0, 1.0, 12.0, []),
    "k-0.667": (2.0 / 3.0, 1.0, 18.0, []),
    "k-0.5": (0.5, 1.0, 24.0, []),
    # the same drop (k = 1) against the time step: no viscous relief of the capillary limit (c2 = 0), c1 halved twice
    "k-1-c2-0": (1.0, 1.0, 12.0, ["numerics.time_step.viscous_capillary=0"]),
    "k-1-c2-0-c1-0.125": (1.0, 1.0, 12.0, ["numerics.time_step.viscous_capillary=0",
                                           "numerics.time_step.capillary=0.125"]),
    "k-1-c2-0-c1-0.0625": (1.0, 1.0, 12.0, ["numerics.time_step.viscous_capillary=0",
                                            "numerics.time_step.capillary=0.0625"]),
    # The first series, at ten times the rate (capillary number 1.5: the liquid leaves as a thread) with the
    # surface forces in the viscous solve, and the settings changed one at a time at k = 1 to find what set the
    # volume (docs/catheter.md, "Tate's law"); the half-flow rerun also halves c2. Measured on earlier builds,
    # before the rows recorded theirs.
    "old-k-1": (1.0, 10.0, 3.0, OLD),
    "old-k-0.667": (2.0 / 3.0, 10.0, 4.5, OLD),
    "old-k-0.5": (0.5, 10.0, 6.0, OLD),
    "old-k-1-half-flow": (1.0, 5.0, 6.0, OLD),
    "old-k-1-half-flow-c2-0.05": (1.0, 5.0, 6.0, OLD + ["numerics.time_step.viscous_capillary=0.05"]),
    "old-k-1-viscosity-0.3": (1.0, 10.0, 3.0, OLD + ["liquid.viscosity=0.3"]),
    "old-k-1-young-110": (1.0, 10.0, 3.0, OLD + ["solid.surface_energy=6.306e-3", "solid_liquid_energy=10e-3"]),
    "old-k-1-l0-1.25e-4": (1.0, 10.0, 3.0, OLD + ["numerics.l0=1.25e-4"]),
    "old-k-1-c2-0": (1.0, 10.0, 3.0, OLD + ["numerics.time_step.viscous_capillary=0"]),
    "old-k-1-c2-0-c1-0.125": (1.0, 10.0, 3.0, OLD + ["numerics.time_step.viscous_capillary=0",
                                                     "numerics.time_step.capillary=0.125"]),
    "old-k-1-c2-0-c1-0.0625": (1.0, 10.0, 3.0, OLD + ["numerics.time_step.viscous_capillary=0",
                                                      "numerics.time_step.capillary=0.0625"]),
}
STEP_SERIES = ("k-1", "k-1-c2-0", "k-1-c2-0-c1-0.125", "k-1-c2-0-c1-0.0625")
OLD_STEP_SERIES = ("old-k-1", "old-k-1-c2-0", "old-k-1-c2-0-c1-0.125", "old-k-1-c2-0-c1-0.0625")
CHECK = ("k-1", "k-0.667", "k-0.5")
OLD_CHECK = ("old-k-1", "old-k-0.667", "old-k-0.5")


def overrides_for(k, flow_factor, end_time, extra):
    base = load_case(CASE)
    return [f"interfacial_tension={base.interfacial_tension * k!r}",
            f"solid.surface_energy={base.solid.surface_energy * k!r}",
            f"solid_liquid_energy={base.solid_liquid_energy * k!r}",
            f"injection.flow_rate={base.injection.flow_rate * k * k * flow_factor!r}",
            f"numerics.end_time={end_time!r}", *extra]


def measure(name, k, flow_factor, end_time, extra, folder):
    overrides = overrides_for(k, flow_factor, end_time, extra)
    case = load_case(CASE, overrides)
    outcome, wall = folder.run(case, name)
    summary, metrics = outcome.summary, outcome.summary["metrics"]
    drop = metrics["drops"][0] if metrics["drops"] else None
    tate, corrected = metrics["tate_volume_m3"], metrics["harkins_brown_volume_m3"]
    volume = drop["volume_m3"] if drop else None
    return {
        "name": name, "overrides": overrides, "status": outcome.status, "reason": outcome.reason,
        "dim": case.numerics.dimension, "l0": case.numerics.l0, "energy_factor": k,
        "tension_n_m": case.tension(), "flow_rate_m3_s": case.flow_rate(), "viscosity_pa_s": case.liquid.viscosity,
        "young_angle_deg": case.young_angle_deg(),
        "viscous_time_s": case.liquid.viscosity * 0.5 * case.tube.outer_diameter / case.tension(),
        "particles": summary["particles"], "steps": summary["steps"], "sim_time_s": summary["sim_time_s"],
        "wall_time_s": wall, "drop_volume_m3": volume, "drop_time_s": drop["time_s"] if drop else None,
        "tate_volume_m3": tate, "harkins_brown_volume_m3": corrected,
        "volume_over_tate": volume / tate if volume else None,
        "volume_over_harkins_brown": volume / corrected if volume and corrected else None,
        "satellites": metrics["satellites"], "mass_balance_error_rel": metrics["mass_balance_error_rel"],
        "parts": summary["parts"],      # the build and wall time of each invocation
    }


def plot(runs, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from engine.observe.references import harkins_brown_volume
    base = load_case(CASE)
    fig, (ax, steps) = plt.subplots(1, 2, figsize=(12, 4.6))
    sigma = np.linspace(0.4, 1.1, 50) * base.tension()
    r, weight = 0.5 * base.tube.outer_diameter, base.drop_weight_density()
    ax.plot(sigma * 1e3, 2 * np.pi * r * sigma / weight * 1e9, "k--", label="Tate, ideal")
    corrected = [harkins_brown_volume(r, s, weight)[0] for s in sigma]
    ax.plot(sigma * 1e3, np.array(corrected, dtype=float) * 1e9, "k-", label="Tate with Harkins-Brown")
    check = [x for x in runs if x["name"] in CHECK and x["drop_volume_m3"]]
    ax.scatter([x["tension_n_m"] * 1e3 for x in check], [x["drop_volume_m3"] * 1e9 for x in check], marker="o",
               s=40, zorder=3, label="simulated at the case's step (c1 0.25, c2 0.1): energies x k, flow rate x k^2")
    old = [x for x in runs if x["name"] in OLD_CHECK and x["drop_volume_m3"]]
    ax.scatter([x["tension_n_m"] * 1e3 for x in old], [x["drop_volume_m3"] * 1e9 for x in old], marker="o",
               s=40, zorder=3, facecolors="none", edgecolors="grey",
               label="first series: 10 x the rate, surface forces in the viscous solve")
    variants = [x for x in runs if x["name"] not in CHECK + OLD_CHECK + STEP_SERIES + OLD_STEP_SERIES]
    for x in variants:
        if x["drop_volume_m3"]:
            ax.scatter(x["tension_n_m"] * 1e3, x["drop_volume_m3"] * 1e9, marker="^", s=30, zorder=3)
            text = x["name"]
        else:
            text = f"{x['name']}: {x['status']} at {x['sim_time_s']:.2g} s, no drop"
        y = x["drop_volume_m3"] * 1e9 if x["drop_volume_m3"] else 0.3 + 0.4 * variants.index(x)
        ax.annotate(text, (x["tension_n_m"] * 1e3, y), fontsize=7, xytext=(4, 0), textcoords="offset points")
    ax.set_xlabel("tension sigma (mN/m)")
    ax.set_ylabel("detached volume (mm^3 = 1e-9 m^3)")
    ax.set_title(f"Tate's law, 3D, l0 = {base.numerics.l0 * 1e3:.3g} mm, OD {base.tube.outer_diameter * 1e3:g} mm")
    ax.set_ylim(bottom=0)
    ax.set_xlim(sigma[0] * 1e3 - 0.5, sigma[-1] * 1e3 + 2.5)     # room for the labels
    ax.legend(fontsize=8)
    for names, label, style in ((STEP_SERIES, "k = 1", "o-"),
                                (OLD_STEP_SERIES, "first series, k = 1 (10 x the rate, old placement)", "s:")):
        series = [x for x in runs if x["name"] in names and x["drop_volume_m3"]]
        if not series:
            continue
        dts = [x["sim_time_s"] / x["steps"] for x in series]
        steps.plot(np.array(dts) * 1e6, [x["drop_volume_m3"] * 1e9 for x in series], style, label=label)
        for x, dt in zip(series, dts):
            steps.annotate(x["name"], (dt * 1e6, x["drop_volume_m3"] * 1e9), fontsize=6, xytext=(4, -8),
                           textcoords="offset points")
    steps.axhline(base.tate_volume() * 1e9, color="k", ls="--", label="Tate, ideal")
    corrected_here = harkins_brown_volume(r, base.tension(), weight)[0]
    if corrected_here:
        steps.axhline(corrected_here * 1e9, color="k", label="Tate with Harkins-Brown")
    steps.set_xlim(left=0)
    steps.set_ylim(bottom=0)
    steps.legend(fontsize=8)
    steps.set_xlabel("mean time step (us)")
    steps.set_ylabel("detached volume (mm^3 = 1e-9 m^3)")
    steps.set_title(f"The same drop against the time step (sigma = {base.tension() * 1e3:g} mN/m)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    measure_named_runs(
        __doc__.splitlines()[0], list(RUNS), lambda name: " ".join(overrides_for(*RUNS[name])),
        lambda name, folder: measure(name, *RUNS[name], folder),
        lambda r: (f"{r['status']} {r['reason']}: volume {r['drop_volume_m3']} m^3 at {r['drop_time_s']} s, "
                   f"{r['volume_over_tate']} x Tate, {r['volume_over_harkins_brown']} x Harkins-Brown, "
                   f"{r['wall_time_s']:.0f} s wall, {r['steps']} steps"),
        OUT, plot)


if __name__ == "__main__":
    main()
