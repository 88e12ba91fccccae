"""The job function: run one stored job through the engine, reporting to the store. Both backends call it.

It never raises for anything the job itself did wrong: a numerical failure, a full disk, a permission error
or a bug all end the job ``failed`` with the reason, and the log and the result file keep what was done.
A cancel ends it ``cancelled`` within one output interval (the check is on every step); a shutdown of the
service puts it back in the queue, and the next run resumes from the checkpoint in its result file.
"""
import os
import socket
import threading
import time
import traceback

from engine.io import checkpoint
from engine.simulate import Observer
from engine.spec import SpecError
from engine.spec.loading import validate_stored_case
from jobs.progress import ProgressBar     # the CLI's progress lines are the job's log

HEARTBEAT_S = 2.0        # how often a running job says it is alive, whatever the engine is doing
REPORT_S = 0.5           # how often progress figures go to the store (and the cancel flag is read)


def worker_name() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


class JobReporter(Observer):
    """Progress, events and the stop flag (a cancel, or the job given to another worker) between the time loop
    and the store."""

    def __init__(self, store, job_id, worker):
        self.store, self.job_id, self.worker = store, job_id, worker
        self.stop = False
        self.last_report = 0.0

    def on_start(self, sim):
        self.started = time.perf_counter()
        self.start_steps, self.start_t = sim.steps, sim.t
        self.end = sim.numerics.end_time
        self.wanted_drops = getattr(sim.case, "stop_after_drops", None)
        job = self.store.get(self.job_id)
        self.drops = job["drops"] if job else 0     # a resumed job keeps the drops before its checkpoint

    def on_step(self, sim, health):
        now = time.perf_counter()
        if now - self.last_report >= REPORT_S:
            self.last_report = now
            self.report(sim)

    def on_event(self, sim, event):
        self.store.add_event(self.job_id, event)
        self.drops += event["kind"] == "detachment"
        self.report(sim)

    def report(self, sim):
        elapsed = time.perf_counter() - self.started
        fraction = min(1.0, sim.t / self.end)
        if self.wanted_drops:
            fraction = max(fraction, min(1.0, self.drops / self.wanted_drops))
        done = (sim.t - self.start_t) / self.end
        rate = (sim.steps - self.start_steps) / elapsed if elapsed > 0 else None
        eta = elapsed * (1 - fraction) / done if done > 0 else None
        self.stop |= self.store.report_progress(self.job_id, self.worker, progress=fraction,
                                                sim_time_s=float(sim.t), steps=int(sim.steps), steps_per_s=rate,
                                                eta_s=eta)


class Heartbeat(threading.Thread):
    """Keeps the job's heartbeat fresh while numba compiles or a long step runs; reads the stop flag too."""

    def __init__(self, store, job_id, reporter):
        super().__init__(daemon=True, name=f"heartbeat-{job_id}")
        self.store, self.job_id, self.reporter = store, job_id, reporter
        self.done = threading.Event()

    def run(self):
        while not self.done.wait(HEARTBEAT_S):
            try:
                self.reporter.stop |= self.store.report_progress(self.job_id, self.reporter.worker)
            except Exception:       # a locked or briefly unreachable store: try again at the next beat
                pass


def run_job(store, job, shutdown=lambda: False) -> str:
    """Run a job already claimed (state running); returns its final state (or 'queued' after a shutdown)."""
    job_id = job["id"]
    log = open(store.log_path(job_id), "a", encoding="utf-8", buffering=1)
    try:
        return _run(store, job, log, shutdown)
    finally:
        log.close()


def _run(store, job, log, shutdown):
    from engine.runner import run_case

    job_id, worker = job["id"], job["worker"]
    stamp = time.strftime("%Y-%m-%d %H:%M:%S")
    log.write(f"{stamp} job {job_id} attempt {job['attempts']} on {worker}\n")
    try:
        case = validate_stored_case(job["spec"])
    except SpecError as error:      # the stored spec was valid when submitted: only a code change can do this
        reason = "the stored spec no longer validates: " + "; ".join(error.lines)
        log.write(reason + "\n")
        store.finish(job_id, "failed", reason, worker=worker)
        return "failed"
    output = store.result_path(job_id)
    saved = checkpoint.read(output) if output.exists() else None
    if saved is not None:       # the events after the checkpoint come again
        store.keep_events(job_id, saved.counts["events"])
        log.write(f"resuming from the checkpoint at t = {saved.time:.6g} s\n")
    reporter = JobReporter(store, job_id, worker)
    heartbeat = Heartbeat(store, job_id, reporter)
    heartbeat.start()
    try:
        outcome = run_case(case, output, [reporter, ProgressBar(stream=log)],
                           stop_requested=lambda: reporter.stop or shutdown(), resume=saved or False)
    except OSError as error:
        reason = f"cannot write the result file: {error.strerror or error} ({error.filename or output.name})"
        log.write(reason + "\n")
        store.finish(job_id, "failed", reason, worker=worker)
        return "failed"
    except Exception as error:      # a bug: the job fails with its reason, the worker lives on
        log.write(traceback.format_exc())
        reason = f"internal error: {type(error).__name__}: {error}"
        store.finish(job_id, "failed", reason, worker=worker)
        return "failed"
    finally:
        heartbeat.done.set()
        heartbeat.join()
    summary = outcome.summary
    store.report_progress(job_id, worker, sim_time_s=float(summary["sim_time_s"]), steps=int(summary["steps"]))
    now = store.get(job_id)
    if outcome.status == "completed":
        state, reason = "succeeded", outcome.reason
    elif outcome.status == "failed":
        state, reason = "failed", outcome.reason
    elif now is not None and now["cancel_requested"]:
        state, reason = "cancelled", f"cancelled at t = {summary['sim_time_s']:.4g} s"
    elif shutdown():
        state, reason = "queued", f"the service stopped at t = {summary['sim_time_s']:.4g} s; it resumes from there"
        summary = None
    else:
        log.write(f"job {job_id} was given to another worker; this one ({worker}) stopped\n")
        return "lost"
    store.finish(job_id, state, reason, summary, worker=worker)
    log.write(f"{time.strftime('%Y-%m-%d %H:%M:%S')} job {job_id} {state}{': ' + reason if reason else ''}\n")
    return state


