"""Growth of the largest speed in a water column at rest, periodic in x (no side walls): the stillness diagnosis.

The hydrostatic_2d case is run with its side walls replaced by a periodic axis. The script prints the largest
fluid speed every 20 steps. The initial transient decays, then a single column starts to slide and grows
exponentially from round-off. Extra arguments are spec overrides, e.g. numerics.gradient=standard. Quoted in
docs/validation.md.
"""
import sys
from pathlib import Path

import numpy as np

from engine.scene import _assemble, _vertical, lattice_block, wall_shell
from engine.simulate import Simulation
from engine.spec import load_case, wall_layers

ROOT = Path(__file__).resolve().parents[2]


def periodic_column(overrides):
    case = load_case(ROOT / "cases/hydrostatic_2d.yaml", ["numerics.end_time=1", *overrides])
    n = case.numerics
    layers = wall_layers(n)
    fluid = lattice_block([0, 0], [case.tank_width, case.liquid_depth], n.l0)
    floor = wall_shell([0, 0], [case.tank_width, case.wall_height], n.l0, layers, np.array([False, True]),
                       np.array([False, False]))
    scene = _assemble(fluid, floor, np.array([case.tank_width, 0.0]), np.array([0, -(layers + 2) * n.l0]),
                      np.array([case.tank_width, 2 * case.wall_height]), case, _vertical(2, -case.gravity))
    return case, Simulation(case, scene)


if __name__ == "__main__":
    case, sim = periodic_column(sys.argv[1:])
    for step in range(1, 201):
        sim.begin_step()
        health = sim.step(sim.dt_towards(case.numerics.end_time))
        if step % 20 == 0:
            print(f"step {step:4d}  t = {sim.t:.3f} s  max speed {health.max_speed:.2e} m/s")
