"""One site per contact line on a 2D plate, the default there (``wettability.contact_line_sites: auto``; issue 3;
engine/terms/contact_line.py; docs/wettability.md, "One site per contact line is the default on 2D plates"), and
the shipped Table 2 drop it settles (in this file so that its long run goes to another test process than
test_drops.py's five Young angles).
"""
import numpy as np
import pytest

from engine.particles import WALL
from engine.scene import build_scene
from engine.simulate import Simulation
from engine.spec import load_case
from engine.spec.loading import SpecError
from tests.cases.test_drops import energies_for
from tests.conftest import CASES, droplab, summary_of


@pytest.mark.parametrize("start", [60.0, 120.0, 150.0])
def test_each_contact_line_has_one_site(start):
    """With one site per contact line, a cap started at 60, 120 or 150 deg has one site at each edge, the liquid
    particle nearest to the edge of the wetted plate (engine/terms/contact_line.py, contact_line_claims), also
    under the overhang; the edge particles (contact_line_sites = edge_particles) give two to a line here
    (docs/wettability.md, "One site per contact line")."""
    drop = load_case(CASES / "sessile_drop_2d.yaml", ["liquid.viscosity=0.05", "drop_radius=1e-3", "numerics.l0=1e-4",
                                                      "plate_width=1e-2", f"initial_angle={start}",
                                                      "wettability.contact_line_sites=one_per_line",
                                                      *energies_for(90.0)])
    sim = Simulation(drop, build_scene(drop))
    for _ in range(2):      # the first step finds the dry wall, the second measures the contact line
        sim.begin_step()
        sim.step(1e-6)
    sites = np.flatnonzero(~np.isnan(sim.surface_forces.contact_cosine))
    x = sim.particles.position[sites, 0]
    assert (x > 0).sum() == 1 and (x < 0).sum() == 1
    dry = sim.surface & (sim.particles.kind == WALL)
    for i in sites:     # the site is the liquid nearest to the first dry wall particle beyond it
        wall = np.flatnonzero(dry & (np.sign(sim.particles.position[:, 0]) == np.sign(sim.particles.position[i, 0])))
        first = wall[np.argmin(np.abs(sim.particles.position[wall, 0]))]
        liquid = np.flatnonzero(sim.is_fluid)
        distance = np.linalg.norm(sim.particles.position[liquid] - sim.particles.position[first], axis=1)
        assert liquid[np.argmin(distance)] == i


@pytest.mark.parametrize("start", [20.0, 26.0])
def test_a_flat_cap_keeps_its_sites(start):
    """A cap started at 20 or 26 deg rises 1.5 l0 above the plate only beyond 6 l0 of its line; its circle reaches
    further, so both sites have an angle and a force (without the further reach neither had one)."""
    drop = load_case(CASES / "sessile_drop_2d.yaml", ["liquid.viscosity=0.05", "drop_radius=1e-3", "numerics.l0=1e-4",
                                                      "plate_width=1.2e-2", f"initial_angle={start}",
                                                      "wettability.contact_line_sites=one_per_line",
                                                      *energies_for(start)])
    sim = Simulation(drop, build_scene(drop))
    for _ in range(2):
        sim.begin_step()
        sim.step(1e-6)
    sites = np.flatnonzero(~np.isnan(sim.surface_forces.contact_cosine))
    x = sim.particles.position[sites, 0]
    assert (x > 0).sum() == 1 and (x < 0).sum() == 1


@pytest.mark.parametrize("case, overrides", [("sessile_drop_3d.yaml", []),
                                             ("sessile_drop_2d.yaml", ["tension_model=potential"]),
                                             ("catheter_preview_3d.yaml", [])])
def test_one_site_per_line_is_refused_where_it_does_not_act(case, overrides):
    """The option acts on 2D plates with the surface pressure only; elsewhere the case is refused, naming it."""
    with pytest.raises(SpecError, match="contact_line_sites"):
        load_case(CASES / case, [*overrides, "wettability.contact_line_sites=one_per_line"])


@pytest.mark.parametrize("case, overrides, sites, one_per_line", [
    ("sessile_drop_2d.yaml", [], "auto", True),
    ("sessile_drop_2d.yaml", ["wettability.contact_line_sites=edge_particles"], "edge_particles", False),
    ("sessile_drop_3d.yaml", [], "auto", False),
    ("sessile_drop_2d.yaml", ["tension_model=potential"], "auto", False),
    ("catheter_planar_2d.yaml", ["tension_model=surface_pressure"], "auto", False)])
def test_auto_sites_are_one_per_line_on_a_2d_plate_only(case, overrides, sites, one_per_line):
    """The default, auto, takes one site per line where that acts (a 2D plate with the surface pressure), with the
    dry walls out of the pressure equation, and the edge particles elsewhere (a 3D plate, the pair potential, a
    tube); edge_particles asks for them on a 2D plate too."""
    drop = load_case(CASES / case, overrides)
    sim = Simulation(drop, build_scene(drop))
    assert drop.wettability.contact_line_sites == sites
    assert sim.surface_forces.one_site_per_line is one_per_line
    assert sim.dry_walls_outside is one_per_line


@pytest.fixture(scope="module")
def table_2_drop(tmp_path_factory):
    """The shipped Table 2 case (SCR780 on PTFE, R = 10 l0, 16 s from the half disc), run once for the tests that
    read it."""
    out = tmp_path_factory.mktemp("table_2") / "sessile_drop_2d.h5"
    process = droplab("run", CASES / "sessile_drop_2d.yaml", "-o", out, "--json")
    assert process.returncode == 0, process.stderr
    return summary_of(process)["metrics"]


def test_table_2_materials_give_26_degrees(table_2_drop):
    """Young's 26.1 deg within 3 deg by the cap fit and by 2 atan(h/b), from the energies alone (measured 26.17 and
    26.63 deg with one thread; the edge particles give 28.03 and 29.19). The drop is also checked for bursts: over
    the last quarter its fastest particle stays below 1e-4 m/s (measured 3.5e-6; a 12 s run read a late
    rearrangement at 9.6 s, 6.4e-3 m/s). That guard is not the bar of a drop at rest, the next test's."""
    assert table_2_drop["young_angle_deg"] == pytest.approx(26.08, abs=0.01)
    assert abs(table_2_drop["contact_angle_deg"] - 26.1) <= 3.0
    assert abs(table_2_drop["contact_angle_height_deg"] - 26.1) <= 3.0
    assert table_2_drop["spurious_speed_m_s"] <= 1e-4


def test_the_settled_table_2_drop_meets_the_free_drops_bar_at_rest(table_2_drop):
    """The bar of a drop at rest that the free drop meets (test_drops.py): a spurious capillary number of 1e-3
    (measured 2.4e-4, 3.5e-6 m/s). Before a fragment rejoined a body only within REJOIN l0, 2.8e-3: the outermost particle,
    at the link distance from the drop, flickered in and out of it and took the line's site for one step each time."""
    assert table_2_drop["spurious_capillary_number"] <= 1e-3


def test_a_fragment_on_the_plate_does_not_take_the_drops_site():
    """A liquid particle lying alone on the plate 1.8 l0 beyond the drop's edge (as one flung off the line does) is
    no body with a cap: it neither wets the plate nor holds a site, and the drop's own edge keeps its site. Before,
    the lone particle took the line's site and its force from a circle through the drop's surface, which flung it
    along the plate, and the Table 2 drop's 2 atan(h/b) read 20.5 deg against its cap's 26.55."""
    drop = load_case(CASES / "sessile_drop_2d.yaml", ["liquid.viscosity=0.05", "drop_radius=1e-3", "numerics.l0=1e-4",
                                                      "plate_width=1e-2", "initial_angle=60",
                                                      "wettability.contact_line_sites=one_per_line",
                                                      *energies_for(60.0)])
    sim = Simulation(drop, build_scene(drop))
    p, l0 = sim.particles, drop.numerics.l0
    for _ in range(2):
        sim.begin_step()
        sim.step(1e-6)
    sites = np.flatnonzero(~np.isnan(sim.surface_forces.contact_cosine))
    edge = sites[np.argmax(p.position[sites, 0])]
    liquid = np.flatnonzero(sim.is_fluid)
    lone = liquid[np.argmax(p.position[liquid, 1])]         # the top of the cap, moved onto the plate
    p.position[lone] = [p.position[edge, 0] + 1.8 * l0, p.position[liquid, 1].min()]
    p.velocity[lone] = 0.0
    lone_id, edge_id = p.ids[lone], p.ids[edge]
    for _ in range(2):
        sim.begin_step()
        sim.step(1e-6)
    sites = np.flatnonzero(~np.isnan(sim.surface_forces.contact_cosine))
    right = sites[p.position[sites, 0] > 0]
    assert lone_id not in p.ids[sites] and list(p.ids[right]) == [edge_id]
