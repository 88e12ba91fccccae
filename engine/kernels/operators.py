"""MPS differential operators over a neighbour list (PHYSICS 1, "Operators", and 1.8e).

Every operator evaluates rows where ``rows[i]`` is true and takes neighbours j with ``include[j]``
true and r_ij < re. They are written for any dimension d; ``n0`` and ``lam`` are the lattice
reference values for the same radius (see :mod:`engine.kernels.weight`).
"""
import numpy as np
from numba import njit, prange

from engine.kernels.neighbours import separation
from engine.kernels.weight import weight


@njit(cache=True, inline="always")
def _distance(pos, i, j, period, rij):
    r2 = 0.0
    for axis in range(pos.shape[1]):
        rij[axis] = separation(pos, i, j, axis, period)
        r2 += rij[axis] * rij[axis]
    return np.sqrt(r2)


@njit(cache=True, parallel=True)
def gradient(pos, period, start, index, field, rows, include, re, n0, corrected):
    """<grad phi>_i = (d/n0) sum (phi_j - phi^_i) r_ij w / r^2, phi^_i the local minimum.

    With ``corrected`` the sum is pre-multiplied by the inverse of (d/n0) sum w r(x)r/r^2
    (Khayyer & Gotoh 2011, PHYSICS 1.8e), which makes the gradient exact for linear fields on any
    particle arrangement; where that matrix is near singular (surfaces) the standard form is used.
    """
    n, dim = pos.shape
    out = np.zeros((n, dim))
    for i in prange(n):
        if not rows[i]:
            continue
        rij = np.empty(dim)
        lowest = field[i]
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if include[j] and _distance(pos, i, j, period, rij) < re and field[j] < lowest:
                lowest = field[j]
        acc = np.zeros(dim)
        moment = np.zeros((dim, dim))
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if not include[j]:
                continue
            r = _distance(pos, i, j, period, rij)
            w = weight(r, re)
            if w == 0.0:
                continue
            scale = (field[j] - lowest) * w / (r * r)
            for a in range(dim):
                acc[a] += scale * rij[a]
                if corrected:
                    for b in range(dim):
                        moment[a, b] += w * rij[a] * rij[b] / (r * r)
        use_correction = False
        if corrected:
            moment *= dim / n0
            det = np.linalg.det(moment)
            use_correction = det > 0.3  # the perfect lattice gives 1; surfaces fall far below
        if use_correction:
            out[i] = np.linalg.solve(moment, acc) * (dim / n0)
        else:
            for a in range(dim):
                out[i, a] = acc[a] * dim / n0
    return out


@njit(cache=True, parallel=True)
def divergence(pos, period, start, index, vel, rows, include, re, n0):
    """<div u>_i = (d/n0) sum (u_ij . r_ij) w / r^2."""
    n, dim = pos.shape
    out = np.zeros(n)
    for i in prange(n):
        if not rows[i]:
            continue
        rij = np.empty(dim)
        acc = 0.0
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if not include[j]:
                continue
            r = _distance(pos, i, j, period, rij)
            w = weight(r, re)
            if w == 0.0:
                continue
            dot = 0.0
            for a in range(dim):
                dot += (vel[j, a] - vel[i, a]) * rij[a]
            acc += dot * w / (r * r)
        out[i] = acc * dim / n0
    return out


@njit(cache=True, parallel=True)
def laplacian(pos, period, start, index, field, rows, include, re, n0, lam):
    """<lap phi>_i = (2d/(lambda n0)) sum (phi_j - phi_i) w, with lambda in m^2."""
    n, dim = pos.shape
    out = np.zeros(n)
    coefficient = 2.0 * dim / (lam * n0)
    for i in prange(n):
        if not rows[i]:
            continue
        rij = np.empty(dim)
        acc = 0.0
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if include[j]:
                acc += (field[j] - field[i]) * weight(_distance(pos, i, j, period, rij), re)
        out[i] = acc * coefficient
    return out
