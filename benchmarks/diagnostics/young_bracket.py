"""Young's angle approached from both sides: the 2D drops of benchmarks/contact_angle.py (R = 10 l0, 0.8 s),
each started as a circular cap on either side of its Young angle (``initial_angle``), and the in-situ
liquid-wall potential sum under the middle of the wetted base against the lattice S_wall.

Usage: python benchmarks/diagnostics/young_bracket.py [key.path=value ...]
       python benchmarks/diagnostics/young_bracket.py --shapes YOUNG START OUT.png [key.path=value ...]
       python benchmarks/diagnostics/young_bracket.py --ellipse [key.path=value ...]
The first form prints one JSON line per drop: the circle-fit angle, 2 atan(h/b) and the RMS distance (in l0)
of the fitted surface particles from their circle, every 0.1 s, and at the end the liquid-wall sum and the
height of the first liquid layer above the wall layer. The second draws the drop at six times. The third
follows a free 2D drop (cases/droplet_2d.yaml at l0 = 0.1 mm, mu = 0.05 Pa s) from a 2:1 ellipse: its aspect
ratio and rigid rotation every 0.02 s.
The drop figures of docs/wettability.md, "Young's angle from both sides", come from this script (the lattice
moduli and tensions from lattice_moduli.py).
"""
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from contact_angle import MODELS, case_for  # noqa: E402
from engine.observe.drops import cap_angle_deg, fit_circle, height_angle_deg  # noqa: E402
from engine.scene import build_scene  # noqa: E402
from engine.simulate import Simulation, SimulationFailed  # noqa: E402
from engine.spec import load_case, validate_case  # noqa: E402
from engine.spec.loading import apply_overrides  # noqa: E402
from engine.terms.interfacial_tension import potential, split_sum  # noqa: E402

END_TIME = 0.8
PAIRS = [(30, 90), (30, 20), (60, 90), (60, 35), (90, 120), (90, 60), (120, 90), (120, 150)]


def simulation(young, start, overrides):
    spec = case_for(young, MODELS["adhesion (Tier 1)"], 1.0e-4, END_TIME).model_dump()
    spec["initial_angle"] = start
    case = validate_case(apply_overrides(spec, overrides))
    return Simulation(case, build_scene(case))


def run_to(sim, t):
    while sim.t < t * (1 - 1e-9):
        sim.begin_step()
        sim.step(sim.dt_towards(t))


def shape(sim):
    """(circle-fit angle, 2 atan(h/b), RMS distance of the fitted particles from the circle in l0)."""
    p, l0 = sim.particles, sim.l0
    liquid = sim.is_fluid & (p.phase == 0)
    surface = p.position[liquid & sim.surface]
    upper = surface[surface[:, -1] > 1.5 * l0]
    centre, radius = fit_circle(upper)
    residual = np.sqrt(((np.sqrt(((upper - centre) ** 2).sum(axis=1)) - radius) ** 2).mean()) / l0
    return cap_angle_deg(surface, l0), height_angle_deg(p.position[liquid], l0), residual


def wall_contact(sim):
    """Under the middle 60 % of the base: the sum of phi over liquid-wall pairs per liquid column (one per
    particle of the first layer) over S_wall, and the mean height of the first layer above the wall layer (l0)."""
    p, l0 = sim.particles, sim.l0
    re = sim.case.numerics.radius("tension") / l0
    liquid = p.position[sim.is_fluid & (p.phase == 0)]
    wall = p.position[~sim.is_fluid]
    base = liquid[liquid[:, -1] < l0, 0]
    lo, hi = base.min() + 0.2 * (base.max() - base.min()), base.max() - 0.2 * (base.max() - base.min())
    middle = liquid[(liquid[:, 0] > lo) & (liquid[:, 0] < hi)]
    total = sum(potential(np.sqrt(((wall - x) ** 2).sum(axis=1)) / l0, re).sum() for x in middle)
    first_layer = middle[middle[:, -1] < l0, -1]
    return total / len(first_layer) / split_sum(2, re), first_layer.mean() / l0 + 0.5


def bracket(overrides):
    for young, start in PAIRS:
        sim, started, history = simulation(young, start, overrides), time.perf_counter(), []
        row = {"young_deg": young, "initial_angle_deg": start, "t_circle_height_residual": history}
        try:
            for k in range(1, 9):
                run_to(sim, k * END_TIME / 8)
                history.append([round(sim.t, 3), *(round(v, 2) for v in shape(sim))])
            wall_sum, gap = wall_contact(sim)
            row.update(status="completed", wall_sum_over_s_wall=round(wall_sum, 3), first_layer_height_l0=round(gap, 3))
        except SimulationFailed as failure:
            row.update(status=f"failed: {failure}")
        print(json.dumps({**row, "wall_time_s": round(time.perf_counter() - started)}), flush=True)


def draw(young, start, out, overrides):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    sim = simulation(young, start, overrides)
    times = np.linspace(0.0, END_TIME / 2, 6)
    fig, axes = plt.subplots(len(times), 1, figsize=(7, 1.6 * len(times)))
    for ax, t in zip(axes, times):
        run_to(sim, t)
        liquid = sim.is_fluid & (sim.particles.phase == 0)
        x = sim.particles.position[liquid] * 1e3
        ax.scatter(x[:, 0], x[:, 1], s=3, c=np.where(sim.surface[liquid], "tab:red", "tab:blue"))
        ax.set(xlim=(-3, 3), ylim=(-0.1, 1.8), aspect="equal")
        ax.set_title(f"t = {sim.t:.2f} s", fontsize=8)
    axes[-1].set_xlabel("x (mm)")
    fig.suptitle(f"Young {young} deg, started as a {start} deg cap", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=90)


def ellipse(overrides):
    case = load_case(ROOT / "cases" / "droplet_2d.yaml", ["tension_model=potential", "initial_shape=ellipse", "aspect_ratio=2.0", "numerics.l0=1e-4",
                                                          "liquid.viscosity=0.05", "numerics.end_time=0.2", *overrides])
    sim = Simulation(case, build_scene(case))
    for k in range(1, 11):
        run_to(sim, 0.02 * k)
        x = sim.particles.position[sim.is_fluid]
        v = sim.particles.velocity[sim.is_fluid]
        x, v = x - x.mean(axis=0), v - v.mean(axis=0)
        spread = np.linalg.eigvalsh(np.cov(x.T))
        omega = (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0]).sum() / (x ** 2).sum()
        print(f"t = {sim.t:.2f} s  aspect ratio {np.sqrt(spread[-1] / spread[0]):.3f}  rotation {omega:.3g} rad/s  "
              f"max speed {np.sqrt((v ** 2).sum(axis=1)).max():.3g} m/s", flush=True)


if __name__ == "__main__":
    if sys.argv[1:2] == ["--shapes"]:
        draw(int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5:])
    elif sys.argv[1:2] == ["--ellipse"]:
        ellipse(sys.argv[2:])
    else:
        bracket(sys.argv[1:])
