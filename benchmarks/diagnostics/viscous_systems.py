"""Iterations and time of the implicit viscous solve on one system of a case: the three-column Jacobi-PCG that the
engine uses against the deflated CG (engine/kernels/deflation.py) run on each velocity component.

Usage: python benchmarks/diagnostics/viscous_systems.py CASE.yaml STEPS [key.path=value ...]
Runs STEPS steps of the case, assembles that state's viscous system (body force only) and solves it from the
current velocities to the case's tolerance with both, three times each. The figures of docs/pressure-solver.md's
section on the viscous solve come from this script.
"""
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from benchmarks.diagnostics.ppe_systems import advance  # noqa: E402
from engine.kernels.deflation import solve_deflated_cg  # noqa: E402
from engine.kernels.sparse import solve_cg_columns  # noqa: E402
from engine.particles import FLUID  # noqa: E402
from engine.terms.viscosity import assemble_viscous_system  # noqa: E402


def main():
    case, sim, dt = advance(sys.argv[1], int(sys.argv[2]), sys.argv[3:])
    p, nl = sim.particles, sim.neighbours
    forcing = np.ascontiguousarray(np.broadcast_to(sim.body, p.position.shape))
    rows, indptr, indices, values, diag, rhs = assemble_viscous_system(
        p.position, p.velocity, nl.period, *nl.within(sim.re_visc), p.kind, FLUID, sim.density, sim.viscosity,
        p.wall_normal, p.wall_depth, 0.1 * sim.l0, sim.re_visc, sim.viscous_coefficient, forcing, dt)
    settings = case.numerics.viscosity
    start = np.ascontiguousarray(p.velocity[rows, :sim.dimension].T)
    nu = float((sim.viscosity / sim.density).max())
    print(f"t = {sim.t:.4g} s, {len(rows)} unknowns, nu dt / l0^2 = {nu * dt / sim.l0 ** 2:.3g}")
    for _ in range(3):
        x = start.copy()
        began = time.perf_counter()
        iterations, _ = solve_cg_columns(indptr, indices, values, diag, np.ascontiguousarray(rhs), x,
                                         settings.tolerance, settings.max_iterations)
        columns = time.perf_counter() - began
        began, deflated = time.perf_counter(), 0
        for c in range(sim.dimension):
            xc = start[c].copy()
            deflated += solve_deflated_cg(indptr, indices, values, diag, np.ascontiguousarray(rhs[c]), xc,
                                          settings.tolerance, settings.max_iterations, p.position[rows],
                                          case.numerics.pressure.deflation_cell * sim.l0, sim.re_visc)[0]
        each = time.perf_counter() - began
        print(f"three-column Jacobi-PCG: {iterations.tolist()} iterations, {1e3 * columns:.2f} ms | "
              f"deflated CG per component: {deflated} iterations in all, {1e3 * each:.2f} ms")


if __name__ == "__main__":
    main()
