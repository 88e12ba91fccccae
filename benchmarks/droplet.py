"""Free drops with the two tension models: Laplace pressure, oscillation period and currents at rest (issue 3;
PHYSICS 6).

The test liquid of PHYSICS 6 (rho 1000 kg/m^3, mu 1e-3 Pa s, sigma 10.8 mN/m, R = 1 mm) as the shipped
cases/droplet_2d.yaml and cases/droplet_3d.yaml, for tension_model = potential (the pair potential of PHYSICS 3)
and surface_pressure (the Young-Laplace pressure of engine/terms/surface_curvature.py), each without and with
particle shifting:

- square (cube) start: mode 4, Laplace pressure, for two mode-4 periods and a half;
- ellipse (spheroid) start, aspect 1.3: mode 2, the PHYSICS 6 reference (24.7 ms in 2D, 21.4 ms in 3D), for two
  periods and a half;
- circle (sphere) start, aspect 1.0: a drop at rest, whose largest speed over the last quarter of two mode-2
  periods is the spurious current (capillary number mu u / sigma).

Each row: completed or the failure, the errors against the analytic values, the spurious capillary number and the
wall time. Writes docs/benchmarks/droplet.json and docs/benchmarks/droplet.png.
Usage: python benchmarks/droplet.py [--dimension 2|3] [--quick]
"""
import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from engine.runner import run_case  # noqa: E402
from engine.spec import load_case  # noqa: E402

MODELS = ("potential", "surface_pressure")
SHIFTING = {"none": [], "fickian": ["numerics.shifting.method=fickian", "numerics.shifting.strength=0.1"]}
# start: (overrides, end time in analytic periods of its mode); the period is set per dimension below
STARTS = {"square": (["initial_shape=square"], 2.5), "ellipse": (["initial_shape=ellipse", "aspect_ratio=1.3"], 2.5),
          "rest": (["initial_shape=ellipse", "aspect_ratio=1.0"], 2.0)}
PERIODS = {2: {"square": 7.99e-3, "ellipse": 24.7e-3, "rest": 24.7e-3},
           3: {"square": 7.05e-3, "ellipse": 21.4e-3, "rest": 21.4e-3}}


def measure(dimension, model, shifting, start, workdir):
    overrides, periods = STARTS[start]
    end = periods * PERIODS[dimension][start]
    case = load_case(ROOT / "cases" / f"droplet_{dimension}d.yaml",
                     [f"tension_model={model}", f"numerics.end_time={end:.6g}", "numerics.output_interval=5e-4",
                      *overrides, *SHIFTING[shifting]])
    started = time.perf_counter()
    outcome = run_case(case, Path(workdir) / "droplet.h5")
    m = outcome.summary["metrics"]
    row = {"dim": dimension, "tension_model": model, "shifting": shifting, "start": start,
           "status": outcome.status, "reason": outcome.reason, "particles": outcome.summary["particles"],
           "steps": outcome.summary["steps"], "wall_time_s": time.perf_counter() - started,
           "volume_change_rel": m.get("volume_change_rel"),
           "spurious_capillary_number": m.get("spurious_capillary_number")}
    if outcome.status == "completed":
        for name in ("laplace_pressure",) + (("oscillation_period",) if start != "rest" else ()):
            value, exact = m.get(f"{name}_pa" if name.startswith("laplace") else f"{name}_s"), \
                m.get(f"{name}_analytic_pa" if name.startswith("laplace") else f"{name}_analytic_s")
            row[name] = value
            row[f"{name}_error_rel"] = None if value is None or value != value else (value - exact) / exact
    return row


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    quantities = (("laplace_pressure_error_rel", "Laplace pressure error (rel)", ("square", "ellipse", "rest")),
                  ("oscillation_period_error_rel", "period error (rel)", ("square", "ellipse")),
                  ("spurious_capillary_number", "spurious Ca at rest", ("rest",)))
    labels = [f"{model[:9]}/{shift[:4]}" for model in MODELS for shift in SHIFTING]
    for ax, (key, title, starts) in zip(axes, quantities):
        for offset, (dim, start) in enumerate((d, s) for d in (2, 3) for s in starts):
            xs, ys, fails = [], [], []
            for k, (model, shift) in enumerate((m, s) for m in MODELS for s in SHIFTING):
                row = next((r for r in rows if (r["dim"], r["tension_model"], r["shifting"], r["start"]) ==
                            (dim, model, shift, start)), None)
                if row is None:
                    continue
                x = k + 0.12 * offset
                if row["status"] != "completed" or row.get(key) is None:
                    fails.append(x)
                else:
                    xs.append(x)
                    ys.append(abs(row[key]))
            line = ax.scatter(xs, ys, label=f"{dim}D {start}", s=18)
            ax.scatter(fails, [ax.get_ylim()[1] if ys else 1.0] * len(fails), marker="x", c=line.get_facecolor())
        if key != "spurious_capillary_number":
            ax.axhline(0.10, color="grey", lw=0.8, ls="--")
        else:
            ax.axhline(1e-3, color="grey", lw=0.8, ls="--")
        ax.set(title=title, yscale="log", xticks=range(len(labels)))
        ax.set_xticklabels(labels, rotation=30, fontsize=7)
        ax.legend(fontsize=6)
    fig.suptitle("free drops: |error| by tension model / shifting (x: failed; dashed: the issue's bar)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dimension", type=int, choices=(2, 3), action="append",
                        help="only this dimension (repeatable; default both)")
    parser.add_argument("--quick", action="store_true", help="no shifting, square and rest starts only")
    args = parser.parse_args()
    dims = args.dimension or [2, 3]
    shiftings = ["none"] if args.quick else list(SHIFTING)
    starts = ["square", "rest"] if args.quick else list(STARTS)
    out = ROOT / "docs" / "benchmarks"
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"droplet{'-quick' if args.quick else ''}.json"
    old = json.loads(path.read_text())["runs"] if path.exists() else []
    rows = [r for r in old if r["dim"] not in dims]
    with tempfile.TemporaryDirectory() as workdir:
        for dim in dims:
            for model in MODELS:
                for shifting in shiftings:
                    for start in starts:
                        row = measure(dim, model, shifting, start, workdir)
                        rows.append(row)
                        print(f"{dim}D {model:16s} {shifting:8s} {start:8s} {row['status']:10s} "
                              f"Laplace {row.get('laplace_pressure_error_rel')!s:.6s}  period "
                              f"{row.get('oscillation_period_error_rel')!s:.6s}  "
                              f"Ca {row['spurious_capillary_number']!s:.7s}"
                              f"  {row['wall_time_s']:.0f} s {row['reason'][:70]}", flush=True)
                        path.write_text(json.dumps({"runs": rows}, indent=1))
    plot(rows, path.with_suffix(".png"))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
