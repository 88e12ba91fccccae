"""The catheter scene: a vertical tube with its tip at z = 0, liquid in the bore, inflow at the top, an
optional pre-filled cap under the tip and, with ``ambient_model = particles``, an open tank of ambient.

Lattice: the horizontal sites are placed symmetrically about the axis with the tube's outer surface on a
half spacing, so the outer diameter is exact whenever it is a whole number of spacings (it sets the
perimeter a drop hangs from, PHYSICS 7); the bore is rounded to whole wall layers and the inflow keeps
the flow rate exact regardless. In 3D the cylinder is the set of lattice sites between the two radii
(a staircase), with the analytic normals and depths used by the no-slip mirror.
"""
import math

import numpy as np

from engine.particles import DUMMY, INFLOW, WALL
from engine.spec import wall_layers
from engine.terms.inflow import InflowZone
from engine.terms.walls import TubeWall


def tube_radii(case):
    """(inner, outer) radii of the tube on the lattice, m, and the wall's thickness in layers."""
    l0 = case.numerics.l0
    outer = max(1, round(case.tube.outer_diameter / l0)) * 0.5 * l0
    layers = max(1, math.floor((case.tube.outer_diameter - case.tube.inner_diameter) / (2 * l0) + 0.5 + 1e-3))
    layers = min(layers, max(1, math.floor(outer / l0 - 1.0 + 1e-3)))     # at least one bore column each side
    return outer - layers * l0, outer, layers


def _horizontal_sites(case, reach):
    """Horizontal lattice sites within ``reach`` of the axis: (M, d-1), symmetric about it."""
    l0, d = case.numerics.l0, case.numerics.dimension
    count = math.ceil(reach / l0) + 1
    axis = (np.arange(-count, count + 1) + _lattice_offset(case)) * l0
    axis = axis[np.abs(axis) <= reach]
    if d == 2:
        return axis[:, None]
    return np.stack(np.meshgrid(axis, axis, indexing="ij"), axis=-1).reshape(-1, 2)


def _lattice_offset(case):
    """0.5 when the outer radius is a whole number of spacings (sites at half spacings), else 0."""
    return 0.5 if round(case.tube.outer_diameter / case.numerics.l0) % 2 == 0 else 0.0


def _column_sites(horizontal, heights):
    """Every combination of horizontal sites and heights: (M * H, d)."""
    h = np.repeat(horizontal, len(heights), axis=0)
    z = np.tile(heights, len(horizontal))
    return np.column_stack([h, z])


def _radius(sites):
    return np.sqrt((sites[:, :-1] ** 2).sum(axis=1))


def _tube_wall(case, inner, outer, heights):
    """Tube particles with the inward normal and depth of the nearest of the bore, outer and tip surfaces."""
    sites = _column_sites(_horizontal_sites(case, outer), heights)
    rho = _radius(sites)
    solid = (rho > inner) & (rho < outer)
    sites, rho = sites[solid], rho[solid]
    depths = np.column_stack([rho - inner, outer - rho, sites[:, -1]])
    nearest = depths.argmin(axis=1)
    depth = depths[np.arange(len(sites)), nearest]
    radial = np.zeros_like(sites)
    radial[:, :-1] = sites[:, :-1] / rho[:, None]
    down = np.zeros(sites.shape[1])
    down[-1] = -1.0
    normal = np.where((nearest == 0)[:, None], -radial, np.where((nearest == 1)[:, None], radial, down))
    kind = np.where(depth < case.numerics.largest_radius(True), WALL, DUMMY).astype(np.int8)
    return sites, kind, normal, depth


def prefill_cap(case, outer):
    """Lattice sites of the pre-filled drop under the tip, of ``prefill_volume``: a sphere (disc in 2D) hanging
    from the outer rim, which it meets in the tip's plane; a volume too small for that is a half sphere
    (half disc) centred on the tip."""
    l0, d, volume = case.numerics.l0, case.numerics.dimension, case.prefill_volume
    if volume <= 0.0:
        return np.zeros((0, d))
    radius = math.sqrt(volume / math.pi) if d == 2 else (3.0 * volume / (4.0 * math.pi)) ** (1.0 / 3.0)
    if radius > outer:
        centre = -math.sqrt(radius ** 2 - outer ** 2)
    else:
        radius = math.sqrt(2.0 * volume / math.pi) if d == 2 else (3.0 * volume / (2.0 * math.pi)) ** (1.0 / 3.0)
        centre = 0.0
    heights = -(np.arange(math.ceil((radius - centre) / l0) + 1) + 0.5) * l0
    sites = _column_sites(_horizontal_sites(case, radius + l0), heights)
    offset = sites.copy()
    offset[:, -1] -= centre
    return sites[(offset ** 2).sum(axis=1) <= radius ** 2]


def _tank_extent(case):
    """Half width and depth of the region (the tank), m, snapped so its lattice is the tube's."""
    l0 = case.numerics.l0
    shift = (0.5 - _lattice_offset(case)) % 1.0
    half_width = (round(0.5 * case.domain_width / l0 - shift) + shift) * l0
    return half_width, max(1, round(case.depth_below_tip / l0)) * l0


def _keys(sites, l0):
    """Integer keys of lattice sites, for matching two sets of them."""
    k = np.round(sites / l0 * 2).astype(np.int64) + 100_000
    key = k[:, 0]
    for axis in range(1, k.shape[1]):
        key = key * 200_003 + k[:, axis]
    return key


def _column_speeds(case, columns, inner):
    """Downward speed of each bore column, m/s: the chosen profile, scaled so the columns carry Q exactly."""
    l0, d = case.numerics.l0, case.numerics.dimension
    rho = np.sqrt((columns ** 2).sum(axis=1))
    shape = np.ones(len(columns)) if case.injection.profile == "uniform" else 1.0 - (rho / inner) ** 2
    return shape * case.flow_rate() / (shape.sum() * l0 ** (d - 1))


def build_catheter(case, assemble, lattice_block, wall_shell):
    """Scene of a catheter_injection case, with the scene package's assembler and lattice helpers."""
    n = case.numerics
    d, l0 = n.dimension, n.l0
    inner, outer, layers = tube_radii(case)
    length = max(1, round(case.tube.length / l0)) * l0
    heights = (np.arange(round(length / l0)) + 0.5) * l0
    tube = _tube_wall(case, inner, outer, heights)
    columns = _horizontal_sites(case, inner)
    columns = columns[np.sqrt((columns ** 2).sum(axis=1)) < inner]
    bore = _column_sites(columns, heights)
    inlet = length - case.inflow_depth()
    cap = prefill_cap(case, outer)
    fluid = np.concatenate([bore[bore[:, -1] < inlet], cap])
    inflow_sites = bore[bore[:, -1] > inlet]
    half_width, depth = _tank_extent(case)
    margin = (wall_layers(n, True) + 2) * l0
    lower = np.array([-half_width - margin] * (d - 1) + [-depth - margin])
    upper = np.array([half_width + margin] * (d - 1) + [length + margin])
    ambient, walls = None, tube
    if case.ambient_particles() is not None:
        tank_lower = np.array([-half_width] * (d - 1) + [-depth])
        box = lattice_block(tank_lower, np.array([half_width] * (d - 1) + [round(case.tank_top() / l0) * l0]), l0)
        in_tube = (_radius(box) < outer) & (box[:, -1] > 0.0)
        taken = np.isin(_keys(box, l0), _keys(cap, l0)) if len(cap) else np.zeros(len(box), bool)
        ambient = box[~in_tube & ~taken]
        tank_upper = np.array([half_width] * (d - 1) + [length])
        sides = np.array([True] * (d - 1) + [False])      # side walls and a floor; open at the top
        tank = wall_shell(tank_lower, tank_upper, l0, wall_layers(n, True), np.ones(d, bool), sides)
        walls = tuple(np.concatenate([a, b]) for a, b in zip(tube, tank))
    down = np.zeros(d)
    down[-1] = -case.body_acceleration()
    scene = assemble(fluid, walls, np.zeros(d), lower, upper, case, down, ambient=ambient, inflow_sites=inflow_sites)
    scene.inflow = InflowZone(columns=columns, speed=_column_speeds(case, columns, inner), inlet=inlet,
                              seal=inlet + 0.5 * case.inflow_depth(), top=length - 0.5 * l0, l0=l0,
                              flow_rate=case.flow_rate())
    p = scene.particles
    entering = p.kind == INFLOW
    p.velocity[entering] = scene.inflow.velocities(p.position[entering])
    scene.tube = TubeWall(inner=inner, outer=outer, tip=0.0, top=length, margin=min(0.5 * l0, 0.25 * (outer - inner)))
    scene.wall_layers = layers
    return scene
