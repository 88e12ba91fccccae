"""Walls: no-slip by mirrored velocities (Morris, Fox & Zhu 1997) for the viscous term.

Wall and dummy particles carry the inward normal of their wall and their depth d_j behind its
surface (PHYSICS 1, "Walls"). For a fluid particle i at distance d_i in front of that surface the
wall velocity seen in the viscous sum is extrapolated through the surface, so
u_i - u_j = beta (u_i - u_wall) with beta = 1 + d_j / d_i. This puts the no-slip plane on the wall
surface (half a spacing in front of the first wall layer) instead of on the wall particles, which
the plain MPS Laplacian would do (a 28 % error in the Poiseuille peak speed at re = 3.1).
"""
from numba import njit

from engine.kernels.neighbours import pair_offset


@njit(cache=True, inline="always")
def mirror_factor(pos, i, j, period, wall_normal, wall_depth, closest_gap):
    """beta = 1 + d_j / max(d_i, closest_gap) for fluid i and wall or dummy particle j."""
    dx, dy, dz, _ = pair_offset(pos, i, j, period)
    gap = -(dx * wall_normal[j, 0] + dy * wall_normal[j, 1]) - wall_depth[j]
    if pos.shape[1] == 3:
        gap -= dz * wall_normal[j, 2]
    return 1.0 + wall_depth[j] / max(gap, closest_gap)
