"""Incomplete Cholesky IC(0) preconditioned CG in numba, for the pressure-solver comparison only.

The factor keeps the sparsity of the lower triangle of A (no fill-in); applying it is a forward and a
backward triangular solve, which are sequential. Used by benchmarks/pressure_solver.py.
"""
import numpy as np
from numba import njit


@njit(cache=True)
def lower_triangle(indptr, indices, values, diag):
    """Strictly-lower CSR part of A (columns sorted) plus the diagonal, from diag + off-diagonal CSR."""
    n = diag.shape[0]
    counts = np.zeros(n, dtype=np.int64)
    for i in range(n):
        for m in range(indptr[i], indptr[i + 1]):
            if indices[m] < i:
                counts[i] += 1
    lp = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        lp[i + 1] = lp[i] + counts[i]
    li = np.empty(lp[-1], dtype=np.int64)
    lv = np.empty(lp[-1])
    for i in range(n):
        k = lp[i]
        for m in range(indptr[i], indptr[i + 1]):
            if indices[m] < i:
                li[k] = indices[m]
                lv[k] = values[m]
                k += 1
        order = np.argsort(li[lp[i]:lp[i + 1]])
        li[lp[i]:lp[i + 1]] = li[lp[i]:lp[i + 1]][order]
        lv[lp[i]:lp[i + 1]] = lv[lp[i]:lp[i + 1]][order]
    return lp, li, lv


@njit(cache=True)
def factorise(lp, li, lv, diag):
    """IC(0): L with L L^T ~ A on the pattern of A's lower triangle; returns (L values, L diagonal)."""
    n = diag.shape[0]
    values = lv.copy()
    d = np.empty(n)
    for i in range(n):
        for a in range(lp[i], lp[i + 1]):
            k = li[a]
            s = values[a]
            # subtract sum_j L_ij L_kj over common columns j < k (both rows sorted)
            p, q = lp[i], lp[k]
            while p < a and q < lp[k + 1]:
                if li[p] == li[q]:
                    s -= values[p] * values[q]
                    p += 1
                    q += 1
                elif li[p] < li[q]:
                    p += 1
                else:
                    q += 1
            values[a] = s / d[k]
        s = diag[i]
        for a in range(lp[i], lp[i + 1]):
            s -= values[a] * values[a]
        d[i] = np.sqrt(s) if s > 0 else np.sqrt(diag[i])
    return values, d


@njit(cache=True)
def apply(lp, li, values, d, r, z):
    """z = (L L^T)^-1 r."""
    n = r.shape[0]
    for i in range(n):
        s = r[i]
        for a in range(lp[i], lp[i + 1]):
            s -= values[a] * z[li[a]]
        z[i] = s / d[i]
    for i in range(n - 1, -1, -1):
        z[i] /= d[i]
        for a in range(lp[i], lp[i + 1]):
            z[li[a]] -= values[a] * z[i]


@njit(cache=True)
def solve_ic_cg(indptr, indices, values, diag, b, x, tolerance, max_iterations):
    """IC(0)-preconditioned CG (factorisation included); returns (iterations, ||r||/||b||)."""
    lp, li, lv = lower_triangle(indptr, indices, values, diag)
    lvals, ld = factorise(lp, li, lv, diag)
    n = b.shape[0]
    b_norm = np.sqrt((b * b).sum())
    r = np.empty(n)
    for i in range(n):
        acc = diag[i] * x[i]
        for m in range(indptr[i], indptr[i + 1]):
            acc += values[m] * x[indices[m]]
        r[i] = b[i] - acc
    z = np.empty(n)
    apply(lp, li, lvals, ld, r, z)
    p = z.copy()
    ap = np.empty(n)
    rz = (r * z).sum()
    residual = np.sqrt((r * r).sum()) / b_norm
    iterations = 0
    while residual > tolerance and iterations < max_iterations:
        for i in range(n):
            acc = diag[i] * p[i]
            for m in range(indptr[i], indptr[i + 1]):
                acc += values[m] * p[indices[m]]
            ap[i] = acc
        alpha = rz / (p * ap).sum()
        x += alpha * p
        r -= alpha * ap
        residual = np.sqrt((r * r).sum()) / b_norm
        apply(lp, li, lvals, ld, r, z)
        rz_next = (r * z).sum()
        p = z + (rz_next / rz) * p
        rz = rz_next
        iterations += 1
    return iterations, residual
