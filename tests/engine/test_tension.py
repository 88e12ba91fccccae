"""Tension potential, wettability coefficients and drop measurements against analytic values (PHYSICS 3, 4, 6)."""
import math

import numpy as np
import pytest

from engine.kernels.neighbours import NeighbourList
from engine.observe.drops import cap_angle_deg, crossing_period, fit_circle, oscillation_period_analytic
from engine.particles import FLUID
from engine.scene import build_scene
from engine.spec import load_case
from engine.spec.cases import young_angle_deg
from engine.terms.interfacial_tension import coefficient, potential, potential_acceleration, split_sum
from engine.terms.wettability import flat_surface_sums, heaviside, wall_coefficients
from tests.conftest import CASES

L0 = 1.0e-4


def test_split_sums_match_the_lattice_table():
    # PHYSICS 3, table of S (units of l0^3)
    assert split_sum(2, 3.1) == pytest.approx(9.697, abs=1e-3)
    assert split_sum(3, 3.1) == pytest.approx(26.458, abs=1e-3)
    assert split_sum(2, 2.1) == pytest.approx(0.5345, abs=1e-4)
    assert split_sum(3, 2.1) == pytest.approx(1.068, abs=1e-3)
    # a wall of one layer misses the pairs that reach deeper
    assert split_sum(2, 3.1, 1) < split_sum(2, 3.1, 2) < split_sum(2, 3.1, 3) == pytest.approx(split_sum(2, 3.1))


def test_potential_has_its_well_at_l0_and_ends_at_re():
    r = np.linspace(0.5, 3.5, 3001)
    phi = potential(r, 3.1)
    assert r[np.argmax(phi)] == pytest.approx(1.0, abs=1e-3)      # the pair energy -C phi is lowest at l0
    assert potential(3.1, 3.1) == 0.0 and potential(3.2, 3.1) == 0.0


def test_free_surface_coefficient_matches_physics():
    # C = 0.2062 sigma/l0^2 (2D) and 0.07559 sigma/l0 (3D) for a free surface at re = 3.1
    assert coefficient(2 * 0.01, 2, L0, 3.1) == pytest.approx(0.2062 * 0.01 / L0 ** 2, rel=1e-3)
    assert coefficient(2 * 0.01, 3, L0, 3.1) == pytest.approx(0.07559 * 0.01 / L0, rel=1e-3)


def test_flat_surface_sums_match_physics():
    assert flat_surface_sums(2, 3.1) == pytest.approx((-5.855, -3.578), abs=1e-3)
    assert flat_surface_sums(3, 3.1) == pytest.approx((-20.215, -13.035), abs=1e-3)


@pytest.mark.parametrize("dim", [2, 3])
def test_potential_force_on_a_flat_slab(dim):
    """Bulk particles feel no net force; a surface particle is pulled in by C times the basis sum."""
    size = 12 if dim == 2 else 10       # three neighbour cells across the periodic axes
    axis = np.arange(size) * L0
    pos = np.stack(np.meshgrid(*([axis + 0.5 * L0] * dim), indexing="ij"), -1).reshape(-1, dim)
    period = np.array([size * L0] * (dim - 1) + [0.0])     # periodic sideways: a flat slab with a top surface
    re = 3.1 * L0
    nl = NeighbourList(dim, np.array([0.0] * (dim - 1) + [-L0]), np.full(dim, size * L0), period, re, 0.0)
    nl.build(pos)
    c = np.array([[2.0e5]])
    density = np.full(len(pos), 1000.0)
    accel = potential_acceleration(pos, period, nl.start, nl.index, np.zeros(len(pos), np.int8),
                                   np.ones(len(pos), bool), c, density, L0, re, L0 ** dim)
    height = pos[:, -1]
    bulk = (height > 4 * L0) & (height < (size - 4) * L0)   # more than re from both surfaces
    assert np.abs(accel[bulk]).max() < 1e-9 * np.abs(accel).max()
    top = np.isclose(height, (size - 0.5) * L0)
    basis = -flat_surface_sums(dim, 3.1)[0] * L0 ** 2
    expected = c[0, 0] * basis / (1000.0 * L0 ** dim)
    assert accel[top, -1] == pytest.approx(-expected, rel=1e-9)      # pulled down, into the liquid
    assert np.abs(accel[top, :-1]).max() < 1e-9 * expected


def test_wall_coefficients_follow_young_dupre():
    sigma, l0 = 0.01, L0
    cohesion = coefficient(2 * sigma, 2, l0, 3.1)
    neutral, _ = wall_coefficients(0.0, sigma, False, 2, l0, 3.1, 3)
    assert neutral == pytest.approx(0.5 * cohesion, rel=1e-3)        # 90 deg: half the liquid's cohesion
    wetting, _ = wall_coefficients(1.0, sigma, False, 2, l0, 3.1, 3)
    assert wetting == pytest.approx(cohesion, rel=1e-3)
    liquid, ambient = wall_coefficients(0.5, sigma, True, 2, l0, 3.1, 3)
    assert liquid + ambient == pytest.approx(coefficient(sigma, 2, l0, 3.1), rel=1e-3)
    assert liquid - ambient == pytest.approx(0.5 * coefficient(sigma, 2, l0, 3.1), rel=1e-3)


def test_heaviside_of_eq_20():
    assert heaviside(-0.375, 0.75) == pytest.approx(1.0)
    assert heaviside(0.0, 0.75) == pytest.approx(0.5)
    assert heaviside(0.375, 0.75) == pytest.approx(0.0)
    x = np.linspace(-0.5, 0.5, 101)
    assert np.all(np.diff([heaviside(v, 0.75) for v in x]) <= 1e-15)


def test_young_angle_of_table_2():
    assert young_angle_deg(10.5e-3, 10.8e-3, 0.8e-3) == pytest.approx(26.08, abs=0.01)
    assert young_angle_deg(2e-3, 10.8e-3, 2e-3) == pytest.approx(90.0)
    assert young_angle_deg(30e-3, 10.8e-3, 1e-3) == 0.0        # complete wetting


@pytest.mark.parametrize("angle", [30.0, 90.0, 150.0])
def test_cap_fit_recovers_the_angle(angle):
    """Surface particles half a spacing inside a circular cap on z = 0 give back its angle."""
    theta = math.radians(angle)
    radius = 40 * L0
    centre_height = -radius * math.cos(theta)
    phi = np.linspace(-math.pi, math.pi, 2000)
    inner = radius - 0.5 * L0
    points = np.column_stack([inner * np.sin(phi), centre_height + inner * np.cos(phi)])
    points = points[points[:, 1] > 0.5 * L0]
    assert cap_angle_deg(points, L0) == pytest.approx(angle, abs=0.2)
    centre, r = fit_circle(points)
    assert r == pytest.approx(inner, rel=1e-6)


def test_crossing_period_of_a_damped_cosine():
    t = np.linspace(0.0, 0.05, 2000)
    signal = 3.0 + np.exp(-t / 0.03) * np.cos(2 * math.pi * t / 0.0079)
    assert crossing_period(t, signal) == pytest.approx(0.0079, rel=0.02)
    assert math.isnan(crossing_period(t[:100], signal[:100]))


def test_rayleigh_and_lamb_periods_of_physics_6():
    # nu = 1e-6, R = 1 mm, rho = 1000, sigma = 0.0108: T = 24.7 ms (2D) and 21.4 ms (3D), mode 2
    assert oscillation_period_analytic(2, 2, 0.0108, 1e-3, 1000.0) == pytest.approx(24.7e-3, rel=2e-3)
    assert oscillation_period_analytic(2, 3, 0.0108, 1e-3, 1000.0) == pytest.approx(21.4e-3, rel=2e-3)


@pytest.mark.parametrize("dim, angle", [(2, 40.0), (2, 90.0), (2, 130.0), (3, 130.0)])
def test_sessile_drop_starts_as_a_cap_of_the_initial_angle_and_the_half_discs_area(dim, angle):
    case = load_case(CASES / f"sessile_drop_{dim}d.yaml", [f"initial_angle={angle}", "drop_radius=2e-3",
                                                           "plate_width=1.2e-2", "numerics.l0=1e-4"])
    scene = build_scene(case)
    l0 = case.numerics.l0
    drop = scene.particles.position[scene.particles.kind == FLUID]
    half_disc = (math.pi / 2 if dim == 2 else 2 * math.pi / 3) * (case.drop_radius / l0) ** dim
    assert len(drop) == pytest.approx(half_disc, rel=0.03)
    radius = case.cap_radius(angle)
    centre = np.zeros(dim)
    centre[-1] = -radius * math.cos(math.radians(angle))
    if dim == 3:
        drop = drop[np.abs(drop[:, 1]) < 0.5 * l0 + 1e-12][:, [0, 2]]      # the section through the axis
        centre = centre[[0, 2]]
    rim = drop[np.sqrt(((drop - centre) ** 2).sum(axis=1)) > radius - l0]      # the outer layer of the cap
    assert cap_angle_deg(rim, l0) == pytest.approx(angle, abs=3.0)
