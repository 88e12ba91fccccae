"""Sessile-drop benchmark: the emergent contact angle against Young's for every wettability model, and run time
against angle error over resolution.

Each angle is chosen through the energies only: gamma^l = 10.8 mN/m, gamma^sl = 10 mN/m and
gamma^s = gamma^sl + gamma^l cos(theta_Y). The contact_angle models are given theta_Y itself. Models: the
surface-pressure tension with the contact-line force (the default), and the pair potential with each wall model. The liquid has the
density of water and mu = 0.05 Pa s, so that a 1 mm drop settles in a few tenths of a second. The contact-line
force's sites are one per contact line (the default on a 2D plate), or the edge particles
(wettability.contact_line_sites).

Writes docs/benchmarks/contact_angle.json and docs/benchmarks/contact_angle.png.
Usage: python benchmarks/contact_angle.py [--quick | --only MODEL ... [--resolution] | --paper-options]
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

GAMMA_L, GAMMA_SL = 10.8e-3, 10.0e-3
# (tension model, wettability): the pair potential with each wall model, and the surface pressure (the default)
# with the contact-line force whose wall pull comes from the energies or from the angle, at one site per contact
# line (the default sites on a 2D plate) or at the edge particles
MODELS = {
    "surface pressure + contact line, energies (default: one site per line)": ("surface_pressure",
                                                                               {"model": "adhesion"}),
    "surface pressure + contact line, angle input": ("surface_pressure", {"model": "contact_angle"}),
    "surface pressure + contact line, energies, edge particles": ("surface_pressure", {
        "model": "adhesion", "contact_line_sites": "edge_particles"}),
    "adhesion (Tier 1)": ("potential", {"model": "adhesion"}),
    "contact_angle (input)": ("potential", {"model": "contact_angle"}),
    "paper, recommended options": ("potential", {"model": "paper"}),
    "paper, curvature factor none": ("potential", {"model": "paper", "paper": {"curvature_factor": "none"}}),
}
# the paper's model with each other choice of its ambiguities A1-A7 (PHYSICS 4), one at a time, from the
# recommended options and from the curvature factor off (the set whose runs last longest)
PAPER_ALTERNATIVES = [("A1", "pair_sums", "all_neighbours"), ("A2", "tension_reference", "per_particle"),
                      ("A3", "surface_normal", "liquid"), ("A4", "heaviside_input", "signed"),
                      ("A5", "curvature_factor", "sin"), ("A6", "curvature_sign", "none"),
                      ("A7", "dimension_factor", "one")]
for ambiguity, option, choice in PAPER_ALTERNATIVES:
    MODELS[f"paper, {ambiguity} {option}={choice}"] = ("potential", {"model": "paper", "paper": {option: choice}})
for ambiguity, option, choice in PAPER_ALTERNATIVES:
    if option != "curvature_factor":
        MODELS[f"paper, curvature none, {ambiguity} {option}={choice}"] = (
            "potential", {"model": "paper", "paper": {"curvature_factor": "none", option: choice}})
RESOLVED = "surface pressure + contact line, energies (default: one site per line)"   # the resolution series' model


def case_for(angle, model, l0, end_time):
    tension_model, wettability = model
    wettability = dict(wettability)
    if wettability["model"] == "contact_angle":
        wettability["contact_angle"] = angle
    return validate_case({
        "kind": "sessile_drop", "name": f"sessile-{angle:g}", "tension_model": tension_model,
        "liquid": {"name": "test liquid", "density": 1000.0, "viscosity": 0.05, "surface_energy": GAMMA_L},
        "solid": {"name": "test plate", "surface_energy": GAMMA_SL + GAMMA_L * math.cos(math.radians(angle))},
        "solid_liquid_energy": GAMMA_SL, "wettability": wettability, "drop_radius": 1.0e-3, "plate_width": 1.0e-2,
        "numerics": {"dimension": 2, "l0": l0, "end_time": end_time, "output_interval": end_time / 20}})


def measure(case, workdir):
    started = time.perf_counter()
    outcome = run_case(case, Path(workdir) / f"{case.name}.h5")
    wall = time.perf_counter() - started
    m = outcome.summary["metrics"]

    def finite(value):      # a drop spread flat has no cap to fit: null, not NaN (which is not JSON)
        return value if value is not None and math.isfinite(value) else None

    return {"status": outcome.status, "reason": outcome.reason, "young_angle_deg": m["young_angle_deg"],
            "contact_angle_deg": finite(m.get("contact_angle_deg")),
            "contact_angle_height_deg": finite(m.get("contact_angle_height_deg")),
            "spurious_speed_m_s": m["spurious_speed_m_s"], "particles": outcome.summary["particles"],
            "steps": outcome.summary["steps"], "wall_time_s": wall,
            "ms_per_step": {k: 1e3 * v / max(1, outcome.summary["steps"]) for k, v in outcome.summary["timing_s"].items()}}


def plot(result, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    left.plot([0, 180], [0, 180], "k:", label="Young")
    for model, rows in result["angles"].items():
        ok = [r for r in rows if r["status"] == "completed" and r["contact_angle_deg"] is not None]
        if ok:      # models whose every run failed (most of the paper's option sets) have no points
            left.plot([r["young_angle_deg"] for r in ok], [r["contact_angle_deg"] for r in ok], "o-", label=model)
    left.set(xlabel="Young's angle (deg)", ylabel="emergent angle (deg)", title="2D sessile drop")
    left.legend(fontsize=7)
    for angle, rows in result["resolution"].items():
        ok = [r for r in rows if r["status"] == "completed" and r["contact_angle_deg"] is not None]
        right.loglog([r["wall_time_s"] for r in ok], [max(0.05, abs(r["contact_angle_deg"] - r["young_angle_deg"]))
                                                      for r in ok], "o-", label=f"Young {angle} deg")
        for r in ok:
            right.annotate(f"l0={r['l0']:g}", (r["wall_time_s"], max(0.05, abs(r["contact_angle_deg"] - r["young_angle_deg"]))),
                           fontsize=7)
    right.set(xlabel="run time (s)", ylabel="|angle error| (deg)")
    right.set_title(f"{result.get('resolution_model', RESOLVED)}, three resolutions", fontsize=8)
    right.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="two angles, one model, short runs (a smoke test)")
    parser.add_argument("--only", nargs="+", choices=list(MODELS), help="rerun these models only, keeping the other "
                        "rows of docs/benchmarks/contact_angle.json")
    parser.add_argument("--paper-options", action="store_true", help="run the paper model's option sets only "
                        "(one ambiguity changed at a time), keeping the other rows")
    parser.add_argument("--resolution", action="store_true", help="with --only: rerun the resolution series too")
    args = parser.parse_args()
    angles = [30.0, 90.0] if args.quick else [30.0, 60.0, 90.0, 120.0, 150.0]
    models = dict(list(MODELS.items())[:1]) if args.quick else MODELS
    end_time = 0.05 if args.quick else 0.4
    result = {"end_time_s": end_time, "angles": {}, "resolution": {}}
    previous = ROOT / "docs" / "benchmarks" / "contact_angle.json"
    if args.paper_options:
        args.only = [name for name in MODELS if name.startswith("paper, A") or name.startswith("paper, curvature none, ")]
    if args.only:
        result = json.loads(previous.read_text())
        result.setdefault("resolution_model", "adhesion (Tier 1)")     # files written before the surface pressure
        models = {name: MODELS[name] for name in args.only}
        # drop the rows of models whose label is no longer in MODELS
        result["angles"] = {name: rows for name, rows in result["angles"].items() if name in MODELS}
    with tempfile.TemporaryDirectory() as workdir:
        for name, model in models.items():
            rows = []
            for angle in angles:
                row = {"l0": 1.0e-4, **measure(case_for(angle, model, 1.0e-4, end_time), workdir)}
                print(f"{name:32s} Young {row['young_angle_deg']:6.1f}  emergent {row['contact_angle_deg']}  "
                      f"({row['wall_time_s']:.1f} s, {row['status']})", flush=True)
                rows.append(row)
            result["angles"][name] = rows
        if not args.only or args.resolution:
            result["resolution"], result["resolution_model"] = {}, RESOLVED
        for angle in ([] if args.only and not args.resolution else [90.0] if args.quick else [30.0, 90.0]):
            rows = []
            for l0 in ([1.0e-4] if args.quick else [1.25e-4, 1.0e-4, 0.7e-4]):
                row = {"l0": l0, **measure(case_for(angle, MODELS[RESOLVED], l0, end_time), workdir)}
                print(f"resolution l0 = {l0:g}: Young {angle:g}, emergent {row['contact_angle_deg']} "
                      f"({row['wall_time_s']:.1f} s)", flush=True)
                rows.append(row)
            result["resolution"][f"{angle:g}"] = rows
    out = ROOT / "docs" / "benchmarks"
    out.mkdir(parents=True, exist_ok=True)
    suffix = "-quick" if args.quick else ""
    (out / f"contact_angle{suffix}.json").write_text(json.dumps(result, indent=1))
    plot(result, out / f"contact_angle{suffix}.png")
    print(f"wrote {out / f'contact_angle{suffix}.json'}")


if __name__ == "__main__":
    main()
