"""Nothing lost: restarts of the service, killed workers, unwritable results, drop events that reach every
reader. Each against a live `droplab serve` (real uvicorn, real worker processes)."""
import json
import os
import signal
import urllib.request
from pathlib import Path

import h5py
import pytest
import yaml

from engine.io.results import ResultFile

DRIP = yaml.safe_load((Path(__file__).parent / "data" / "drip_2d.yaml").read_text())


def _long(server, end_time=6.0):
    return server.submit("hydrostatic_2d", **{"numerics.end_time": end_time, "numerics.output_interval": 0.25})


@pytest.mark.parametrize("how", [signal.SIGTERM, signal.SIGKILL], ids=["stopped", "killed"])
def test_a_restart_loses_no_job_and_the_running_one_resumes(serve, tmp_path, how):
    server = serve("--workers", "1")
    running = _long(server)
    queued = [server.submit("hydrostatic_2d", **{"numerics.end_time": 0.5}) for _ in range(2)]
    server.wait(running["id"], states=("running",), check=lambda j: j["sim_time_s"] > 1.0, timeout=180)
    server.stop(how)
    server.start()
    jobs = [server.wait(job["id"], timeout=300) for job in (running, *queued)]
    assert [job["state"] for job in jobs] == ["succeeded"] * 3, [job["reason"] for job in jobs]
    resumed = jobs[0]
    assert resumed["attempts"] == 2 and resumed["sim_time_s"] == pytest.approx(6.0)
    with ResultFile(server.data_dir / "results" / f"{running['id']}.h5") as result:
        assert result.attrs["resumed"] == 1 and result.status == "completed"    # went on, did not start over
        times = result.times
        assert (times[1:] > times[:-1]).all() and times[-1] == pytest.approx(6.0)   # no frame twice
        health_t = result.health()["t"]
        assert (health_t[1:] > health_t[:-1]).all()


def test_sigkill_of_a_worker_fails_its_job_keeps_its_file_and_spares_the_others(serve):
    server = serve("--workers", "1")
    victim = _long(server, end_time=60.0)
    others = [server.submit("hydrostatic_2d", **{"numerics.end_time": 0.5}) for _ in range(2)]
    job = server.wait(victim["id"], states=("running",), check=lambda j: j["sim_time_s"] > 0.5, timeout=180)
    os.kill(int(job["worker"].rpartition(":")[2]), signal.SIGKILL)
    failed = server.wait(victim["id"], timeout=60)
    assert failed["state"] == "failed" and "SIGKILL" in failed["reason"], failed["reason"]
    with ResultFile(server.data_dir / "results" / f"{victim['id']}.h5") as result:      # the partial file reads
        assert result.frame_count >= 2 and result.status == "running"
    assert [server.wait(o["id"])["state"] for o in others] == ["succeeded", "succeeded"]


def test_an_unwritable_result_fails_the_job_with_the_reason(serve, tmp_path):
    server = serve("--workers", "0")
    job = server.submit("hydrostatic_2d")
    (server.data_dir / "results" / f"{job['id']}.h5").mkdir()       # something that is not a file is in the way
    server.stop()
    server.args = ["--workers", "1", "--viewer-port", "0"]
    server.start()
    done = server.wait(job["id"])
    assert done["state"] == "failed" and "cannot write the result file" in done["reason"], done["reason"]


def test_drop_events_reach_the_store_the_stream_the_file_and_the_summary(serve):
    server = serve("--workers", "1")
    status, job = server.call("POST", "/jobs", {"spec": DRIP})
    assert status == 201, job
    stream = urllib.request.urlopen(f"{server.url}/jobs/{job['id']}/events/stream", timeout=300)
    kinds, events = [], []
    name = None
    for raw in stream:
        line = raw.decode().rstrip("\n")
        if line.startswith("event: "):
            name = line[7:]
            kinds.append(name)
        elif line.startswith("data: ") and name == "event":
            events.append(json.loads(line[6:]))
        if name == "end":
            break
    assert kinds[0] == "state" and kinds[-1] == "end"
    detached = [e for e in events if e["kind"] == "detachment"]
    assert len(detached) == 1 and detached[0]["volume_m3"] > 0 and detached[0]["particles"] >= 20
    done = server.wait(job["id"])
    assert done["state"] == "succeeded" and done["drops"] == 1
    assert server.call("GET", f"/jobs/{job['id']}/events")[1] == events
    drops = done["summary"]["metrics"]["drops"]
    assert drops[0]["volume_m3"] == pytest.approx(detached[0]["volume_m3"])
    with h5py.File(server.data_dir / "results" / f"{job['id']}.h5", "r") as f:
        kinds = f["events"]["kind"].tolist()     # every streamed event (satellites too) is in the file, once
        assert [kind.decode() for kind in kinds] == [e["kind"] for e in events]
        assert f["events"]["time_s"][kinds.index(b"detachment")] == pytest.approx(detached[0]["time_s"])
