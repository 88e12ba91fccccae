"""Preconditioned CG of the semi-implicit step: one matrix, several right-hand sides."""
import numpy as np

from engine.kernels.sparse import solve_cg, solve_cg_columns


def laplacian_like(n, seed):
    """A random sparse symmetric diagonally dominant matrix as (indptr, indices, values, diag)."""
    rng = np.random.default_rng(seed)
    dense = np.zeros((n, n))
    for i in range(n):
        for j in rng.choice(n, 6, replace=False):
            if j != i:
                dense[i, j] = dense[j, i] = -rng.uniform(0.1, 1.0)
    diag = -dense.sum(axis=1) + rng.uniform(0.01, 0.1, n)
    indptr, indices, values = [0], [], []
    for i in range(n):
        cols = np.nonzero(dense[i])[0]
        indices.extend(cols)
        values.extend(dense[i, cols])
        indptr.append(len(indices))
    return np.array(indptr), np.array(indices), np.array(values), diag, dense + np.diag(diag)


def test_columns_solve_each_column_exactly_as_the_single_solve():
    indptr, indices, values, diag, matrix = laplacian_like(300, 1)
    rng = np.random.default_rng(2)
    b = np.vstack([rng.normal(size=300), np.zeros(300), 1e3 * rng.normal(size=300)])
    guess = rng.normal(size=(3, 300))
    x = guess.copy()
    iterations, residuals = solve_cg_columns(indptr, indices, values, diag, b, x, 1e-10, 500)
    for c in range(3):
        alone = guess[c].copy()
        expected = solve_cg(indptr, indices, values, diag, b[c], alone, 1e-10, 500)
        assert (iterations[c], residuals[c]) == expected
        assert np.array_equal(x[c], alone)                 # bit for bit: the same sums in the same order
    assert iterations[1] == 0 and not x[1].any()
    assert np.allclose(matrix @ x[0], b[0], atol=1e-8 * np.linalg.norm(b[0]))


def test_columns_stop_at_the_iteration_limit():
    indptr, indices, values, diag, _ = laplacian_like(200, 3)
    b = np.random.default_rng(4).normal(size=(2, 200))
    x = np.zeros((2, 200))
    iterations, residuals = solve_cg_columns(indptr, indices, values, diag, b, x, 1e-14, 5)
    assert list(iterations) == [5, 5] and (residuals > 1e-14).all()
