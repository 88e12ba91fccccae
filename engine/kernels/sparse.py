"""Sparse symmetric systems of the semi-implicit step: CSR storage and preconditioned CG.

The pressure equation and the implicit viscosity both assemble a symmetric positive-definite
matrix with the neighbour pattern, stored as the diagonal plus CSR off-diagonals over the
unknowns only. ``solve_cg`` is Jacobi-preconditioned conjugate gradients, warm-started from the
given ``x``; every loop is a numba ``prange`` so a solve never returns to Python between
iterations. See docs/pressure-solver.md for the measurements that chose it. ``solve_cg_columns``
runs the same iteration for up to three right-hand sides of one matrix (the viscous solve's
velocity components) with one pass over the matrix per iteration.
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
def residual_of(indptr, indices, values, diag, b, x, out):
    """out = b - A x, each row summed as ``multiply`` sums it."""
    for i in prange(diag.shape[0]):
        acc = diag[i] * x[i]
        for m in range(indptr[i], indptr[i + 1]):
            acc += values[m] * x[indices[m]]
        out[i] = b[i] - acc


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
    residual_of(indptr, indices, values, diag, b, x, r)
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


@njit(cache=True, parallel=True)
def _dots_columns(a, b):
    """The column-wise dot products of two (n, 3) arrays, each summed as ``dot`` sums one vector."""
    acc0 = acc1 = acc2 = 0.0
    for i in prange(a.shape[0]):
        acc0 += a[i, 0] * b[i, 0]
        acc1 += a[i, 1] * b[i, 1]
        acc2 += a[i, 2] * b[i, 2]
    return np.array([acc0, acc1, acc2])


@njit(cache=True, parallel=True)
def _multiply_and_dot_columns(indptr, indices, values, diag, p, ap):
    """ap = A p for the three columns of p, and the products p . ap, in one pass over the matrix."""
    acc0 = acc1 = acc2 = 0.0
    for i in prange(diag.shape[0]):
        row0 = diag[i] * p[i, 0]
        row1 = diag[i] * p[i, 1]
        row2 = diag[i] * p[i, 2]
        for m in range(indptr[i], indptr[i + 1]):
            v = values[m]
            j = indices[m]
            row0 += v * p[j, 0]
            row1 += v * p[j, 1]
            row2 += v * p[j, 2]
        ap[i, 0] = row0
        ap[i, 1] = row1
        ap[i, 2] = row2
        acc0 += p[i, 0] * row0
        acc1 += p[i, 1] * row1
        acc2 += p[i, 2] * row2
    return np.array([acc0, acc1, acc2])


@njit(cache=True, parallel=True)
def _step_and_precondition_columns(x, r, z, p, ap, diag, alpha, active):
    """``_step_and_precondition`` for every active column; returns the columns' (r . r) and (r . z)."""
    rr0 = rr1 = rr2 = rz0 = rz1 = rz2 = 0.0
    for i in prange(x.shape[0]):
        for c in range(3):
            if active[c]:
                x[i, c] += alpha[c] * p[i, c]
                r[i, c] = r[i, c] - alpha[c] * ap[i, c]
                z[i, c] = r[i, c] / diag[i]
        rr0 += r[i, 0] * r[i, 0]
        rr1 += r[i, 1] * r[i, 1]
        rr2 += r[i, 2] * r[i, 2]
        rz0 += r[i, 0] * z[i, 0]
        rz1 += r[i, 1] * z[i, 1]
        rz2 += r[i, 2] * z[i, 2]
    return np.array([rr0, rr1, rr2]), np.array([rz0, rz1, rz2])


@njit(cache=True, parallel=True)
def _update_direction_columns(z, p, beta, active):
    for i in prange(z.shape[0]):
        for c in range(3):
            if active[c]:
                p[i, c] = z[i, c] + beta[c] * p[i, c]


@njit(cache=True)
def solve_cg_columns(indptr, indices, values, diag, b, x, tolerance, max_iterations):
    """Solve A x_c = b_c in place for the up to three rows c of ``b`` and ``x`` ((k, n) arrays, one matrix);
    returns (iterations, ||r|| / ||b||) per column.

    Each column follows ``solve_cg``'s iteration exactly (the same sums in the same order, so the same result),
    and stops at its own tolerance, but one pass over the matrix serves all of them: the implicit viscosity's
    two or three velocity components.
    """
    k, n = b.shape
    bb = np.zeros((n, 3))
    xx = np.zeros((n, 3))
    for c in range(k):
        bb[:, c] = b[c]
        xx[:, c] = x[c]
    b_norm = np.sqrt(_dots_columns(bb, bb))
    r = np.zeros((n, 3))
    ap = np.zeros((n, 3))
    _multiply_and_dot_columns(indptr, indices, values, diag, xx, r)
    for i in range(n):
        for c in range(3):
            r[i, c] = bb[i, c] - r[i, c]
    z = np.zeros((n, 3))
    for i in range(n):
        for c in range(3):
            z[i, c] = r[i, c] / diag[i]
    p = z.copy()
    rz = _dots_columns(r, z)
    rr = _dots_columns(r, r)
    iterations = np.zeros(k, dtype=np.int64)
    residual = np.zeros(k)
    active = np.zeros(3, dtype=np.bool_)
    for c in range(k):
        if b_norm[c] == 0.0:
            xx[:, c] = 0.0
        else:
            residual[c] = np.sqrt(rr[c]) / b_norm[c]
            active[c] = residual[c] > tolerance and max_iterations > 0
    alpha = np.zeros(3)
    beta = np.zeros(3)
    while active.any():
        curvature = _multiply_and_dot_columns(indptr, indices, values, diag, p, ap)
        for c in range(3):
            alpha[c] = rz[c] / curvature[c] if active[c] else 0.0
        rr, rz_next = _step_and_precondition_columns(xx, r, z, p, ap, diag, alpha, active)
        for c in range(k):
            if active[c]:
                iterations[c] += 1
                residual[c] = np.sqrt(rr[c]) / b_norm[c]
                beta[c] = rz_next[c] / rz[c]
                rz[c] = rz_next[c]
        _update_direction_columns(z, p, beta, active)
        for c in range(k):
            active[c] = active[c] and residual[c] > tolerance and iterations[c] < max_iterations
    for c in range(k):
        x[c] = xx[:, c]
    return iterations, residual


@njit(cache=True)
def padded_rows(rows, start):
    """Storage for a one-pass assembly over the neighbour list (``start``) of the particles ``rows``: row r may fill
    ``room[r + 1] - room[r]`` entries from ``room[r]`` of (indices, values), as many as its particle has pairs."""
    room = np.empty(rows.shape[0] + 1, dtype=np.int64)
    room[0] = 0
    for row in range(rows.shape[0]):
        i = rows[row]
        room[row + 1] = room[row] + start[i + 1] - start[i]
    return room, np.empty(room[-1], dtype=np.int32), np.empty(room[-1])


@njit(cache=True, parallel=True)
def compact_rows(room, counts, padded_indices, padded_values):
    """CSR (indptr, int32 indices, values) from rows filled in padded storage: row r's ``counts[r]`` entries start
    at ``room[r]``. An assembly fills each row in the room of its neighbour list in one pass over the pairs,
    instead of a pass that counts the entries and a second that fills them; the packed arrays are the same."""
    indptr = prefix_sum(counts)
    indices = np.empty(indptr[-1], dtype=np.int32)
    values = np.empty(indptr[-1])
    for row in prange(counts.shape[0]):
        source, target = room[row], indptr[row]
        for k in range(counts[row]):
            indices[target + k] = padded_indices[source + k]
            values[target + k] = padded_values[source + k]
    return indptr, indices, values


@njit(cache=True)
def prefix_sum(counts):
    indptr = np.zeros(counts.shape[0] + 1, dtype=np.int64)
    for i in range(counts.shape[0]):
        indptr[i + 1] = indptr[i] + counts[i]
    return indptr
