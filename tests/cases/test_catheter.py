"""The catheter experiment end to end (issue 4): the quick preview detaches a drop, and reports it everywhere."""
import h5py
import numpy as np
import pytest

from tests.conftest import CASES


@pytest.fixture(scope="module")
def preview(tmp_path_factory):
    """One run of the shipped preview, shared by the tests below (it is the slowest run of the suite)."""
    from tests.conftest import droplab, summary_of
    out = tmp_path_factory.mktemp("catheter") / "preview.h5"
    process = droplab("run", CASES / "catheter_preview_2d.yaml", "-o", out, "--json")
    return process, summary_of(process), out


def test_the_preview_detaches_a_drop_and_stops(preview):
    process, summary, _ = preview
    assert process.returncode == 0, process.stderr
    drops = summary["metrics"]["drops"]
    assert len(drops) >= 1 and all(d["volume_m3"] > 0 for d in drops)
    assert summary["status"] == "completed" and "drops detached" in summary["reason"]
    assert summary["metrics"]["mean_drop_volume_m3"] > 0 and summary["metrics"]["mean_drop_interval_s"] > 0
    assert "drop 1 detached at t = " in process.stderr


def test_the_events_are_in_the_result_file(preview):
    _, summary, out = preview
    with h5py.File(out, "r") as f:
        events = f["events"][:]
    detached = events[events["kind"] == b"detachment"]
    drops = summary["metrics"]["drops"]
    assert len(detached) == len(drops)
    assert np.allclose(detached["time_s"], [d["time_s"] for d in drops])
    assert np.allclose(detached["volume_m3"], [d["volume_m3"] for d in drops])
    assert (detached["equivalent_diameter_m"] > 0).all()


def test_mass_in_equals_mass_in_the_tube_plus_the_drops(preview):
    """Injected (initial liquid + Q t, from the boundary condition) against the liquid present plus the
    drops removed after detaching (counted from particles)."""
    _, summary, _ = preview
    assert abs(summary["metrics"]["mass_balance_error_rel"]) < 0.01
