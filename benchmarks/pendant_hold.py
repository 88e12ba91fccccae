"""How much a drop hanging from the catheter holds (issue 4, PHYSICS 6): pre-filled drops of growing volume under
the tip, with no injection to speak of, held for a second or falling, for both tension models.

Each run is cases/catheter_preview_3d.yaml (the paper's liquid, tube and water as reduced gravity, l0 = 1/6 mm)
with ``prefill_volume`` set, the injection slowed to 1e-5 m/s and 1 s to run; a drop that has not detached by
then hangs. Tate's ideal volume for the outer rim is 1.92e-8 m^3 and the experiment's drops fell at 1.80e-8
m^3 (0.94 times it). A sphere released at the rim is not the equilibrium shape, so the largest volume that hangs
bounds the quasi-static critical volume from below. Two runs repeat the surface pressure's bracket at the
inertial capillary step (c2 = 0), the time-step check, and two at l0 = 1.25e-4 m, the spacing check
(docs/catheter.md, "The surface pressure on the catheter").

Writes docs/benchmarks/pendant_hold.json and docs/benchmarks/pendant_hold.png.
Usage: python benchmarks/pendant_hold.py [--only NAME ...] [--list] [--keep DIR [--resume]]
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from engine.spec import load_case  # noqa: E402
from named_runs import measure_named_runs  # noqa: E402

CASE = ROOT / "cases" / "catheter_preview_3d.yaml"
OUT = ROOT / "docs" / "benchmarks" / "pendant_hold.json"
VOLUMES = (1.0e-8, 1.5e-8, 1.75e-8, 2.0e-8, 2.5e-8)
# series of checks: name suffix -> (legend, further overrides)
CHECKS = {"c2-0": ("surface pressure, c2 = 0", ["numerics.time_step.viscous_capillary=0"]),
          "l0-1.25e-4": ("surface pressure, l0 = 1.25e-4 m", ["numerics.l0=1.25e-4"])}
# name: (tension model, pre-filled volume m^3, further overrides)
RUNS = {f"{model}-{volume:g}": (model, volume, []) for model in ("surface_pressure", "potential")
        for volume in VOLUMES}
RUNS.update({f"surface_pressure-{volume:g}-{check}": ("surface_pressure", volume, CHECKS[check][1])
             for check, volumes in (("c2-0", (1.75e-8, 2.0e-8)), ("l0-1.25e-4", (1.5e-8, 1.75e-8)))
             for volume in volumes})


def series(name):
    """The check a run belongs to: the suffix of its name after the volume, '' for the main sweep."""
    return next((check for check in CHECKS if name.endswith(check)), "")


def overrides_for(model, volume, extra):
    return [f"tension_model={model}", f"prefill_volume={volume!r}", "injection.mean_speed=1e-5",
            "numerics.end_time=1.0", "numerics.output_interval=0.05", *extra]


def measure(name, model, volume, extra, folder):
    overrides = overrides_for(model, volume, extra)
    case = load_case(CASE, overrides)
    outcome, wall = folder.run(case, name)
    summary, metrics = outcome.summary, outcome.summary["metrics"]
    drop = metrics["drops"][0] if metrics["drops"] else None
    return {
        "name": name, "overrides": overrides, "status": outcome.status, "reason": outcome.reason,
        "tension_model": model, "dim": case.numerics.dimension, "l0": case.numerics.l0,
        "prefill_volume_m3": volume, "volume_over_tate": volume / metrics["tate_volume_m3"],
        "tate_volume_m3": metrics["tate_volume_m3"], "hangs": drop is None and outcome.status == "completed",
        "fall_time_s": drop["time_s"] if drop else None, "particles": summary["particles"],
        "steps": summary["steps"], "sim_time_s": summary["sim_time_s"], "mean_dt_s": summary["sim_time_s"] /
        max(1, summary["steps"]), "wall_time_s": wall, "satellites": metrics["satellites"],
        "mass_balance_error_rel": metrics["mass_balance_error_rel"],
        "parts": summary["parts"],      # the build and wall time of each invocation
    }


def plot(runs, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 4.4))
    labels = {("surface_pressure", ""): ("surface pressure", "o-"), ("potential", ""): ("potential (default)", "o-"),
              **{("surface_pressure", check): (legend, "s--") for check, (legend, _) in CHECKS.items()}}
    for (model, check), (label, style) in labels.items():
        rows = [r for r in runs if r["tension_model"] == model and series(r["name"]) == check]
        if not rows:
            continue
        x = [r["volume_over_tate"] for r in rows]
        y = [r["fall_time_s"] if not r["hangs"] else r["sim_time_s"] for r in rows]
        line, = ax.plot(x, y, style, label=label)
        for r, xi, yi in zip(rows, x, y):
            if r["hangs"]:
                ax.annotate("hangs", (xi, yi), fontsize=7, xytext=(3, 3), textcoords="offset points",
                            color=line.get_color())
    ax.axvline(0.94, color="k", ls=":", label="experiment's drops (0.94)")
    ax.axvline(1.0, color="k", ls="--", lw=0.8, label="Tate, ideal")
    ax.set_xlabel("pre-filled volume / Tate's ideal volume (1.92e-8 m^3)")
    ax.set_ylabel("time to fall (s); 1 s: still hanging")
    ax.set_title("A drop hanging from the catheter, 3D, l0 = 1/6 mm unless said, no injection")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    measure_named_runs(
        __doc__.splitlines()[0], list(RUNS), lambda name: " ".join(overrides_for(*RUNS[name])),
        lambda name, folder: measure(name, *RUNS[name], folder),
        lambda r: (f"{r['status']} {r['reason']}: {'hangs' if r['hangs'] else 'falls at'} "
                   f"{'' if r['hangs'] else r['fall_time_s']} ({r['volume_over_tate']:.2f} x Tate), "
                   f"{r['wall_time_s']:.0f} s wall, {r['steps']} steps"),
        OUT, plot)


if __name__ == "__main__":
    main()
