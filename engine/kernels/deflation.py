"""Deflated conjugate gradients for the pressure equation: Jacobi-PCG with a coarse correction by cells.

Jacobi-PCG needs more iterations the more particles lie across the liquid (its error is slowest to fall in the
smooth, long-wave modes: 61 iterations at 1.1k particles, 235 at 12.6k in the 2D dam break). Subdomain
deflation (Nicolaides 1987; Frank & Vuik 2001) removes those modes exactly: the unknowns are grouped into
aggregates, the particles of one cubic cell of side ``size`` each, with Z the (unknowns x aggregates) matrix of
ones that says which aggregate each unknown belongs to. With E = Z^T A Z (a small banded SPD matrix) and
P = I - A Z E^-1 Z^T, CG runs on the deflated system P A e = P r0 (the "DEF1" variant); the solution is
e = Z E^-1 Z^T r0 + P^T e~. The deflated residual P r0 - P A e~ is the true residual of the final solution, so
the stopping test is the same ||r|| <= tolerance ||b|| as ``solve_cg``'s. Each iteration adds to Jacobi-PCG a
sum over the aggregates, two triangular solves with E's Cholesky factor and a pass over A Z (a few entries per
row); measured in docs/pressure-solver.md.
"""
import math

import numpy as np
from numba import njit, prange

from engine.kernels.sparse import _step_and_precondition, _update_direction, dot, multiply, residual_of, solve_cg

BREAKDOWN = 1e3     # the deflated iteration is abandoned when its residual grows this many times over its start
TRUE_RESIDUAL_SLACK = 10.0      # ... polished by Jacobi-PCG when its true residual misses the tolerance by at most this


@njit(cache=True)
def true_residual(indptr, indices, values, diag, b, x):
    """||b - A x|| / ||b|| (||b - A x|| where b = 0)."""
    r = np.empty(b.shape[0])
    residual_of(indptr, indices, values, diag, b, x, r)
    bb = dot(b, b)
    return math.sqrt(dot(r, r) / bb) if bb > 0.0 else math.sqrt(dot(r, r))


@njit(cache=True)
def cell_aggregates(pos, size):
    """Aggregate index of each unknown (the occupied cell of side ``size``, m, its particle lies in, numbered
    from 0) and the number of aggregates."""
    n, dim = pos.shape
    lower = np.empty(dim)
    extent = np.ones(dim, dtype=np.int64)
    for a in range(dim):
        lower[a] = pos[:, a].min()
        extent[a] = int((pos[:, a].max() - lower[a]) / size) + 1
    cell = np.zeros(n, dtype=np.int64)
    for i in range(n):
        c = 0
        for a in range(dim):
            c = c * extent[a] + min(int((pos[i, a] - lower[a]) / size), extent[a] - 1)
        cell[i] = c
    # numbered in cell order, so that E is banded (neighbouring cells are at most a row of cells apart in 2D, a
    # plane of cells in 3D)
    number = np.full(extent.prod(), -1, dtype=np.int64)
    for i in range(n):
        number[cell[i]] = 0
    count = 0
    for c in range(number.shape[0]):
        if number[c] == 0:
            number[c] = count
            count += 1
    aggregate = np.empty(n, dtype=np.int64)
    for i in range(n):
        aggregate[i] = number[cell[i]]
    return aggregate, count


@njit(cache=True)
def aggregate_members(aggregate, count):
    """CSR lists of the unknowns in each aggregate: (pointer (count + 1), members)."""
    pointer = np.zeros(count + 1, dtype=np.int64)
    for i in range(aggregate.shape[0]):
        pointer[aggregate[i] + 1] += 1
    for k in range(count):
        pointer[k + 1] += pointer[k]
    fill = pointer[:-1].copy()
    members = np.empty(aggregate.shape[0], dtype=np.int32)
    for i in range(aggregate.shape[0]):
        members[fill[aggregate[i]]] = i
        fill[aggregate[i]] += 1
    return pointer, members


@njit(cache=True, parallel=True)
def coarse_columns(indptr, indices, values, diag, aggregate, width):
    """A Z by rows: for each unknown, the aggregates its row of A touches and the sums of the row's entries over
    each; returns (aggregate ids (n, width), sums (n, width), count per row, whether any row touched more than
    ``width`` aggregates: then the caller must not use the result)."""
    n = diag.shape[0]
    ids = np.empty((n, width), dtype=np.int32)
    sums = np.zeros((n, width))
    used = np.zeros(n, dtype=np.int32)
    overflow = 0
    for i in prange(n):
        ids[i, 0] = aggregate[i]
        sums[i, 0] = diag[i]
        k = 1
        for m in range(indptr[i], indptr[i + 1]):
            a = aggregate[indices[m]]
            slot = -1
            for s in range(k):
                if ids[i, s] == a:
                    slot = s
                    break
            if slot < 0:
                if k == width:
                    overflow += 1
                    break
                slot = k
                ids[i, k] = a
                k += 1
            sums[i, slot] += values[m]
        used[i] = k
    return ids, sums, used, overflow > 0


@njit(cache=True)
def coarse_bandwidth(aggregate, ids, used):
    """The largest |I - J| between two aggregates that A couples: E's band."""
    band = 0
    for i in range(aggregate.shape[0]):
        for s in range(used[i]):
            band = max(band, abs(aggregate[i] - ids[i, s]))
    return band


@njit(cache=True)
def coarse_matrix(aggregate, ids, sums, used, count, band):
    """E = Z^T A Z from the rows of A Z, in banded storage: e[I, I - J] holds E[I, J] for J <= I."""
    e = np.zeros((count, band + 1))
    for i in range(aggregate.shape[0]):
        row = aggregate[i]
        for s in range(used[i]):
            offset = row - ids[i, s]
            if offset >= 0:
                e[row, offset] += sums[i, s]
    return e


@njit(cache=True)
def cholesky(e):
    """L with L L^T = E, both in the banded storage of ``coarse_matrix`` (l[i, i - j] = L[i, j]); the cost is
    k band^2. In numba rather than numpy's LAPACK, whose own threads contend with numba's: on two cores that made a
    deflated dam break five times slower."""
    k, width = e.shape
    band = width - 1
    factor = np.zeros((k, width))
    for j in range(k):
        first = max(0, j - band)
        acc = e[j, 0]
        for m in range(first, j):
            acc -= factor[j, j - m] * factor[j, j - m]
        if not acc > 0.0:
            raise ValueError("coarse matrix of the deflated CG is not positive definite")
        factor[j, 0] = math.sqrt(acc)
        for i in range(j + 1, min(k, j + band + 1)):
            acc = e[i, i - j]
            for m in range(max(first, i - band), j):
                acc -= factor[i, i - m] * factor[j, j - m]
            factor[i, i - j] = acc / factor[j, 0]
    return factor


@njit(cache=True)
def _coarse_solve(factor, rhs):
    """E^-1 rhs with E = L L^T, L in banded storage (``cholesky``)."""
    k, width = factor.shape
    band = width - 1
    y = np.empty(k)
    for i in range(k):
        acc = rhs[i]
        for j in range(max(0, i - band), i):
            acc -= factor[i, i - j] * y[j]
        y[i] = acc / factor[i, 0]
    for i in range(k - 1, -1, -1):
        acc = y[i]
        for j in range(i + 1, min(k, i + band + 1)):
            acc -= factor[j, j - i] * y[j]
        y[i] = acc / factor[i, 0]
    return y


@njit(cache=True, parallel=True)
def _restrict(pointer, members, v):
    """Z^T v: the sum of v over each aggregate."""
    count = pointer.shape[0] - 1
    out = np.zeros(count)
    for k in prange(count):
        acc = 0.0
        for m in range(pointer[k], pointer[k + 1]):
            acc += v[members[m]]
        out[k] = acc
    return out


@njit(cache=True, parallel=True)
def _deflate(ap, ids, sums, used, t, q, p):
    """q = ap - (A Z) t (the deflated product P A p) and p . q, in one pass."""
    acc = 0.0
    for i in prange(ap.shape[0]):
        row = ap[i]
        for s in range(used[i]):
            row -= sums[i, s] * t[ids[i, s]]
        q[i] = row
        acc += p[i] * row
    return acc


@njit(cache=True)
def _transpose_columns(ids, sums, used, v, count):
    """(A Z)^T v."""
    out = np.zeros(count)
    for i in range(v.shape[0]):
        for s in range(used[i]):
            out[ids[i, s]] += sums[i, s] * v[i]
    return out


@njit(cache=True)
def _solve_deflated(indptr, indices, values, diag, b, x, tolerance, max_iterations, aggregate, pointer, members,
                    ids, sums, used, factor):
    """DEF1 on A x = b from the given x, with the aggregates, the rows of A Z and E's factor set up; returns
    (iterations, ||r|| / ||b|| of the recurrence), the residual infinite where the iteration broke down."""
    n = b.shape[0]
    count = pointer.shape[0] - 1
    b_norm = np.sqrt(dot(b, b))
    if b_norm == 0.0:
        x[:] = 0.0
        return 0, 0.0
    r0 = np.empty(n)
    residual_of(indptr, indices, values, diag, b, x, r0)
    # r = P r0: the residual with its coarse part removed
    coarse = _coarse_solve(factor, _restrict(pointer, members, r0))
    r = np.empty(n)
    _deflate(r0, ids, sums, used, coarse, r, r0)      # (its dot product is not needed here)
    e = np.zeros(n)
    z = r / diag
    p = z.copy()
    ap = np.empty(n)
    q = np.empty(n)
    rz = dot(r, z)
    residual = np.sqrt(dot(r, r)) / b_norm
    breakdown = BREAKDOWN * max(residual, tolerance)
    iterations = 0
    while residual > tolerance and iterations < max_iterations:
        if not residual < breakdown:        # growing or NaN: A is not symmetric positive definite
            return iterations, np.inf
        multiply(indptr, indices, values, diag, p, ap)
        t = _coarse_solve(factor, _restrict(pointer, members, ap))
        alpha = rz / _deflate(ap, ids, sums, used, t, q, p)
        rr, rz_next = _step_and_precondition(e, r, z, p, q, diag, alpha)
        iterations += 1
        residual = np.sqrt(rr) / b_norm
        _update_direction(z, p, rz_next / rz)
        rz = rz_next
    # x += Z E^-1 Z^T r0 + P^T e, with P^T e = e - Z E^-1 (A Z)^T e
    back = _coarse_solve(factor, _transpose_columns(ids, sums, used, e, count))
    for i in range(n):
        x[i] += e[i] + coarse[aggregate[i]] - back[aggregate[i]]
    return iterations, residual


def solve_deflated_cg(indptr, indices, values, diag, b, x, tolerance, max_iterations, positions, size, reach):
    """Solve A x = b in place by deflated Jacobi-PCG; returns (iterations, ||r|| / ||b||).

    ``positions`` (unknowns, d; m) place the unknowns in cells of side ``size`` (m); ``reach`` (m) is the
    largest distance between two unknowns that A couples, which bounds the aggregates one row can touch.
    The deflation needs a symmetric A, and its recurrence's residual is the true one only then, so the true
    residual is checked at the end (one more product). Where it misses the tolerance by at most
    TRUE_RESIDUAL_SLACK, Jacobi-PCG polishes the solution from there. Where the deflated iteration breaks down (its
    residual grows BREAKDOWN-fold), does not converge, misses by more, or cannot be set up (positions that are
    not finite, a row touching more aggregates than the bound, E not positive definite), the solve is done again
    by Jacobi-PCG from the same start. The iterations of every part are counted, and the residual returned is
    the true one.
    """
    if b.shape[0] == 0:
        return 0, 0.0
    start = x.copy()
    iterations, residual = _setup_and_solve(indptr, indices, values, diag, b, x, tolerance, max_iterations,
                                            positions, size, reach)
    if residual <= tolerance:
        residual = true_residual(indptr, indices, values, diag, b, x)
        if residual <= tolerance:
            return iterations, residual
        if residual <= TRUE_RESIDUAL_SLACK * tolerance:
            more, residual = solve_cg(indptr, indices, values, diag, b, x, tolerance, max_iterations)
            return iterations + more, residual
    x[:] = start
    more, residual = solve_cg(indptr, indices, values, diag, b, x, tolerance, max_iterations)
    return iterations + more, residual


def _setup_and_solve(indptr, indices, values, diag, b, x, tolerance, max_iterations, positions, size, reach):
    """Aggregates, A Z, E and its factor, then ``_solve_deflated``; (0, inf) where the set-up fails."""
    if not np.isfinite(positions).all():
        return 0, np.inf
    dim = positions.shape[1]
    aggregate, count = cell_aggregates(positions, size)
    pointer, members = aggregate_members(aggregate, count)
    # a ball of radius reach meets at most ceil(2 reach / size) + 1 cells along an axis, one more where a
    # periodic axis wraps it onto the partial last cell; never more than the row's entries plus its own
    longest_row = int(np.diff(indptr).max()) + 1 if len(indptr) > 1 else 1
    width = min(count, longest_row, (math.ceil(2.0 * reach / size) + 2) ** dim)
    ids, sums, used, overflow = coarse_columns(indptr, indices, values, diag, aggregate, width)
    if overflow:
        return 0, np.inf
    try:
        factor = cholesky(coarse_matrix(aggregate, ids, sums, used, count, coarse_bandwidth(aggregate, ids, used)))
    except ValueError:          # E is not positive definite, so neither is A
        return 0, np.inf
    return _solve_deflated(indptr, indices, values, diag, b, x, tolerance, max_iterations, aggregate, pointer,
                           members, ids, sums, used, factor)
