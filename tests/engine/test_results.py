"""Result files: contents, SWMR following from another process, and VTK (ParaView) reading."""
import json
import subprocess
import sys
import textwrap

import h5py
import numpy as np
import pytest

from engine.io import json_ready
from engine.io.results import ResultFile
from tests.conftest import CASES


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    from engine.runner import run_case
    from engine.spec import load_case
    case = load_case(CASES / "dam_break_2d.yaml", ["numerics.l0=0.008", "numerics.end_time=0.03",
                                                     "numerics.output_interval=0.01"])
    path = tmp_path_factory.mktemp("results") / "dam.h5"
    outcome = run_case(case, path)
    return case, path, outcome


def test_file_holds_spec_version_frames_health_and_events(short_run):
    case, path, outcome = short_run
    assert outcome.status == "completed"
    with ResultFile(path) as result:
        assert result.status == "completed"
        assert result.spec["kind"] == "dam_break" and result.spec["numerics"]["l0"] == 0.008
        assert result.attrs["code_version"]
        assert result.frame_count == 4        # t = 0 and three output intervals
        assert np.allclose(result.times, [0.0, 0.01, 0.02, 0.03])
        frame = result.frame(-1)
        assert frame["position"].dtype == np.float32 and frame["position"].shape[1] == 2
        assert set(np.unique(frame["kind"])) == {0, 1, 2}
        assert np.array_equal(np.sort(frame["id"]), np.arange(len(frame["id"])))
        health = result.health()
        assert len(health["t"]) == outcome.summary["steps"]
        assert (health["pressure_iterations"] > 0).all() and (health["pressure_residual"] < 1e-7).all()
        assert np.unique(health["dt"]).size > 1        # the time step adapts
        assert np.isclose(health["t"][-1], 0.03) and np.allclose(np.cumsum(health["dt"]), health["t"])
        assert len(result.events()) == 0
        assert result.summary["metrics"]["column_width_m"] == 0.146


def test_vtk_reads_the_frames(short_run):
    vtk = pytest.importorskip("vtk")
    _, path, _ = short_run
    reader = vtk.vtkHDFReader()
    reader.SetFileName(str(path))
    reader.UpdateInformation()
    info = reader.GetOutputInformation(0)
    times = info.Get(vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    assert np.allclose(times, [0.0, 0.01, 0.02, 0.03])
    reader.UpdateTimeStep(0.03)
    grid = reader.GetOutput()
    with ResultFile(path) as result:
        frame = result.frame(-1)
    assert grid.GetNumberOfPoints() == len(frame["id"])
    points = np.array([grid.GetPoint(i) for i in range(grid.GetNumberOfPoints())])
    assert np.allclose(points[:, :2], frame["position"], atol=1e-6)
    pressure = grid.GetPointData().GetArray("pressure")
    assert pressure is not None and np.isclose(pressure.GetValue(7), frame["pressure"][7])


def test_a_reader_in_another_process_follows_a_file_being_written(tmp_path):
    """The writer holds the file open in SWMR mode; a separate process sees frames appear."""
    path = tmp_path / "live.h5"
    reader_script = textwrap.dedent(f"""
        import sys, time
        from engine.io.results import ResultFile
        print("ready", flush=True)
        deadline = time.time() + 300
        while True:
            try:
                result = ResultFile({str(path)!r}); break
            except (OSError, FileNotFoundError):
                if time.time() > deadline: sys.exit("never opened")
                time.sleep(0.05)
        seen = set()
        while time.time() < deadline:
            result.refresh()
            seen.add(result.frame_count)
            if result.frame_count >= 3:
                print(result.frame_count, result.frame(2)["position"].shape[0]); sys.exit(0)
            time.sleep(0.02)
        sys.exit("timed out")
    """)
    reader = subprocess.Popen([sys.executable, "-c", reader_script], stdout=subprocess.PIPE, text=True)
    assert reader.stdout.readline().strip() == "ready"      # start writing only once the reader is waiting
    from engine.runner import run_case
    from engine.spec import load_case
    case = load_case(CASES / "dam_break_2d.yaml", ["numerics.l0=0.008", "numerics.end_time=0.2",
                                                     "numerics.output_interval=0.01"])
    run_case(case, path)
    out, _ = reader.communicate(timeout=300)
    assert reader.returncode == 0, out
    frames_seen, particles = map(int, out.split())
    assert 3 <= frames_seen < 21 and particles > 0   # it read the file before the writer's last frame
    with h5py.File(path, "r") as f:
        assert f.attrs["status"] == "completed"


def test_figures_become_strict_json():
    value = {"volume_m3": np.float32(2.5), "centroid": np.array([0.0, np.nan]), "kind": b"detachment",
             "drops": [{"time_s": float("inf")}], "steps": np.int64(3)}
    out = json_ready(value)
    assert out == {"volume_m3": 2.5, "centroid": [0.0, None], "kind": "detachment", "drops": [{"time_s": None}],
                   "steps": 3}
    assert json.loads(json.dumps(out, allow_nan=False)) == out
