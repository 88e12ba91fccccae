"""Stability map of drops with tension: where runs stay stable as the time-step factor, the tension, the initial
disorder, the viscosity ratio and the density ratio grow (issue 3; PHYSICS 1.9-1.10).

Stable means: the run completes (no blow-up, no particle lost, solvers converge) and the drop's volume, from the
number density of its inner particles, stays within 1 %. The time-step factor is c1, the safety factor on
Brackbill's capillary step (numerics.time_step.capillary); every other limit keeps its default.

- free drop (free surface), R = 10 l0, l0 = 0.1 mm, rho = 1000 kg/m^3, mu = 0.01 Pa s, sigma = 10.8 mN/m:
  c1 x tension (x0.1, x1, x10) and c1 x initial disorder (0, 0.1, 0.2 l0), with the droplet kind's default
  tension model in vacuum (the surface pressure); ``--free-model potential`` runs them with the pair potential;
- the same drop in an ambient liquid (mu 1e-3 Pa s, rho 1000 kg/m^3) in a closed box of 3 R:
  c1 x viscosity ratio (1 to 1000) and c1 x density ratio (1 to 10, the drop the denser).

Writes docs/benchmarks/stability.json and docs/benchmarks/stability.png.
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
FREE_SURFACE = ("tension (x)", "disorder (l0)")


def drop_case(c1, tension=1.0, disorder=0.0, viscosity_ratio=None, density_ratio=None, free_model=None):
    capillary_time = math.sqrt(1000.0 * RADIUS ** 3 / (SIGMA * tension))
    spec = {"kind": "droplet", "name": "stability",
            "liquid": {"name": "drop", "density": 1000.0, "viscosity": 0.01, "surface_energy": SIGMA * tension},
            "drop_radius": RADIUS, "initial_disorder": disorder,
            "numerics": {"dimension": 2, "l0": L0, "end_time": 2.0 * capillary_time,
                         "output_interval": 2.0 * capillary_time, "time_step": {"capillary": c1}}}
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
            "wall_time_s": time.perf_counter() - started}


def sweep(name, values, make, factors, workdir, rows, save):
    for value in values:
        for c1 in factors:
            row = {"parameter": name, "value": value, "c1": c1, **measure(make(c1, value), workdir)}
            print(f"{name:16s} {value:<7g} c1 = {c1:<5g} {'stable' if row['stable'] else 'UNSTABLE':8s} "
                  f"volume {row['volume_change_rel']!s:24.24s} {row['status']} {row['reason'][:60]}", flush=True)
            rows.append(row)
            save(rows)


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = list(dict.fromkeys(r["parameter"] for r in rows))
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.2), squeeze=False)
    for ax, name in zip(axes[0], names):
        mine = [r for r in rows if r["parameter"] == name]
        for stable, marker, colour in ((True, "o", "tab:green"), (False, "x", "tab:red")):
            pick = [r for r in mine if r["stable"] == stable]
            ax.scatter([r["value"] for r in pick], [r["c1"] for r in pick], marker=marker, c=colour,
                       label="stable" if stable else "unstable")
        ax.set(xlabel=name, ylabel="c1 (capillary factor)", yscale="log")
        if name != "disorder (l0)":
            ax.set_xscale("log")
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
    parser.add_argument("--free-model", choices=("potential", "surface_pressure"), default=None,
                        help="tension model of the free drops (default: the droplet kind's default)")
    args = parser.parse_args()
    factors = [0.5, 2.0] if args.quick else [0.25, 0.5, 1.0, 2.0, 4.0]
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
    free = args.free_model
    if args.free_surface_only and not kept:
        parser.error(f"--free-surface-only keeps the two-phase rows of {path}, which holds none")

    def save(rows):      # after every run, so that an interrupted benchmark keeps what it measured (and kept)
        path.write_text(json.dumps({"volume_bar": VOLUME_BAR, "wall_limit_s": WALL_LIMIT_S, "rows": rows + kept},
                                   indent=1))

    with tempfile.TemporaryDirectory() as workdir:
        if not rows:
            sweep("tension (x)", pick([0.1, 1.0, 10.0]), lambda c1, v: drop_case(c1, tension=v, free_model=free),
                  factors, workdir, rows, save)
            sweep("disorder (l0)", pick([0.0, 0.1, 0.2]), lambda c1, v: drop_case(c1, disorder=v, free_model=free),
                  factors, workdir, rows, save)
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
