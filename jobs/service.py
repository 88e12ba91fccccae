"""The job service: the store, a queue backend, the limits, and the recovery policies, in one object.

Settings come from the environment (each ``DROPLAB_*`` variable below); ``droplab serve`` flags override them.

Recovery policies (what happens to a job when something under it stops):

- The service stops (SIGTERM, Ctrl-C): each running job writes a checkpoint and goes back to ``queued``;
  the next start runs it on from there. Queued jobs stay queued.
- The service is killed (SIGKILL, a power cut): at the next start, running jobs whose worker is gone (a
  process of this machine that no longer exists, or a heartbeat older than ``heartbeat_timeout_s``) are
  re-queued and resume from their last checkpoint (at most ``RESTART_LIMIT`` times); those whose worker
  still lives (a local worker finishes the job it holds when its service dies) are left to it.
- A worker dies while the service runs (its process ends, or its heartbeat stops for
  ``heartbeat_timeout_s``): that counts as a failed attempt. The job is re-queued to resume from its
  checkpoint while it has had fewer than ``max_attempts`` attempts, else it ends ``failed`` with the reason.
  The default, one attempt, fails it: the job itself may be what killed the worker (memory). Every time a
  worker takes the job counts as an attempt, resumes after a service restart included.
- A job whose cancel was asked for ends ``cancelled`` whatever happens to its worker.
"""
import os
import socket
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from jobs.store import JobStore

RESTART_LIMIT = 5


def default_data_dir() -> Path:
    base = os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share"
    return Path(base) / "droplab"


def _env_int(name, default):
    value = os.environ.get(name)
    return default if value in (None, "") else int(value)


@dataclass
class Settings:
    data_dir: Path = field(default_factory=lambda: Path(os.environ.get("DROPLAB_DATA") or default_data_dir()))
    queue: str = field(default_factory=lambda: os.environ.get("DROPLAB_QUEUE", "local"))
    workers: int = field(default_factory=lambda: _env_int("DROPLAB_WORKERS", max(1, (os.cpu_count() or 2) // 2)))
    max_particles: int = field(default_factory=lambda: _env_int("DROPLAB_MAX_PARTICLES", 500_000))
    max_queued: int = field(default_factory=lambda: _env_int("DROPLAB_MAX_QUEUED", 1000))
    max_attempts: int = field(default_factory=lambda: _env_int("DROPLAB_MAX_ATTEMPTS", 1))
    heartbeat_timeout_s: float = field(default_factory=lambda: float(os.environ.get("DROPLAB_HEARTBEAT_TIMEOUT",
                                                                                    "60")))

    def problems(self) -> list[str]:
        cores = os.cpu_count() or 1
        found = []
        if not 0 <= self.workers <= cores:
            found.append(f"workers = {self.workers}: allowed 0 to {cores} (the cores of this machine)")
        if self.max_particles < 1000:
            found.append(f"DROPLAB_MAX_PARTICLES = {self.max_particles}: at least 1000")
        if self.max_queued < 1:
            found.append(f"DROPLAB_MAX_QUEUED = {self.max_queued}: at least 1")
        if self.max_attempts < 1:
            found.append(f"DROPLAB_MAX_ATTEMPTS = {self.max_attempts}: at least 1")
        if self.heartbeat_timeout_s < 5:
            found.append(f"DROPLAB_HEARTBEAT_TIMEOUT = {self.heartbeat_timeout_s:g} s: at least 5 s")
        if not (self.queue == "local" or self.queue.startswith(("redis://", "rediss://", "unix://"))):
            found.append(f"DROPLAB_QUEUE = {self.queue!r}: 'local' or a redis:// URL")
        return found


def _process_alive(pid) -> bool:
    """Whether process ``pid`` of this machine runs (a zombie, dead but not yet reaped, does not)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return True


class Refused(Exception):
    """A request the limits refuse; ``status`` is the HTTP status that says why."""

    def __init__(self, status, message, field=None):
        super().__init__(message)
        self.status, self.message, self.field = status, message, field


class JobService:
    def __init__(self, settings: Settings):
        self.settings = settings
        self.store = JobStore(settings.data_dir)
        if settings.queue == "local":
            from jobs.local import LocalBackend
            self.backend = LocalBackend(self.store, settings.workers, self.worker_lost)
        else:
            from jobs.rq_backend import RQBackend
            self.backend = RQBackend(self.store, settings.queue)
        self._stop = threading.Event()
        self._reaper = None
        self.inherited = set()      # ids of jobs running when this service started, on workers of the last one

    # ---- life -----------------------------------------------------------------------------------
    def start(self):
        self.recover_after_restart()
        self.backend.start()
        for job in self.store.query(state="queued", limit=10 ** 6)[0][::-1]:
            self.backend.submit(job["id"])       # RQ: the queue may have lost them; a second copy is skipped
        self._reaper = threading.Thread(target=self._reap, daemon=True, name="heartbeat-reaper")
        self._reaper.start()

    def stop(self):
        self._stop.set()
        self.backend.stop()

    def recover_after_restart(self):
        """Re-queue the running jobs that lost their worker with the previous service (see the module); those
        whose worker still lives are watched, and follow the same policy if it dies later."""
        self.inherited = set()
        host = socket.gethostname()
        for job in self.store.running():
            if self.worker_gone(job):
                self._requeue_after_restart(job)
            elif (job["worker"] or "").rpartition(":")[0] == host:     # a local worker of the last service
                self.inherited.add(job["id"])

    def _requeue_after_restart(self, job):
        if job["cancel_requested"]:
            self.store.finish(job["id"], "cancelled", "cancelled; its worker stopped with the service")
        elif job["attempts"] >= RESTART_LIMIT:
            self.store.finish(job["id"], "failed", f"gave up after {job['attempts']} attempts that each ended "
                              "with the service")
        elif self.store.finish(job["id"], "queued", "re-queued at a restart of the service; it resumes from its "
                               f"last checkpoint (t <= {job['sim_time_s']:.4g} s)"):
            self.backend.submit(job["id"])

    def _reap(self):
        while not self._stop.wait(min(5.0, self.settings.heartbeat_timeout_s / 4)):
            try:
                self.reap_lost_workers()
            except Exception:       # the store is busy or briefly gone: try again at the next round
                pass

    def worker_gone(self, job) -> bool:
        """Whether a running job's worker has died: its process is gone (this machine), or its heartbeat is."""
        host, _, pid = (job["worker"] or "").rpartition(":")
        if host == socket.gethostname() and pid.isdigit() and not _process_alive(int(pid)):
            return True
        return job["heartbeat"] is None or job["heartbeat"] < time.time() - self.settings.heartbeat_timeout_s

    def reap_lost_workers(self):
        for job in self.store.running():
            if self.backend.owns(job["worker"]) or not self.worker_gone(job):
                continue        # the backend watches its own workers, and can say what happened to them
            if job["id"] in self.inherited:       # a worker of the previous service: that service's end
                self._requeue_after_restart(job)
            else:
                self.worker_lost(job, f"its worker ({job['worker']}) is gone: no process or no heartbeat for "
                                      f"{self.settings.heartbeat_timeout_s:g} s")

    def worker_lost(self, job, what):
        """A job whose worker died: retried from its checkpoint while attempts remain, else failed."""
        where = f"at t = {job['sim_time_s']:.4g} s"
        if job["cancel_requested"]:
            self.store.finish(job["id"], "cancelled", f"cancelled; {what} {where}")
        elif job["attempts"] < self.settings.max_attempts:
            if self.store.finish(job["id"], "queued", f"{what} {where}; re-queued to resume from its checkpoint "
                                 f"(attempt {job['attempts'] + 1} of {self.settings.max_attempts})"):
                self.backend.submit(job["id"])
        else:
            self.store.finish(job["id"], "failed", f"{what} {where}; the result file keeps the frames written "
                              "before")

    # ---- requests -------------------------------------------------------------------------------
    def submit(self, case, comparison_id=None, variant=None) -> dict:
        self.check_limits(case)
        job = self.store.submit(case, comparison_id, variant)
        try:
            self.backend.submit(job["id"])
        except Exception as error:       # the queue's server is down: the job must not wait for nothing
            self.store.request_cancel(job["id"])
            raise Refused(503, f"the queue did not take the job ({type(error).__name__}: {error}); it was "
                          "cancelled, submit it again when the queue is back") from None
        return job

    def check_limits(self, case, extra_jobs=1):
        estimate = case.estimate_particles()
        if estimate > self.settings.max_particles:
            raise Refused(422, f"numerics.l0 = {case.numerics.l0:g} m gives about {estimate:,} particles; this "
                          f"service runs at most {self.settings.max_particles:,} per job (DROPLAB_MAX_PARTICLES): "
                          "use a larger l0", field="numerics.l0")
        queued = self.store.count("queued")
        if queued + extra_jobs > self.settings.max_queued:
            raise Refused(429, f"{queued} jobs are queued and the service holds at most "
                          f"{self.settings.max_queued} (DROPLAB_MAX_QUEUED): try again when some have run")
