"""Scenes: particle arrays and domain for a validated case (DESIGN: engine/scene).

Fluid particles sit at cell centres of an l0 lattice inside the liquid's region; walls are boxes of
``wall_layers`` lattice layers outside the wall surfaces, the first layer WALL and the rest DUMMY,
each carrying the inward normal and its depth behind the surface (used by the no-slip mirror).
"""
from dataclasses import dataclass

import numpy as np

from engine.particles import DUMMY, FLUID, WALL, Particles
from engine.spec import wall_layers


@dataclass
class Scene:
    particles: Particles
    period: np.ndarray          # (d,) m, > 0 on periodic axes
    lower: np.ndarray           # (d,) m, lower corner of the region particles may occupy
    upper: np.ndarray           # (d,) m, upper corner
    density: float              # kg/m^3 of the liquid
    viscosity: float            # Pa s of the liquid
    body_acceleration: np.ndarray  # (d,) m/s^2 on the fluid


def lattice_block(lower, upper, l0):
    """Cell centres of an l0 lattice filling the box [lower, upper]; the counts are rounded."""
    lower = np.asarray(lower, dtype=float)
    counts = np.maximum(1, np.round((np.asarray(upper, dtype=float) - lower) / l0).astype(int))
    axes = [lower[a] + (np.arange(counts[a]) + 0.5) * l0 for a in range(len(lower))]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(lower))


def wall_shell(inner_lower, inner_upper, l0, layers, walled_low, walled_high):
    """Lattice sites in ``layers`` shells outside the box, on the walled sides only.

    Returns positions, kind (WALL for the first layer, DUMMY behind), inward normals and depths.
    """
    inner_lower = np.asarray(inner_lower, float)
    inner_upper = np.asarray(inner_upper, float)
    grow_low = np.where(walled_low, layers * l0, 0.0)
    grow_high = np.where(walled_high, layers * l0, 0.0)
    sites = lattice_block(inner_lower - grow_low, inner_upper + grow_high, l0)
    below = np.clip(inner_lower - sites, 0.0, None)      # distance outside the box, per axis
    above = np.clip(sites - inner_upper, 0.0, None)
    outside = below + above
    keep = outside.max(axis=1) > 0.0
    sites, outside, below, above = sites[keep], outside[keep], below[keep], above[keep]
    depth = np.sqrt((outside ** 2).sum(axis=1))
    normal = (below - above) / depth[:, None]
    layer = np.round(outside.max(axis=1) / l0 - 0.5).astype(int)
    kind = np.where(layer == 0, WALL, DUMMY).astype(np.int8)
    return sites, kind, normal, depth


def _assemble(fluid, walls, period, lower, upper, case, body):
    sites, kinds, normals, depths = walls
    d = fluid.shape[1]
    position = np.concatenate([fluid, sites])
    particles = Particles(
        position=position,
        velocity=np.zeros_like(position),
        kind=np.concatenate([np.full(len(fluid), FLUID, np.int8), kinds]),
        wall_normal=np.concatenate([np.zeros((len(fluid), d)), normals]),
        wall_depth=np.concatenate([np.zeros(len(fluid)), depths]),
    )
    return Scene(particles, np.asarray(period, float), np.asarray(lower, float), np.asarray(upper, float),
                 case.liquid.density, case.liquid.viscosity, np.asarray(body, float))


def _vertical(d, value):
    v = np.zeros(d)
    v[-1] = value
    return v


def _open_tank(case, tank_size, liquid_size):
    """A liquid block in the corner of a tank walled on every side but the top; sizes in m, vertical last."""
    n = case.numerics
    d, l0, layers = n.dimension, n.l0, wall_layers(n)
    inner_lower = np.zeros(d)
    inner_upper = np.asarray(tank_size, float)
    fluid = lattice_block(inner_lower, np.asarray(liquid_size, float), l0)
    walled_high = np.array([True] * (d - 1) + [False])
    walls = wall_shell(inner_lower, inner_upper, l0, layers, np.ones(d, bool), walled_high)
    margin = (layers + 2) * l0
    # splashes may rise a tank height above the walls before they count as lost
    return _assemble(fluid, walls, np.zeros(d), inner_lower - margin,
                     inner_upper + margin + _vertical(d, inner_upper[-1]), case, _vertical(d, -case.gravity))


def build_hydrostatic(case):
    horizontal = [case.tank_width] * (case.numerics.dimension - 1)
    return _open_tank(case, horizontal + [case.wall_height], horizontal + [case.liquid_depth])


def build_dam_break(case):
    depth = [case.tank_depth] if case.numerics.dimension == 3 else []
    return _open_tank(case, [case.tank_width] + depth + [case.tank_height],
                      [case.column_width] + depth + [case.column_height])


def build_poiseuille(case):
    n = case.numerics
    d, l0, layers = n.dimension, n.l0, wall_layers(n)
    length = round(case.channel_length / l0) * l0      # a whole number of spacings keeps the lattice periodic
    inner_lower = np.zeros(d)
    inner_upper = np.array([length] * (d - 1) + [case.channel_width])
    fluid = lattice_block(inner_lower, inner_upper, l0)
    vertical_only = np.array([False] * (d - 1) + [True])
    walls = wall_shell(inner_lower, inner_upper, l0, layers, vertical_only, vertical_only)
    period = np.array([length] * (d - 1) + [0.0])
    margin = _vertical(d, (layers + 2) * l0)
    body = np.zeros(d)
    body[0] = case.body_force
    return _assemble(fluid, walls, period, inner_lower - margin, inner_upper + margin, case, body)


BUILDERS = {"hydrostatic": build_hydrostatic, "dam_break": build_dam_break, "poiseuille": build_poiseuille}


def build_scene(case) -> Scene:
    """Particles and domain of a validated case."""
    return BUILDERS[case.kind](case)
