"""The job store: one SQLite file in the data folder holding jobs, their events, user materials and comparisons.

Every process of the service (the API, the local workers, RQ workers on machines that share the data folder)
opens the same file; each call is one short transaction (``BEGIN IMMEDIATE`` where it changes several rows),
so no process ever sees a half-written job. A worker's updates name the worker: once a job has been given to
another worker (its first one was judged lost), the first one's updates change nothing and tell it to stop.
Time stamps are Unix seconds (UTC). A job's life: ``queued -> running -> succeeded | failed | cancelled``,
and ``running -> queued`` again when the service stops under it (it then resumes from its last checkpoint).
"""
import json
import os
import sqlite3
import time
import uuid
from pathlib import Path

from engine.io import json_ready

STATES = ("queued", "running", "succeeded", "failed", "cancelled")
FINAL_STATES = ("succeeded", "failed", "cancelled")

_SCHEMA = """
CREATE TABLE IF NOT EXISTS jobs (
    id TEXT PRIMARY KEY,
    created REAL NOT NULL,
    updated REAL NOT NULL,
    state TEXT NOT NULL,
    case_name TEXT,
    kind TEXT NOT NULL,
    spec TEXT NOT NULL,
    particles_estimate INTEGER NOT NULL,
    comparison_id TEXT,
    variant TEXT,
    progress REAL NOT NULL DEFAULT 0,
    sim_time_s REAL NOT NULL DEFAULT 0,
    end_time_s REAL NOT NULL,
    steps INTEGER NOT NULL DEFAULT 0,
    steps_per_s REAL,
    eta_s REAL,
    drops INTEGER NOT NULL DEFAULT 0,
    started REAL,
    finished REAL,
    reason TEXT NOT NULL DEFAULT '',
    summary TEXT,
    worker TEXT,
    heartbeat REAL,
    attempts INTEGER NOT NULL DEFAULT 0,
    cancel_requested INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX IF NOT EXISTS jobs_state ON jobs (state, created);
CREATE TABLE IF NOT EXISTS events (
    job_id TEXT NOT NULL,
    seq INTEGER NOT NULL,
    event TEXT NOT NULL,
    PRIMARY KEY (job_id, seq)
);
CREATE TABLE IF NOT EXISTS materials (
    key TEXT PRIMARY KEY,
    kind TEXT NOT NULL,
    data TEXT NOT NULL,
    created REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS comparisons (
    id TEXT PRIMARY KEY,
    created REAL NOT NULL,
    case_name TEXT,
    field TEXT NOT NULL,
    description TEXT NOT NULL DEFAULT ''
);
"""

_PROGRESS_FIELDS = ("progress", "sim_time_s", "steps", "steps_per_s", "eta_s", "drops")


class JobStore:
    """Access to the store in ``data_dir``; cheap to create, one per process (connections are per call)."""

    def __init__(self, data_dir, journal_mode=None):
        self.data_dir = Path(data_dir)
        self.data_dir.mkdir(parents=True, exist_ok=True)
        self.results_dir.mkdir(exist_ok=True)
        self.logs_dir.mkdir(exist_ok=True)
        self.path = self.data_dir / "droplab.sqlite"
        # WAL lets readers and one writer work at once; it needs every process on one host. A data folder
        # shared between machines needs DROPLAB_SQLITE_JOURNAL=delete (and a filesystem with working locks).
        self.journal_mode = (journal_mode or os.environ.get("DROPLAB_SQLITE_JOURNAL", "wal")).lower()
        with self._connect() as db:
            db.execute(f"PRAGMA journal_mode={self.journal_mode}")
            db.executescript(_SCHEMA)

    @property
    def results_dir(self) -> Path:
        return self.data_dir / "results"

    @property
    def logs_dir(self) -> Path:
        return self.data_dir / "logs"

    def result_path(self, job_id) -> Path:
        return self.results_dir / f"{job_id}.h5"

    def log_path(self, job_id) -> Path:
        return self.logs_dir / f"{job_id}.log"

    def _connect(self, transaction=False):
        db = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
        db.row_factory = sqlite3.Row
        db.execute("PRAGMA busy_timeout = 30000")
        return _Closing(db, transaction)

    # ---- jobs -----------------------------------------------------------------------------------
    def submit(self, case, comparison_id=None, variant=None) -> dict:
        """Queue a validated case (an engine.spec case model); returns the new job."""
        now = time.time()
        job_id = uuid.uuid4().hex[:12]
        with self._connect() as db:
            db.execute("INSERT INTO jobs (id, created, updated, state, case_name, kind, spec, particles_estimate, "
                       "comparison_id, variant, end_time_s) VALUES (?, ?, ?, 'queued', ?, ?, ?, ?, ?, ?, ?)",
                       (job_id, now, now, case.name, case.kind, case.model_dump_json(), case.estimate_particles(),
                        comparison_id, variant, case.numerics.end_time))
        return self.get(job_id)

    def get(self, job_id) -> dict | None:
        with self._connect() as db:
            row = db.execute("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return _job(row) if row else None

    def query(self, state=None, kind=None, case_name=None, comparison_id=None, limit=50, offset=0):
        """Jobs newest first, filtered; returns (jobs, total count of the filter)."""
        where, args = [], []
        for column, value in (("state", state), ("kind", kind), ("case_name", case_name),
                              ("comparison_id", comparison_id)):
            if value is not None:
                where.append(f"{column} = ?")
                args.append(value)
        clause = f" WHERE {' AND '.join(where)}" if where else ""
        with self._connect() as db:
            total = db.execute(f"SELECT COUNT(*) FROM jobs{clause}", args).fetchone()[0]
            rows = db.execute(f"SELECT * FROM jobs{clause} ORDER BY created DESC, id LIMIT ? OFFSET ?",
                              [*args, limit, offset]).fetchall()
        return [_job(row) for row in rows], total

    def count(self, state) -> int:
        with self._connect() as db:
            return db.execute("SELECT COUNT(*) FROM jobs WHERE state = ?", (state,)).fetchone()[0]

    def claim(self, worker, job_id=None) -> dict | None:
        """Mark the oldest queued job (or ``job_id`` if it is queued) running for ``worker``; None if none."""
        now = time.time()
        with self._connect() as db:
            if job_id is None:
                row = db.execute("UPDATE jobs SET state = 'running', worker = ?, heartbeat = ?, updated = ?, "
                                 "started = COALESCE(started, ?), attempts = attempts + 1 WHERE id = "
                                 "(SELECT id FROM jobs WHERE state = 'queued' ORDER BY created, id LIMIT 1) "
                                 "AND state = 'queued' RETURNING *", (worker, now, now, now)).fetchone()
            else:
                row = db.execute("UPDATE jobs SET state = 'running', worker = ?, heartbeat = ?, updated = ?, "
                                 "started = COALESCE(started, ?), attempts = attempts + 1 "
                                 "WHERE id = ? AND state = 'queued' RETURNING *",
                                 (worker, now, now, now, job_id)).fetchone()
        return _job(row) if row else None

    def report_progress(self, job_id, worker, **values) -> bool:
        """Store progress figures and the heartbeat of ``worker``'s job; returns whether the worker must stop
        (a cancel was asked for, or the job is no longer running on this worker)."""
        assert set(values) <= set(_PROGRESS_FIELDS), values
        now = time.time()
        sets = ", ".join(f"{name} = ?" for name in values)
        with self._connect() as db:
            row = db.execute(f"UPDATE jobs SET {sets}{', ' if sets else ''}heartbeat = ?, updated = ? WHERE id = ? "
                             "AND state = 'running' AND worker = ? RETURNING cancel_requested",
                             (*values.values(), now, now, job_id, worker)).fetchone()
        return row is None or bool(row[0])

    def add_event(self, job_id, event: dict):
        """Append an engine event, stored as strict JSON (numpy values as numbers, NaN as null)."""
        stored = json.dumps(json_ready(event), allow_nan=False)
        with self._connect(transaction=True) as db:
            db.execute("INSERT INTO events (job_id, seq, event) VALUES (?, (SELECT COALESCE(MAX(seq), -1) + 1 "
                       "FROM events WHERE job_id = ?), ?)", (job_id, job_id, stored))
            if event.get("kind") == "detachment":
                db.execute("UPDATE jobs SET drops = drops + 1 WHERE id = ?", (job_id,))

    def events(self, job_id, after=-1) -> list[dict]:
        """Events with a sequence number above ``after``, each with its ``seq``."""
        with self._connect() as db:
            rows = db.execute("SELECT seq, event FROM events WHERE job_id = ? AND seq > ? ORDER BY seq",
                              (job_id, after)).fetchall()
        return [{"seq": row["seq"], **json.loads(row["event"])} for row in rows]

    def keep_events(self, job_id, count):
        """Keep a job's first ``count`` events (those before the checkpoint a resumed run starts from)."""
        with self._connect(transaction=True) as db:
            db.execute("DELETE FROM events WHERE job_id = ? AND seq >= ?", (job_id, count))
            db.execute("UPDATE jobs SET drops = (SELECT COUNT(*) FROM events WHERE job_id = ? AND "
                       "json_extract(event, '$.kind') = 'detachment') WHERE id = ?", (job_id, job_id))

    def finish(self, job_id, state, reason="", summary=None, worker=None):
        """Give a running job its final state (or ``queued`` to run it again); False if it was not running
        (or, with ``worker``, not running on that worker). The summary is stored as strict JSON: a figure that
        could not be measured (NaN) becomes null, so the API can always serve it."""
        assert state in STATES
        now = time.time()
        final = state in FINAL_STATES
        stored = None if summary is None else json.dumps(json_ready(summary), allow_nan=False)
        with self._connect() as db:
            cursor = db.execute(
                "UPDATE jobs SET state = ?, reason = ?, summary = COALESCE(?, summary), updated = ?, "
                "finished = CASE WHEN ? THEN ? ELSE NULL END, worker = CASE WHEN ? THEN worker ELSE NULL END, "
                "progress = CASE WHEN ? = 'succeeded' THEN 1.0 ELSE progress END "
                "WHERE id = ? AND state = 'running' AND (? IS NULL OR worker = ?)",
                (state, reason, stored, now, final, now, final, state,
                 job_id, worker, worker))
        return cursor.rowcount == 1

    def request_cancel(self, job_id) -> dict | None:
        """Cancel a queued job at once; ask a running one to stop (its worker ends it within an output interval)."""
        now = time.time()
        with self._connect(transaction=True) as db:
            db.execute("UPDATE jobs SET state = 'cancelled', reason = 'cancelled before it started', "
                       "finished = ?, updated = ? WHERE id = ? AND state = 'queued'", (now, now, job_id))
            db.execute("UPDATE jobs SET cancel_requested = 1, updated = ? WHERE id = ? AND state = 'running'",
                       (now, job_id))
        return self.get(job_id)

    def delete(self, job_id):
        with self._connect(transaction=True) as db:
            db.execute("DELETE FROM events WHERE job_id = ?", (job_id,))
            db.execute("DELETE FROM jobs WHERE id = ?", (job_id,))

    def running(self) -> list[dict]:
        return self.query(state="running", limit=10_000)[0]

    # ---- user materials ---------------------------------------------------------------------------
    def add_material(self, key, kind, data):
        with self._connect() as db:
            db.execute("INSERT INTO materials (key, kind, data, created) VALUES (?, ?, ?, ?)",
                       (key, kind, json.dumps(data), time.time()))

    def materials(self) -> list[dict]:
        with self._connect() as db:
            rows = db.execute("SELECT key, kind, data FROM materials ORDER BY key").fetchall()
        return [{"key": row["key"], "kind": row["kind"], "values": json.loads(row["data"])} for row in rows]

    def delete_material(self, key) -> bool:
        with self._connect() as db:
            return db.execute("DELETE FROM materials WHERE key = ?", (key,)).rowcount == 1

    # ---- comparisons ------------------------------------------------------------------------------
    def add_comparison(self, case_name, field, description="") -> str:
        comparison_id = uuid.uuid4().hex[:12]
        with self._connect() as db:
            db.execute("INSERT INTO comparisons (id, created, case_name, field, description) VALUES (?, ?, ?, ?, ?)",
                       (comparison_id, time.time(), case_name, field, description))
        return comparison_id

    def comparison(self, comparison_id) -> dict | None:
        with self._connect() as db:
            row = db.execute("SELECT * FROM comparisons WHERE id = ?", (comparison_id,)).fetchone()
        return dict(row) if row else None


class _Closing:
    """``with`` for a connection that also closes it (sqlite3's own context manager only commits); with
    ``transaction``, the block is one transaction, committed at its end or rolled back on an error."""

    def __init__(self, db, transaction):
        self.db, self.transaction = db, transaction

    def __enter__(self):
        if self.transaction:
            self.db.execute("BEGIN IMMEDIATE")
        return self.db

    def __exit__(self, kind, error, trace):
        try:
            if self.transaction:
                self.db.execute("COMMIT" if kind is None else "ROLLBACK")
        finally:
            self.db.close()


def _job(row) -> dict:
    job = dict(row)
    job["spec"] = json.loads(job["spec"])
    job["summary"] = json.loads(job["summary"]) if job["summary"] else None
    job["cancel_requested"] = bool(job["cancel_requested"])
    return job
