"""Walls: no-slip by mirrored velocities (Morris, Fox & Zhu 1997) for the viscous term.

Wall and dummy particles carry the inward normal of their wall and their depth d_j behind its
surface (PHYSICS 1, "Walls"). For a fluid particle i at distance d_i in front of that surface the
wall velocity seen in the viscous sum is extrapolated through the surface, so
u_i - u_j = beta (u_i - u_wall) with beta = 1 + d_j / d_i. This puts the no-slip plane on the wall
surface (half a spacing in front of the first wall layer) instead of on the wall particles, which
the plain MPS Laplacian would do (a 28 % error in the Poiseuille peak speed at re = 3.1).

A catheter's wall is thinner than the kernel radius: :class:`TubeWall` removes the pairs that would
interact through it (PHYSICS 1, catheter caveat), and puts liquid that a step carried into its solid back on
the solid's face.
"""
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from engine.kernels.neighbours import pair_offset
from engine.particles import DUMMY, WALL


@njit(cache=True, inline="always")
def mirror_factor(pos, i, j, period, wall_normal, wall_depth, closest_gap):
    """beta = 1 + d_j / max(d_i, closest_gap) for fluid i and wall or dummy particle j.

    A fluid particle well behind the plane of j's surface (d_i < -closest_gap) faces another surface of the
    wall, as with a thin wall (the catheter) whose far face's particles are in reach, or a particle pushed
    into a wall: such pairs enter unmirrored (beta = 1), as plain MPS walls do; mirroring them through the
    wrong face would multiply the friction.
    """
    dx, dy, dz, _ = pair_offset(pos, i, j, period)
    gap = -(dx * wall_normal[j, 0] + dy * wall_normal[j, 1]) - wall_depth[j]
    if pos.shape[1] == 3:
        gap -= dz * wall_normal[j, 2]
    if gap < -closest_gap:
        return 1.0
    return 1.0 + wall_depth[j] / max(gap, closest_gap)


# ---- thin walls: no pair interacts through the catheter (PHYSICS 1, catheter caveat) ---------------

@dataclass
class TubeWall:
    """A vertical tube around the axis x = 0 (and y = 0), from its tip up to ``top``; radii and heights in m.

    The tube is thinner than the kernel radius, so liquid in the bore and liquid on the outer wall would
    otherwise see each other through it. :meth:`filter_pairs` marks for removal every pair of moving particles whose
    segment passes through the tube's solid, shrunk by ``margin`` on the curved faces (so that neighbours
    in a film around the tube, whose chord grazes the staircase surface, still interact), once per
    neighbour-list build.
    """
    inner: float
    outer: float
    tip: float
    top: float
    margin: float

    def filter_pairs(self, pos, start, index, kind):
        """Which pairs of the neighbour list to keep (one bool per pair)."""
        return pairs_clear_of_tube(pos, start, index, kind, WALL, DUMMY, self.inner + self.margin,
                                   self.outer - self.margin, self.tip, self.top)

    def contact_faces(self, pos, wall_normal, thin_wall, is_fluid, faces, depth, l0):
        """The tube's surfaces for a contact line (engine/terms/surface_forces.py ``contact_faces``): gives the
        lowest row of ``thin_wall`` particles the tip face as its second face in ``faces`` and ``depth`` (the
        first stays its side, bore or outer, or none where its own surface is the tip's), and returns
        (wetting, reaches), (N, 2) each: which liquid particles wet, and which lie over, each kind of face. A side
        face is wetted by liquid beside it, but the outer one is reached by a contact line down to a spacing below
        the tip: that is where the line leaves the rim for the outer wall."""
        d = pos.shape[1]
        height = pos[:, -1] - self.tip
        rho = np.sqrt((pos[:, :-1] ** 2).sum(axis=1))
        tip_row = thin_wall & (height < l0)
        faces[tip_row, 1, d - 1] = -1.0
        depth[tip_row, 1] = height[tip_row]
        faces[tip_row & (wall_normal[:, -1] < -0.5), 0] = 0.0
        margin = 0.25 * l0      # the faces end at the radii, less the staircase's roughness
        under_tip_face = (rho > self.inner - margin) & (rho < self.outer + margin)
        wetting = np.column_stack([is_fluid & (height > 0.0), is_fluid & under_tip_face])
        reaches = np.column_stack([(height > 0.0) | ((height > -l0) & (rho > self.outer - margin)), under_tip_face])
        return wetting, reaches

    def keep_out(self, pos, vel, is_fluid):
        """Put liquid that a step carried into the tube's solid back on its nearest face; returns how many
        particles were moved (:func:`push_out_of_tube`)."""
        return push_out_of_tube(pos, vel, is_fluid, self.inner, self.outer, self.tip, self.top)

    def holds(self, pos):
        """True for positions inside the tube's solid (its own wall particles)."""
        rho = np.sqrt((pos[:, :-1] ** 2).sum(axis=1))
        return (rho > self.inner) & (rho < self.outer) & (pos[:, -1] > self.tip) & (pos[:, -1] < self.top)


@njit(cache=True, parallel=True)
def push_out_of_tube(pos, vel, is_fluid, inner, outer, tip, top):
    """Move every fluid particle whose centre lies in the tube's solid (inner < r < outer, tip < z < top; m) onto
    the nearest of its faces, the bore, the outer wall or the tip face, and take away its velocity (m/s) into that
    face, keeping the part along it; returns how many were moved. The top face is never the nearest: it lies above
    the modelled liquid.

    The solid is impermeable, but a wall of two layers of a cubic lattice is not: a particle fits in the middle
    of a cube of wall sites, 0.87 l0 from each, where the collision (below 0.5 l0) does not act, and a thin wall
    pushes with at most the liquid's own pressure (``gradient``'s cap). In a 3D catheter run hundreds of liquid
    particles had crept into the wall within a second, and two of them, which the pair filter (the solid shrunk
    by its margin) no longer let see each other, came to lie on top of each other and blew the run up
    (docs/catheter.md). A particle put on a face is outside the solid for :meth:`TubeWall.holds` and the pair
    filter alike (rounding may leave it a hair inside; the next step puts it back)."""
    n, dim = pos.shape
    z = dim - 1
    moved = 0
    for i in prange(n):
        if not is_fluid[i] or not (tip < pos[i, z] < top):
            continue
        r = 0.0
        for axis in range(z):
            r += pos[i, axis] * pos[i, axis]
        r = np.sqrt(r)
        if not (inner < r < outer):
            continue
        to_bore, to_outer, to_tip = r - inner, outer - r, pos[i, z] - tip
        if to_tip <= to_bore and to_tip <= to_outer:
            pos[i, z] = tip
            vel[i, z] = min(vel[i, z], 0.0)
        else:
            # the face's normal out of the solid is outward * r_hat: -r_hat on the bore, +r_hat on the outer wall
            target, outward = (inner, -1.0) if to_bore < to_outer else (outer, 1.0)
            into = 0.0
            for axis in range(z):
                into -= outward * vel[i, axis] * pos[i, axis] / r
            for axis in range(z):
                unit = pos[i, axis] / r
                pos[i, axis] = target * unit
                if into > 0.0:
                    vel[i, axis] += into * outward * unit
        moved += 1
    return moved


@njit(cache=True, inline="always")
def _quadratic_interval(a, b, c):
    """The s-interval where a s^2 + b s + c < 0 (a >= 0), as (low, high); empty when low >= high."""
    if a <= 0.0:
        if b == 0.0:
            return (-1e300, 1e300) if c < 0.0 else (0.0, 0.0)
        root = -c / b
        return (-1e300, root) if b > 0.0 else (root, 1e300)
    disc = b * b - 4.0 * a * c
    if disc <= 0.0:
        return 0.0, 0.0
    q = np.sqrt(disc)
    return (-b - q) / (2.0 * a), (-b + q) / (2.0 * a)


@njit(cache=True, inline="always")
def crosses_tube(pos, i, j, inner, outer, tip, top):
    """True when the segment from particle i to j passes through the annulus inner < r < outer, tip < z < top."""
    dim = pos.shape[1]
    z = dim - 1
    # r(s)^2 = |h_i + s (h_j - h_i)|^2 over the horizontal axes, s in [0, 1]
    a = b = c = 0.0
    for axis in range(z):
        h = pos[i, axis]
        dh = pos[j, axis] - h
        a += dh * dh
        b += 2.0 * h * dh
        c += h * h
    low, high = 0.0, 1.0
    dz = pos[j, z] - pos[i, z]
    if dz != 0.0:
        s_tip, s_top = (tip - pos[i, z]) / dz, (top - pos[i, z]) / dz
        low, high = max(low, min(s_tip, s_top)), min(high, max(s_tip, s_top))
    elif not (tip < pos[i, z] < top):
        return False
    out_low, out_high = _quadratic_interval(a, b, c - outer * outer)      # inside the outer surface
    low, high = max(low, out_low), min(high, out_high)
    if low >= high:
        return False
    in_low, in_high = _quadratic_interval(a, b, c - inner * inner)        # inside the bore
    return in_low >= in_high or low < in_low or in_high < high


@njit(cache=True, parallel=True)
def pairs_clear_of_tube(pos, start, index, kind, wall_kind, dummy_kind, inner, outer, tip, top):
    """For each pair of the neighbour list (start, index): False where two moving particles see each other through
    the tube, True otherwise."""
    n = start.shape[0] - 1
    keep = np.ones(index.shape[0], dtype=np.bool_)
    for i in prange(n):
        for m in range(start[i], start[i + 1]):
            j = index[m]
            moving = kind[i] != wall_kind and kind[i] != dummy_kind and kind[j] != wall_kind and kind[j] != dummy_kind
            # tested from the lower index to the higher, so that i sees j exactly when j sees i: a segment that
            # grazes the tube could otherwise round differently in the two directions, and the pressure
            # equation would lose its symmetry (which the deflated CG needs)
            first, second = (np.int64(i), np.int64(j)) if i < j else (np.int64(j), np.int64(i))
            if moving and crosses_tube(pos, first, second, inner, outer, tip, top):
                keep[m] = False
    return keep
