"""Stability map of drops with tension: where runs stay stable as the time-step factor, the tension, the initial
disorder, the viscosity ratio and the density ratio grow (issue 3; PHYSICS 1.9-1.10).

Stable means: the run completes (no blow-up, no particle lost, solvers converge) and the drop's volume, from the
number density of its inner particles, stays within 1 %. The time-step factor is c1, the safety factor on
Brackbill's capillary step (numerics.time_step.capillary); every other limit keeps its default.

- free drop (free surface), R = 10 l0, l0 = 0.1 mm, rho = 1000 kg/m^3, mu = 0.01 Pa s, sigma = 10.8 mN/m:
  c1 x tension (x0.1, x1, x10) and c1 x initial disorder (0, 0.1, 0.2 l0), with each tension model (the surface
  pressure, the droplet kind's default in vacuum, and the pair potential);
- the viscous-capillary factor c2 (numerics.time_step.viscous_capillary, PHYSICS 1.10) on the same free drop made
  viscous (mu = 0.1 Pa s and SCR780's 0.742 Pa s), where the viscous time mu l0 / sigma sets the step:
  c2 from 0.025 to 0.8 at c1 = 0.25, with each tension model;
- the same drop in an ambient liquid (mu 1e-3 Pa s, rho 1000 kg/m^3) in a closed box of 3 R:
  c1 x viscosity ratio (1 to 1000) and c1 x density ratio (1 to 10, the drop the denser).

Every row keeps the run's milliseconds per step by part (neighbours, tension, wettability, viscosity, pressure,
other): the cost of each term. Writes docs/benchmarks/stability.json and docs/benchmarks/stability.png.
Usage: python benchmarks/stability.py [--quick]
"""
import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from engine.runner import run_case  # noqa: E402
from engine.spec import validate_case  # noqa: E402

SIGMA, RADIUS, L0 = 10.8e-3, 1.0e-3, 1.0e-4
VOLUME_BAR = 0.01
WALL_LIMIT_S = 60      # a run that has not finished by then counts as unstable (its time step collapsed)
FREE_SURFACE = ("tension (x)", "disorder (l0)", "viscosity (Pa s)")
FREE_MODELS = ("surface_pressure", "potential")


def drop_case(c1, tension=1.0, disorder=0.0, viscosity_ratio=None, density_ratio=None, free_model=None, c2=None,
              viscosity=0.01):
    capillary_time = math.sqrt(1000.0 * RADIUS ** 3 / (SIGMA * tension))
    time_step = {"capillary": c1} if c2 is None else {"capillary": c1, "viscous_capillary": c2}
    spec = {"kind": "droplet", "name": "stability",
            "liquid": {"name": "drop", "density": 1000.0, "viscosity": viscosity, "surface_energy": SIGMA * tension},
            "drop_radius": RADIUS, "initial_disorder": disorder,
            "numerics": {"dimension": 2, "l0": L0, "end_time": 2.0 * capillary_time,
                         "output_interval": 2.0 * capillary_time, "time_step": time_step}}
    if free_model is not None and viscosity_ratio is None and density_ratio is None:
        spec["tension_model"] = free_model
    if viscosity_ratio is not None or density_ratio is not None:
        ambient_density = 1000.0 / (density_ratio or 1.0)
        spec["liquid"]["viscosity"] = 1.0e-3 * (viscosity_ratio or 1.0)
        spec["ambient"] = {"name": "ambient", "density": ambient_density, "viscosity": 1.0e-3, "surface_energy": 0.0}
        spec["interfacial_tension"] = SIGMA * tension
        spec["box_size"] = 3.0 * RADIUS
        spec["numerics"]["pressure"] = {"negative": "keep"}
    return validate_case(spec)


def measure(case, workdir):
    model = case.tension_method()
    started = time.perf_counter()
    outcome = run_case(case, Path(workdir) / "stability.h5",
                       stop_requested=lambda: time.perf_counter() - started > WALL_LIMIT_S)
    m = outcome.summary["metrics"]
    volume = m.get("volume_change_rel")
    stable = outcome.status == "completed" and volume is not None and abs(volume) <= VOLUME_BAR
    reason = outcome.reason if outcome.status != "interrupted" else f"did not finish within {WALL_LIMIT_S} s of wall time"
    return {"tension_model": model, "stable": stable, "status": outcome.status, "reason": reason, "volume_change_rel": volume,
            "spurious_speed_m_s": m.get("spurious_speed_m_s"), "steps": outcome.summary["steps"],
            "wall_time_s": time.perf_counter() - started,
            "ms_per_step": {part: 1e3 * seconds / max(1, outcome.summary["steps"])
                            for part, seconds in outcome.summary["timing_s"].items()}}


def sweep(name, values, make, factors, workdir, rows, save, factor="c1"):
    """Run ``make(f, value)`` for every value and every factor f (c1, or c2 with ``factor="c2"``)."""
    for value in values:
        for f in factors:
            case = make(f, value)
            row = {"parameter": name, "value": value, "c1": case.numerics.time_step.capillary,
                   "c2": case.numerics.time_step.viscous_capillary, **measure(case, workdir)}
            print(f"{name:16s} {value:<7g} {factor} = {f:<5g} {row['tension_model']:16s} "
                  f"{'stable' if row['stable'] else 'UNSTABLE':8s} volume {row['volume_change_rel']!s:24.24s} "
                  f"{row['status']} {row['reason'][:60]}", flush=True)
            rows.append(row)
            save(rows)


def plot(rows, path):
    """One panel per parameter (and per tension model for the free drops): stable and unstable runs over the
    parameter and the factor swept (c1, or c2 for the viscous drops)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = list(dict.fromkeys((r["parameter"], r["tension_model"] if r["parameter"] in FREE_SURFACE else None)
                                for r in rows))
    columns = min(4, len(panels))
    lines = math.ceil(len(panels) / columns)
    fig, axes = plt.subplots(lines, columns, figsize=(3.2 * columns, 3.0 * lines), squeeze=False)
    for ax, (name, model) in zip(axes.flat, panels):
        mine = [r for r in rows if r["parameter"] == name and (model is None or r["tension_model"] == model)]
        factor = "c2" if name == "viscosity (Pa s)" else "c1"
        for stable, marker, colour in ((True, "o", "tab:green"), (False, "x", "tab:red")):
            pick = [r for r in mine if r["stable"] == stable]
            ax.scatter([r["value"] for r in pick], [r[factor] for r in pick], marker=marker, c=colour,
                       label="stable" if stable else "unstable")
        label = {"c1": "c1 (capillary factor)", "c2": "c2 (viscous-capillary factor)"}[factor]
        ax.set(xlabel=name, ylabel=label, yscale="log", title=(model or "two phases").replace("_", " "))
        ax.title.set_fontsize(9)
        if name in ("tension (x)", "viscosity ratio", "density ratio"):
            ax.set_xscale("log")
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="two factors and the ends of each range")
    parser.add_argument("--two-phase-only", action="store_true", help="rerun the two-phase sweeps, keeping the "
                        "free-surface rows of docs/benchmarks/stability.json")
    parser.add_argument("--free-surface-only", action="store_true", help="rerun the free-surface sweeps, keeping "
                        "the two-phase rows of docs/benchmarks/stability.json")
    args = parser.parse_args()
    factors = [0.5, 2.0] if args.quick else [0.25, 0.5, 1.0, 2.0, 4.0]
    viscous_factors = [0.1, 0.4] if args.quick else [0.025, 0.05, 0.1, 0.2, 0.4, 0.8]
    two_phase_factors = [0.25] if args.quick else [0.125, 0.25, 0.5]
    pick = (lambda values: [values[0], values[-1]]) if args.quick else (lambda values: values)
    out = ROOT / "docs" / "benchmarks"
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"stability{'-quick' if args.quick else ''}.json"
    rows, kept = [], []
    if args.two_phase_only and path.exists():
        rows = [r for r in json.loads(path.read_text())["rows"] if r["parameter"] in FREE_SURFACE]
    if args.free_surface_only and path.exists():
        kept = [r for r in json.loads(path.read_text())["rows"] if r["parameter"] not in FREE_SURFACE]
    if args.free_surface_only and not kept:
        parser.error(f"--free-surface-only keeps the two-phase rows of {path}, which holds none")

    def save(rows):      # after every run, so that an interrupted benchmark keeps what it measured (and kept)
        path.write_text(json.dumps({"volume_bar": VOLUME_BAR, "wall_limit_s": WALL_LIMIT_S, "rows": rows + kept},
                                   indent=1))

    with tempfile.TemporaryDirectory() as workdir:
        if not rows:
            for model in FREE_MODELS:
                sweep("tension (x)", pick([0.1, 1.0, 10.0]),
                      lambda c1, v: drop_case(c1, tension=v, free_model=model), factors, workdir, rows, save)
                sweep("disorder (l0)", pick([0.0, 0.1, 0.2]),
                      lambda c1, v: drop_case(c1, disorder=v, free_model=model), factors, workdir, rows, save)
                sweep("viscosity (Pa s)", pick([0.1, 0.742]),
                      lambda c2, v: drop_case(0.25, viscosity=v, c2=c2, free_model=model), viscous_factors, workdir,
                      rows, save, factor="c2")
        if kept:
            plot(rows + kept, path.with_suffix(".png"))
            print(f"wrote {path}")
            return
        sweep("viscosity ratio", pick([1.0, 10.0, 100.0, 1000.0]), lambda c1, v: drop_case(c1, viscosity_ratio=v),
              two_phase_factors, workdir, rows, save)
        sweep("density ratio", pick([1.0, 2.0, 5.0, 10.0]), lambda c1, v: drop_case(c1, density_ratio=v),
              two_phase_factors, workdir, rows, save)
    plot(rows, path.with_suffix(".png"))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
