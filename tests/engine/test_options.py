"""Each numerics option changes what it says it changes (short in-process dam-break runs)."""
import numpy as np
import pytest

from engine.io.results import ResultFile
from engine.runner import run_case
from engine.spec import load_case
from tests.conftest import CASES

SHORT = ["numerics.l0=0.008", "numerics.end_time=0.06", "numerics.output_interval=0.06"]


def run(tmp_path, *overrides):
    case = load_case(CASES / "dam_break_2d.yaml", [*SHORT, *overrides])
    path = tmp_path / f"run{len(list(tmp_path.iterdir()))}.h5"
    outcome = run_case(case, path)
    assert outcome.status == "completed", outcome.reason
    with ResultFile(path) as result:
        return result.frame(-1), result.health()


@pytest.fixture(scope="module")
def default(tmp_path_factory):
    return run(tmp_path_factory.mktemp("default"))


def test_negative_pressures_are_clamped_or_kept(tmp_path, default):
    assert default[0]["pressure"].min() >= 0.0
    kept, _ = run(tmp_path, "numerics.pressure.negative=keep")
    assert kept["pressure"].min() < 0.0


@pytest.mark.parametrize("override", ["numerics.pressure.source=number_density", "numerics.gradient=standard",
                                      "numerics.collision.method=none", "numerics.free_surface.test=number_density"])
def test_option_changes_the_run(tmp_path, default, override):
    frame, health = run(tmp_path, override)
    same_order = np.argsort(frame["id"]), np.argsort(default[0]["id"])
    moved = np.abs(frame["position"][same_order[0]] - default[0]["position"][same_order[1]]).max()
    assert moved > 1e-6, f"{override} left the particles where the defaults put them"


def test_density_only_test_flags_at_least_as_many_surface_particles(tmp_path):
    """n < beta n0 alone flags a superset of n < beta n0 AND a lopsided neighbourhood (on the same state)."""
    from engine.scene import build_scene
    from engine.simulate import Simulation
    from engine.terms.free_surface import detect_free_surface
    case = load_case(CASES / "dam_break_2d.yaml", SHORT)
    sim = Simulation(case, build_scene(case))
    for _ in range(20):
        sim.begin_step()
        sim.step(sim.dt_towards(case.numerics.end_time))
    p, nl, fs = sim.particles, sim.neighbours, case.numerics.free_surface
    args = (p.position, nl.period, nl.start, nl.index, sim.n, sim.in_equation, sim.n0, fs.beta, sim.re_n)
    both = detect_free_surface(*args, True, fs.distribution_threshold * sim.l0)
    density_only = detect_free_surface(*args, False, 0.0)
    assert (density_only | ~both).all() and density_only.sum() > both.sum()
