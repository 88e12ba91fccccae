"""The same life cycle on the scale-out backend: a real Debian redis-server, two `droplab worker` processes
(RQ) and a `droplab serve --queue redis://...` that share one data folder."""
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest
import yaml

from engine.io.results import ResultFile
from tests.conftest import droplab_command
from tests.server.conftest import LiveServer, free_port

DRIP = yaml.safe_load((Path(__file__).parent / "data" / "drip_2d.yaml").read_text())
REDIS = shutil.which("redis-server") or "/usr/bin/redis-server"


@pytest.fixture
def cluster(tmp_path):
    """redis-server, the API on it, and a factory of RQ workers; everything is stopped at the end."""
    assert Path(REDIS).exists(), "redis-server is missing: .ci/run installs Debian's redis-server"
    port = free_port()
    redis = subprocess.Popen([REDIS, "--port", str(port), "--bind", "127.0.0.1", "--save", "", "--appendonly", "no"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"redis://127.0.0.1:{port}/0"
    data = tmp_path / "data"
    workers = []

    def worker():
        log = open(tmp_path / f"worker-{len(workers)}.log", "w")
        process = subprocess.Popen([*droplab_command(), "worker", "--queue", url, "--data", str(data)],
                                   stdout=log, stderr=subprocess.STDOUT, env={**os.environ, "NUMBA_NUM_THREADS": "1"})
        workers.append(process)
        return process
    time.sleep(0.3)
    server = LiveServer(data, "--queue", url).start()
    server.worker = worker
    yield server
    server.stop()
    for process in workers:
        if process.poll() is None:
            process.kill()
        process.wait()
    redis.kill()
    redis.wait()


def test_jobs_run_on_two_rq_workers_with_progress_events_result_and_delete(cluster, tmp_path):
    server = cluster
    first, second = server.worker(), server.worker()
    jobs = [server.submit("hydrostatic_2d", **{"numerics.end_time": 1.0}) for _ in range(3)]
    status, drip = server.call("POST", "/jobs", {"spec": DRIP})
    assert status == 201
    done = [server.wait(job["id"], timeout=300) for job in [*jobs, drip]]
    assert [job["state"] for job in done] == ["succeeded"] * 4, [job["reason"] for job in done]
    pids = {job["worker"].rpartition(":")[2] for job in done}
    assert pids <= {str(first.pid), str(second.pid)} and len(pids) == 2        # both workers took jobs
    assert all(job["progress"] == 1 and job["summary"]["status"] == "completed" for job in done)
    events = server.call("GET", f"/jobs/{drip['id']}/events")[1]
    assert [e["kind"] for e in events].count("detachment") == 1 and done[-1]["drops"] == 1
    status, body = server.call("GET", f"/jobs/{jobs[0]['id']}/result", raw=True)
    (tmp_path / "r.h5").write_bytes(body)
    with ResultFile(tmp_path / "r.h5") as result:
        assert status == 200 and result.status == "completed"
    assert server.call("DELETE", f"/jobs/{jobs[0]['id']}")[0] == 204
    assert server.call("GET", f"/jobs/{jobs[0]['id']}")[0] == 404


def test_cancel_and_a_stopped_worker_on_rq(cluster):
    server = cluster
    first = server.worker()
    job = server.submit("hydrostatic_2d", **{"numerics.end_time": 100.0, "numerics.output_interval": 0.25})
    server.wait(job["id"], states=("running",), check=lambda j: j["sim_time_s"] > 0.5, timeout=180)
    # SIGTERM: the worker checkpoints the job, puts it back in the queue and exits; another one resumes it
    first.send_signal(signal.SIGTERM)
    assert first.wait(60) == 0
    requeued = server.call("GET", f"/jobs/{job['id']}")[1]
    assert requeued["state"] == "queued" and "resumes" in requeued["reason"]
    second = server.worker()
    server.wait(job["id"], states=("running",), check=lambda j: j["attempts"] == 2 and j["sim_time_s"] > 1.0,
                timeout=180)
    assert server.call("POST", f"/jobs/{job['id']}/cancel")[0] == 202
    done = server.wait(job["id"], timeout=60)
    assert done["state"] == "cancelled" and done["worker"].endswith(f":{second.pid}")
    with ResultFile(server.data_dir / "results" / f"{job['id']}.h5") as result:
        assert result.attrs["resumed"] == 1 and result.status == "interrupted"


def test_sigkill_of_an_rq_worker_fails_its_job_and_the_other_worker_goes_on(cluster):
    server = cluster
    victim_worker = server.worker()
    victim = server.submit("hydrostatic_2d", **{"numerics.end_time": 100.0})
    server.wait(victim["id"], states=("running",), check=lambda j: j["sim_time_s"] > 0.3, timeout=180)
    other = server.submit("hydrostatic_2d", **{"numerics.end_time": 0.5})
    server.worker()
    victim_worker.kill()
    failed = server.wait(victim["id"], timeout=60)
    assert failed["state"] == "failed" and "is gone" in failed["reason"], failed["reason"]
    assert server.wait(other["id"], timeout=120)["state"] == "succeeded"
