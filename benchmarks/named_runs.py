"""Named benchmark runs that are kept between invocations (benchmarks/catheter.py, tate.py, pendant_hold.py).

``--list`` shows the runs, ``--only NAME ...`` remeasures some and keeps the others' rows from the JSON file,
``--keep DIR`` keeps the result files in DIR for later diagnostics, and every row is saved as soon as it is
measured, so an interrupted benchmark keeps what it measured. With ``--keep DIR --resume`` a run that an earlier
invocation left unfinished in DIR goes on from its last checkpoint (engine/io/checkpoint.py), and its wall time
adds up over the invocations: a run longer than a session can be measured in parts.
"""
import argparse
import contextlib
import json
import os
import subprocess
import tempfile
import time
from pathlib import Path

import h5py

from engine.io import checkpoint, json_ready
from engine.runner import run_case
from engine.simulate import Observer


MACHINE = {"cores": 2, "note": "shared 2-core machine"}
ROOT = Path(__file__).resolve().parents[1]


UNFINISHED = ("running", "interrupted")      # result-file statuses of a run that can go on (killed, Ctrl-C)


def _build():
    """The commit the benchmark runs (with '+dirty' for uncommitted changes), or 'unknown' outside git."""
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                                cwd=ROOT, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                               text=True, cwd=ROOT, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return commit + ("+dirty" if dirty else "")


class WallClock(Observer):
    """A run's wall time and its time split over all its invocations ("parts"), written beside its result file at
    every frame, so that a resumed run adds the earlier parts. What a killed part spent after its last frame is
    lost: at most one output interval's worth."""

    def __init__(self, path, earlier=None):
        earlier = earlier or {"wall_time_s": 0.0, "timing_s": {}, "parts": []}
        self.path, self.earlier, self.started = path, earlier, time.perf_counter()
        self.parts = earlier["parts"] + [{"build": _build(), "wall_time_s": 0.0}]
        self.timing = None      # the time split over all parts (s); None where an earlier part's is unknown

    def elapsed(self):
        return self.earlier["wall_time_s"] + time.perf_counter() - self.started

    def _record(self, sim):
        self.parts[-1]["wall_time_s"] = time.perf_counter() - self.started
        before = self.earlier.get("timing_s")
        self.timing = None if before is None else {part: before.get(part, 0.0) + seconds
                                                   for part, seconds in sim.timers.total.items()}
        state = {"wall_time_s": self.elapsed(), "sim_time_s": sim.t, "timing_s": self.timing, "parts": self.parts}
        scratch = self.path.with_suffix(".tmp")
        scratch.write_text(json.dumps(state))
        os.replace(scratch, self.path)

    def on_frame(self, sim):
        self._record(sim)

    def on_finish(self, sim, status, reason):
        self._record(sim)


def _without_end_time(spec):
    return {**spec, "numerics": {k: v for k, v in spec["numerics"].items() if k != "end_time"}}


class RunFolder:
    """Where a benchmark's runs write their result files (NAME.h5), and whether a run goes on from the checkpoint
    that an unfinished earlier invocation left there. A resumed run must be the same case; only its end time may
    grow (the file keeps the first part's spec). Its summary's wall time, time split (None where an earlier
    part's is unknown) and ``parts`` (the build and wall time of each invocation) cover all parts."""

    def __init__(self, path, resume=False):
        self.path, self.resume = Path(path), resume

    def run(self, case, name):
        """Run ``case`` into NAME.h5: the outcome and the wall time it took over all parts (s)."""
        path, clock_path = self.path / f"{name}.h5", self.path / f"{name}.wall.json"
        status, stored = _stored(path)
        saved, earlier = None, None
        if status in UNFINISHED and not self.resume:
            raise SystemExit(f"{path} holds an unfinished run: add --resume to go on with it, or remove it")
        if self.resume and status in UNFINISHED:
            saved = checkpoint.read(path)
        if self.resume and saved is None:
            print(f"  {name}: {'no unfinished run with a checkpoint' if status is None else 'the run is ' + status}"
                  f" in {path}: starting over", flush=True)
        if saved is not None:
            if _without_end_time(stored) != _without_end_time(json.loads(case.model_dump_json())):
                raise SystemExit(f"{path} holds another case than {name}'s: remove it to start over")
            if case.numerics.end_time <= saved.time:
                raise SystemExit(f"{name}: numerics.end_time = {case.numerics.end_time} s is not after the "
                                 f"checkpoint's t = {saved.time:.6g} s")
            earlier = json.loads(clock_path.read_text()) if clock_path.exists() else None
            interval = case.numerics.output_interval
            if earlier is None or abs(earlier["sim_time_s"] - saved.time) > interval * (1 + 1e-9):
                raise SystemExit(f"{clock_path} is missing or not at the checkpoint's t = {saved.time:.6g} s: the "
                                 "earlier parts' wall time is unknown; remove the files to start over")
            earlier.setdefault("parts", [{"build": "unknown", "wall_time_s": earlier["wall_time_s"]}])
            print(f"  resuming {name} at t = {saved.time:.4g} s after {earlier['wall_time_s']:.0f} s of wall time",
                  flush=True)
        clock = WallClock(clock_path, earlier)
        outcome = run_case(case, path, observers=[clock], resume=saved or False)
        outcome.summary.update({"wall_time_s": clock.elapsed(), "timing_s": clock.timing, "parts": clock.parts})
        return outcome, clock.elapsed()


def _stored(path):
    """A result file's status and spec, or (None, None) where there is no readable one."""
    try:
        with h5py.File(path, "r", libver="latest", swmr=True) as f:
            return str(f.attrs["status"]), json.loads(f["spec"][()])
    except (OSError, KeyError):
        return None, None


def write_runs(out, rows, **extra):
    """The benchmark's JSON file: the machine, any ``extra`` entries, and the list of ``runs`` (strict JSON: a
    figure that could not be measured, NaN, is null)."""
    out.write_text(json.dumps(json_ready({"machine": MACHINE, **extra, "runs": rows}), indent=1, allow_nan=False))


def measure_named_runs(description, names, describe, measure, report, out, plot, save=None):
    """Parse the command line, measure the selected runs, plot all rows in ``names`` order with
    ``plot(rows, png_path)`` beside ``out`` and return them (None after --list). ``describe(name)`` is the run's
    settings as text, ``measure(name, folder)`` its row (with a "name"), made with ``folder.run(case, name)``
    (:class:`RunFolder`), ``report(row)`` the line printed after it; ``save(rows)`` writes the JSON file ``out``
    (default: :func:`write_runs`)."""
    save = save or (lambda rows: write_runs(out, rows))
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--only", nargs="*", choices=list(names), metavar="NAME",
                        help="names of the runs to (re)measure; the others are kept")
    parser.add_argument("--list", action="store_true", help="list the runs and exit")
    parser.add_argument("--keep", metavar="DIR", help="write the runs' result files into DIR and keep them "
                        "(default: a scratch directory that is removed at the end)")
    parser.add_argument("--resume", action="store_true", help="with --keep: a run left unfinished in DIR goes on "
                        "from its last checkpoint, its wall time added to the earlier invocations'")
    args = parser.parse_args()
    if args.resume and not args.keep:
        parser.error("--resume needs --keep DIR, the folder that holds the unfinished runs")
    if args.list:
        for name in names:
            print(name, describe(name))
        return None
    previous = json.loads(out.read_text())["runs"] if out.exists() else []
    rows = {r["name"]: r for r in previous if r["name"] in names}
    with (contextlib.nullcontext(args.keep) if args.keep else tempfile.TemporaryDirectory()) as workdir:
        for name in names:
            if args.only is not None and name not in args.only:
                continue
            print(f"{name}: {describe(name)}", flush=True)
            row = measure(name, RunFolder(workdir, args.resume))
            if row.get("status") == "interrupted":
                print(f"  {name} interrupted at t = {row.get('sim_time_s', 0):.4g} s: its row is not saved"
                      + (f"; go on with --keep {args.keep} --resume" if args.keep else ""), flush=True)
                break
            rows[name] = row
            print(f"  {report(rows[name])}", flush=True)
            save([rows[n] for n in names if n in rows])
    rows = [rows[n] for n in names if n in rows]
    plot(rows, out.with_suffix(".png"))
    return rows
