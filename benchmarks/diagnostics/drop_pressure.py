"""Radial profile of the PPE pressure and number density in a drop after STEPS steps, and the potential's virial.

The mechanical pressure of a pair-potential liquid is the PPE pressure plus the virial
(1/(2 d l0^d)) sum_j C r (r - l0)(r - re) of the potential; docs/wettability.md compares both with sigma/R.
Usage: python benchmarks/diagnostics/drop_pressure.py CASE.yaml STEPS [key.path=value ...]
"""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from engine.scene import build_scene  # noqa: E402
from engine.simulate import Simulation  # noqa: E402
from engine.spec import load_case  # noqa: E402


def main():
    case = load_case(sys.argv[1], sys.argv[3:])
    if case.tension_method() != "potential":
        sys.exit("drop_pressure.py diagnoses the pair potential: add tension_model=potential for a free drop")
    sim = Simulation(case, build_scene(case))
    p, l0 = sim.particles, case.numerics.l0
    for _ in range(int(sys.argv[2])):
        sim.begin_step()
        health = sim.step(sim.dt_towards(case.numerics.end_time))
    print(f"after {sim.steps} steps: max speed {health.max_speed:.3g} m/s")
    liquid = sim.is_fluid & (p.phase == 0)
    r = np.sqrt(((p.position - p.position[liquid].mean(axis=0)) ** 2).sum(axis=1)) / l0
    for ring in range(int(r[liquid].max()) + 1):
        m = liquid & (r >= ring) & (r < ring + 1)
        if m.any():
            print(f"r {ring:3d}-{ring + 1:3d} l0: P {p.pressure[m].mean():9.2f} +- {p.pressure[m].std():7.2f} Pa  "
                  f"n/n0 {sim.n[m].mean() / sim.n0:.3f}  surface {sim.surface[m].sum()}/{m.sum()}")
    c, re, d, nl = sim.surface_forces.coefficients[0, 0], case.numerics.radius("tension"), sim.dimension, sim.neighbours
    inner = liquid & (r < 0.5 * r[liquid].max())
    virial = []
    for i in np.nonzero(inner)[0]:
        js = nl.index[nl.start[i]:nl.start[i + 1]]
        dist = np.sqrt(((p.position[js] - p.position[i]) ** 2).sum(axis=1))
        dist = dist[(dist > 0) & (dist < re)]
        virial.append((c * dist * (dist - l0) * (dist - re)).sum() / (2 * d * l0 ** d))
    ppe, vir = p.pressure[inner].mean(), float(np.mean(virial))
    print(f"inner half: PPE {ppe:.1f} Pa, virial {vir:.1f} Pa, sum {ppe + vir:.1f} Pa; sigma/R analytic "
          f"{(d - 1) * case.tension() / (np.sqrt(liquid.sum() / np.pi) * l0 if d == 2 else (3 * liquid.sum() / (4 * np.pi)) ** (1 / 3) * l0):.2f} Pa")


if __name__ == "__main__":
    main()
