"""Particle shifting: a small move of each fluid particle down its neighbours' density gradient (Fickian shifting,
Lind, Xu, Stansby & Rogers 2012; Skillen et al. 2013; PHYSICS 1, "Collision" for the anti-clustering it extends).

Pure-pressure MPS lets particles bunch into streaks and voids where the flow strains them; the pair potential hid
this by its cohesion, and the surface-pressure tension model (engine/terms/surface_curvature.py) has none, so it
needs the order back. Each step, after the corrector,

    dr_i = -A l0^2 / k_lattice  sum_j (r_j - r_i) w_ij / r_ij^2

moves a particle away from where its neighbours crowd; k_lattice is the sum's stiffness on the perfect lattice
(the sum's change per l0 of displacement, measured in code, :func:`lattice_stiffness`), so A is the fraction of a
particle's displacement from its lattice site undone per step. Near a free surface the missing neighbours would
push particles out of the liquid, so there the move keeps only its part along the surface (the normal component
along the particle's own neighbour deficiency, engine/terms/surface_curvature.outward_normals, is removed).
A move never exceeds ``largest``.
"""
from functools import lru_cache

import numpy as np
from numba import njit, prange

from engine.kernels.neighbours import pair_offset
from engine.kernels.weight import lattice_sites, weight
from engine.terms.surface_curvature import outward_normals


@lru_cache(maxsize=None)
def lattice_stiffness(dimension: int, re_over_l0: float) -> float:
    """d(sum_j (r_j - r_i) w / r^2)/d(displacement of i), in units of 1/l0^2, on the perfect lattice."""
    grid = lattice_sites(dimension, re_over_l0)
    epsilon = 1e-4
    offset = grid - np.eye(dimension)[0] * epsilon
    r = np.sqrt((offset ** 2).sum(axis=1))
    inside = (r > 0) & (r < re_over_l0) & (np.abs(grid).sum(axis=1) > 0)
    w = re_over_l0 / r[inside] - 1.0
    total = (offset[inside, 0] * w / r[inside] ** 2).sum()
    return float(total / epsilon)


@njit(cache=True, parallel=True)
def shift_displacements(pos, period, start, index, movable, include, normals, re, coefficient, largest):
    """The shift dr (N, d) in m of every ``movable`` particle (zero elsewhere); neighbours in ``include``;
    ``coefficient`` = A l0^2 / k_lattice (m^2). The component along a particle's unit ``normals`` row is removed
    (a zero row removes nothing)."""
    n, dim = pos.shape
    out = np.zeros((n, dim))
    for i in prange(n):
        if not movable[i]:
            continue
        gx = gy = gz = 0.0
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if not include[j]:
                continue
            dx, dy, dz, r = pair_offset(pos, i, j, period)
            w = weight(r, re)
            if w == 0.0:
                continue
            c = w / (r * r)
            gx += c * dx
            gy += c * dy
            gz += c * dz
        sx, sy, sz = -coefficient * gx, -coefficient * gy, -coefficient * gz
        mx, my, mz = normals[i, 0], normals[i, 1], normals[i, 2]
        along = sx * mx + sy * my + sz * mz
        sx, sy, sz = sx - along * mx, sy - along * my, sz - along * mz
        size = np.sqrt(sx * sx + sy * sy + sz * sz)
        if size > largest:
            sx, sy, sz = sx * largest / size, sy * largest / size, sz * largest / size
        out[i, 0] = sx
        out[i, 1] = sy
        if dim == 3:
            out[i, 2] = sz
    return out


@njit(cache=True, parallel=True)
def near_surface(pos, period, start, index, surface, re):
    """True for surface particles and for every particle with a surface neighbour within ``re``."""
    n = pos.shape[0]
    out = np.zeros(n, dtype=np.bool_)
    for i in prange(n):
        if surface[i]:
            out[i] = True
            continue
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if surface[j] and pair_offset(pos, i, j, period)[3] < re:
                out[i] = True
                break
    return out


class Shifting:
    """The shift of one run: its settings and lattice constant (numerics.shifting)."""

    def __init__(self, numerics):
        settings = numerics.shifting
        self.re = numerics.radius("number_density")
        k = lattice_stiffness(numerics.dimension, self.re / numerics.l0)
        self.coefficient = settings.strength * numerics.l0 ** 2 / k
        self.largest = settings.largest * numerics.l0

    def displacements(self, sim):
        """dr (N, d) in m for the fluid particles at the current positions."""
        p, nl = sim.particles, sim.neighbours
        near = near_surface(p.position, nl.period, nl.start, nl.index, sim.surface, self.re)
        normals = outward_normals(p.position, nl.period, nl.start, nl.index, near, sim.in_equation, self.re)
        return shift_displacements(p.position, nl.period, nl.start, nl.index, sim.is_fluid, sim.in_equation,
                                   normals, self.re, self.coefficient, self.largest)
