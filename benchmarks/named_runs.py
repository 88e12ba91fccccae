"""Named benchmark runs that are kept between invocations (benchmarks/catheter.py, tate.py, pendant_hold.py).

``--list`` shows the runs, ``--only NAME ...`` remeasures some and keeps the others' rows from the JSON file,
``--keep DIR`` keeps the result files in DIR for later diagnostics, and every row is saved as soon as it is
measured, so an interrupted benchmark keeps what it measured.
"""
import argparse
import contextlib
import json
import tempfile
import time

from engine.runner import run_case


MACHINE = {"cores": 2, "note": "shared 2-core machine"}


def timed_run(case, path):
    """Run ``case`` into the result file ``path``: the outcome and the wall time it took (s)."""
    started = time.perf_counter()
    outcome = run_case(case, path)
    return outcome, time.perf_counter() - started


def write_runs(out, rows, **extra):
    """The benchmark's JSON file: the machine, any ``extra`` entries, and the list of ``runs``."""
    out.write_text(json.dumps({"machine": MACHINE, **extra, "runs": rows}, indent=1))


def measure_named_runs(description, names, describe, measure, report, out, plot, save=None):
    """Parse the command line, measure the selected runs in a scratch directory, plot all rows in ``names`` order
    with ``plot(rows, png_path)`` beside ``out`` and return them (None after --list). ``describe(name)`` is the
    run's settings as text, ``measure(name, workdir)`` its row (with a "name"), ``report(row)`` the line printed
    after it; ``save(rows)`` writes the JSON file ``out`` (default: :func:`write_runs`)."""
    save = save or (lambda rows: write_runs(out, rows))
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--only", nargs="*", choices=list(names), metavar="NAME",
                        help="names of the runs to (re)measure; the others are kept")
    parser.add_argument("--list", action="store_true", help="list the runs and exit")
    parser.add_argument("--keep", metavar="DIR", help="write the runs' result files into DIR and keep them "
                        "(default: a scratch directory that is removed at the end)")
    args = parser.parse_args()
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
            rows[name] = measure(name, workdir)
            print(f"  {report(rows[name])}", flush=True)
            save([rows[n] for n in names if n in rows])
    rows = [rows[n] for n in names if n in rows]
    plot(rows, out.with_suffix(".png"))
    return rows
