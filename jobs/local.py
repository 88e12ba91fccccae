"""The embedded backend: worker processes on this machine that take jobs from the store. No server needed.

``LocalBackend`` (in the API process) starts the workers, watches them, and starts a new one when one dies;
the job a dead worker held ends ``failed`` with the signal or exit code. Each worker (``python -m
jobs.local``) loops: claim the oldest queued job, run it, repeat. Policies:

- a worker killed mid-run (SIGKILL, the out-of-memory killer) fails its job rather than retrying it, since
  the job itself may be what killed it; its result file keeps every frame flushed before;
- SIGTERM to a worker (the service stopping) interrupts its job at the end of the current step, writes a
  checkpoint and puts the job back in the queue;
- a worker whose service has gone (killed, not stopped) finishes the job it holds, then exits: the next
  ``droplab serve`` finds that job still running with a fresh heartbeat and leaves it be.
"""
import os
import signal
import subprocess
import sys
import threading
import time

from jobs.execute import run_job, worker_name
from jobs.store import JobStore

POLL_S = 0.5


class LocalBackend:
    """Worker processes sharing this machine's cores; ``submit`` needs nothing: workers poll the store."""

    name = "local"

    def __init__(self, store, workers, on_lost):
        self.store, self.count = store, workers
        self.on_lost = on_lost          # callable(job, what happened): the service's policy for a lost worker
        self.processes = []
        self.stopping = threading.Event()
        self.watcher = None
        self.host = worker_name().split(":")[0]

    def start(self):
        for _ in range(self.count):
            self.processes.append(self._spawn())
        self.watcher = threading.Thread(target=self._watch, daemon=True, name="local-workers")
        self.watcher.start()

    def submit(self, job_id):
        """Workers find queued jobs themselves."""

    def owns(self, worker) -> bool:
        """Whether ``worker`` (host:pid) is one of the processes this backend started and watches (its watcher
        replaces a dead one within POLL_S, and knows the signal that ended it)."""
        return worker in {f"{self.host}:{p.pid}" for p in self.processes}

    def stop(self, grace_s=60.0):
        """Ask every worker to checkpoint and stop; kill those that do not within ``grace_s``."""
        self.stopping.set()
        for process in self.processes:
            if process.poll() is None:
                process.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + grace_s
        for process in self.processes:
            try:
                process.wait(max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()

    def _spawn(self):
        env = dict(os.environ)
        # the workers share the cores: numba's threads per worker (an explicit NUMBA_NUM_THREADS wins)
        env.setdefault("NUMBA_NUM_THREADS", str(max(1, len(os.sched_getaffinity(0)) // max(1, self.count))))
        env["DROPLAB_SERVICE_PID"] = str(os.getpid())
        return subprocess.Popen([sys.executable, "-m", "jobs.local", str(self.store.data_dir)], env=env,
                                stdin=subprocess.DEVNULL)

    def _watch(self):
        while not self.stopping.wait(POLL_S):
            try:
                self._replace_dead_workers()
            except Exception:       # a busy store: the next round sees the same dead worker again
                pass

    def _replace_dead_workers(self):
        for index, process in enumerate(self.processes):
            code = process.poll()
            if code is None or self.stopping.is_set():
                continue
            how = f"killed by {_signal_name(-code)}" if code < 0 else f"exited with code {code}"
            for job in self.store.running():
                if job["worker"] == f"{self.host}:{process.pid}":
                    self.on_lost(job, f"its worker process (pid {process.pid}) was {how}")
            self.processes[index] = self._spawn()


def _signal_name(number):
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


def worker_loop(data_dir):
    """One local worker: run queued jobs until SIGTERM, or until the service that started it is gone."""
    store = JobStore(data_dir)
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    # Ctrl-C of `droplab serve` reaches the whole group: the service stops its workers itself (SIGTERM), so
    # that none of them exits before the service knows it is stopping
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    service = int(os.environ.get("DROPLAB_SERVICE_PID", "0"))
    me = worker_name()
    while not stop.is_set():
        if service and not _alive(service):
            return
        job = store.claim(me)
        if job is None:
            stop.wait(POLL_S)
            continue
        run_job(store, job, shutdown=stop.is_set)


def _alive(pid):
    """Whether the service that started this worker still runs (a dead parent makes init ours)."""
    return os.getppid() == pid


if __name__ == "__main__":
    worker_loop(sys.argv[1])
