"""Particle number density n_i = sum_{j != i} w(r_ij) (PHYSICS 1, Koshizuka & Oka 1996)."""
import numpy as np
from numba import njit, prange

from engine.kernels.neighbours import distance_squared
from engine.kernels.weight import weight


@njit(cache=True, parallel=True)
def number_density(pos, period, start, index, re):
    """Number density of every particle, counting fluid, wall and dummy neighbours alike."""
    n = pos.shape[0]
    out = np.zeros(n)
    for i in prange(n):
        acc = 0.0
        for m in range(start[i], start[i + 1]):
            acc += weight(np.sqrt(distance_squared(pos, i, index[m], period)), re)
        out[i] = acc
    return out


@njit(cache=True, parallel=True)
def density_error(n, kind, surface, n0, fluid_kind):
    """Mean and max of |n - n0|/n0 over fluid particles that are not on the free surface."""
    total = 0.0
    worst = 0.0
    count = 0
    for i in prange(n.shape[0]):
        if kind[i] == fluid_kind and not surface[i]:
            e = abs(n[i] - n0) / n0
            total += e
            count += 1
            worst = max(worst, e)
    return (total / count if count else 0.0), worst
