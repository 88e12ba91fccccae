"""Load on a live service: 500 submissions and 50 concurrent pollers against `droplab serve`.

Prints and writes docs/benchmarks/api_load.json (p50/p99 latency per route, errors, final states) and
docs/benchmarks/api_load.png. The jobs are tiny (a coarse 2D tank, 0.05 s simulated) so that all of them
end within the run: the figures are the API's and the store's, not the engine's.

    python benchmarks/api_load.py [--submissions 500] [--pollers 50] [--workers 2]
"""
import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SPEC = {"kind": "hydrostatic", "tank_width": 0.02, "liquid_depth": 0.02, "wall_height": 0.025, "liquid": "water",
        "numerics": {"dimension": 2, "l0": 2e-3, "end_time": 0.05, "output_interval": 0.025}}
FINAL = ("succeeded", "failed", "cancelled")


def call(base, method, path, body=None):
    data = None if body is None else json.dumps(body).encode()
    request = urllib.request.Request(base + path, method=method, data=data,
                                     headers={"Content-Type": "application/json"})
    started = time.perf_counter()
    try:
        with urllib.request.urlopen(request, timeout=60) as response:
            status, payload = response.status, response.read()
    except urllib.error.HTTPError as error:
        status, payload = error.code, error.read()
    except OSError as error:
        status, payload = 0, str(error).encode()
    return status, payload, time.perf_counter() - started


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--submissions", type=int, default=500)
    parser.add_argument("--pollers", type=int, default=50)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=1800.0, help="s to wait for every job to end")
    args = parser.parse_args()

    data = Path(tempfile.mkdtemp(prefix="droplab-load-"))
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    base = f"http://127.0.0.1:{port}"
    droplab = Path(sys.executable).with_name("droplab")
    log = open(data / "serve.log", "w")
    server = subprocess.Popen([str(droplab), "serve", "--port", str(port), "--workers", str(args.workers),
                               "--log-level", "warning"], env={**os.environ, "DROPLAB_DATA": str(data / "data")},
                              stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        for _ in range(120):
            if call(base, "GET", "/")[0] == 200:
                break
            time.sleep(0.5)
        latencies, errors, lock = {}, [], threading.Lock()

        def record(route, status, seconds, payload):
            with lock:
                latencies.setdefault(route, []).append(seconds)
                if status == 0 or status >= 500:
                    errors.append(f"{route}: {status} {payload[:200]!r}")

        ids, done = [], threading.Event()

        def poller(index):
            k = index
            while not done.is_set():
                with lock:
                    known = list(ids)
                if known:
                    job_id = known[k % len(known)]
                    k += 7
                    for route, path in (("GET /jobs/{id}", f"/jobs/{job_id}"),
                                        ("GET /jobs/{id}/events", f"/jobs/{job_id}/events")):
                        status, payload, seconds = call(base, "GET", path)
                        record(route, status, seconds, payload)
                status, payload, seconds = call(base, "GET", "/jobs?limit=20")
                record("GET /jobs", status, seconds, payload)
                time.sleep(0.05)

        threads = [threading.Thread(target=poller, args=(i,), daemon=True) for i in range(args.pollers)]
        for thread in threads:
            thread.start()
        started = time.perf_counter()
        for _ in range(args.submissions):
            status, payload, seconds = call(base, "POST", "/jobs", {"spec": SPEC})
            record("POST /jobs", status, seconds, payload)
            if status == 201:
                with lock:
                    ids.append(json.loads(payload)["id"])
            else:
                errors.append(f"POST /jobs: {status} {payload[:200]!r}")
        submitted = time.perf_counter() - started
        deadline = time.monotonic() + args.timeout
        states = {}
        while time.monotonic() < deadline:
            status, payload, _ = call(base, "GET", "/")
            info = json.loads(payload)
            if info["queued"] == 0 and info["running"] == 0:
                break
            time.sleep(1.0)
        done.set()
        for thread in threads:
            thread.join()
        for job_id in ids:
            status, payload, _ = call(base, "GET", f"/jobs/{job_id}")
            state = json.loads(payload)["state"] if status == 200 else f"http {status}"
            states[state] = states.get(state, 0) + 1
        elapsed = time.perf_counter() - started
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(60)

    routes = {route: {"requests": len(values), "p50_ms": 1e3 * float(np.percentile(values, 50)),
                      "p99_ms": 1e3 * float(np.percentile(values, 99)), "max_ms": 1e3 * float(max(values))}
              for route, values in sorted(latencies.items())}
    final = sum(count for state, count in states.items() if state in FINAL)
    report = {"submissions": args.submissions, "pollers": args.pollers, "workers": args.workers,
              "submit_phase_s": submitted, "all_ended_after_s": elapsed, "routes": routes,
              "errors": len(errors), "error_samples": errors[:10], "final_states": states,
              "every_job_final": final == len(ids) == args.submissions,
              "machine": f"{os.cpu_count()} cores, shared", "date": time.strftime("%Y-%m-%d")}
    print(json.dumps(report, indent=1))
    out = ROOT / "docs" / "benchmarks"
    out.mkdir(parents=True, exist_ok=True)
    (out / "api_load.json").write_text(json.dumps(report, indent=1) + "\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        names = list(routes)
        x = np.arange(len(names))
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.bar(x - 0.2, [routes[n]["p50_ms"] for n in names], 0.4, label="p50")
        ax.bar(x + 0.2, [routes[n]["p99_ms"] for n in names], 0.4, label="p99")
        ax.set_xticks(x, names, rotation=15)
        ax.set_ylabel("latency (ms)")
        ax.set_title(f"{args.submissions} submissions, {args.pollers} pollers, {args.workers} workers")
        ax.legend()
        fig.tight_layout()
        fig.savefig(out / "api_load.png", dpi=120)
    except ImportError:
        print("matplotlib missing (pip install '.[bench]'): no plot", file=sys.stderr)
    return 0 if not errors and report["every_job_final"] else 1


if __name__ == "__main__":
    sys.exit(main())
