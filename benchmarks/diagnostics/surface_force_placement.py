"""The runs behind docs/wettability.md, "Where the surface forces enter the step": the same drops with the
surface forces after the implicit viscous solve (projection) and inside it (predictor).

Usage: python benchmarks/diagnostics/surface_force_placement.py SET [SET ...]
SET is one of
- right_angle: the Young 90 deg drop (R = 1 mm, mu = 0.05 Pa s, 8 mm plate, 0.1 s) at c1 = 0.5, 0.25, 0.1, 0.05;
- table2: cases/sessile_drop_2d.yaml as it was when measured (SCR780, l0 = 1e-4 m, 1 s) at c1 = 0.25 and 0.0625
  (about 2 and 8 minutes a run);
- sweep: the adhesion sweep of benchmarks/contact_angle.py (Young 30-150 deg, 0.4 s) at c1 = 0.25;
- tate_low_rate: cases/tate_check_3d.yaml at 4.4e-10 m^3/s (a tenth of its flow rate then, its own now), c2 = 0, c1 = 0.25, 0.125, 0.0625
  (projection only; 5-13 minutes a run).
Prints one line per run: placement, c1, status, circle-fit angle and 2 atan(h/b), or the detached volumes.
"""
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from contact_angle import MODELS, case_for  # noqa: E402
from engine.runner import run_case  # noqa: E402
from engine.spec import load_case, validate_case  # noqa: E402

PLACEMENTS = ("projection", "predictor")
RIGHT_ANGLE = ["tension_model=potential", "liquid.viscosity=0.05", "liquid.density=1000", "solid.surface_energy=0.0108",
               "solid_liquid_energy=0.0108", "drop_radius=1e-3", "plate_width=8e-3", "numerics.end_time=0.1",
               "numerics.l0=1e-4", "numerics.output_interval=0.05"]
TATE_LOW_RATE = ["injection.flow_rate=4.4e-10", "numerics.end_time=12", "numerics.output_interval=0.25",
                 "numerics.time_step.viscous_capillary=0"]


def runs(name):
    """(label, case) pairs of one set."""
    sessile = ROOT / "cases" / "sessile_drop_2d.yaml"
    if name == "right_angle":
        for c1 in (0.5, 0.25, 0.1, 0.05):
            for placement in PLACEMENTS:
                yield f"{placement} c1={c1}", load_case(sessile, [*RIGHT_ANGLE, f"numerics.time_step.capillary={c1}",
                                                                  f"numerics.surface_forces={placement}"])
    elif name == "table2":
        for c1 in (0.25, 0.0625):
            for placement in PLACEMENTS:
                yield f"{placement} c1={c1}", load_case(sessile, ["tension_model=potential", "numerics.l0=1e-4",
                                                                  "numerics.end_time=1.0",
                                                                  "numerics.output_interval=0.05",
                                                                  f"numerics.time_step.capillary={c1}",
                                                                  f"numerics.surface_forces={placement}"])
    elif name == "sweep":
        for placement in PLACEMENTS:
            for angle in (30.0, 60.0, 90.0, 120.0, 150.0):
                spec = case_for(angle, MODELS["adhesion (Tier 1)"], 1.0e-4, 0.4).model_dump()
                spec["numerics"]["surface_forces"] = placement
                yield f"{placement} Young {angle:g}", validate_case(spec)
    elif name == "tate_low_rate":
        for c1 in (0.25, 0.125, 0.0625):
            yield f"projection c1={c1}", load_case(ROOT / "cases" / "tate_check_3d.yaml",
                                                   [*TATE_LOW_RATE, f"numerics.time_step.capillary={c1}"])
    else:
        raise SystemExit(f"unknown set {name!r}; choose from right_angle, table2, sweep, tate_low_rate")


def main():
    workdir = Path(tempfile.mkdtemp())
    for name in sys.argv[1:]:
        for index, (label, case) in enumerate(runs(name)):
            outcome = run_case(case, workdir / f"{name}-{index}.h5")
            m, s = outcome.summary["metrics"], outcome.summary
            figures = (f"drops {[d['volume_m3'] for d in m['drops']]} m^3" if "drops" in m else
                       f"circle fit {m.get('contact_angle_deg')} deg, 2 atan(h/b) {m.get('contact_angle_height_deg')} deg")
            print(f"{name} {label}: {outcome.status} {outcome.reason[:50]} {figures}, {s['steps']} steps, "
                  f"t = {s['sim_time_s']:.4g} s", flush=True)


if __name__ == "__main__":
    main()
