"""Deflated CG of the pressure equation (engine/kernels/deflation.py) against direct solves and Jacobi-PCG."""
from pathlib import Path

import numpy as np
import pytest

from engine.kernels.deflation import cell_aggregates, cholesky, solve_deflated_cg
from engine.kernels.sparse import solve_cg
from engine.scene import build_scene
from engine.simulate import Simulation
from engine.spec import load_case
from tests.engine.test_sparse import laplacian_like

ROOT = Path(__file__).resolve().parents[2]


def lattice_poisson(side, spacing=1.0):
    """The 5-point Laplacian of a side x side lattice with P = 0 beyond its edges, and the lattice positions."""
    index = np.arange(side * side).reshape(side, side)
    indptr, indices, values = [0], [], []
    for a in range(side):
        for b in range(side):
            for da, db in ((-1, 0), (1, 0), (0, -1), (0, 1)):
                if 0 <= a + da < side and 0 <= b + db < side:
                    indices.append(index[a + da, b + db])
                    values.append(-1.0)
            indptr.append(len(indices))
    grid = np.stack(np.meshgrid(np.arange(side), np.arange(side), indexing="ij"), -1).reshape(-1, 2) * spacing
    return np.array(indptr), np.array(indices), np.array(values), np.full(side * side, 4.0), grid


def dense(indptr, indices, values, diag):
    a = np.diag(diag)
    for i in range(len(diag)):
        a[i, indices[indptr[i]:indptr[i + 1]]] = values[indptr[i]:indptr[i + 1]]
    return a


def test_cells_are_numbered_compactly_in_cell_order():
    pos = np.array([[2.5, 0.1], [0.2, 0.3], [0.4, 2.2], [2.1, 0.9], [0.1, 0.1]])
    aggregate, count = cell_aggregates(pos, 1.0)
    # occupied cells (0,0), (0,2) and (2,0) relative to the lowest corner, numbered in that order
    assert count == 3
    assert list(aggregate) == [2, 0, 1, 2, 0]


def banded(e, band):
    """The banded storage of ``coarse_matrix``: out[i, i - j] = e[i, j] for 0 <= i - j <= band."""
    out = np.zeros((len(e), band + 1))
    for i in range(len(e)):
        for j in range(max(0, i - band), i + 1):
            out[i, i - j] = e[i, j]
    return out


def test_banded_cholesky_matches_numpy():
    rng = np.random.default_rng(3)
    k, band = 40, 5
    e = np.zeros((k, k))
    for i in range(k):
        for j in range(max(0, i - band), i):
            e[i, j] = e[j, i] = -rng.uniform(0.1, 1.0)
    e += np.diag(-e.sum(axis=1) + 1.0)
    assert np.allclose(cholesky(banded(e, band)), banded(np.linalg.cholesky(e), band), rtol=0, atol=1e-12)


def test_coarse_matrix_that_is_not_positive_definite_is_refused():
    with pytest.raises(ValueError, match="not positive definite"):
        cholesky(banded(np.array([[1.0, 2.0], [2.0, 1.0]]), 1))


def test_lattice_poisson_is_solved_in_a_fraction_of_the_jacobi_iterations():
    indptr, indices, values, diag, grid = lattice_poisson(48)
    rng = np.random.default_rng(4)
    b = rng.normal(size=len(diag))
    jacobi = np.zeros_like(b)
    jacobi_iterations, _ = solve_cg(indptr, indices, values, diag, b, jacobi, 1e-10, 10000)
    x = np.zeros_like(b)
    iterations, residual = solve_deflated_cg(indptr, indices, values, diag, b, x, 1e-10, 10000, grid, 6.0, 1.0)
    exact = np.linalg.solve(dense(indptr, indices, values, diag), b)
    assert np.abs(x - exact).max() <= 1e-8 * np.abs(exact).max()
    # the returned residual is the true one of the returned solution
    true = np.linalg.norm(b - dense(indptr, indices, values, diag) @ x) / np.linalg.norm(b)
    assert residual <= 1e-10 and true == pytest.approx(residual, rel=1e-3, abs=1e-14)
    assert iterations * 2 < jacobi_iterations          # 61 against 171


def test_random_couplings_warm_start_and_zero_right_hand_side():
    indptr, indices, values, diag, matrix = laplacian_like(300, 5)
    pos = np.random.default_rng(6).uniform(0.0, 10.0, (300, 2))      # couplings reach across the whole box
    b = np.random.default_rng(7).normal(size=300)
    x = np.random.default_rng(8).normal(size=300)
    iterations, residual = solve_deflated_cg(indptr, indices, values, diag, b, x, 1e-10, 1000, pos, 3.0, 15.0)
    assert residual <= 1e-10 and np.allclose(matrix @ x, b, atol=1e-8 * np.linalg.norm(b))
    again = x.copy()
    assert solve_deflated_cg(indptr, indices, values, diag, b, again, 1e-6, 1000, pos, 3.0, 15.0)[0] == 0
    zero = np.ones(300)
    assert solve_deflated_cg(indptr, indices, values, diag, np.zeros(300), zero, 1e-8, 1000, pos, 3.0, 15.0) == \
        (0, 0.0) and not zero.any()


def test_dam_break_pressure_system_gives_the_jacobi_pressure():
    """On the PPE of a running 2D dam break, both solvers reach the same pressure within the tolerance."""
    case = load_case(ROOT / "cases/dam_break_2d.yaml", ["numerics.l0=0.008", "numerics.end_time=0.05"])
    sim = Simulation(case, build_scene(case))
    while sim.t < 0.05 - 1e-12:
        sim.begin_step()
        dt = sim.dt_towards(0.05)
        sim.step(dt)
    rows, indptr, indices, values, diag, rhs, guess = sim.pressure_system(dt)
    jacobi, deflated = guess.copy(), guess.copy()
    jacobi_iterations, _ = solve_cg(indptr, indices, values, diag, rhs, jacobi, 1e-10, 10000)
    iterations, _ = solve_deflated_cg(indptr, indices, values, diag, rhs, deflated, 1e-10, 10000,
                                      sim.particles.position[rows], 6 * sim.l0, sim.re_lap)
    assert 0 < iterations < jacobi_iterations / 2       # deflated, not the fallback
    assert np.abs(deflated - jacobi).max() <= 1e-7 * np.abs(jacobi).max()


def test_an_unsymmetric_system_is_solved_by_the_jacobi_fallback():
    """The deflation assumes a symmetric matrix; a catheter's PPE once lost its symmetry on two pairs and the
    deflated iteration diverged (relative residual 3e13). Such a solve falls back to Jacobi-PCG."""
    indptr, indices, values, diag, grid = lattice_poisson(30)
    values = values.copy()
    values[indptr[200]:indptr[201]] *= 0.2          # row 200 couples less to its neighbours than they to it
    a = dense(indptr, indices, values, diag)
    b = np.random.default_rng(9).normal(size=len(diag))
    x = np.zeros_like(b)
    iterations, residual = solve_deflated_cg(indptr, indices, values, diag, b, x, 1e-9, 10000, grid, 6.0, 1.0)
    assert residual <= 1e-9
    assert np.linalg.norm(b - a @ x) / np.linalg.norm(b) == pytest.approx(residual, rel=1e-2)
    alone = np.zeros_like(b)
    jacobi_iterations, _ = solve_cg(indptr, indices, values, diag, b, alone, 1e-9, 10000)
    assert np.array_equal(x, alone) and iterations > jacobi_iterations     # redone by Jacobi-PCG from the start


def test_a_row_beyond_the_aggregate_bound_falls_back_instead_of_overflowing():
    """Couplings reaching further than the ``reach`` given would touch more aggregates per row than the arrays
    hold (periodic axes can do that too); the set-up notices and the solve is done by Jacobi-PCG."""
    indptr, indices, values, diag, matrix = laplacian_like(300, 10)
    pos = np.random.default_rng(11).uniform(0.0, 10.0, (300, 2))
    b = np.random.default_rng(12).normal(size=300)
    x = np.zeros(300)
    iterations, residual = solve_deflated_cg(indptr, indices, values, diag, b, x, 1e-10, 1000, pos, 1.0, 0.1)
    alone = np.zeros(300)
    assert (iterations, residual) == solve_cg(indptr, indices, values, diag, b, alone, 1e-10, 1000)
    assert np.array_equal(x, alone) and np.allclose(matrix @ x, b, atol=1e-8 * np.linalg.norm(b))


@pytest.mark.parametrize("case_file", ["catheter_two_phase_2d.yaml", "catheter_coarse_3d.yaml"])
def test_catheter_pressure_equation_is_symmetric(case_file):
    """Pairs through the tube are dropped for both directions alike (engine/terms/walls.py), so the PPE matrix
    stays symmetric, as the deflated CG needs."""
    case = load_case(ROOT / "cases" / case_file, ["numerics.end_time=1e-3", "numerics.output_interval=1e-3"])
    sim = Simulation(case, build_scene(case))
    sim.begin_step()
    dt = sim.dt_towards(1e-3)
    sim.step(dt)
    _, indptr, indices, values, diag, _, _ = sim.pressure_system(dt)
    rows = np.repeat(np.arange(len(diag)), np.diff(indptr))
    entries = dict(zip(zip(rows.tolist(), indices.tolist()), values.tolist()))
    assert len(entries) == len(values)
    assert all(entries.get((j, i)) == v for (i, j), v in entries.items())


def _dam_break_pressure(*overrides):
    case = load_case(ROOT / "cases/dam_break_2d.yaml", ["numerics.l0=0.008", "numerics.end_time=0.02", *overrides])
    sim = Simulation(case, build_scene(case))
    while sim.t < 0.02 - 1e-12:
        sim.begin_step()
        sim.step(sim.dt_towards(0.02))
    return sim.particles.pressure.copy(), int(sim.in_equation.sum())


def test_auto_picks_the_solver_by_system_size():
    """Method auto solves systems below deflation_min_unknowns (about 900 unknowns here) by Jacobi-PCG and larger
    ones by the deflated CG, step for step as those methods do."""
    auto, unknowns = _dam_break_pressure()
    assert unknowns < 1000
    jacobi, _ = _dam_break_pressure("numerics.pressure.method=jacobi_cg")
    deflated, _ = _dam_break_pressure("numerics.pressure.method=deflated_cg")
    low_threshold, _ = _dam_break_pressure("numerics.pressure.deflation_min_unknowns=100")
    assert np.array_equal(auto, jacobi) and np.array_equal(low_threshold, deflated)
    assert not np.array_equal(jacobi, deflated)
