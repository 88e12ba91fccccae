"""Vertical force balance on a hanging drop in a catheter run (docs/catheter.md, "Why the drop does not fall").

Reads one frame of a result file, rebuilds the neighbour list there and sums, over the liquid below the tip
(the drop) and over all liquid: the wall's adhesion potential, the liquid-liquid potential, the pressure
gradient and the reduced weight, against the most a contact line can hold (2 pi r_out sigma in 3D; in 2D
2 sigma, per metre of depth, as are all the 2D forces).

Usage: python benchmarks/diagnostics/catheter_forces.py CASE.yaml RESULT.h5 FRAME
(the case the result was run from, e.g. cases/catheter_coarse_3d.yaml, and a frame index)
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from engine.io.results import ResultFile  # noqa: E402
from engine.kernels.operators import gradient  # noqa: E402
from engine.scene import build_scene  # noqa: E402
from engine.simulate import Simulation  # noqa: E402
from engine.spec import load_case  # noqa: E402
from engine.terms.interfacial_tension import potential_acceleration  # noqa: E402


def main(case_path, result_path, frame_index):
    case = load_case(case_path)
    sim = Simulation(case, build_scene(case))
    with ResultFile(result_path) as result:
        frame = result.frame(frame_index)
    d, p = case.numerics.dimension, sim.particles
    count = len(frame["kind"])
    p.position, p.velocity = frame["position"].astype(float), frame["velocity"].astype(float)
    p.kind, p.phase = frame["kind"].astype(np.int8), frame["phase"].astype(np.int8)
    p.pressure, p.ids = frame["pressure"].astype(float), frame["id"]
    p.wall_normal, p.wall_depth = np.zeros((count, d)), np.zeros(count)     # not used by these forces
    sim._set_derived(count)
    sim.neighbours.invalidate()
    sim.neighbours.build(p.position)
    nl, forces = sim.neighbours, sim.surface_forces
    liquid = (p.kind == 0) & (p.phase == 0)
    drop = liquid & (p.position[:, -1] < 0.0)
    mass = sim.density * sim.l0 ** d
    wall_only, liquid_only = forces.coefficients.copy(), forces.coefficients.copy()
    wall_only[0, 0] = 0.0
    liquid_only[0, 1:] = 0.0
    print(f"frame {frame_index} at t = {frame['time']:.4g} s; vertical forces, N (drop = liquid below the tip)")
    for name, coefficients in (("wall adhesion potential", wall_only), ("liquid-liquid potential", liquid_only)):
        a = potential_acceleration(p.position, nl.period, nl.start, nl.index, p.phase, sim.is_fluid, coefficients,
                                   sim.density, sim.l0, forces.re, sim.l0 ** d)
        print(f"  {name:26s} drop {np.sum(mass[drop] * a[drop, -1]):+.3e}   all liquid "
              f"{np.sum(mass[liquid] * a[liquid, -1]):+.3e}")
    g = gradient(p.position, nl.period, nl.start, nl.index, p.pressure, sim.is_fluid, sim.in_equation, sim.re_grad,
                 sim.n0_grad, case.numerics.gradient == "corrected",
                 sim.surface if sim.surface_pressure else np.zeros(p.count, dtype=bool), sim.thin_wall, sim.density)
    print(f"  {'pressure gradient':26s} drop {-np.sum(sim.l0 ** d * g[drop, -1]):+.3e}   all liquid "
          f"{-np.sum(sim.l0 ** d * g[liquid, -1]):+.3e}")
    print(f"  {'reduced weight':26s} drop {-np.sum(mass[drop]) * case.body_acceleration():+.3e}   all liquid "
          f"{-np.sum(mass[liquid]) * case.body_acceleration():+.3e}")
    hold = np.pi * case.tube.outer_diameter * case.tension() if d == 3 else 2.0 * case.tension()
    print(f"  most the contact line can hold ({'2 pi r_out sigma' if d == 3 else '2 sigma, per m'}): {hold:.3e}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]))
