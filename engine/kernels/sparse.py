"""Sparse symmetric systems of the semi-implicit step: CSR storage and preconditioned CG.

The pressure equation and the implicit viscosity both assemble a symmetric positive-definite
matrix with the neighbour pattern, stored as the diagonal plus CSR off-diagonals over the
unknowns only. ``solve_cg`` is Jacobi-preconditioned conjugate gradients, warm-started from the
given ``x``; every loop is a numba ``prange`` so a solve never returns to Python between
iterations. See docs/pressure-solver.md for the measurements that chose it.
"""
import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def multiply(indptr, indices, values, diag, x, out):
    """out = A x for A = diag + off-diagonal CSR."""
    for i in prange(diag.shape[0]):
        acc = diag[i] * x[i]
        for m in range(indptr[i], indptr[i + 1]):
            acc += values[m] * x[indices[m]]
        out[i] = acc


@njit(cache=True, parallel=True)
def dot(a, b):
    acc = 0.0
    for i in prange(a.shape[0]):
        acc += a[i] * b[i]
    return acc


@njit(cache=True, parallel=True)
def _multiply_and_dot(indptr, indices, values, diag, p, ap):
    """ap = A p and the product p . ap, in one pass."""
    acc = 0.0
    for i in prange(diag.shape[0]):
        row = diag[i] * p[i]
        for m in range(indptr[i], indptr[i + 1]):
            row += values[m] * p[indices[m]]
        ap[i] = row
        acc += p[i] * row
    return acc


@njit(cache=True, parallel=True)
def _step_and_precondition(x, r, z, p, ap, diag, alpha):
    """x += alpha p, r -= alpha ap, z = r / diag; returns (r . r, r . z), in one pass."""
    rr = 0.0
    rz = 0.0
    for i in prange(x.shape[0]):
        x[i] += alpha * p[i]
        ri = r[i] - alpha * ap[i]
        r[i] = ri
        zi = ri / diag[i]
        z[i] = zi
        rr += ri * ri
        rz += ri * zi
    return rr, rz


@njit(cache=True, parallel=True)
def _update_direction(z, p, beta):
    for i in prange(z.shape[0]):
        p[i] = z[i] + beta * p[i]


@njit(cache=True)
def solve_cg(indptr, indices, values, diag, b, x, tolerance, max_iterations):
    """Solve A x = b in place; returns (iterations, ||r|| / ||b||).

    Converged when the residual norm falls to ``tolerance`` times the norm of b. A zero right-hand
    side has the zero solution. Each iteration is three parallel passes over the unknowns.
    """
    n = b.shape[0]
    b_norm = np.sqrt(dot(b, b))
    if b_norm == 0.0:
        x[:] = 0.0
        return 0, 0.0
    r = np.empty(n)
    multiply(indptr, indices, values, diag, x, r)
    for i in range(n):
        r[i] = b[i] - r[i]
    z = r / diag
    p = z.copy()
    ap = np.empty(n)
    rz = dot(r, z)
    residual = np.sqrt(dot(r, r)) / b_norm
    iterations = 0
    while residual > tolerance and iterations < max_iterations:
        alpha = rz / _multiply_and_dot(indptr, indices, values, diag, p, ap)
        rr, rz_next = _step_and_precondition(x, r, z, p, ap, diag, alpha)
        iterations += 1
        residual = np.sqrt(rr) / b_norm
        _update_direction(z, p, rz_next / rz)
        rz = rz_next
    return iterations, residual


@njit(cache=True)
def prefix_sum(counts):
    indptr = np.zeros(counts.shape[0] + 1, dtype=np.int64)
    for i in range(counts.shape[0]):
        indptr[i + 1] = indptr[i] + counts[i]
    return indptr
