"""Iterations of Jacobi-PCG and the deflated CG on one PPE system of a case, and the matrix's symmetry.

Usage: python benchmarks/diagnostics/ppe_systems.py CASE.yaml STEPS [key.path=value ...]
Runs STEPS steps of the case (with Jacobi-PCG), then takes that step's pressure system and solves it from the
same warm start with both solvers at the case's tolerance. Prints the unknowns, the largest asymmetry
|A - A^T| relative to the largest entry, and each solver's iterations and residual. The iteration figures of
docs/pressure-solver.md for the catheter scenes and the sessile drop come from this script.
"""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from engine.kernels.deflation import solve_deflated_cg  # noqa: E402
from engine.kernels.sparse import solve_cg  # noqa: E402
from engine.scene import build_scene  # noqa: E402
from engine.simulate import Simulation  # noqa: E402
from engine.spec import load_case  # noqa: E402


def asymmetry(indptr, indices, values):
    rows = np.repeat(np.arange(len(indptr) - 1), np.diff(indptr))
    entries = dict(zip(zip(rows.tolist(), indices.tolist()), values.tolist()))
    worst = max((abs(v - entries.get((j, i), 0.0)) for (i, j), v in entries.items()), default=0.0)
    return worst / max(np.abs(values).max(), 1e-300) if len(values) else 0.0


def advance(case_file, steps, overrides):
    """The case's simulation after ``steps`` steps (at least one), and the last step's dt (s)."""
    case = load_case(case_file, overrides)
    sim = Simulation(case, build_scene(case))
    dt = 0.0
    for _ in range(max(1, steps)):
        sim.begin_step()
        dt = sim.dt_towards(case.numerics.end_time)
        sim.step(dt)
    return case, sim, dt


def main():
    case, sim, dt = advance(sys.argv[1], int(sys.argv[2]), [*sys.argv[3:], "numerics.pressure.method=jacobi_cg"])
    rows, indptr, indices, values, diag, rhs, guess = sim.pressure_system(dt)
    solver = case.numerics.pressure
    print(f"t = {sim.t:.4g} s, {len(diag)} unknowns, asymmetry {asymmetry(indptr, indices, values):.2e}")
    x = guess.copy()
    print("jacobi_cg   iterations %d, residual %.2e" % solve_cg(indptr, indices, values, diag, rhs, x, solver.tolerance,
                                                             solver.max_iterations))
    x = guess.copy()
    print("deflated_cg iterations %d, residual %.2e" % solve_deflated_cg(
        indptr, indices, values, diag, rhs, x, solver.tolerance, solver.max_iterations, sim.particles.position[rows],
        solver.deflation_cell * sim.l0, sim.re_lap))


if __name__ == "__main__":
    main()
