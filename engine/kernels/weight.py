"""The MPS weight function and its lattice reference values (PHYSICS 1, Koshizuka & Oka 1996).

w(r) = re/r - 1 for 0 < r < re, else 0. The reference number density n0 and the Laplacian
coefficient lambda are lattice sums over a perfect square (2D) or cubic (3D) lattice with the same
radius re as the operator that uses them.
"""
from functools import lru_cache

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def weight(r, re):
    """MPS kernel w(r) = re/r - 1 inside the radius, 0 outside (and at r = 0)."""
    if r <= 0.0 or r >= re:
        return 0.0
    return re / r - 1.0


def lattice_sites(dimension: int, re_over_l0: float) -> np.ndarray:
    """Offsets (in l0) of the perfect square (cubic) lattice sites around one at the origin, the origin
    included, reaching far enough that no site inside re is missed."""
    half = int(np.ceil(re_over_l0)) + 1
    axis = np.arange(-half, half + 1, dtype=np.float64)
    return np.stack(np.meshgrid(*([axis] * dimension), indexing="ij"), axis=-1).reshape(-1, dimension)


@lru_cache(maxsize=None)
def lattice_reference(dimension: int, re_over_l0: float) -> tuple[float, float, int]:
    """Return (n0, lambda/l0^2, neighbour count) of a perfect lattice, all in units of l0."""
    grid = lattice_sites(dimension, re_over_l0)
    r = np.sqrt((grid**2).sum(axis=1))
    inside = (r > 0) & (r < re_over_l0)
    w = re_over_l0 / r[inside] - 1.0
    n0 = float(w.sum())
    lam = float((r[inside] ** 2 * w).sum() / w.sum())
    return n0, lam, int(inside.sum())
