"""Scale-out on RQ: with ``DROPLAB_QUEUE=redis://...`` jobs go to a Redis queue that ``droplab worker`` processes
on any machine take them from. Every machine must see the same data folder (``DROPLAB_DATA``): the job store
and the result files live there, so progress, cancel and events work as on the embedded backend, and the
job function is the same (:func:`jobs.execute.run_job`).

The workers are RQ ``SimpleWorker`` s (a job runs in the worker process, not in a fork): numba's compiled
kernels stay warm from one job to the next, and the store's heartbeat detects a dead worker whatever killed it.
SIGTERM (or Ctrl-C) to a worker makes its job write a checkpoint and go back in the queue, then the worker
exits; the job resumes on whichever worker takes it next.
"""
import os
import threading

from jobs.execute import run_job, worker_name
from jobs.store import JobStore

QUEUE_NAME = "droplab"
_shutdown = threading.Event()       # set by the worker's warm-shutdown signal; the running job polls it


def _connect(url):
    from redis import Redis
    return Redis.from_url(url)


class RQBackend:
    """Submits job ids to the Redis queue at ``url``; the workers read everything else from the store."""

    name = "redis"

    def __init__(self, store, url):
        from rq import Queue
        self.store, self.url = store, url
        self.redis = _connect(url)
        self.queue = Queue(QUEUE_NAME, connection=self.redis)

    def start(self):
        self.redis.ping()       # a wrong URL or a server that is down fails `droplab serve` at once

    def submit(self, job_id):
        enqueue(self.queue, self.store, self.url, job_id)

    def owns(self, worker) -> bool:
        """RQ workers are watched through their heartbeat only."""
        return False

    def stop(self, grace_s=0.0):
        """The workers are not ours: they go on with the queue."""


def enqueue(queue, store, url, job_id):
    queue.enqueue(run_queued_job, job_id, str(store.data_dir.resolve()), url, job_timeout=-1, result_ttl=3600,
                  failure_ttl=7 * 86400, description=f"droplab job {job_id}")


def run_queued_job(job_id, data_dir, url):
    """The RQ job: claim the stored job (skip it if it is no longer queued: cancelled, or taken) and run it.
    A worker started with its own data folder (where the shared one is mounted on its machine) uses that."""
    store = JobStore(os.environ.get("DROPLAB_DATA") or data_dir)
    job = store.claim(worker_name(), job_id)
    if job is None:
        return "skipped"
    state = run_job(store, job, shutdown=_shutdown.is_set)
    if state == "queued":       # this worker is stopping: the job goes back in the queue for another one
        from rq import Queue
        enqueue(Queue(QUEUE_NAME, connection=_connect(url)), store, url, job_id)
    return state


def work(url, burst=False):
    """Run one RQ worker on the droplab queue until it is stopped (or, with ``burst``, the queue is empty)."""
    from rq import Queue, SimpleWorker

    class DroplabWorker(SimpleWorker):
        def handle_warm_shutdown_request(self):
            _shutdown.set()

        def subscribe(self):
            """RQ's own listens for commands in reads of up to 60 s, and a stopping worker joins that thread without
            a timeout: once the unsubscribe's reply has been read, the next read waits out its 60 s, so a worker could
            take a minute from SIGTERM to exit (a CI run's did, under load). Reads of 1 s here."""
            self.pubsub = self.connection.pubsub()
            self.pubsub.subscribe(**{self.pubsub_channel_name: self.handle_payload})
            handler = getattr(self, "_pubsub_exception_handler", None)     # RQ's own, where this RQ has one
            self.pubsub_thread = self.pubsub.run_in_thread(sleep_time=1.0, daemon=True, exception_handler=handler)

    connection = _connect(url)
    worker = DroplabWorker([Queue(QUEUE_NAME, connection=connection)], connection=connection)
    worker.work(burst=burst, with_scheduler=False)
