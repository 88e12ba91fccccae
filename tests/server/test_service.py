"""The job life cycle over HTTP against a live `droplab serve` with local workers."""
import h5py
import numpy as np
import pytest

from engine.io.results import ResultFile


def test_submit_progress_result_summary_and_delete(serve, tmp_path):
    server = serve("--workers", "1")
    status, cases = server.call("GET", "/cases")
    assert status == 200 and "catheter_planar_2d" in [c["name"] for c in cases["items"]]
    job = server.submit("hydrostatic_2d", **{"numerics.end_time": 1.5})
    assert job["state"] in ("queued", "running") and job["spec"]["numerics"]["end_time"] == 1.5
    seen = server.wait(job["id"], states=("running", "succeeded"), check=lambda j: j["progress"] > 0)
    assert 0 < seen["progress"] <= 1
    done = server.wait(job["id"])
    assert done["state"] == "succeeded", done["reason"]
    assert done["progress"] == 1 and done["sim_time_s"] == pytest.approx(1.5)
    assert done["summary"]["status"] == "completed" and "pressure_error_rel" in done["summary"]["metrics"]
    status, summary = server.call("GET", f"/jobs/{job['id']}/summary")
    assert status == 200 and summary == done["summary"]
    status, listed = server.call("GET", "/jobs?state=succeeded&limit=5")
    assert status == 200 and listed["total"] == 1 and listed["items"][0]["id"] == job["id"]
    status, events = server.call("GET", f"/jobs/{job['id']}/events")
    assert status == 200 and events == []
    # the result: whole, then a range of it
    status, whole = server.call("GET", f"/jobs/{job['id']}/result", raw=True)
    assert status == 200 and whole[:8] == b"\x89HDF\r\n\x1a\n"
    path = tmp_path / "download.h5"
    path.write_bytes(whole)
    with ResultFile(path) as result:
        assert result.status == "completed" and result.frame_count > 1
    status, part = server.call("GET", f"/jobs/{job['id']}/result", headers={"Range": "bytes=8-15"}, raw=True)
    assert status == 206 and part == whole[8:16]
    status, log = server.call("GET", f"/jobs/{job['id']}/log", raw=True)
    assert status == 200 and b"succeeded" in log
    # delete removes the job, its file and its log
    assert server.call("DELETE", f"/jobs/{job['id']}")[0] == 204
    assert server.call("GET", f"/jobs/{job['id']}")[0] == 404
    assert not (server.data_dir / "results" / f"{job['id']}.h5").exists()


def test_cancel_mid_run_stops_within_an_output_interval_and_leaves_a_valid_file(serve):
    server = serve("--workers", "1")
    interval = 5.0
    job = server.submit("hydrostatic_2d", **{"numerics.end_time": 200.0, "numerics.output_interval": interval})
    server.wait(job["id"], states=("running",), check=lambda j: j["sim_time_s"] > 0.2, timeout=120)
    at_cancel = server.call("GET", f"/jobs/{job['id']}")[1]["sim_time_s"]
    status, answer = server.call("POST", f"/jobs/{job['id']}/cancel")
    assert status == 202 and answer["state"] in ("running", "cancelled")
    done = server.wait(job["id"], timeout=60)
    assert done["state"] == "cancelled" and "cancelled at t" in done["reason"]
    assert done["sim_time_s"] - at_cancel < interval
    with ResultFile(server.data_dir / "results" / f"{job['id']}.h5") as result:
        assert result.status == "interrupted"
        assert result.times[-1] == pytest.approx(done["sim_time_s"])     # a frame at the stop
        assert np.isfinite(result.frame(-1)["position"]).all()
    assert server.call("POST", f"/jobs/{job['id']}/cancel")[0] == 409
    # a queued job is cancelled at once, before any worker takes it
    first = server.submit("hydrostatic_2d", **{"numerics.end_time": 30.0})
    second = server.submit("hydrostatic_2d")
    status, answer = server.call("POST", f"/jobs/{second['id']}/cancel")
    assert answer["state"] == "cancelled" and "before it started" in answer["reason"]
    server.call("POST", f"/jobs/{first['id']}/cancel")
    assert server.wait(first["id"])["state"] == "cancelled"
    assert server.call("GET", f"/jobs/{second['id']}")[1]["attempts"] == 0


def test_a_job_that_blows_up_fails_with_the_reason_and_keeps_its_last_good_frame(serve):
    server = serve("--workers", "1")
    job = server.submit("poiseuille_2d", **{"numerics.viscosity.method": "explicit"})
    done = server.wait(job["id"])
    assert done["state"] == "failed" and "unstable" in done["reason"]
    with h5py.File(server.data_dir / "results" / f"{job['id']}.h5", "r") as f:
        assert f.attrs["status"] == "failed"
        last = f["VTKHDF/Points"][-f["VTKHDF/NumberOfPoints"][-1]:]
        assert np.isfinite(last).all()
        assert f["VTKHDF/Steps/Values"][-1] == pytest.approx(done["summary"]["sim_time_s"])
    status, log = server.call("GET", f"/jobs/{job['id']}/log", raw=True)
    assert b"unstable" in log


def test_comparison_of_three_materials_gives_one_row_each(serve):
    server = serve("--workers", "1")
    # a third liquid, added over the API with its pair energies
    for body in ({"kind": "liquid", "key": "test_oil", "name": "test oil", "density": 1200.0, "viscosity": 0.5,
                  "surface_energy": 0.03, "source": "made up for a test"},
                 {"kind": "solid_liquid", "solid": "ptfe_catheter", "liquid": "test_oil", "energy": 0.005},
                 {"kind": "liquid_liquid", "liquids": ["test_oil", "water"], "energy": 0.02}):
        status, answer = server.call("POST", "/materials", body)
        assert status == 201, answer
    status, answer = server.call("DELETE", "/materials/test_oil")
    assert status == 409 and "ptfe_catheter/test_oil" in answer["error"]["detail"]     # its pairs name it
    status, materials = server.call("GET", "/materials")
    assert {"key": "test_oil", "origin": "user"}.items() <= next(m for m in materials if m["key"] == "test_oil").items()
    body = {"case": "catheter_planar_2d", "overrides": {"numerics.end_time": 0.002, "numerics.output_interval": 0.001},
            "field": "liquid",
            "values": ["scr780", "test_oil", "scr780_thin"]}
    status, answer = server.call("POST", "/comparisons", body)
    assert status == 422 and answer["error"]["problems"][0]["field"] == "liquid"   # unknown material named
    status, answer = server.call("POST", "/materials", {"kind": "liquid", "key": "scr780_thin", "name": "thin",
                                                        "density": 1100.0, "viscosity": 0.05, "surface_energy": 0.03})
    assert status == 201
    for pair in ({"kind": "solid_liquid", "solid": "ptfe_catheter", "liquid": "scr780_thin", "energy": 0.01},
                 {"kind": "liquid_liquid", "liquids": ["scr780_thin", "water"], "energy": 0.02}):
        assert server.call("POST", "/materials", pair)[0] == 201
    status, comparison = server.call("POST", "/comparisons", body)
    assert status == 201, comparison
    for row in comparison["rows"]:
        server.wait(row["job_id"], timeout=600)
    status, table = server.call("GET", f"/comparisons/{comparison['id']}")
    assert [row["variant"] for row in table["rows"]] == body["values"]
    assert all(row["state"] == "succeeded" for row in table["rows"]), table
    young = [row["young_angle_deg"] for row in table["rows"]]
    assert len(set(young)) == 3 and all(0 < angle < 180 for angle in young)
    status, csv_text = server.call("GET", f"/comparisons/{comparison['id']}/table.csv", raw=True)
    lines = csv_text.decode().strip().splitlines()
    assert status == 200 and lines[0].startswith("variant,job_id,state") and len(lines) == 4


def test_serve_submit_queues_a_shipped_case_in_the_data_folder(tmp_path):
    from tests.server.conftest import LiveServer
    data = tmp_path / "chosen"
    server = LiveServer(tmp_path / "unused", "--data", str(data), "--workers", "0", "--submit", "hydrostatic_2d")
    server.start()
    try:
        jobs = server.call("GET", "/jobs")[1]["items"]
        assert [j["case"] for j in jobs] == ["hydrostatic_2d"] and jobs[0]["state"] == "queued"
        assert server.call("GET", "/")[1]["data_dir"] == str(data) and (data / "droplab.sqlite").exists()
    finally:
        server.stop()
