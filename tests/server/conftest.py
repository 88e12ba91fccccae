"""A live droplab service for the tests: the real CLI, the real uvicorn, real worker processes."""
import json
import os
import signal
import socket
import subprocess
import time
import urllib.error
import urllib.request

import pytest

from tests.conftest import droplab_command

FINAL = ("succeeded", "failed", "cancelled")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LiveServer:
    """``droplab serve`` in its own process group; ``start()``, ``kill()`` and ``start()`` again on one data folder."""

    def __init__(self, data_dir, *args, env=None):
        self.data_dir, self.env = data_dir, env or {}
        self.args = list(args) if "--viewer-port" in args else [*args, "--viewer-port", "0"]
        self.port = free_port()
        self.process = None
        self.log = data_dir.parent / f"serve-{self.port}.log"

    @property
    def url(self):
        return f"http://127.0.0.1:{self.port}"

    def start(self, timeout=60):
        env = {**os.environ, "DROPLAB_DATA": str(self.data_dir), "DROPLAB_HEARTBEAT_TIMEOUT": "8", **self.env}
        with open(self.log, "a") as log:
            self.process = subprocess.Popen([*droplab_command(), "serve", "--port", str(self.port), *self.args],
                                            env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"droplab serve exited: {self.log.read_text()[-2000:]}")
            try:
                self.call("GET", "/openapi.json")
                return self
            except OSError:
                time.sleep(0.3)
        raise RuntimeError(f"droplab serve did not answer in {timeout} s: {self.log.read_text()[-2000:]}")

    def stop(self, sig=signal.SIGTERM, timeout=60):
        """Signal the whole group (serve and its workers), as a terminal's Ctrl-C or a kill -9 would."""
        if self.process is None or self.process.poll() is not None:
            return
        os.killpg(self.process.pid, sig)
        try:
            self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait()

    def call(self, method, path, body=None, headers=None, raw=False):
        """(status, decoded JSON or bytes); HTTP errors are answers too."""
        data = None if body is None else (body if isinstance(body, bytes) else json.dumps(body).encode())
        request = urllib.request.Request(self.url + path, method=method, data=data,
                                         headers={"Content-Type": "application/json", **(headers or {})})
        try:
            with urllib.request.urlopen(request, timeout=30) as response:
                status, payload = response.status, response.read()
        except urllib.error.HTTPError as error:
            status, payload = error.code, error.read()
        if raw:
            return status, payload
        return status, json.loads(payload) if payload else None

    def wait(self, job_id, states=FINAL, timeout=300, check=None):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            status, job = self.call("GET", f"/jobs/{job_id}")
            assert status == 200, job
            if job["state"] in states and (check is None or check(job)):
                return job
            time.sleep(0.3)
        raise AssertionError(f"job {job_id} still {job['state']} after {timeout} s: {job}")

    def submit(self, case="hydrostatic_2d", expect=201, **overrides):
        status, job = self.call("POST", "/jobs", {"case": case, "overrides": overrides})
        assert status == expect, job
        return job


@pytest.fixture
def serve(tmp_path):
    """Factory of live servers on a data folder of this test; all are stopped at the end."""
    servers = []

    def make(*args, data_dir=None, env=None):
        server = LiveServer(data_dir or tmp_path / "data", *args, env=env)
        servers.append(server)
        return server.start()
    yield make
    for server in servers:
        server.stop()
