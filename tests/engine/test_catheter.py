"""The catheter's parts (issue 4): the thin-wall pair filter, the inflow's flow rate, cluster labelling, the tube
contact angle, the spec."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from engine.kernels.neighbours import NeighbourList
from engine.kernels.clusters import label_clusters
from engine.observe.detachment import equivalent_diameter, tube_contact_angle_deg
from engine.particles import FLUID, INFLOW, WALL
from engine.scene import build_scene
from engine.scene.catheter import tube_radii
from engine.simulate import Simulation
from engine.spec import SpecError, load_case
from engine.terms.walls import crosses_tube, pairs_clear_of_tube, push_out_of_tube
from tests.conftest import CASES

L0 = 1e-4
INNER, OUTER, TOP = 2 * L0, 5 * L0, 20 * L0


def _crosses(a, b):
    return crosses_tube(np.array([a, b], dtype=float), 0, 1, INNER, OUTER, 0.0, TOP)


@pytest.mark.parametrize("dimension", [2, 3])
def test_a_segment_through_the_wall_is_blocked_and_others_are_not(dimension):
    def point(x, z):
        return [x, z] if dimension == 2 else [x, 0.0, z]
    # bore to the outside, through the wall: blocked
    assert _crosses(point(1.5 * L0, 5 * L0), point(5.5 * L0, 5 * L0))
    assert _crosses(point(-1.5 * L0, 5 * L0), point(-5.5 * L0, 6 * L0))
    # within the bore, within the outside, and around the tip below it: free
    assert not _crosses(point(-1.5 * L0, 5 * L0), point(1.5 * L0, 6 * L0))
    assert not _crosses(point(5.5 * L0, 5 * L0), point(6.5 * L0, 8 * L0))
    assert not _crosses(point(1.5 * L0, -0.5 * L0), point(5.5 * L0, -0.5 * L0))
    # from the bore down past the tip to the outside: the segment crosses r = 5 l0 below the tip, but r = 2 l0
    # above it, so it passes through the solid and is blocked
    assert _crosses(point(1.5 * L0, 2 * L0), point(5.5 * L0, -1.5 * L0))


def test_a_chord_around_the_outer_wall_is_free_in_3d_with_the_margin():
    """Two particles of a film 0.2 l0 outside the tube (staircase sites stray that close), 3 l0 apart: their
    chord dips inside the outer surface, but not into the solid shrunk by the filter's margin."""
    radius = OUTER + 0.2 * L0
    half_angle = math.asin(1.5 * L0 / radius)
    a = [radius * math.cos(half_angle), radius * math.sin(half_angle), 5 * L0]
    b = [radius * math.cos(half_angle), -radius * math.sin(half_angle), 5 * L0]
    pos = np.array([a, b])
    assert crosses_tube(pos, 0, 1, INNER, OUTER, 0.0, TOP)
    assert not crosses_tube(pos, 0, 1, INNER + 0.5 * L0, OUTER - 0.5 * L0, 0.5 * L0, TOP)


def test_the_filter_keeps_pairs_with_walls_and_drops_pairs_through_them():
    pos = np.array([[1.5 * L0, 5 * L0], [5.5 * L0, 5 * L0], [3.5 * L0, 5 * L0], [0.5 * L0, 5 * L0]])
    kind = np.array([FLUID, FLUID, WALL, INFLOW], dtype=np.int8)
    nl = NeighbourList(2, [-1e-3, -1e-3], [1e-3, 2e-3], [0.0, 0.0], 4.2 * L0, 0.1 * L0)
    nl.build(pos)
    keep = pairs_clear_of_tube(pos, nl.start, nl.index, kind, WALL, 2, INNER, OUTER, 0.0, TOP)
    neighbours = {i: {int(nl.index[m]) for m in range(nl.start[i], nl.start[i + 1]) if keep[m]} for i in range(4)}
    assert neighbours[0] == {2, 3} and neighbours[1] == {2} and neighbours[2] == {0, 1, 3}


def test_the_filtered_list_keeps_each_short_list_in_the_full_list_s_order():
    """A list built with the tube's filter: the short lists hold exactly the kept pairs within their radius plus
    the skin, in the order of the full list."""
    pos = np.array([[x * L0, z * L0] for x in np.arange(-1.0, 8.0) for z in np.arange(0.0, 9.0)])
    pos = pos + np.random.default_rng(3).uniform(-0.2, 0.2, pos.shape) * L0
    kind = np.full(len(pos), FLUID, dtype=np.int8)
    kind[np.abs(pos[:, 0] - 3.5 * L0) < 0.6 * L0] = WALL
    skin = 0.1 * L0
    nl = NeighbourList(2, [-2e-3, -1e-3], [9e-3, 9e-3], [0.0, 0.0], 4.2 * L0, skin,
                       pair_filter=lambda p, start, index: pairs_clear_of_tube(p, start, index, kind, WALL, 2, INNER,
                                                                               OUTER, 0.0, TOP),
                       radii=(0.5 * L0, 2.1 * L0))
    nl.build(pos)
    keep = pairs_clear_of_tube(pos, nl.start, nl.index, kind, WALL, 2, INNER, OUTER, 0.0, TOP)
    assert keep.all()                               # the built list is the filtered one
    for radius in (0.5 * L0, 2.1 * L0):
        start, index = nl.within(radius)
        for i in range(len(pos)):
            full = nl.index[nl.start[i]:nl.start[i + 1]]
            expected = [j for j in full if np.linalg.norm(pos[j] - pos[i]) < radius + skin]
            assert index[start[i]:start[i + 1]].tolist() == [int(j) for j in expected]


@pytest.mark.parametrize("dimension", [2, 3])
def test_liquid_in_the_tube_s_solid_goes_back_to_the_nearest_face(dimension):
    """A liquid centre inside the wall is put on the nearest face (bore, outer wall, tip face) and loses its
    velocity into that face, keeping the part along it; liquid outside the solid, and wall particles, stay."""
    def point(x, z, across=0.0):      # x along the radial direction (0.6, 0.8) in 3D, ``across`` at right angles
        return [x, z] if dimension == 2 else [x * 0.6 - across * 0.8, x * 0.8 + across * 0.6, z]
    pos = np.array([point(2.3 * L0, 8 * L0),      # just behind the bore's surface (r = 2 l0)
                    point(4.6 * L0, 8 * L0),      # just behind the outer surface (r = 5 l0)
                    point(3.5 * L0, 0.2 * L0),    # just above the tip's plane, inside the wall
                    point(2.4 * L0, 8 * L0),      # behind the bore's surface, moving back into the bore
                    point(5.5 * L0, 8 * L0),      # a film outside: untouched
                    point(1.0 * L0, 8 * L0),      # bore liquid: untouched
                    point(3.5 * L0, -0.2 * L0),   # under the tip face: untouched
                    point(3.5 * L0, 8 * L0)])     # a wall particle: untouched
    radial, upward, across = (np.array(point(1.0, 0.0)), np.array(point(0.0, 0.1)),
                              np.array(point(0.0, 0.0, 0.05)))
    vel = np.array([0.3 * radial + upward + across,       # outwards: into the wall, with parts along the face
                    -0.2 * radial + across,                # inwards: into the wall
                    np.array(point(0.1, 0.4, 0.05)),       # upwards: into the tip face, and along it
                    -0.1 * radial + upward,                # back into the bore: kept
                    -radial, radial, radial, radial], dtype=float)
    before_pos, before_vel = pos.copy(), vel.copy()
    fluid = np.array([True] * 7 + [False])
    assert push_out_of_tube(pos, vel, fluid, INNER, OUTER, 0.0, TOP) == 4
    radius = np.sqrt((pos[:, :-1] ** 2).sum(axis=1))
    assert radius[0] == pytest.approx(INNER) and radius[1] == pytest.approx(OUTER)
    assert radius[3] == pytest.approx(INNER)
    assert pos[2, -1] == 0.0 and radius[2] == pytest.approx(3.5 * L0)
    np.testing.assert_allclose(pos[[0, 1, 3], -1], before_pos[[0, 1, 3], -1])      # moved along the normal only
    np.testing.assert_allclose(vel[0], upward + across, atol=1e-15)
    np.testing.assert_allclose(vel[1], across, atol=1e-15)
    np.testing.assert_allclose(vel[2], point(0.1, 0.0, 0.05), atol=1e-15)
    np.testing.assert_allclose(vel[3], before_vel[3])
    np.testing.assert_array_equal(pos[4:], before_pos[4:])
    np.testing.assert_array_equal(vel[4:], before_vel[4:])
    # a tip-face particle already moving down keeps its velocity
    pos, vel = np.array([point(3.5 * L0, 0.2 * L0)]), np.array([point(0.1, -0.4)])
    push_out_of_tube(pos, vel, np.array([True]), INNER, OUTER, 0.0, TOP)
    np.testing.assert_allclose(vel[0], point(0.1, -0.4))


def test_a_catheter_step_keeps_liquid_out_of_the_wall():
    """The time loop applies the constraint: liquid put inside the tube's wall is outside it after one step."""
    case = load_case(CASES / "catheter_planar_2d.yaml", ["numerics.end_time=1e-4", "numerics.output_interval=1e-4"])
    sim = Simulation(case, build_scene(case))
    tube, p = sim.scene.tube, sim.particles
    liquid = np.nonzero((p.kind == FLUID) & (p.position[:, 1] > 10 * case.numerics.l0))[0][:3]   # bore liquid
    p.position[liquid, 0] = np.sign(p.position[liquid, 0] + 1e-12) * 0.5 * (tube.inner + tube.outer)
    sim.begin_step()
    sim.step(1e-5)
    assert not tube.holds(p.position[p.kind == FLUID]).any()


def test_clusters_are_labelled_by_connection():
    pos = np.array([[0.0, 0.0], [1.2, 0.0], [2.4, 0.0], [10.0, 0.0], [11.0, 0.0], [20.0, 0.0]]) * L0
    nl = NeighbourList(2, [-L0, -L0], [25 * L0, L0], [0.0, 0.0], 3.0 * L0, 0.1 * L0)
    nl.build(pos)
    member = np.array([True, True, True, True, True, False])
    labels = label_clusters(pos, nl.period, nl.start, nl.index, member, 1.5 * L0)
    assert labels[0] == labels[1] == labels[2] and labels[3] == labels[4] and labels[0] != labels[3]
    assert labels[5] == -1
    assert equivalent_diameter(math.pi / 6, 3) == pytest.approx(1.0)
    assert equivalent_diameter(math.pi / 4, 2) == pytest.approx(1.0)


def _meniscus_on_the_tube(angle, contact_height=10 * L0, film_height=0.0):
    """The tube contact angle read from the free-surface particles of a meniscus that leaves the outer wall
    (radius OUTER, tip at z = 0) at ``angle`` (deg, through the liquid from the wall pointing down) at
    ``contact_height``, down to the tip, over eight azimuths, jittered by 0.1 l0; a film continues the meniscus
    up the wall for ``film_height``."""
    rng = np.random.default_rng(1)
    theta, contact = math.radians(angle), np.array([contact_height, OUTER + 0.3 * L0])
    s = np.arange(0.0, 8 * L0, 0.25 * L0)
    z, rho = contact[0] - s * math.cos(theta), contact[1] + s * math.sin(theta)
    up = np.arange(0.25 * L0, film_height, 0.25 * L0)
    z, rho = np.concatenate([z, contact[0] + up]), np.concatenate([rho, np.full_like(up, contact[1])])
    z, rho = z[z > 0], rho[z > 0]
    phi = np.repeat(np.arange(8) * math.pi / 4, len(z))
    z, rho = np.tile(z, 8), np.tile(rho, 8)
    position = np.column_stack([rho * np.cos(phi), rho * np.sin(phi), z]) + rng.uniform(-0.1, 0.1, (len(z), 3)) * L0
    sim = SimpleNamespace(particles=SimpleNamespace(position=position), l0=L0, surface=np.ones(len(z), bool),
                          scene=SimpleNamespace(tube=SimpleNamespace(outer=OUTER, tip=0.0)))
    return tube_contact_angle_deg(sim, np.ones(len(z), bool))


@pytest.mark.parametrize("angle", [28.0, 60.0, 120.0])
def test_the_tube_contact_angle_is_the_meniscus_slope(angle):
    assert _meniscus_on_the_tube(angle) == pytest.approx(angle, abs=1.0)
    assert _meniscus_on_the_tube(angle, contact_height=3 * L0) == pytest.approx(angle, abs=1.5)


def test_no_angle_for_a_film_or_a_meniscus_too_short_to_fit():
    assert math.isnan(_meniscus_on_the_tube(28.0, film_height=10 * L0))     # the band is the film
    assert math.isnan(_meniscus_on_the_tube(5.0))                           # as flat as a film
    assert math.isnan(_meniscus_on_the_tube(28.0, contact_height=L0))       # 1.1 l0 of surface above the tip


@pytest.mark.parametrize("case_file", ["catheter_planar_2d.yaml", "catheter_paper_3d.yaml"])
def test_the_tube_keeps_its_outer_diameter_and_the_inflow_carries_q_exactly(case_file):
    case = load_case(CASES / case_file)
    inner, outer, layers = tube_radii(case)
    assert 2 * outer == pytest.approx(case.tube.outer_diameter)
    scene = build_scene(case)
    inflow = scene.inflow
    carried = inflow.speed.sum() * case.numerics.l0 ** (case.numerics.dimension - 1)
    assert carried == pytest.approx(case.flow_rate(), rel=1e-12)
    assert (inflow.speed > 0).all()
    p = scene.particles
    moving = p.kind == INFLOW
    assert moving.any() and np.allclose(p.velocity[moving, -1] < 0, True)


def test_inflow_turns_into_liquid_at_the_rate_q():
    """Kinematics only: advance the inflow for 0.2 s; the liquid that entered is Q t within one layer."""
    case = load_case(CASES / "catheter_planar_2d.yaml")
    sim = Simulation(case, build_scene(case))
    inflow, p = sim.inflow, sim.particles
    dt, t = 1e-3, 0.0
    for _ in range(200):
        moving = sim.moves & ~sim.is_fluid
        p.position[moving] += dt * p.velocity[moving]
        inflow.advance(dt)
        inflow.update(sim)
        t += dt
    expected = case.flow_rate() * t / case.numerics.l0 ** 2
    assert abs(inflow.entered - expected) <= len(inflow.columns)
    assert (p.kind == INFLOW).sum() > 0 and p.count == len(p.ids) == len(np.unique(p.ids))


def test_catheter_spec_refuses_what_cannot_work():
    with pytest.raises(SpecError) as error:
        load_case(CASES / "catheter_planar_2d.yaml", ["injection.flow_rate=1e-9"])
    assert "exactly one of injection.mean_speed" in str(error.value)
    with pytest.raises(SpecError) as error:
        load_case(CASES / "catheter_planar_2d.yaml", ["tube.outer_diameter=0.4e-3"])
    assert "tube.outer_diameter" in str(error.value)
    with pytest.raises(SpecError) as error:
        load_case(CASES / "catheter_planar_2d.yaml", ["tube.length=5e-4"])
    assert "tube.length" in str(error.value)
    case = load_case(CASES / "catheter_planar_2d.yaml")
    assert case.body_acceleration() == pytest.approx(9.81 * 180 / 1180)
    assert case.young_angle_deg() == pytest.approx(26.08, abs=0.01)


def test_the_tubes_filter_blocks_the_lowest_row_through_the_wall():
    """Bore and outer-film particles of the row at 0.5 l0 above the tip must not see each other either."""
    from engine.terms.walls import TubeWall
    tube = TubeWall(inner=INNER, outer=OUTER, tip=0.0, top=TOP, margin=0.5 * L0)
    pos = np.array([[1.5 * L0, 0.5 * L0], [5.5 * L0, 0.5 * L0], [1.5 * L0, -0.5 * L0], [5.5 * L0, -0.5 * L0]])
    kind = np.full(4, FLUID, dtype=np.int8)
    nl = NeighbourList(2, [-1e-3, -1e-3], [1e-3, 2e-3], [0.0, 0.0], 4.5 * L0, 0.1 * L0)
    nl.build(pos)
    keep = tube.filter_pairs(pos, nl.start, nl.index, kind)

    def kept(i):
        return {int(nl.index[m]) for m in range(nl.start[i], nl.start[i + 1]) if keep[m]}
    assert 1 not in kept(0)                             # through the wall's lowest row: blocked
    assert 3 in kept(2)                                 # below the tip: free
    assert tube.holds(np.array([[3.5 * L0, 0.5 * L0], [1.5 * L0, 0.5 * L0]])).tolist() == [True, False]


def test_a_uniform_profile_and_a_flow_rate_carry_the_same_q():
    mean = load_case(CASES / "catheter_paper_3d.yaml")
    case = load_case(CASES / "catheter_paper_3d.yaml", ["injection.mean_speed=null",
                                                        f"injection.flow_rate={mean.flow_rate()}",
                                                        "injection.profile=uniform"])
    assert case.flow_rate() == pytest.approx(math.pi * 0.25e-3 ** 2 * 8.5e-3)
    speed = build_scene(case).inflow.speed
    assert np.allclose(speed, speed[0])
    assert speed.sum() * case.numerics.l0 ** 2 == pytest.approx(mean.flow_rate(), rel=1e-12)
    parabolic = build_scene(mean).inflow.speed
    assert parabolic.max() > speed[0] > parabolic.min()


def test_the_particle_estimate_counts_the_scene_and_the_injected_liquid():
    """The estimate (limits, run-time estimates) is the scene at the start plus the liquid injected by the end."""
    case = load_case(CASES / "catheter_preview_3d.yaml", ["numerics.end_time=1e-3", "numerics.output_interval=1e-3"])
    built = build_scene(case).particles.count
    assert abs(case.estimate_particles() / built - 1) < 0.15, (case.estimate_particles(), built)
    later = load_case(CASES / "catheter_preview_3d.yaml", ["numerics.end_time=10.001"])
    added = case.flow_rate() * 10.0 / case.numerics.l0 ** 3
    assert later.estimate_particles() - case.estimate_particles() == pytest.approx(added, abs=1)


# Psi at x = r/V^(1/3) as PHYSICS 6 tabulates it: the fit F = 1/(2 pi Psi) must reproduce the table (a check of
# the transcribed coefficients, within the table's three digits)
HARKINS_BROWN_PSI = {0.3: 0.735, 0.5: 0.648, 0.8: 0.601, 1.0: 0.611, 1.2: 0.654}


@pytest.mark.parametrize("x", sorted(HARKINS_BROWN_PSI))
def test_the_harkins_brown_fit_follows_the_table(x):
    from engine.observe.references import harkins_brown_factor
    assert 1.0 / (2 * math.pi * harkins_brown_factor(x)) == pytest.approx(HARKINS_BROWN_PSI[x], rel=5e-3)


@pytest.mark.parametrize("x", [0.31, 0.5, 0.84, 1.19])
def test_the_corrected_tate_volume_solves_the_implicit_law(x):
    """Round trip: choose a drop of volume V0 whose x is given, derive the tension the law needs to hold it, and
    ask for the volume at that tension; the solver must find V0 again."""
    from engine.observe.references import harkins_brown_factor, harkins_brown_volume
    radius, weight = 5e-4, 1178.8 * 9.81
    volume = (radius / x) ** 3
    tension = volume * weight * harkins_brown_factor(x) / radius
    found, found_x = harkins_brown_volume(radius, tension, weight)
    assert found == pytest.approx(volume, rel=1e-9) and found_x == pytest.approx(x, rel=1e-9)


def test_the_corrected_tate_volume_is_refused_outside_the_fit():
    from engine.observe.references import harkins_brown_volume
    radius, tension = 5e-4, 10.8e-3
    # the paper's drop in water is too large for the fit (x = 0.19); a drop that weighs nothing has no volume
    assert harkins_brown_volume(radius, tension, 180.0 * 9.81) == (None, None)
    assert harkins_brown_volume(radius, tension, 0.0) == (None, None)
    # a wide tip and a weak tension: the drop would be smaller than the tip (x above 1.2)
    assert harkins_brown_volume(5e-3, 1e-4, 1178.8 * 9.81) == (None, None)


def test_the_tate_case_s_reference_volumes():
    from engine.observe.references import harkins_brown_volume
    case = load_case(CASES / "tate_check_3d.yaml")
    weight = (1180.0 - 1.2) * 9.81
    assert case.drop_weight_density() == pytest.approx(weight, rel=1e-12)
    assert case.tate_volume() == pytest.approx(2 * math.pi * 5e-4 * 10.8e-3 / weight, rel=1e-9)
    volume, x = harkins_brown_volume(0.5 * case.tube.outer_diameter, case.tension(), case.drop_weight_density())
    assert volume == pytest.approx(2.01e-9, rel=5e-3) and x == pytest.approx(0.396, abs=2e-3)
    assert case.young_angle_deg() == pytest.approx(26.08, abs=0.01)
