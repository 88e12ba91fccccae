"""The per-step health figures and the checks that stop a run that has gone wrong (issue 2, point 8)."""
import math

import numpy as np
import pytest

from engine.kernels.health import count_outside, non_finite, speed_extremes
from engine.scene import build_scene
from engine.simulate import SimulationFailed, Simulation, StepHealth
from engine.spec import load_case
from tests.conftest import CASES


def test_speed_extremes_over_fluid_particles_only():
    velocity = np.array([[3.0, 4.0], [0.0, 1.0], [100.0, 0.0]])
    before = np.array([[3.0, 0.0], [0.0, 0.0], [0.0, 0.0]])
    fluid = np.array([True, True, False])
    assert speed_extremes(velocity, before, fluid) == (5.0, 4.0)
    assert speed_extremes(velocity, before, np.zeros(3, bool)) == (0.0, 0.0)
    assert speed_extremes(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0, bool)) == (0.0, 0.0)


def test_non_finite_and_outside_name_what_is_wrong():
    position = np.array([[0.5, 0.5], [0.2, 0.9], [7.0, 0.5]])
    velocity = np.zeros((3, 2))
    pressure = np.zeros(3)
    fluid = np.array([True, True, False])
    lower, upper = np.zeros(2), np.ones(2)
    assert non_finite(position, velocity, pressure, fluid) == (False, False, False)
    assert count_outside(position, fluid, lower, upper, np.array([True, True])) == 0    # the outsider is a wall
    fluid[2] = True
    assert count_outside(position, fluid, lower, upper, np.array([True, True])) == 1
    assert count_outside(position, fluid, lower, upper, np.array([False, True])) == 0   # x is periodic
    velocity[1, 1] = math.nan
    pressure[0] = math.inf
    assert non_finite(position, velocity, pressure, fluid) == (False, True, True)


@pytest.fixture
def tank():
    case = load_case(CASES / "hydrostatic_2d.yaml")
    return Simulation(case, build_scene(case))


def health(sim):
    return StepHealth(sim.t, 1e-4, 0, 0.0, 0, 0.0, 0.0, 0.0, 0, False)


def test_a_non_finite_velocity_stops_the_run_with_its_name(tank):
    fluid = np.nonzero(tank.is_fluid)[0]
    tank.particles.velocity[fluid[3], 0] = math.nan
    with pytest.raises(SimulationFailed, match="non-finite velocity"):
        tank._check(health(tank))


def test_a_particle_out_of_the_domain_stops_the_run_with_the_count(tank):
    fluid = np.nonzero(tank.is_fluid)[0]
    tank.particles.position[fluid[:2], 1] = tank.scene.upper[1] + 1.0
    with pytest.raises(SimulationFailed, match="2 particles left the domain"):
        tank._check(health(tank))
    tank.particles.position[fluid[:2], 1] = tank.scene.upper[1] - 1e-3
    tank._check(health(tank))                       # back inside: nothing to report
