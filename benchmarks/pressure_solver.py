"""Pressure Poisson solver comparison on real PPE systems taken from a running 2D dam break.

Compares, on the same matrices and to the same relative tolerance: the engine's numba Jacobi-PCG
(cold and warm-started from the previous step's pressure), its deflated CG with cells of 4, 6 and 8 l0
(engine/kernels/deflation.py, the default from 1000 unknowns), IC(0)-preconditioned CG in numba
(benchmarks/ic0.py; sequential triangular solves, factorisation included) and pyamg
smoothed-aggregation AMG as a CG preconditioner (setup included, as the matrix changes every step). Writes docs/benchmarks/pressure_solver.json.
Needs the ``bench`` extra (scipy, pyamg).
"""
import json
import sys
import time
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from engine.kernels.deflation import solve_deflated_cg  # noqa: E402
from engine.kernels.sparse import solve_cg  # noqa: E402
from engine.scene import build_scene  # noqa: E402
from engine.simulate import Simulation  # noqa: E402
from engine.spec import load_case  # noqa: E402

from ic0 import solve_ic_cg  # noqa: E402  (benchmarks/ is on sys.path when run as a script)


def timed(fn, repeats=3):
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - start)
    return best, result


def main(l0=0.0028, tolerance=1e-8):
    import pyamg
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    case = load_case(ROOT / "cases/dam_break_2d.yaml", [f"numerics.l0={l0}", "numerics.end_time=0.12"])
    sim = Simulation(case, build_scene(case))
    rows_out = []
    while sim.t < case.numerics.end_time - 1e-12:
        sim.begin_step()
        dt = sim.dt_towards(case.numerics.end_time)
        sim.step(dt)
        if sim.steps % 60 != 0:
            continue
        # the state after the step is the next step's warm start; rebuild this step's system to measure it
        rows, indptr, indices, values, diag, rhs, guess = sim.pressure_system(dt)
        n = len(diag)
        A = sp.csr_matrix((values, indices, indptr), shape=(n, n)) + sp.diags(diag)
        b_norm = np.linalg.norm(rhs)
        row = {"t_s": sim.t, "unknowns": n, "nonzeros": int(A.nnz)}

        t, (it, res) = timed(lambda: solve_cg(indptr, indices, values, diag, rhs, np.zeros(n), tolerance, 100000))
        row["jacobi_cg_cold"] = {"seconds": t, "iterations": int(it)}
        t, (it, res) = timed(lambda: solve_cg(indptr, indices, values, diag, rhs, guess.copy(), tolerance, 100000))
        row["jacobi_cg_warm"] = {"seconds": t, "iterations": int(it), "residual": float(res)}

        def with_scipy(make_preconditioner):
            count = [0]
            M = make_preconditioner()
            x, info = spla.cg(A, rhs, x0=guess.copy(), rtol=tolerance, M=M, maxiter=100000,
                              callback=lambda xk: count.__setitem__(0, count[0] + 1))
            return count[0], float(np.linalg.norm(rhs - A @ x) / b_norm)

        positions = sim.particles.position[rows]
        for cell in (4, 6, 8):
            t, (it, res) = timed(lambda: solve_deflated_cg(indptr, indices, values, diag, rhs, guess.copy(), tolerance,
                                                           100000, positions, cell * l0, sim.re_lap))
            row[f"deflated_cg_{cell}l0_warm"] = {"seconds": t, "iterations": int(it), "residual": float(res)}

        t, (it, res) = timed(lambda: solve_ic_cg(indptr, indices, values, diag, rhs, guess.copy(), tolerance, 100000))
        row["ic0_cg_warm"] = {"seconds": t, "iterations": int(it), "residual": float(res)}

        def amg():
            return pyamg.smoothed_aggregation_solver(A.tocsr()).aspreconditioner(cycle="V")

        t, (it, res) = timed(lambda: with_scipy(amg))
        row["amg_cg_pyamg_warm"] = {"seconds": t, "iterations": it, "residual": res}
        print(json.dumps(row), flush=True)
        rows_out.append(row)
    out = ROOT / "docs" / "benchmarks" / "pressure_solver.json"
    out.write_text(json.dumps({"case": "dam_break_2d", "l0": l0, "tolerance": tolerance,
                               "threads": numba.get_num_threads(), "systems": rows_out}, indent=1))


if __name__ == "__main__":
    main()
