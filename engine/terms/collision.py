"""Anti-clustering collision of close particles (PHYSICS 1, "Collision"; Koshizuka & Oka 1996).

Fluid pairs closer than ``distance`` that approach each other exchange an inelastic impulse
(restitution ``e``); a wall or dummy partner has infinite mass. Each particle gathers its own
corrections (Jacobi style), so the loop is parallel and independent of particle order; the position
moves by dt times the velocity change, as in MPS-Basic.
"""
import numpy as np
from numba import njit, prange

from engine.kernels.neighbours import separation


@njit(cache=True, parallel=True)
def collide(pos, vel, period, start, index, kind, fluid_kind, distance, restitution, dt):
    """Apply collision impulses in place; returns the number of fluid particles that collided."""
    n, dim = pos.shape
    change = np.zeros((n, dim))
    hits = np.zeros(n, dtype=np.int64)
    d2 = distance * distance
    for i in prange(n):
        if kind[i] != fluid_kind:
            continue
        rij = np.empty(dim)
        for m in range(start[i], start[i + 1]):
            j = index[m]
            r2 = 0.0
            for a in range(dim):
                rij[a] = separation(pos, i, j, a, period)
                r2 += rij[a] * rij[a]
            if r2 >= d2 or r2 == 0.0:
                continue
            r = np.sqrt(r2)
            approach = 0.0
            for a in range(dim):
                approach += (vel[j, a] - vel[i, a]) * rij[a] / r
            if approach >= 0.0:
                continue
            # equal masses share the impulse; an immovable wall takes all of it
            share = 0.5 if kind[j] == fluid_kind else 1.0
            for a in range(dim):
                change[i, a] += (1.0 + restitution) * share * approach * rij[a] / r
            hits[i] = 1
    for i in prange(n):
        for a in range(dim):
            vel[i, a] += change[i, a]
            pos[i, a] += dt * change[i, a]
    return hits.sum()
