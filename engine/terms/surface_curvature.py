"""Interfacial tension as a surface pressure: the Young-Laplace jump P_s = sigma kappa (PHYSICS 3 and 6).

The pair potential of engine/terms/interfacial_tension.py makes the liquid an elastic solid at rest (it holds
shear: docs/wettability.md). This model has no bulk force at all: the tension enters only as the pressure that
the free-surface particles hold in the PPE, P_s = sigma kappa_s instead of 0 (Young-Laplace), where kappa_s is the
total curvature of the surface there (1/R in 2D, 1/R1 + 1/R2 in 3D). The projection carries the jump into the
drop, and differences of surface pressure drive the flow that rounds it. Three parts make it work in MPS:

- kappa_s from a weighted least-squares quadric through the surface particles around s, in the frame of its
  outward normal n_s (minus its neighbours' weighted mean offset, as in the free-surface test): the height h
  along n_s against the tangential offsets, h = a + b s + c s^2 (2D) or a + b u + c v + d u^2 + e u v + f v^2
  (3D), and kappa the curvature of that graph at s. Surface neighbours whose normal is more than 90 deg from
  n_s (the far side of a thin sheet) are left out; where too few remain, kappa is filled in from the fitted
  neighbours (:func:`fill_unfitted`). The fit sees the particles' layer, half a spacing inside the surface, so
  engine/terms/surface_forces.py takes kappa out to the surface: kappa / (1 + kappa l0 / (2 (d - 1))).
- the pressure gradient of a surface particle measured from its own pressure rather than its neighbours'
  minimum, with the corrective matrix (engine/kernels/operators.py): a corner of high pressure is pushed in.
- negative pressures kept (PHYSICS 1, step 5: no clamp inside a drop): a concave surface holds a negative
  jump, and clamping the interior beside it measurably flings the drop apart (docs/wettability.md).
"""
import numpy as np
from numba import njit, prange

from engine.kernels.neighbours import pair_offset
from engine.kernels.weight import weight

ALIGNED = 0.0     # surface neighbours whose normal is more than 90 deg from the particle's are another surface


@njit(cache=True, parallel=True)
def outward_normals(pos, period, start, index, surface, include, re):
    """Unit outward normal of every surface particle (zero elsewhere): minus the w-weighted mean offset of its
    neighbours in ``include`` (liquid and wall alike)."""
    n = pos.shape[0]
    normals = np.zeros((n, 3))
    for i in prange(n):
        if not surface[i]:
            continue
        mx = my = mz = 0.0
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if not include[j]:
                continue
            dx, dy, dz, r = pair_offset(pos, i, j, period)
            w = weight(r, re)
            mx -= w * dx
            my -= w * dy
            mz -= w * dz
        length = np.sqrt(mx * mx + my * my + mz * mz)
        if length > 0.0:
            normals[i, 0] = mx / length
            normals[i, 1] = my / length
            normals[i, 2] = mz / length
    return normals


@njit(cache=True)
def _solve_in_place(a, b, size):
    """Solve a x = b (size <= 6) by Gaussian elimination with partial pivoting; False when singular."""
    for col in range(size):
        pivot = col
        for row in range(col + 1, size):
            if abs(a[row, col]) > abs(a[pivot, col]):
                pivot = row
        if abs(a[pivot, col]) < 1e-12:
            return False
        if pivot != col:
            for k in range(size):
                a[col, k], a[pivot, k] = a[pivot, k], a[col, k]
            b[col], b[pivot] = b[pivot], b[col]
        for row in range(col + 1, size):
            factor = a[row, col] / a[col, col]
            for k in range(col, size):
                a[row, k] -= factor * a[col, k]
            b[row] -= factor * b[col]
    for col in range(size - 1, -1, -1):
        total = b[col]
        for k in range(col + 1, size):
            total -= a[col, k] * b[k]
        b[col] = total / a[col, col]
    return True


@njit(cache=True)
def tangents(dim, nx, ny, nz):
    """Unit tangents (t1, t2) of the unit normal: in 2D t1 = n turned by 90 deg and t2 = 0; in 3D both
    orthogonal to n, (n, t1, t2) right-handed."""
    if dim == 2:
        return -ny, nx, 0.0, 0.0, 0.0, 0.0
    return _tangents_3d(nx, ny, nz)


@njit(cache=True)
def _tangents_3d(nx, ny, nz):
    if abs(nx) < 0.9:
        ex, ey, ez = 1.0, 0.0, 0.0
    else:
        ex, ey, ez = 0.0, 1.0, 0.0
    t1x, t1y, t1z = ny * ez - nz * ey, nz * ex - nx * ez, nx * ey - ny * ex
    length = np.sqrt(t1x * t1x + t1y * t1y + t1z * t1z)
    t1x, t1y, t1z = t1x / length, t1y / length, t1z / length
    return t1x, t1y, t1z, ny * t1z - nz * t1y, nz * t1x - nx * t1z, nx * t1y - ny * t1x


@njit(cache=True, inline="always")
def fit_point(pos, period, start, index, i, m, surface, normals, radius, nx, ny, nz):
    """Offset from particle i (in units of ``radius``) and weight (1 - r/radius)^2 of the m-th point of a fit
    around i: its surface neighbours within ``radius`` whose normal is within 90 deg of i's (nx, ny, nz), and for
    m = start[i + 1] the particle itself (weight 1); weight 0 for a neighbour left out."""
    if m == start[i + 1]:
        return 0.0, 0.0, 0.0, 1.0
    j = index[m]
    if not surface[j] or normals[j, 0] * nx + normals[j, 1] * ny + normals[j, 2] * nz < ALIGNED:
        return 0.0, 0.0, 0.0, 0.0
    dx, dy, dz, r = pair_offset(pos, i, j, period)
    if r >= radius:
        return 0.0, 0.0, 0.0, 0.0
    return dx / radius, dy / radius, dz / radius, (1.0 - r / radius) ** 2


@njit(cache=True, inline="always")
def add_fit_point(a, b, basis, w, h, size):
    """Add a point of weight ``w``, value ``h`` and ``basis`` row to the normal equations a x = b of a weighted
    least-squares fit (solved by :func:`_solve_in_place`)."""
    for p in range(size):
        b[p] += w * basis[p] * h
        for q in range(size):
            a[p, q] += w * basis[p] * basis[q]


@njit(cache=True, parallel=True)
def surface_curvature(pos, period, start, index, surface, normals, radius, largest):
    """Total curvature kappa (1/m; > 0 where the surface is convex) of every surface particle, zero elsewhere;
    |kappa| is capped at ``largest``. Fit over surface neighbours within ``radius``, weighted (1 - r/radius)^2."""
    n, dim = pos.shape
    size = 3 if dim == 2 else 6
    kappa = np.zeros(n)
    for i in prange(n):
        if not surface[i]:
            continue
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        if nx == 0.0 and ny == 0.0 and nz == 0.0:
            kappa[i] = np.nan       # no normal (no neighbours, or perfectly balanced ones): filled in like no fit
            continue
        t1x, t1y, t1z, t2x, t2y, t2z = tangents(dim, nx, ny, nz)
        a = np.zeros((size, size))
        b = np.zeros(size)
        basis = np.zeros(size)
        points = 0
        for m in range(start[i], start[i + 1] + 1):     # the last one is the particle itself
            dx, dy, dz, w = fit_point(pos, period, start, index, i, m, surface, normals, radius, nx, ny, nz)
            if w == 0.0:
                continue
            h = dx * nx + dy * ny + dz * nz
            u = dx * t1x + dy * t1y + dz * t1z
            basis[0] = 1.0
            basis[1] = u
            if dim == 2:
                basis[2] = u * u
            else:
                v = dx * t2x + dy * t2y + dz * t2z
                basis[2] = v
                basis[3] = u * u
                basis[4] = u * v
                basis[5] = v * v
            add_fit_point(a, b, basis, w, h, size)
            points += 1
        if points < size + 1 or not _solve_in_place(a, b, size):
            kappa[i] = np.nan       # no fit: filled in from the neighbours by fill_unfitted
            continue
        if dim == 2:
            slope = b[1]
            k = -2.0 * b[2] / (1.0 + slope * slope) ** 1.5
        else:
            hu, hv, huu, huv, hvv = b[1], b[2], 2.0 * b[3], b[4], 2.0 * b[5]
            k = -((1.0 + hv * hv) * huu - 2.0 * hu * hv * huv + (1.0 + hu * hu) * hvv) / \
                (1.0 + hu * hu + hv * hv) ** 1.5
        kappa[i] = min(max(k / radius, -largest), largest)
    return kappa


@njit(cache=True, parallel=True)
def fill_unfitted(pos, period, start, index, surface, value, radius):
    """``value`` where it is a number; at the NaNs (no fit: a tip, or a fragment within reach of a surface; or, from
    the caller, a contact-line particle whose own fit is one-sided) the
    (1 - r/radius)^2-weighted mean of the fitted surface neighbours within ``radius``, whatever their normal, so
    that a fragment holds the pressure of the surface it belongs to and is not pushed off it; 0 with none."""
    n = pos.shape[0]
    out = np.zeros(n)
    for i in prange(n):
        if not surface[i]:
            continue
        if not np.isnan(value[i]):
            out[i] = value[i]
            continue
        total, weights = fitted_mean(pos, period, start, index, i, surface, value, radius)
        if weights > 0.0:
            out[i] = total / weights
    return out


@njit(cache=True, inline="always")
def fitted_mean(pos, period, start, index, i, surface, value, radius):
    """(sum w value_j, sum w) over the surface neighbours of i within ``radius`` whose value is a number, with
    w = (1 - r/radius)^2."""
    total = weights = 0.0
    for m in range(start[i], start[i + 1]):
        j = index[m]
        if not surface[j] or np.isnan(value[j]):
            continue
        r = pair_offset(pos, i, j, period)[3]
        if r >= radius:
            continue
        w = (1.0 - r / radius) ** 2
        total += w * value[j]
        weights += w
    return total, weights
