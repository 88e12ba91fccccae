"""Wettability: how a liquid and a solid wall attract each other (PHYSICS 3 and 4).

Three models, named in the case's ``wettability.model``:

- ``adhesion`` (Tier 1, the default): the wall joins the pair potential of
  :mod:`engine.terms.interfacial_tension` with the coefficient whose split costs the adhesional work
  W^a = gamma^s + gamma^l - gamma^sl (paper eqs 5-8, Dupre). No contact angle is an input: it emerges.
- ``contact_angle`` (the conventional "interaction ratio", Kondo & Matsumoto 2021): the same potential,
  with W = gamma^l (1 + cos theta) from a prescribed angle. For theta equal to Young's angle of the
  energies it is the adhesion model; it is here so that runs can be compared by their input.
- ``paper`` (Tier 2): the paper's eqs 9-20 as written, with the ambiguities A1-A7 of PHYSICS 4 as
  named options (:class:`engine.spec.wettability.PaperOptions`). It replaces the pair potential for
  the liquid: it carries both the liquid's tension and its adhesion to the wall.

That is with the pair-potential tension. With the surface-pressure tension model (``tension_model``) there is no
potential: ``adhesion`` and ``contact_angle`` give the adhesion tension of the contact-line force of
:mod:`engine.terms.contact_line` (gamma^s - gamma^sl, or gamma^l cos theta), and ``paper`` is refused.

With an ambient liquid in particles, the liquid and the ambient share the wall: their coefficients
differ by gamma cos(theta) and add up to the cohesion of the liquids, so Young's balance holds for
the liquid-ambient-solid contact line.
"""
import math
from functools import lru_cache

import numpy as np
from numba import njit, prange

from engine.kernels.neighbours import pair_offset
from engine.kernels.weight import lattice_sites, weight
from engine.terms.interfacial_tension import coefficient, force_magnitude, split_sum


def wall_coefficients(cos_theta, tension, with_ambient, dimension, l0, re_over_l0, wall_layers):
    """Potential coefficients (liquid-wall, ambient-wall) for a Young angle with cosine ``cos_theta``.

    Free surface: W^a = gamma (1 + cos theta). With an ambient liquid (both liquids cohesive with
    C = gamma / (S l0^(4-d))), the liquid and ambient coefficients differ by gamma cos theta / S_wall.
    """
    scale = l0 ** (4 - dimension)
    s_bulk = split_sum(dimension, re_over_l0)
    s_wall = split_sum(dimension, re_over_l0, wall_layers)
    if not with_ambient:
        return tension * (1.0 + cos_theta) / (s_wall * scale), 0.0
    cohesion = tension / s_bulk
    difference = tension * cos_theta / s_wall
    return 0.5 * (cohesion + difference) / scale, 0.5 * (cohesion - difference) / scale


# ---- the paper's model (Tier 2) -----------------------------------------------------------------

@lru_cache(maxsize=None)
def flat_surface_sums(dimension: int, re: float):
    """(T^n, T^t) of eqs 13-14 for a particle on a flat lattice surface, with the inward normal, in units
    of l0^(3-d); PHYSICS 4 A2 lists -5.855 and -3.578 (2D) and -20.215 and -13.035 (3D) at re = 3.1.

    The magnitude of T^n is also the "basis" force on a flat surface particle, in units of l0^2.
    """
    grid = lattice_sites(dimension, re)
    grid = grid[(grid[:, -1] <= 0) & (np.abs(grid).sum(axis=1) > 0)]     # the liquid below a surface particle
    r = np.sqrt((grid ** 2).sum(axis=1))
    fp = force_magnitude(r, re)
    along_normal = -grid[:, -1] / r          # inward normal (0, ..., -1)
    along_tangent = grid[:, 0] / r
    t_n = float((fp * along_normal)[along_normal > 0].sum())
    t_t = float((fp * along_tangent)[along_tangent > 0].sum())
    return t_n, t_t


OPTION_CODES = {
    "pair_sums": ("split", "all_neighbours"),                   # A1
    "tension_reference": ("flat_lattice", "per_particle"),      # A2
    "surface_normal": ("wall_near_solid", "liquid"),            # A3
    "heaviside_input": ("magnitude", "signed"),                 # A4
    "curvature_factor": ("cos", "sin", "none"),                 # A5
    "curvature_sign": ("divergence", "none"),                   # A6
    "dimension_factor": ("dimension", "one"),                   # A7
}


def option_codes(options):
    """The string options as the small integers the kernel switches on (never seen by users)."""
    return np.array([OPTION_CODES[name].index(getattr(options, name)) for name in OPTION_CODES], dtype=np.int64)


@njit(cache=True, inline="always")
def heaviside(x, width):
    """Eq. 20: 1 below -width/2, 0 above width/2, C1-smooth in between."""
    if x < -0.5 * width:
        return 1.0
    if x > 0.5 * width:
        return 0.0
    return 1.0 - 0.5 * ((2.0 * x + width) / width + math.sin(2.0 * math.pi * x / width) / math.pi)


@njit(cache=True, parallel=True)
def _surface_normals(pos, period, start, index, kind, material, fluid_kind, liquid, surface, wall_normal, re,
                     use_wall_normal):
    """n^Surf (outward, unit) and the 'active' flag (free surface or touching the wall) of liquid particles."""
    n, dim = pos.shape
    normal = np.zeros((n, 3))
    active = np.zeros(n, dtype=np.bool_)
    for i in prange(n):
        if kind[i] != fluid_kind or material[i] != liquid:
            continue
        sx = sy = sz = 0.0
        nearest = -1
        nearest_r = re
        for m in range(start[i], start[i + 1]):
            j = index[m]
            dx, dy, dz, r = pair_offset(pos, i, j, period)
            if r >= re or r == 0.0:
                continue
            if kind[j] == fluid_kind:
                w = weight(r, re)
                sx -= w * dx
                sy -= w * dy
                sz -= w * dz
            elif r < nearest_r:
                nearest, nearest_r = j, r
        if nearest >= 0 and use_wall_normal:
            sx = -wall_normal[nearest, 0]      # outward from the liquid = into the wall
            sy = -wall_normal[nearest, 1]
            sz = -wall_normal[nearest, 2] if dim == 3 else 0.0
        length = math.sqrt(sx * sx + sy * sy + sz * sz)
        if length > 0.0:
            normal[i, 0], normal[i, 1], normal[i, 2] = sx / length, sy / length, sz / length
        active[i] = surface[i] or nearest >= 0
    return normal, active


@njit(cache=True, parallel=True)
def paper_acceleration(pos, period, start, index, kind, material, fluid_kind, liquid, surface, wall_normal, density,
                       l0, re, gamma_s, gamma_l, gamma_sl, flat_tn, flat_tt, basis, heaviside_width, codes):
    """Acceleration f^T_i / rho_i of eqs 9-20 on the active liquid particles (PHYSICS 4), zero elsewhere."""
    n, dim = pos.shape
    pair_sums, reference, normal_choice, h_input, curvature, sign_rule, dim_rule = (
        codes[0], codes[1], codes[2], codes[3], codes[4], codes[5], codes[6])
    normal, active = _surface_normals(pos, period, start, index, kind, material, fluid_kind, liquid, surface,
                                      wall_normal, re, normal_choice == 0)
    area = l0 ** (dim - 1)
    volume = l0 ** dim
    out = np.zeros((n, dim))
    for i in prange(n):
        if not active[i]:
            continue
        nx, ny, nz = normal[i, 0], normal[i, 1], normal[i, 2]
        # tangent: any unit vector normal to n
        if abs(nz) < 0.9:
            tx, ty, tz = -ny, nx, 0.0
        else:
            tx, ty, tz = 0.0, -nz, ny
        t_len = math.sqrt(tx * tx + ty * ty + tz * tz)
        tx, ty, tz = tx / t_len, ty / t_len, tz / t_len
        flx = fly = flz = 0.0      # F_l: sum of f^p e_ij over liquid neighbours
        fsx = fsy = fsz = 0.0      # F_s: over solid neighbours
        tn = tt = 0.0
        divergence = 0.0
        cos_sum = sin_sum = 0.0
        others = 0
        for m in range(start[i], start[i + 1]):
            j = index[m]
            dx, dy, dz, r = pair_offset(pos, i, j, period)
            if r >= re or r == 0.0:
                continue
            fp = (r - l0) * (r - re)
            ex, ey, ez = dx / r, dy / r, dz / r
            if kind[j] == fluid_kind:
                flx += fp * ex
                fly += fp * ey
                flz += fp * ez
            else:
                fsx += fp * ex
                fsy += fp * ey
                fsz += fp * ez
            # eqs 13-14 with the inward normal -n
            en = -(ex * nx + ey * ny + ez * nz)
            et = ex * tx + ey * ty + ez * tz
            if en > 0.0:
                tn += fp * en
            if et > 0.0:
                tt += fp * et
            if active[j]:
                c = normal[j, 0] * nx + normal[j, 1] * ny + normal[j, 2] * nz
                c = min(1.0, max(-1.0, c))
                cos_sum += c
                sin_sum += math.sqrt(1.0 - c * c)
                others += 1
                divergence += ((normal[j, 0] - nx) * dx + (normal[j, 1] - ny) * dy + (normal[j, 2] - nz) * dz) \
                    / (r * r) * weight(r, re)
        # eq. 12: the coefficients, per particle (A2) or from the flat lattice
        difference = flat_tn - flat_tt
        if reference == 1 and abs(tn - tt) / area > 0.1 * abs(difference):
            difference = (tn - tt) / area
        c_s = gamma_s / (l0 * difference)
        c_l = gamma_l / (l0 * difference)
        c_sl = gamma_sl / (l0 * difference)
        # eqs 9-11 (A1: which neighbours each term sums over)
        if pair_sums == 0:
            fax = (c_s - c_sl) * fsx + c_l * flx
            fay = (c_s - c_sl) * fsy + c_l * fly
            faz = (c_s - c_sl) * fsz + c_l * flz
            fdx = (c_s - c_sl) * fsx - c_l * flx
            fdy = (c_s - c_sl) * fsy - c_l * fly
            fdz = (c_s - c_sl) * fsz - c_l * flz
        else:
            fax = (c_s + c_l - c_sl) * (fsx + flx)
            fay = (c_s + c_l - c_sl) * (fsy + fly)
            faz = (c_s + c_l - c_sl) * (fsz + flz)
            fdx = (c_s - c_l - c_sl) * (fsx + flx)
            fdy = (c_s - c_l - c_sl) * (fsy + fly)
            fdz = (c_s - c_l - c_sl) * (fsz + flz)
        # eqs 17, 18, 20 (A3 normal, A4 Heaviside input)
        fa_n = fax * nx + fay * ny + faz * nz
        f_basis = abs(c_l) * basis
        if h_input == 0:
            x = math.sqrt(fdx * fdx + fdy * fdy + fdz * fdz) / f_basis - 0.5 * heaviside_width
        else:
            x = (fdx * nx + fdy * ny + fdz * nz) / f_basis
        h = heaviside(x, heaviside_width)
        f0 = fa_n * nx - h * fdx
        f1 = fa_n * ny - h * fdy
        f2 = fa_n * nz - h * fdz
        # eq. 19 (A5 curvature factor, A6 sign, A7 dimension factor)
        if curvature == 2:
            factor = 1.0 / volume
        else:
            mean = (cos_sum if curvature == 0 else sin_sum) / others if others else 0.0
            k = 1.0 / mean - 1.0 if mean > 1e-6 else 0.0
            s = 1.0
            if sign_rule == 0 and divergence < 0.0:
                s = -1.0
            factor = s * (dim if dim_rule == 0 else 1.0) / volume * k
        scale = factor / density[i]
        out[i, 0] = f0 * scale
        out[i, 1] = f1 * scale
        if dim == 3:
            out[i, 2] = f2 * scale
    return out


def pair_coefficients(case, material_count, wall_layers):
    """The matrix C[a, b] (N/m^3 in 2D, N/m^2 in 3D) of the pair potential between materials, for a case with
    tension; the wall is the last material. Zero where the paper's model takes over (the liquid's own row) and
    everywhere with a surface pressure (no ambient then; the wall acts through the contact-line force)."""
    n = case.numerics
    d, l0, re = n.dimension, n.l0, n.radius("tension") / n.l0
    sigma = case.tension()
    matrix = np.zeros((material_count, material_count))
    with_ambient = case.ambient_particles() is not None
    if with_ambient:
        matrix[0, 0] = matrix[1, 1] = coefficient(sigma, d, l0, re)
    elif case.tension_method() == "potential":     # a surface pressure replaces the liquid's own potential
        matrix[0, 0] = coefficient(2.0 * sigma, d, l0, re)
    wettability = getattr(case, "wettability", None)
    if case.tension_method() == "surface_pressure":     # the wall acts at the contact line (contact_line.py)
        return matrix
    if wettability is None:
        if with_ambient:    # the walls of an ambient's box attract it as it attracts itself, the drop not at all
            matrix[1, material_count - 1] = matrix[1, 1]
        return matrix
    if wettability.model == "paper":
        matrix[0, 0] = 0.0
        return matrix
    if wettability.model == "contact_angle":
        cos_theta = math.cos(math.radians(wettability.contact_angle))
    else:   # adhesion: W^a / gamma^l - 1, the energies' cos(theta) without ever forming the angle
        cos_theta = (case.solid.surface_energy - case.solid_liquid_energy) / sigma
    liquid_wall, ambient_wall = wall_coefficients(cos_theta, sigma, with_ambient, d, l0, re, wall_layers)
    solid = material_count - 1
    matrix[0, solid] = liquid_wall
    if with_ambient:
        matrix[1, solid] = ambient_wall
    return matrix

