"""The surface-pressure tension model and particle shifting against analytic values (engine/terms/surface_curvature.py,
engine/terms/shifting.py, engine/terms/pressure.py)."""
import json
import math

import numpy as np
import pytest

from engine.kernels.operators import gradient
from engine.spec import SpecError, load_case
from engine.spec.loading import validate_stored_case
from engine.terms.shifting import lattice_stiffness, near_surface, shift_displacements
from engine.terms.surface_curvature import fill_unfitted, outward_normals, surface_curvature
from tests.conftest import CASES
from tests.engine.test_operators import L0, lattice, neighbours


def rings(dim, radius, layers):
    """A relaxed drop: concentric circles (spheres) a spacing apart, each evenly covered at about l0 spacing;
    returns the positions and the flag of the outer layer."""
    points, outer = [], []
    for k in range(layers):
        r = radius - k * L0
        if dim == 2:
            count = round(2 * math.pi * r / L0)
            angle = 2 * math.pi * (np.arange(count) + 0.5 * k) / count
            layer = r * np.column_stack([np.cos(angle), np.sin(angle)])
        else:           # a Fibonacci sphere
            count = round(4 * math.pi * r * r / L0 ** 2)
            z = 1 - (2 * np.arange(count) + 1) / count
            phi = np.pi * (3 - math.sqrt(5)) * np.arange(count)
            layer = r * np.column_stack([np.sqrt(1 - z * z) * np.cos(phi), np.sqrt(1 - z * z) * np.sin(phi), z])
        points.append(layer)
        outer.append(np.full(len(layer), k == 0))
    return np.concatenate(points), np.concatenate(outer)


@pytest.mark.parametrize("dim, radius, tolerance", [(2, 20 * L0, 0.005), (3, 10 * L0, 0.02)])
def test_fitted_curvature_of_a_circle_and_a_sphere(dim, radius, tolerance):
    """A quadric through a circle (sphere) is exact to second order: measured 0.26 % (2D) and 1.5 % (3D)."""
    pos, surface = rings(dim, radius, 4)
    re = 3.1 * L0
    nl = neighbours(pos, re)
    everyone = np.ones(len(pos), bool)
    normals = outward_normals(pos, nl.period, nl.start, nl.index, surface, everyone, re)
    radial = pos[surface] / np.linalg.norm(pos[surface], axis=1)[:, None]
    assert np.einsum("ij,ij->i", normals[surface, :dim], radial).min() > 0.99
    kappa = surface_curvature(pos, nl.period, nl.start, nl.index, surface, normals, re, (dim - 1) / L0)
    exact = (dim - 1) / radius
    assert np.abs(kappa[surface] / exact - 1).max() < tolerance
    # a flat sheet has none
    flat = lattice(dim, 10)
    top = flat[:, -1] == flat[:, -1].max()
    nl = neighbours(flat, re)
    normals = outward_normals(flat, nl.period, nl.start, nl.index, top, np.ones(len(flat), bool), re)
    kappa = surface_curvature(flat, nl.period, nl.start, nl.index, top, normals, re, 1 / L0)
    inner = top & (np.abs(flat[:, :-1] - flat[:, :-1].mean(axis=0)) < 2 * L0).all(axis=1)
    assert np.abs(kappa[inner]).max() < 1e-6 / L0


def test_a_particle_without_a_fit_takes_its_surface_neighbours_curvature():
    pos = np.array([[0.0, 0.0], [L0, 0.0], [2 * L0, 0.0], [10 * L0, 0.0]])
    surface = np.ones(4, bool)
    value = np.array([np.nan, 2.0, 4.0, np.nan])
    nl = neighbours(pos, 3.1 * L0)
    filled = fill_unfitted(pos, nl.period, nl.start, nl.index, surface, value, 3.1 * L0)
    w1, w2 = (1 - 1 / 3.1) ** 2, (1 - 2 / 3.1) ** 2
    assert filled[0] == pytest.approx((2 * w1 + 4 * w2) / (w1 + w2))
    assert filled[1:3].tolist() == [2.0, 4.0] and filled[3] == 0.0      # a lone particle holds no pressure


@pytest.mark.parametrize("dim", [2, 3])
def test_a_surface_particle_is_pushed_by_its_own_pressure(dim):
    """Own reference: a surface particle of higher pressure than its neighbours is pushed into the liquid; with
    the neighbours' minimum (plain MPS) it would feel nothing from its own pressure."""
    pos = lattice(dim, 7)
    top = np.argmin(np.abs(pos - np.r_[3 * L0 * np.ones(dim - 1), 6 * L0]).sum(axis=1))
    pressure = np.full(len(pos), 10.0)
    pressure[top] = 30.0
    nl = neighbours(pos, 2.1 * L0)
    rows = np.zeros(len(pos), bool)
    rows[top] = True
    own = rows.copy()
    args = (pos, nl.period, nl.start, nl.index, pressure, rows, np.ones(len(pos), bool), 2.1 * L0, 1.0, True)
    nowhere = np.zeros(len(pos), bool)
    same = np.ones(len(pos))
    pushed, plain = gradient(*args, own, nowhere, same), gradient(*args, nowhere, nowhere, same)
    assert np.all(plain[top] == 0.0)
    assert pushed[top, -1] > 0.0 and np.abs(pushed[top, :-1]).max() < 1e-9 * abs(pushed[top, -1])   # -grad P: down


@pytest.mark.parametrize("dim", [2, 3])
def test_shifting_leaves_a_lattice_and_undoes_a_displacement(dim):
    re, strength = 3.1 * L0, 0.1
    pos = lattice(dim, 9)
    centre = np.argmin(np.abs(pos - 4 * L0).sum(axis=1))
    nl = neighbours(pos, re)
    inside = np.zeros(len(pos), bool)
    inside[centre] = True
    coefficient = strength * L0 ** 2 / lattice_stiffness(dim, re / L0)
    args = (nl.period, nl.start, nl.index, inside, np.ones(len(pos), bool), np.zeros((len(pos), 3)), re,
            coefficient, 0.5 * L0)
    assert np.abs(shift_displacements(pos, *args)[centre]).max() < 1e-12 * L0
    moved = pos.copy()
    moved[centre, 0] += 0.01 * L0
    nl = neighbours(moved, re)
    shift = shift_displacements(moved, nl.period, nl.start, nl.index, *args[3:])[centre]
    assert shift[0] == pytest.approx(-strength * 0.01 * L0, rel=0.02) and np.abs(shift[1:]).max() < 1e-9 * L0


def test_shifting_keeps_surface_particles_on_their_surface():
    """A surface particle moved along and off its surface is shifted back along it only: the missing neighbours
    above would push it out of the liquid, and that part is removed."""
    re, strength = 3.1 * L0, 0.1
    pos = lattice(2, 9)
    top = pos[:, 1] == pos[:, 1].max()
    nl = neighbours(pos, re)
    near = near_surface(pos, nl.period, nl.start, nl.index, top, re)
    assert near[top].all() and near[pos[:, 1] > pos[:, 1].max() - 3 * L0].all() and not near[pos[:, 1] < 2 * L0].any()
    middle = top & (np.abs(pos[:, 0] - 4 * L0) < 0.5 * L0)
    moved = pos.copy()
    moved[middle] += np.array([0.01, 0.01]) * L0
    nl = neighbours(moved, re)
    args = (nl.period, nl.start, nl.index, middle, np.ones(len(pos), bool))
    coefficient = strength * L0 ** 2 / lattice_stiffness(2, 3.1)
    normals = outward_normals(moved, nl.period, nl.start, nl.index, near, np.ones(len(pos), bool), re)
    free = shift_displacements(moved, *args, np.zeros((len(pos), 3)), re, coefficient, 0.5 * L0)[middle][0]
    kept = shift_displacements(moved, *args, normals, re, coefficient, 0.5 * L0)[middle][0]
    assert free[1] > 0.1 * abs(free[0])                    # unrestricted, it would leave the liquid
    assert abs(kept[1]) < 0.1 * abs(kept[0]) and kept[0] < 0     # along the surface, back towards its site



def test_a_site_whose_own_normal_points_into_the_wall_is_fitted_about_its_normal_among_all_particles():
    """Under an overhang an edge particle's normal (from the particles in the pressure equation) can tilt into the
    wall, where the dummy layers leave a gap; the surface particles above then disagree with it and the fit has
    too few points. Without a fallback there is no site and the contact line stays pinned (a Table 2 drop stopped
    at 40 deg; docs/wettability.md, "Table 2, run to rest"). surface_forces passes the second normals for edge
    particles off the free surface with no site near them only."""
    from engine.terms.contact_line import _site_plane
    pos = np.array([[0.0, 0.3], [-0.22, 1.41], [0.64, 0.84], [-0.6, 2.3]]) * L0      # the site, then its surface
    surface = np.array([False, True, True, True])
    tilted, filled = np.array([0.747, -0.665, 0.0]), np.array([0.937, 0.35, 0.0])
    normals = np.array([tilted, [0.6, 0.8, 0.0], [0.863, 0.506, 0.0], [0.6, 0.8, 0.0]])
    filled_normals = np.zeros_like(normals)
    filled_normals[0] = filled
    nl = neighbours(pos, 3.1 * L0)
    args = (pos, nl.period, nl.start, nl.index, 0, surface)
    *normal, plane = _site_plane(*args, normals, filled_normals, 3.1 * L0, 2, 0.0)
    assert normal == pytest.approx(filled.tolist()) and len(plane) == 2
    # a normal the surface agrees with is kept: the fallback changes nothing where the first fit works
    normals[0] = [0.8, 0.6, 0.0]
    *normal, plane = _site_plane(*args, normals, filled_normals, 3.1 * L0, 2, 0.0)
    assert normal == pytest.approx([0.8, 0.6, 0.0]) and len(plane) == 2
    # with neither normal there is no site
    normals[0] = tilted
    *normal, plane = _site_plane(*args, normals, np.zeros_like(normals), 3.1 * L0, 2, 0.0)
    assert len(plane) == 0


def test_only_edge_particles_with_no_site_near_them_get_the_fallback_fit():
    """The fallback fit is for a contact line that has lost its sites, not a second site beside a working one."""
    from engine.terms.contact_line import without_site_nearby
    pos = np.array([[0.0, 0.0], [L0, 0.0], [4 * L0, 0.0], [6 * L0, 0.0]])
    candidates = np.array([True, True, True, False])
    site = np.array([True, False, False, True])
    nl = neighbours(pos, 3.1 * L0)
    lonely = without_site_nearby(pos, nl.period, nl.start, nl.index, candidates, site, 1.5 * L0)
    # 0 is a site itself, 1 lies 1 l0 from it, 2 lies 2 l0 from the site at 3 (beyond 1.5 l0), 3 is no candidate
    assert lonely.tolist() == [False, False, True, False]

def test_held_pressure_is_what_the_surface_imposes_on_a_still_block():
    """With no source, the PPE interior takes the pressure that the Dirichlet (surface) particles hold."""
    from engine.kernels.sparse import solve_cg
    from engine.kernels.weight import lattice_reference
    from engine.terms.pressure import assemble_pressure_system, number_unknowns, scatter_pressure
    re = 3.1 * L0
    pos = lattice(2, 10)
    edge = (pos == pos.min(axis=0)).any(axis=1) | (pos == pos.max(axis=0)).any(axis=1)
    nl = neighbours(pos, re)
    everyone = np.ones(len(pos), bool)
    unknown, count = number_unknowns(everyone, edge)
    n0, lam = lattice_reference(2, 3.1)[:2]
    held = np.where(edge, 7.5, 0.0)
    rows, indptr, indices, values, diag, rhs = assemble_pressure_system(
        pos, nl.period, nl.start, nl.index, unknown, count, everyone, np.full(len(pos), 1000.0), re,
        4.0 / (lam * L0 ** 2 * n0), 0.0, np.zeros_like(pos), re, 1.0, np.full(len(pos), n0), n0, 0.0, 1e-4, held)
    x = np.zeros(count)
    solve_cg(indptr, indices, values, diag, rhs, x, 1e-12, 1000)
    pressure = np.zeros(len(pos))
    scatter_pressure(rows, x, pressure, False, held)
    assert np.allclose(pressure, 7.5, rtol=1e-8)


def test_surface_pressure_is_the_default_in_vacuum_and_needs_negative_pressures():
    assert load_case(CASES / "droplet_2d.yaml").tension_method() == "surface_pressure"
    assert load_case(CASES / "sessile_drop_2d.yaml").tension_method() == "surface_pressure"
    water = "ambient={name: water, density: 1000.0, viscosity: 1.0e-3, surface_energy: 0.0}"
    assert load_case(CASES / "droplet_2d.yaml", [water]).tension_method() == "potential"
    # the paper's model carries the liquid's own tension: it keeps the potential, and refuses the surface pressure
    assert load_case(CASES / "sessile_drop_2d.yaml", ["wettability.model=paper"]).tension_method() == "potential"
    with pytest.raises(SpecError, match="wettability.model = 'paper'"):
        load_case(CASES / "sessile_drop_2d.yaml", ["wettability.model=paper", "tension_model=surface_pressure"])
    # the catheter takes the surface pressure with the reduced-gravity ambient only (it needs a free surface)
    assert load_case(CASES / "catheter_planar_2d.yaml", ["tension_model=surface_pressure"]).tension_method() == \
        "surface_pressure"
    with pytest.raises(SpecError, match="ambient_model = 'reduced_gravity'"):
        load_case(CASES / "catheter_two_phase_2d.yaml", ["tension_model=surface_pressure"])
    with pytest.raises(SpecError, match="acts on a free surface"):
        load_case(CASES / "droplet_2d.yaml", ["tension_model=surface_pressure", water])
    # a spec that names the clamp (as every spec stored before this model does) keeps the potential
    assert load_case(CASES / "droplet_2d.yaml", ["numerics.pressure.negative=clamp"]).tension_method() == "potential"
    with pytest.raises(SpecError, match="negative = 'clamp'"):
        load_case(CASES / "droplet_2d.yaml", ["tension_model=surface_pressure", "numerics.pressure.negative=clamp"])


def test_a_stored_sessile_spec_runs_with_the_tension_model_it_was_stored_with():
    """A job's spec is stored as JSON and validated again when it runs or resumes: sessile specs stored before the
    kind had tension_model were potential runs and stay so; specs stored now carry the key."""
    stored = json.loads(load_case(CASES / "sessile_drop_2d.yaml").model_dump_json())
    assert stored["tension_model"] is None
    assert validate_stored_case(stored).tension_method() == "surface_pressure"
    del stored["tension_model"]
    assert validate_stored_case(stored).tension_method() == "potential"
    droplet = json.loads(load_case(CASES / "droplet_2d.yaml").model_dump_json())
    assert validate_stored_case(droplet).tension_method() == "surface_pressure"


def test_a_stored_sessile_spec_keeps_the_contact_line_sites_it_ran_with():
    """Sessile specs stored before wettability.contact_line_sites existed ran with the edge particles and stay so;
    specs stored since carry the key, the default auto among them."""
    stored = json.loads(load_case(CASES / "sessile_drop_2d.yaml").model_dump_json())
    assert validate_stored_case(stored).wettability.contact_line_sites == "auto"
    del stored["wettability"]["contact_line_sites"]
    assert validate_stored_case(stored).wettability.contact_line_sites == "edge_particles"

