"""Free-surface detection (PHYSICS 1, "Free surface").

A particle is on the free surface when its number density is deficient, n_i < beta n0
(Koshizuka & Oka 1996), and, with the ``distribution`` test on, its neighbours are also lopsided:
|sum w r_ij| / sum w > threshold l0 (Khayyer, Gotoh & Shao 2009). The second test keeps interior
particles with a momentary density dip from becoming spurious zero-pressure points.
"""
import numpy as np
from numba import njit, prange

from engine.kernels.neighbours import separation
from engine.kernels.weight import weight


@njit(cache=True, parallel=True)
def detect_free_surface(pos, period, start, index, n, candidates, n0, beta, re, use_distribution, threshold):
    """Boolean surface flag for every particle in ``candidates`` (others get False)."""
    count, dim = pos.shape
    surface = np.zeros(count, dtype=np.bool_)
    for i in prange(count):
        if not candidates[i] or n[i] >= beta * n0:
            continue
        if not use_distribution:
            surface[i] = True
            continue
        moment = np.zeros(dim)
        rij = np.empty(dim)
        total = 0.0
        for m in range(start[i], start[i + 1]):
            j = index[m]
            r2 = 0.0
            for a in range(dim):
                rij[a] = separation(pos, i, j, a, period)
                r2 += rij[a] * rij[a]
            w = weight(np.sqrt(r2), re)
            total += w
            for a in range(dim):
                moment[a] += w * rij[a]
        if total == 0.0:
            surface[i] = True
        else:
            surface[i] = np.sqrt((moment * moment).sum()) / total > threshold
    return surface
