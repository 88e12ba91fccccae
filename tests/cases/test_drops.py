"""Drops with interfacial tension and wettability (issue 3; PHYSICS 3, 4 and 6).

The "must show" bars are tests here (the 3D drops in test_drops_3d.py), each with its measured figure in a
comment or docstring (docs/wettability.md).
"""
import math

import numpy as np
import pytest

from engine.scene import build_scene
from engine.simulate import Simulation
from engine.spec import load_case
from tests.conftest import CASES

ANGLES_GAMMA_L, ANGLES_GAMMA_SL = 10.8e-3, 10.0e-3


def energies_for(angle):
    """--set overrides that give a Young angle through the energies only (gamma^s from cos theta)."""
    solid = ANGLES_GAMMA_SL + ANGLES_GAMMA_L * math.cos(math.radians(angle))
    return [f"liquid.surface_energy={ANGLES_GAMMA_L}", f"solid.surface_energy={solid}",
            f"solid_liquid_energy={ANGLES_GAMMA_SL}"]


def test_table_2_case_derives_young_from_the_library(run_case):
    process, summary, _ = run_case(CASES / "sessile_drop_2d.yaml", "numerics.end_time=3e-4",
                                   "numerics.output_interval=3e-4")
    assert process.returncode == 0, process.stderr
    assert summary["metrics"]["young_angle_deg"] == pytest.approx(26.08, abs=0.01)
    process, summary, _ = run_case(CASES / "sessile_drop_2d.yaml", "numerics.end_time=3e-4",
                                   "numerics.output_interval=3e-4", *energies_for(120.0))
    assert summary["metrics"]["young_angle_deg"] == pytest.approx(120.0, abs=1e-6)


def test_scenes_without_tension_have_no_surface_forces():
    sim = Simulation(case := load_case(CASES / "hydrostatic_2d.yaml"), build_scene(case))
    assert sim.surface_forces is None
    drop = load_case(CASES / "sessile_drop_2d.yaml", ["tension_model=potential"])
    sim = Simulation(drop, build_scene(drop))
    c = sim.surface_forces.coefficients
    assert c[0, 0] > 0 and c[0, 1] > 0 and sim.surface_forces.paper is None
    assert sim.surface_forces.adhesion_tension is None
    # Tier 1: the wall coefficient is the liquid's times W^a / (2 gamma^l) = 0.949 (PHYSICS 3)
    assert c[0, 1] / c[0, 0] == pytest.approx(20.5 / 21.6, rel=2e-3)


def test_with_a_surface_pressure_the_wall_acts_through_the_contact_line_only():
    drop = load_case(CASES / "sessile_drop_2d.yaml")
    forces = Simulation(drop, build_scene(drop)).surface_forces
    assert forces.surface_pressure and not forces.uses_potential and forces.has_forces
    # the adhesion tension gamma^s - gamma^sl of Table 2 (19.5 - 9.8 mN/m), never an angle
    assert forces.adhesion_tension == pytest.approx(drop.solid.surface_energy - drop.solid_liquid_energy)
    angle = load_case(CASES / "sessile_drop_2d.yaml", ["wettability.model=contact_angle",
                                                        "wettability.contact_angle=60"])
    forces = Simulation(angle, build_scene(angle)).surface_forces
    assert forces.adhesion_tension == pytest.approx(0.5 * angle.tension())


@pytest.mark.parametrize("start", [60.0, 120.0])
def test_contact_line_force_pushes_towards_young_from_either_side(start):
    """On a cap started at 60 or 120 deg, the contact-line force of a Young 30 deg plate pulls the liquid at each
    edge outwards and that of a 150 deg plate inwards (engine/terms/contact_line.py)."""
    outward = {}
    for young in (30.0, 150.0):
        drop = load_case(CASES / "sessile_drop_2d.yaml", ["liquid.viscosity=0.05", "drop_radius=1e-3",
                                                          "numerics.l0=1e-4",
                                                          "plate_width=1e-2", f"initial_angle={start}",
                                                          *energies_for(young)])
        sim = Simulation(drop, build_scene(drop))
        for _ in range(2):      # the first step finds the dry wall, the second measures the contact line
            sim.begin_step()
            sim.step(1e-6)
        sites = ~np.isnan(sim.surface_forces.contact_cosine)
        x = sim.particles.position[:, 0]
        assert sites.sum() >= 2 and (x[sites] > 0).any() and (x[sites] < 0).any()
        acceleration = sim.surface_forces.contact_line_acceleration(sim, sim.neighbours)[:, 0]
        outward[young] = (acceleration * np.sign(x))[sim.is_fluid].sum()
        assert np.abs(acceleration[~sim.is_fluid]).max() == 0.0
    assert outward[30.0] > 0.0 > outward[150.0]


@pytest.mark.parametrize("sites", ["auto", "edge_particles"])
def test_the_contact_line_holds_the_pressure_of_the_surface_beside_it(sites):
    """The surface pressure at a contact-line particle is sigma kappa with the curvature of the surface beside it:
    its own fit is one-sided and turns with the wall (engine/terms/surface_forces.py, held_pressure). The half
    disc's corner particles would otherwise hold several times the drop's pressure. With either kind of site (the
    edge particles are the sites of tubes and 3D plates)."""
    drop = load_case(CASES / "sessile_drop_2d.yaml", ["liquid.viscosity=0.05", "drop_radius=1e-3", "numerics.l0=1e-4",
                                                      "plate_width=1e-2", f"wettability.contact_line_sites={sites}",
                                                      *energies_for(30.0)])
    sim = Simulation(drop, build_scene(drop))
    for _ in range(3):
        sim.begin_step()
        sim.step(1e-6)
    forces, nl, p = sim.surface_forces, sim.neighbours, sim.particles
    edge = forces.contact_line_particles(sim, nl) & sim.surface
    assert edge.sum() >= 2
    beside = sim.surface & sim.is_fluid & ~edge
    for i in np.where(edge)[0]:
        near = beside & (np.linalg.norm(p.position - p.position[i], axis=1) < forces.curvature_radius)
        assert near.any()
        assert sim.held[near].min() - 1e-9 <= sim.held[i] <= sim.held[near].max() + 1e-9


@pytest.mark.parametrize("sites", ["auto", "edge_particles"])
def test_a_spreading_drop_keeps_its_contact_line_particles(sites, run_case):
    """A Young 30 deg drop spreading from the half disc, at an output interval that shifts its steps: before the
    contact line held the surface's pressure, the corner particles' own curvature flung liquid off the contact
    line and the run stopped at 0.113 s with particles leaving the domain (edge particles, the only sites then)."""
    process, summary, _ = run_case(CASES / "sessile_drop_2d.yaml", "liquid.viscosity=0.05", "liquid.density=1000",
                                   "drop_radius=1e-3", "numerics.l0=1e-4", "plate_width=1e-2",
                                   "numerics.end_time=0.15", "numerics.output_interval=0.025",
                                   f"wettability.contact_line_sites={sites}", *energies_for(30.0))
    assert process.returncode == 0, process.stderr
    assert summary["metrics"]["spurious_speed_m_s"] < 0.01


def test_paper_model_replaces_the_liquid_potential():
    drop = load_case(CASES / "sessile_drop_2d.yaml", ["wettability.model=paper"])
    sim = Simulation(drop, build_scene(drop))
    assert not sim.surface_forces.uses_potential and sim.surface_forces.paper is not None
    sim.begin_step()
    health = sim.step(sim.dt_towards(1e-4))
    assert math.isfinite(health.max_speed) and sim.timers.total["tension"] > 0
    assert sim.timers.total["wettability"] == 0.0          # no contact-line force: the wall acts in the pair loop


def test_the_contact_line_force_is_timed_as_wettability():
    drop = load_case(CASES / "sessile_drop_2d.yaml", ["tension_model=surface_pressure"])
    sim = Simulation(drop, build_scene(drop))
    assert sim.surface_forces.adhesion_tension is not None
    sim.begin_step()
    sim.step(sim.dt_towards(1e-4))
    assert sim.timers.total["wettability"] > 0.0


@pytest.fixture(scope="module")
def droplet_2d(tmp_path_factory):
    from tests.conftest import droplab, summary_of
    out = tmp_path_factory.mktemp("droplet") / "droplet_2d.h5"
    process = droplab("run", CASES / "droplet_2d.yaml", "-o", out, "--json")
    assert process.returncode == 0, process.stderr
    return summary_of(process)["metrics"]


def test_laplace_pressure_2d_within_10_percent(droplet_2d):
    m = droplet_2d
    assert abs(m["laplace_pressure_pa"] - m["laplace_pressure_analytic_pa"]) <= 0.10 * m["laplace_pressure_analytic_pa"]


def test_oscillation_period_2d_within_10_percent(droplet_2d):
    m = droplet_2d
    assert abs(m["oscillation_period_s"] - m["oscillation_period_analytic_s"]) <= 0.10 * m["oscillation_period_analytic_s"]


# measured 30.4 / 59.9 / 89.75 / 119.2 / 148.65 deg at output intervals 0.02 (these tests), 0.025 and 0.04 s, with
# one thread and with two: the default's one site per contact line. The edge particles (contact_line_sites =
# edge_particles) give 32.1 / 62.6 / 90.5 / 124.0 / 153.1 deg, outside the bar at 120 and 150 deg; the pair
# potential gave 40.5, 76.6, 97.0, 121.8 deg and a failed run at 150 deg (docs/wettability.md)
@pytest.mark.parametrize("angle", [30.0, 60.0, 90.0, 120.0, 150.0], ids=lambda a: f"young{a:g}")
def test_sessile_drop_2d_angle_within_3_degrees_of_young(angle, run_case):
    process, summary, _ = run_case(CASES / "sessile_drop_2d.yaml", "liquid.viscosity=0.05", "liquid.density=1000",
                                   "drop_radius=1e-3", "numerics.l0=1e-4", "plate_width=1e-2",
                                   "numerics.end_time=0.4",
                                   "numerics.output_interval=0.02", *energies_for(angle))
    assert process.returncode == 0, process.stderr
    assert abs(summary["metrics"]["contact_angle_deg"] - angle) <= 3.0


def _right_angle_drop(run_case, placement):
    """The Young 90 deg drop of docs/wettability.md at a long step (c1 = 0.5), 0.1 s from a half disc."""
    process, summary, _ = run_case(CASES / "sessile_drop_2d.yaml", "tension_model=potential", "liquid.viscosity=0.05",
                                   "liquid.density=1000", "drop_radius=1e-3", "numerics.l0=1e-4", "plate_width=8e-3",
                                   "numerics.end_time=0.1", "numerics.output_interval=0.05",
                                   "numerics.time_step.capillary=0.5",
                                   f"numerics.surface_forces={placement}", *energies_for(90.0))
    assert process.returncode == 0, process.stderr
    return summary["metrics"]["contact_angle_deg"]


def test_surface_forces_after_the_viscous_solve_do_not_spread_a_drop(run_case):
    """Put into the implicit viscous solve, the surface forces spread a 90 deg drop to about 55 deg within
    0.1 s at this step; added after it (the default) the drop keeps about 99 deg (102 deg at a tenth of the
    step)."""
    projection, predictor = _right_angle_drop(run_case, "projection"), _right_angle_drop(run_case, "predictor")
    assert projection > 80.0 and projection - predictor > 25.0


def test_a_drop_at_rest_stays_at_rest(run_case):
    """A circular 2D drop with Oh = mu / sqrt(rho sigma R) = 0.48 settles within a few ms (the decay time of its
    mode 2 is R^2 / (4 nu) = 5 ms); over the last quarter of 30 ms its fastest particle must stay below the
    stated bound, a capillary number mu u / sigma of 1e-3 (measured 1.7e-4; the potential model: 0.28)."""
    process, summary, _ = run_case(CASES / "droplet_2d.yaml", "initial_shape=ellipse", "aspect_ratio=1.0",
                                   "liquid.viscosity=0.05")
    assert process.returncode == 0, process.stderr
    assert summary["metrics"]["spurious_capillary_number"] <= 1e-3


def _droplet(*overrides):
    case = load_case(CASES / "droplet_2d.yaml", ["numerics.l0=1e-4", *overrides])
    return Simulation(case, build_scene(case))


def _running_dt(*overrides):
    """The stable step of a droplet after its first step (the growth limit out of the way)."""
    sim = _droplet(*overrides)
    sim.dt_previous = 1.0
    return sim.stable_dt()


def test_capillary_factors_set_the_time_step():
    assert _running_dt("numerics.time_step.capillary=0.125") == \
        pytest.approx(0.5 * _running_dt("numerics.time_step.capillary=0.25"))
    assert _running_dt("numerics.time_step.viscous_capillary=10") > _running_dt()
    # before the flow has started there is no viscous relief: the first step is the inertial limit
    assert _droplet("numerics.time_step.viscous_capillary=10").stable_dt() == pytest.approx(_droplet().stable_dt())


def test_a_drop_in_an_ambient_liquid_takes_half_the_capillary_factor():
    """In benchmarks/stability.py a drop in an ambient liquid of particles kept its volume within 1 % at viscosity
    ratios 1-1000 only at c1 = 0.125 (docs/wettability.md, "Stability"): that is the default there, 0.25 elsewhere,
    and a factor given in the case wins."""
    two_liquids = ("ambient={name: ambient, density: 1000.0, viscosity: 1.0e-3, surface_energy: 0.0}",
                   "interfacial_tension=0.0108", "box_size=3e-3", "numerics.pressure.negative=keep")
    assert _running_dt() == pytest.approx(_running_dt("numerics.time_step.capillary=0.25"))
    assert _running_dt(*two_liquids) == pytest.approx(_running_dt(*two_liquids, "numerics.time_step.capillary=0.125"))
    assert _running_dt(*two_liquids, "numerics.time_step.capillary=0.25") == \
        pytest.approx(2.0 * _running_dt(*two_liquids))


def test_the_step_is_the_smallest_named_limit():
    sim = _droplet()
    sim.dt_previous = 1.0
    limits = sim.step_limits()
    assert set(limits) == {"max", "capillary"}       # at rest, zero gravity: no Courant or acceleration limit
    assert sim.stable_dt() == min(limits.values()) == limits["capillary"]
    sim.max_speed = 1e3                              # a fast particle: the Courant limit takes over
    assert sim.stable_dt() == sim.step_limits()["courant"] < limits["capillary"]


def test_tension_radius_and_disorder_change_the_scene():
    wide, paper = _droplet("tension_model=potential"), _droplet("tension_model=potential", "numerics.radii.tension=3.1")
    assert wide.surface_forces.re == pytest.approx(4.0e-4) and paper.surface_forces.re == pytest.approx(3.1e-4)
    assert wide.surface_forces.coefficients[0, 0] != paper.surface_forces.coefficients[0, 0]
    moved = _droplet("initial_disorder=0.2").particles.position - wide.particles.position
    assert 0 < abs(moved).max() <= 0.2e-4 + 1e-12


def test_droplet_in_an_ambient_runs_with_two_materials():
    sim = _droplet("ambient={name: water, density: 100.0, viscosity: 1.0, surface_energy: 0.0}",
                   "interfacial_tension=0.0108", "box_size=3e-3", "numerics.pressure.negative=keep")
    assert set(np.unique(sim.density)) == {1000.0, 100.0} and set(np.unique(sim.viscosity)) == {1.0e-3, 1.0}
    for _ in range(3):
        sim.begin_step()
        assert math.isfinite(sim.step(sim.dt_towards(1.0)).max_speed)


def test_a_drop_ten_times_denser_than_its_ambient_stays_calm():
    """Density ratio 10 (issue 3): a square drop relaxing in a light ambient moves at the capillary speed,
    about 0.1 m/s. With the plain -grad P/rho_i, which does not weigh pairs by density as the PPE does, it
    reached 23 m/s within these 400 steps (docs/wettability.md, "Stability")."""
    sim = _droplet("ambient={name: light, density: 100.0, viscosity: 1.0e-3, surface_energy: 0.0}",
                   "interfacial_tension=0.0108", "box_size=3e-3", "numerics.pressure.negative=keep",
                   "numerics.time_step.capillary=0.125")
    fastest = 0.0
    for _ in range(400):
        sim.begin_step()
        fastest = max(fastest, sim.step(sim.dt_towards(1.0)).max_speed)
    assert fastest < 1.0


def test_box_size_needs_an_ambient():
    from engine.spec import SpecError
    with pytest.raises(SpecError, match="box_size is the box of the ambient"):
        load_case(CASES / "droplet_2d.yaml", ["box_size=3e-3"])


PAPER_OPTIONS = ["pair_sums=all_neighbours", "tension_reference=per_particle", "surface_normal=liquid",
                 "heaviside_input=signed", "curvature_factor=sin", "curvature_factor=none", "curvature_sign=none",
                 "dimension_factor=one", "heaviside_width=0.5"]


@pytest.mark.parametrize("option", PAPER_OPTIONS)
def test_each_paper_option_changes_the_force(option):
    """The same state, one option changed: the paper model's surface force differs."""
    def force(*overrides):
        case = load_case(CASES / "sessile_drop_2d.yaml", ["wettability.model=paper", "numerics.l0=1e-4", *overrides])
        sim = Simulation(case, build_scene(case))
        sim.begin_step()
        sim.step(1e-6)            # free-surface flags for the state
        return sim.surface_forces.pair_acceleration(sim, sim.neighbours)
    assert np.abs(force(f"wettability.paper.{option}") - force()).max() > 0.0


def test_shifting_moves_particles_only_when_switched_on():
    plain = _droplet("initial_disorder=0.2")
    shifted = _droplet("initial_disorder=0.2", "numerics.shifting.method=fickian", "numerics.shifting.largest=0.02")
    assert plain.shifting is None and shifted.shifting is not None
    for sim in (plain, shifted):
        sim.begin_step()
        sim.step(sim.dt_towards(1.0))
    moved = np.linalg.norm(shifted.particles.position - plain.particles.position, axis=1)
    assert 0 < moved.max() <= 0.02e-4 * (1 + 1e-9)      # a shift, never past numerics.shifting.largest
    from engine.spec import SpecError
    with pytest.raises(SpecError, match="numerics.shifting.strength"):
        load_case(CASES / "droplet_2d.yaml", ["numerics.shifting.strength=0"])
