"""Drops in 3D (issue 3; PHYSICS 3, 4 and 6): the Laplace pressure of a spheroid and a sessile drop's angle. Apart
from tests/cases/test_drops.py only so that the suite's processes (pytest-xdist, one file each at a time)
share the long runs."""
import pytest

from tests.conftest import CASES


def test_laplace_pressure_3d_within_10_percent(run_case):
    # the first 20 ms of the shipped spheroid (a period of its mode 2): the pressure is averaged over the last 5 ms
    process, summary, _ = run_case(CASES / "droplet_3d.yaml", "numerics.end_time=0.02")
    assert process.returncode == 0, process.stderr
    m = summary["metrics"]
    assert abs(m["laplace_pressure_pa"] - m["laplace_pressure_analytic_pa"]) <= 0.10 * m["laplace_pressure_analytic_pa"]


def _sessile_3d(run_case, *overrides):
    process, summary, _ = run_case(CASES / "sessile_drop_3d.yaml", *overrides)
    assert process.returncode == 0, process.stderr
    m = summary["metrics"]
    return m["contact_angle_deg"], m["young_angle_deg"]


@pytest.mark.parametrize("young", [60.0, 90.0], ids=["young60", "young90_shipped"])
def test_sessile_drop_3d_angle_within_5_degrees(young, run_case):
    """The issue asks for one 3D angle; two are checked: Young 60 deg (gamma^s = gamma^sl + gamma^l / 2; measured
    60.7 deg), to which the shipped drop spreads from the hemisphere, and the case as shipped at Young 90 deg
    (89.0 deg; 79.5 before the contact line held the surface's pressure). Young 120 deg still misses (96.7 deg:
    `droplab run cases/sessile_drop_3d.yaml --json --set solid.surface_energy=0.0046`; docs/wettability.md)."""
    overrides = ("solid.surface_energy=0.0154", "plate_width=3.6e-3") if young == 60.0 else ()
    angle, measured_young = _sessile_3d(run_case, *overrides)
    assert measured_young == pytest.approx(young, abs=0.01)
    assert abs(angle - young) <= 5.0
