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
import tempfile
import time
from pathlib import Path

import h5py

from engine.io import checkpoint
from engine.runner import run_case
from engine.simulate import Observer


MACHINE = {"cores": 2, "note": "shared 2-core machine"}


class WallClock(Observer):
    """The wall time of a run over all its invocations, written beside its result file at every frame (JSON), so
    that a resumed run adds the earlier invocations' time. What a killed invocation spent after its last frame
    is lost: at most one output interval's worth."""

    def __init__(self, path, before=0.0):
        self.path, self.before, self.started = path, before, time.perf_counter()

    def elapsed(self):
        return self.before + time.perf_counter() - self.started

    def on_frame(self, sim):
        self.path.write_text(json.dumps({"wall_time_s": self.elapsed(), "sim_time_s": sim.t}))


def _without_end_time(spec):
    return {**spec, "numerics": {k: v for k, v in spec["numerics"].items() if k != "end_time"}}


class RunFolder:
    """Where a benchmark's runs write their result files (NAME.h5), and whether a run goes on from the checkpoint
    that an unfinished earlier invocation left there. A resumed run must be the same case; only its end time may
    have grown (the file keeps the first invocation's spec)."""

    def __init__(self, path, resume=False):
        self.path, self.resume = Path(path), resume

    def run(self, case, name):
        """Run ``case`` into NAME.h5: the outcome and the wall time it took over all invocations (s)."""
        path, clock_path = self.path / f"{name}.h5", self.path / f"{name}.wall.json"
        saved = checkpoint.read(path) if self.resume else None
        before = 0.0
        if saved is not None:
            with h5py.File(path, "r", libver="latest", swmr=True) as f:
                stored = json.loads(f["spec"][()])
            if _without_end_time(stored) != _without_end_time(json.loads(case.model_dump_json())):
                raise SystemExit(f"{path} holds another case than {name}'s: remove it or leave out --resume")
            if clock_path.exists():
                before = json.loads(clock_path.read_text())["wall_time_s"]
            else:
                print(f"  warning: no {clock_path.name}: the earlier invocations' wall time is not counted", flush=True)
            print(f"  resuming {name} at t = {saved.time:.4g} s after {before:.0f} s of wall time", flush=True)
        clock = WallClock(clock_path, before)
        outcome = run_case(case, path, observers=[clock], resume=saved or False)
        return outcome, clock.elapsed()


def write_runs(out, rows, **extra):
    """The benchmark's JSON file: the machine, any ``extra`` entries, and the list of ``runs``."""
    out.write_text(json.dumps({"machine": MACHINE, **extra, "runs": rows}, indent=1))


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
            rows[name] = measure(name, RunFolder(workdir, args.resume))
            print(f"  {report(rows[name])}", flush=True)
            save([rows[n] for n in names if n in rows])
    rows = [rows[n] for n in names if n in rows]
    plot(rows, out.with_suffix(".png"))
    return rows
