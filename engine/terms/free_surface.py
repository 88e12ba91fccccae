"""Free-surface detection (PHYSICS 1, "Free surface").

A particle is on the free surface when its number density is deficient, n_i < beta n0
(Koshizuka & Oka 1996), and, with the ``distribution`` test on, its neighbours are also lopsided:
|sum w r_ij| / sum w > threshold l0 (Khayyer, Gotoh & Shao 2009). The second test keeps interior
particles with a momentary density dip from becoming spurious zero-pressure points.
"""
import numpy as np
from numba import njit, prange

from engine.kernels.neighbours import pair_offset
from engine.kernels.weight import weight


@njit(cache=True, parallel=True)
def detect_free_surface(pos, period, start, index, n, candidates, n0, beta, re, use_distribution, threshold):
    """Boolean surface flag for every particle in ``candidates`` (others get False)."""
    count = pos.shape[0]
    surface = np.zeros(count, dtype=np.bool_)
    for i in prange(count):
        if not candidates[i] or n[i] >= beta * n0:
            continue
        if not use_distribution:
            surface[i] = True
            continue
        m0 = m1 = m2 = 0.0
        total = 0.0
        for m in range(start[i], start[i + 1]):
            dx, dy, dz, r = pair_offset(pos, i, index[m], period)
            w = weight(r, re)
            total += w
            m0 += w * dx
            m1 += w * dy
            m2 += w * dz
        surface[i] = total == 0.0 or np.sqrt(m0 * m0 + m1 * m1 + m2 * m2) / total > threshold
    return surface
