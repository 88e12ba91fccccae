"""Wettability with the surface-pressure tension model: the unbalanced Young force on the contact line.

The surface pressure sigma kappa (engine/terms/surface_curvature.py) is the interface's normal force per area. On a
drop that meets a wall the interface is an open surface, and a pressure alone leaves out the two forces at its
edge, the contact line: the interface's own pull, sigma along its tangent into the interface, and the wall's, the
adhesion tension gamma^s - gamma^sl (wetting a unit area of wall frees gamma^s and costs gamma^sl; it is the
adhesional work less gamma^l, paper eqs 5-8). The wall takes their normal parts; along the wall, out from the
liquid, per unit length of contact line,

    f = (gamma^s - gamma^sl) - sigma cos(theta),

with theta the angle of the interface to the wall, measured through the liquid from the surface particles. The
energies are the input and the angle is a measurement. f vanishes at Young's angle, so this model enforces Young's
balance at the contact line: what the sessile-drop tests check with it is that the discrete drop reaches it,
not that Young's law emerges from a molecular-like balance as with the pair potential (docs/wettability.md).
With the ``contact_angle`` wettability model the adhesion tension is sigma cos(theta_input) instead.

- Sites on a 2D plate (``wettability.contact_line_sites`` ``auto``, the default, or ``one_per_line``): each dry wall
  particle with a wet one of its surface beside it, the edge of the wetted wall, is claimed by the liquid particle
  nearest to its point on the wall's surface (dry here: no liquid within WET_REACH l0 of that point,
  :func:`dry_faces`): one site per piece of contact line whatever the angle (under an overhang the liquid at the
  line stands higher than the first layer). Only bodies of liquid (particles linked within clusters.LINK l0) of
  LEAST_BODY particles or more wet the plate and hold sites: a fragment flung off the line has no cap to measure
  (a fragment rejoins a body only within REJOIN l0 of it, so that membership does not flicker at the link).
  The angle there is the cap's: the circle (sphere) through the site's own body, with the mean fitted curvature of
  the surface particles within CAP_REACH l0 of the site and more than CAP_LIFT l0 above the wall (within CAP_FAR l0
  where a flat cap has too few nearer), off the contact line, its centre fitted to them, taken out half a spacing to
  the surface and met with the wall's surface plane, as the cap probe measures the whole cap (docs/wettability.md,
  "One site per contact line").
- Sites otherwise (tubes, 3D plates, and 2D plates with ``edge_particles``): liquid particles less than one spacing
  above a wall's surface, in front of it, with a dry wall particle (no liquid over it) of that same surface within
  1.5 l0: the edge of the wetted wall, under an overhang too. At an edge of the solid (a tube's tip) the wall does
  not run on beside the liquid, so no site there pulls the liquid round it: the contact line is free to take any
  angle at an edge, as Gibbs' criterion has it.
- The angle at those sites: the plane fitted through the surface particles around it, bent by the curvature of the
  surface nearby (a quadric of its own would rest on two or three points at an edge), followed down to the wall's
  surface plane. The plane is fitted about the site's normal. An edge particle off the free surface (under an
  overhang) with no site within EDGE_REACH of it, whose normal no fit agrees with (the walls' dummy layers are
  outside the pressure equation and tilt it into the wall), is fitted about its normal among all particles, so
  that the line keeps a site there.
- Each site's force (a site stands for l0 of contact line, so its liquid of mass rho l0^d carries f l0^(d-1)) is
  shared out over the liquid within ``SPREAD`` spacings (at most the fit's radius, which the neighbour lists
  reach), as the wedge of liquid at a real contact line carries it. On the square lattice the sites along a
  diagonal stretch of a 3D contact line are fewer per length (about 0.71 per l0), so the force there is weaker:
  that changes how fast the line moves, not where it stops (f = 0 at Young either way).
"""
import math

import numpy as np
from numba import njit, prange

from engine.kernels.neighbours import pair_offset
from engine.terms.surface_curvature import _solve_in_place, add_fit_point, fit_point, fitted_mean, tangents

SITE_HEIGHT = 1.0     # a contact-line site is less than this many l0 above a wall's surface
EDGE_REACH = 1.5      # ... and has a dry wall particle within this many l0
SPREAD = 2.1          # a site's force is shared by the liquid within this many l0 of it
FRONT = 0.5           # a site lies in front of its wall's surface: less than this many l0 behind it
SAME_FACE = 0.9       # ... and a dry wall particle beside it has a normal this close to that surface's (cosine)
# on a plate (no edge of the solid in the scene)
BESIDE = 1.1          # a dry wall particle with a wet one of its surface this many l0 beside it is the wet wall's edge
CLAIM_REACH = 2.0     # ... and the liquid particle nearest to it, within this many l0, is a site of the contact line
CAP_REACH = 6.0       # a site's angle is fitted through the surface particles within this many l0 of it
CAP_LIFT = 1.5        # ... and more than this many l0 above its wall's surface (as the cap probe fits the cap)
CAP_FAR = 12.0        # ... or, where fewer than dim + 1 are, through those within this many l0
WET_REACH = 1.0       # a plate's wall particle is wet where liquid lies within this many l0 of its surface point
LEAST_BODY = 10       # a body of fewer particles is a fragment: it neither wets a plate nor holds a site
REJOIN = 1.45         # l0: a particle that was not in a body last step joins one only this close to it (it leaves
                      # beyond clusters.LINK): else a particle at the link distance flickers in and out, taking the
                      # line's site for a step each time (docs/wettability.md, "One site per contact line is the
                      # default on 2D plates")
GAUSS_NEWTON = 6      # iterations of the fit of the circle's centre


@njit(cache=True)
def _root_towards_wall(c0, c1, c2):
    """Smallest s >= 0 with c0 + c1 s + c2 s^2 = 0 (the fitted surface reaching the wall plane), or -1."""
    if abs(c2) < 1e-12:
        if abs(c1) < 1e-12:
            return -1.0
        s = -c0 / c1
        return s if s >= 0.0 else -1.0
    disc = c1 * c1 - 4.0 * c2 * c0
    if disc < 0.0:
        return -1.0
    root = math.sqrt(disc)
    best = -1.0
    for s in ((-c1 - root) / (2.0 * c2), (-c1 + root) / (2.0 * c2)):
        if s >= 0.0 and (best < 0.0 or s < best):
            best = s
    return best


@njit(cache=True)
def _fit_plane(pos, period, start, index, i, surface, normals, radius, dim, nx, ny, nz, bend):
    """Coefficients (a, b[, c]) of the plane h = a + b u (+ c v) through the surface particles around i (offsets
    in units of ``radius`` along the normal (nx, ny, nz) and its tangents, less the ``bend``), or an empty array
    where the normal is zero or fewer than dim + 1 points agree with it."""
    size = dim      # a line in 2D, a plane in 3D
    if nx == 0.0 and ny == 0.0 and nz == 0.0:
        return np.zeros(0)
    t1x, t1y, t1z, t2x, t2y, t2z = tangents(dim, nx, ny, nz)
    a = np.zeros((size, size))
    b = np.zeros(size)
    basis = np.zeros(size)
    points = 0
    for m in range(start[i], start[i + 1] + 1):     # the last one is the site itself
        dx, dy, dz, w = fit_point(pos, period, start, index, i, m, surface, normals, radius, nx, ny, nz)
        if w == 0.0:
            continue
        u = dx * t1x + dy * t1y + dz * t1z
        v = dx * t2x + dy * t2y + dz * t2z
        h = dx * nx + dy * ny + dz * nz - 0.5 * bend * (u * u + v * v)
        basis[0] = 1.0
        basis[1] = u
        if size == 3:
            basis[2] = v
        add_fit_point(a, b, basis, w, h, size)
        points += 1
    if points < size + 1 or not _solve_in_place(a, b, size):
        return np.zeros(0)
    return b


@njit(cache=True)
def _site_plane(pos, period, start, index, i, surface, normals, filled_normals, radius, dim, bend):
    """The normal a site's plane is fitted about and the plane's coefficients (empty: no fit): ``normals[i]``,
    or where that is zero or too few surface particles agree with it, ``filled_normals[i]``."""
    nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
    b = _fit_plane(pos, period, start, index, i, surface, normals, radius, dim, nx, ny, nz, bend)
    if len(b):
        return nx, ny, nz, b
    nx, ny, nz = filled_normals[i, 0], filled_normals[i, 1], filled_normals[i, 2]
    return nx, ny, nz, _fit_plane(pos, period, start, index, i, surface, normals, radius, dim, nx, ny, nz, bend)


@njit(cache=True, parallel=True)
def contact_line_forces(pos, period, start, index, surface, edge, is_wall, faces, face_depth, face_dry, reaches,
                        normals, filled_normals, kappa, radius, l0, sigma, adhesion_tension):
    """Force per unit length of contact line (N/m, along the wall, out from the liquid) at every site among the
    ``edge`` particles, zero elsewhere, and the cosine of the angle measured there (NaN where it is not a site).
    Each wall particle has up to two surfaces: ``faces`` (N, 2, 3; inward normals, zero for none), its depth behind
    them ``face_depth`` (N, 2; m) and whether no liquid is over them ``face_dry`` (N, 2). ``reaches[i, f]`` says
    whether liquid particle i lies over the extent of a face f at all (below a tube's bore it does not lie over the
    tip face, though in front of its plane). ``surface`` marks the free-surface liquid particles that the fit
    passes through; ``kappa`` is their fitted curvature (1/m, NaN where unfitted)."""
    n, dim = pos.shape
    force = np.zeros((n, 3))
    cosine = np.full(n, np.nan)
    for i in prange(n):
        if not edge[i]:
            continue
        # the nearest wall surface the particle is in front of (a wall particle may lie on two, at a tube's tip),
        # and the particle's height above it
        nearest, face, nearest_r = -1, 0, min((SITE_HEIGHT + 1.0) * l0, radius)     # within the fit's reach
        height = 0.0
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if not is_wall[j]:
                continue
            ox, oy, oz, r = pair_offset(pos, i, j, period)     # from i to the wall particle
            for f in range(2):
                above = -(ox * faces[j, f, 0] + oy * faces[j, f, 1] + oz * faces[j, f, 2]) - face_depth[j, f]
                if r < nearest_r and reaches[i, f] and above > -FRONT * l0 and \
                        (faces[j, f, 0] != 0.0 or faces[j, f, 1] != 0.0 or faces[j, f, 2] != 0.0):
                    nearest, face, nearest_r, height = j, f, r, above
        if nearest < 0 or height >= SITE_HEIGHT * l0:
            continue
        wx, wy, wz = faces[nearest, face, 0], faces[nearest, face, 1], faces[nearest, face, 2]
        # the wall must run on dry beside the site on that same surface (not round an edge of the solid)
        same_face = False
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if not is_wall[j] or pair_offset(pos, i, j, period)[3] >= EDGE_REACH * l0:
                continue
            for f in range(2):
                if face_dry[j, f] and faces[j, f, 0] * wx + faces[j, f, 1] * wy + faces[j, f, 2] * wz > SAME_FACE:
                    same_face = True
        if not same_face:
            continue
        # the surface through the surface particles around i, in units of the radius: a plane h = a + b u (+ c v)
        # bent by the curvature of the surface nearby (a fit of its own would rest on too few points at an edge);
        # fitted about ``normals``, or where that fails about ``filled_normals`` (engine/terms/surface_forces.py
        # passes those for the edge particles under an overhang that have no site near them)
        bend, weights = fitted_mean(pos, period, start, index, i, surface, kappa, radius)
        bend = -bend / weights * radius / (dim - 1) if weights > 0.0 else 0.0   # h_uu = h_vv, in units of 1/radius
        nx, ny, nz, b = _site_plane(pos, period, start, index, i, surface, normals, filled_normals, radius, dim, bend)
        if not len(b):
            continue
        t1x, t1y, t1z, t2x, t2y, t2z = tangents(dim, nx, ny, nz)
        # follow the fitted surface down to the wall's surface plane along the steepest descent
        gu = -(wx * t1x + wy * t1y + wz * t1z)
        gv = -(wx * t2x + wy * t2y + wz * t2z)
        g = math.sqrt(gu * gu + gv * gv)
        s = -1.0
        if g > 1e-9:
            gu, gv = gu / g, gv / g
            wn = wx * nx + wy * ny + wz * nz
            h_s = b[1] * gu + (b[2] * gv if dim == 3 else 0.0)      # h along the path: b0 + h_s s + h_ss s^2
            h_ss = 0.5 * bend
            c0 = height / radius + b[0] * wn
            c1 = -g + h_s * wn
            c2 = h_ss * wn
            s = _root_towards_wall(c0, c1, c2)
        if s < 0.0 or s > 4.0 * (height + l0) / radius:
            s = 0.0                                 # no crossing nearby: the slope at the particle
        u, v = s * gu, s * gv
        hu = b[1] + bend * u
        hv = (b[2] if dim == 3 else 0.0) + bend * v
        fx = nx - hu * t1x - hv * t2x
        fy = ny - hu * t1y - hv * t2y
        fz = nz - hu * t1z - hv * t2z
        length = math.sqrt(fx * fx + fy * fy + fz * fz)
        fx, fy, fz = fx / length, fy / length, fz / length
        c = fx * wx + fy * wy + fz * wz
        c = min(max(c, -1.0), 1.0)
        # out from the liquid along the wall: the fitted normal's part in the wall plane
        ex, ey, ez = fx - c * wx, fy - c * wy, fz - c * wz
        e = math.sqrt(ex * ex + ey * ey + ez * ez)
        if e < 1e-6:        # the fitted surface lies flat on the wall: no direction along it
            continue
        magnitude = adhesion_tension - sigma * c
        force[i, 0] = magnitude * ex / e
        force[i, 1] = magnitude * ey / e
        force[i, 2] = magnitude * ez / e
        cosine[i] = c
    return force, cosine


@njit(cache=True)
def _cap_circle(pos, period, i, surface_index, body, normals, kappa, wx, wy, wz, height, l0, dim):
    """The contact angle at site i from the circle (sphere) through the surface particles of its own body (``body``:
    the label of each particle's) within CAP_REACH l0 of it and more than CAP_LIFT l0 above its wall's surface, or
    within CAP_FAR l0 where fewer than dim + 1 are nearer (``surface_index``: the free-surface liquid particles off
    the contact line), with the radius of their
    mean fitted curvature ``kappa`` (1/m) and the centre fitted to them, taken out to the surface half a spacing
    outside the particles and met with the wall's surface plane (``height``: the site's height above it, m;
    (wx, wy, wz) its normal): the cap probe's measurement (engine/observe/drops.py) made near the site. Returns
    (cos theta, the unit direction out from the liquid along the wall, True), or False in the last place where
    fewer than dim + 1 points lie there."""
    nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
    distance = np.full(len(surface_index), np.inf)      # of the surface particles above the lift, the others inf
    for k in range(len(surface_index)):
        j = surface_index[k]
        if body[j] != body[i] or np.isnan(kappa[j]) or \
                normals[j, 0] * nx + normals[j, 1] * ny + normals[j, 2] * nz < 0.0:
            continue
        ox, oy, oz, r = pair_offset(pos, i, j, period)
        if height + ox * wx + oy * wy + oz * wz > CAP_LIFT * l0:
            distance[k] = r
    chosen = distance < CAP_REACH * l0
    if chosen.sum() < dim + 1:
        # a flat cap rises above the lift only beyond CAP_REACH: its points within CAP_FAR
        chosen = distance < CAP_FAR * l0
    points = int(chosen.sum())
    if points < dim + 1:
        return 0.0, 0.0, 0.0, 0.0, False
    # offsets from the site (units of l0) and outward normals of the chosen points
    px, py, pz = np.zeros(points), np.zeros(points), np.zeros(points)
    qx, qy, qz = np.zeros(points), np.zeros(points), np.zeros(points)
    curvature = 0.0
    k = 0
    for index_k in range(len(surface_index)):
        if not chosen[index_k]:
            continue
        j = surface_index[index_k]
        ox, oy, oz, _ = pair_offset(pos, i, j, period)
        px[k], py[k], pz[k] = ox / l0, oy / l0, oz / l0
        qx[k], qy[k], qz[k] = normals[j, 0], normals[j, 1], normals[j, 2]
        curvature += kappa[j] * l0 / (dim - 1)
        k += 1
    curvature /= points
    if abs(curvature) < 1e-4:
        curvature = 1e-4 if curvature >= 0.0 else -1e-4
    rho = 1.0 / curvature           # signed: > 0 where the surface is convex, the centre inside the liquid
    radius = abs(rho)
    cx = cy = cz = 0.0
    for k in range(points):         # each point's centre along its normal
        cx += px[k] - rho * qx[k]
        cy += py[k] - rho * qy[k]
        cz += pz[k] - rho * qz[k]
    cx, cy, cz = cx / points, cy / points, cz / points
    for _ in range(GAUSS_NEWTON):   # least squares of |p - c| - radius over the centre
        a = np.zeros((3, 3))
        b = np.zeros(3)
        for k in range(points):
            dx, dy, dz = px[k] - cx, py[k] - cy, pz[k] - cz
            d = math.sqrt(dx * dx + dy * dy + dz * dz)
            if d == 0.0:
                continue
            g = (-dx / d, -dy / d, -dz / d)
            res = d - radius
            for p in range(dim):
                b[p] -= g[p] * res
                for q in range(dim):
                    a[p, q] += g[p] * g[q]
        if not _solve_in_place(a, b, dim):
            return 0.0, 0.0, 0.0, 0.0, False
        cx += b[0]
        cy += b[1]
        if dim == 3:
            cz += b[2]
    convex = rho > 0.0
    outer = radius + 0.5 if convex else radius - 0.5
    centre_height = height / l0 + cx * wx + cy * wy + cz * wz
    if outer <= 0.0 or abs(centre_height) >= outer:
        return 0.0, 0.0, 0.0, 0.0, False
    c = -centre_height / outer if convex else centre_height / outer
    # out from the liquid along the wall: from the centre's foot towards the site on a convex cap
    ex, ey, ez = -cx, -cy, -cz
    if not convex:
        ex, ey, ez = cx, cy, cz
    along = ex * wx + ey * wy + ez * wz
    ex, ey, ez = ex - along * wx, ey - along * wy, ez - along * wz
    e = math.sqrt(ex * ex + ey * ey + ez * ez)
    if e < 1e-6:
        return 0.0, 0.0, 0.0, 0.0, False
    return c, ex / e, ey / e, ez / e, True


@njit(cache=True, parallel=True)
def claimed_contact_line_forces(pos, period, claim_wall, claim_face, claims, faces, face_depth, surface_index, body,
                                normals, kappa, l0, sigma, adhesion_tension):
    """Force per unit length of contact line (N/m, along the wall, out from the liquid) at the sites of a plate
    (:func:`contact_line_claims`), times each site's claims, zero elsewhere, and the cosine of the angle measured
    there by :func:`_cap_circle` (NaN where it is not a site or the fit fails)."""
    n, dim = pos.shape
    force = np.zeros((n, 3))
    cosine = np.full(n, np.nan)
    for i in prange(n):
        j, f = claim_wall[i], claim_face[i]
        if j < 0:
            continue
        wx, wy, wz = faces[j, f, 0], faces[j, f, 1], faces[j, f, 2]
        ox, oy, oz, _ = pair_offset(pos, i, j, period)      # from i to the wall particle
        height = -(ox * wx + oy * wy + oz * wz) - face_depth[j, f]
        c, ex, ey, ez, fitted = _cap_circle(pos, period, i, surface_index, body, normals, kappa, wx, wy, wz, height,
                                            l0, dim)
        if not fitted:
            continue
        magnitude = (adhesion_tension - sigma * c) * claims[i]
        force[i, 0], force[i, 1], force[i, 2] = magnitude * ex, magnitude * ey, magnitude * ez
        cosine[i] = c
    return force, cosine


@njit(cache=True)
def contact_line_claims(pos, period, start, index, is_fluid, is_wall, faces, face_depth, face_dry, l0):
    """The sites of a contact line on a plate: each dry wall particle with a wet one of its surface within BESIDE l0
    (the edge of the wetted wall) is claimed by the liquid particle nearest to its point on the wall's surface, in
    front of it and within CLAIM_REACH l0. One site per piece of the line, whatever the angle: under an overhang
    the liquid at the line stands higher than the first layer. Returns, per particle, the wall particle and face
    of its claim (-1: none) and its number of claims (the pieces of line it stands for). Serial: claims add up."""
    n = pos.shape[0]
    claim_wall = np.full(n, -1, dtype=np.int64)
    claim_face = np.zeros(n, dtype=np.int64)
    claims = np.zeros(n)
    for j in range(n):
        if not is_wall[j]:
            continue
        for f in range(2):
            nx, ny, nz = faces[j, f, 0], faces[j, f, 1], faces[j, f, 2]
            if not face_dry[j, f] or (nx == 0.0 and ny == 0.0 and nz == 0.0):
                continue
            boundary = False
            for m in range(start[j], start[j + 1]):
                k = index[m]
                if not is_wall[k]:
                    continue
                ox, oy, oz, r = pair_offset(pos, j, k, period)
                if r > BESIDE * l0:
                    continue
                for g in range(2):      # a wet face of k in the plane of j's face
                    if not face_dry[k, g] and faces[k, g, 0] * nx + faces[k, g, 1] * ny + faces[k, g, 2] * nz > \
                            SAME_FACE and abs(ox * nx + oy * ny + oz * nz + face_depth[k, g] - face_depth[j, f]) < \
                            0.25 * l0:
                        boundary = True
            if not boundary:
                continue
            best, best_r = -1, CLAIM_REACH * l0
            for m in range(start[j], start[j + 1]):
                i = index[m]
                if not is_fluid[i]:
                    continue
                ox, oy, oz, r = pair_offset(pos, j, i, period)     # from the wall particle to i
                if ox * nx + oy * ny + oz * nz - face_depth[j, f] <= -FRONT * l0:
                    continue
                qx, qy, qz = ox - nx * face_depth[j, f], oy - ny * face_depth[j, f], oz - nz * face_depth[j, f]
                q = math.sqrt(qx * qx + qy * qy + qz * qz)
                if q < best_r:
                    best, best_r = i, q
            if best >= 0:
                claim_wall[best], claim_face[best] = j, f
                claims[best] += 1.0
    return claim_wall, claim_face, claims


@njit(cache=True, parallel=True)
def without_site_nearby(pos, period, start, index, candidates, site, reach):
    """The ``candidates`` that are not sites themselves and have no ``site`` within ``reach`` (m)."""
    n = pos.shape[0]
    out = np.zeros(n, dtype=np.bool_)
    for i in prange(n):
        if not candidates[i] or site[i]:
            continue
        alone = True
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if site[j] and pair_offset(pos, i, j, period)[3] < reach:
                alone = False
                break
        out[i] = alone
    return out


@njit(cache=True, parallel=True)
def spread_line_force(pos, period, start, index, force, is_fluid, density, l0, reach):
    """Acceleration (m/s^2) of the liquid from the sites' line forces (N/m), each shared out with the weight
    (1 - r/reach)^2 over the liquid within ``reach`` (m) of it and the site itself."""
    n, dim = pos.shape
    total = np.zeros(n)
    for i in prange(n):
        if force[i, 0] == 0.0 and force[i, 1] == 0.0 and force[i, 2] == 0.0:
            continue
        acc = 1.0
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if is_fluid[j]:
                r = pair_offset(pos, i, j, period)[3]
                if r < reach:
                    acc += (1.0 - r / reach) ** 2
        total[i] = acc
    out = np.zeros((n, dim))
    for k in prange(n):
        if not is_fluid[k]:
            continue
        ax = ay = az = 0.0
        if total[k] > 0.0:
            ax, ay, az = force[k, 0] / total[k], force[k, 1] / total[k], force[k, 2] / total[k]
        for m in range(start[k], start[k + 1]):
            i = index[m]
            if total[i] == 0.0:
                continue
            r = pair_offset(pos, k, i, period)[3]
            if r >= reach:
                continue
            share = (1.0 - r / reach) ** 2 / total[i]
            ax += force[i, 0] * share
            ay += force[i, 1] * share
            az += force[i, 2] * share
        scale = 1.0 / (density[k] * l0 * l0)
        out[k, 0] = ax * scale
        out[k, 1] = ay * scale
        if dim == 3:
            out[k, 2] = az * scale
    return out


@njit(cache=True, parallel=True)
def dry_faces(pos, period, start, index, wetting, rows, faces, face_depth, l0, reach, from_surface):
    """For the wall particles in ``rows`` (others: False) and each of their faces, True where no liquid particle
    within ``reach`` (m) lies in front of that face's surface. ``wetting[k, f]``: liquid particle k can wet face f
    (liquid below a tube's tip lies in front of the plane of its outer wall, but not over it).

    - A thin wall, wet on one face and dry on the other, or a tube's tip row, wet below and dry on the outer side:
      the reach is EDGE_REACH l0 from the wall particle's centre.
    - A plate's first layer (``from_surface``): the reach is WET_REACH l0 from the particle's point on the wall's
      surface, so the plate is wet where liquid stands on it. The edge of the wetted plate that
      :func:`contact_line_claims` reads from these moves with the nearest liquid; the free-surface flag of the wall
      particles, a threshold on their number density, flipped at the line from step to step and the claim with it
      (a Table 2 drop's line jumped 2 l0 each step)."""
    n = pos.shape[0]
    dry = np.zeros((n, 2), dtype=np.bool_)
    for j in prange(n):
        if not rows[j]:
            continue
        for f in range(2):
            wx, wy, wz = faces[j, f, 0], faces[j, f, 1], faces[j, f, 2]
            if wx == 0.0 and wy == 0.0 and wz == 0.0:
                continue
            wet = False
            for m in range(start[j], start[j + 1]):
                k = index[m]
                if not wetting[k, f]:
                    continue
                ox, oy, oz, r = pair_offset(pos, j, k, period)     # from the wall particle to k
                if from_surface:        # ... and from its point on the wall's surface
                    sx, sy, sz = ox - face_depth[j, f] * wx, oy - face_depth[j, f] * wy, oz - face_depth[j, f] * wz
                    r = math.sqrt(sx * sx + sy * sy + sz * sz)
                if r < reach and ox * wx + oy * wy + oz * wz - face_depth[j, f] > -FRONT * l0:
                    wet = True
                    break
            dry[j, f] = not wet
    return dry


@njit(cache=True, parallel=True)
def contact_line_edge(pos, period, start, index, is_fluid, dry_wall, l0):
    """Liquid particles with a dry wall particle (one with a dry face) within EDGE_REACH l0: the
    edge of the wetted wall, whatever the angle (under an overhang the edge need not be a free-surface particle)."""
    n = pos.shape[0]
    edge = np.zeros(n, dtype=np.bool_)
    for i in prange(n):
        if not is_fluid[i]:
            continue
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if dry_wall[j] and pair_offset(pos, i, j, period)[3] < EDGE_REACH * l0:
                edge[i] = True
                break
    return edge
