"""Named benchmark runs that are kept between invocations (benchmarks/catheter.py, benchmarks/tate.py).

``--list`` shows the runs, ``--only NAME ...`` remeasures some and keeps the others' rows from the JSON file,
and every row is saved as soon as it is measured, so an interrupted benchmark keeps what it measured.
"""
import argparse
import json
import tempfile


def measure_named_runs(description, names, describe, measure, report, save, out):
    """Parse the command line, measure the selected runs in a scratch directory and return all rows in ``names``
    order (None after --list). ``describe(name)`` is the run's settings as text, ``measure(name, workdir)`` its
    row (with a "name"), ``report(row)`` the line printed after it, ``save(rows)`` writes the JSON file ``out``."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--only", nargs="*", choices=list(names), metavar="NAME",
                        help="names of the runs to (re)measure; the others are kept")
    parser.add_argument("--list", action="store_true", help="list the runs and exit")
    args = parser.parse_args()
    if args.list:
        for name in names:
            print(name, describe(name))
        return None
    previous = json.loads(out.read_text())["runs"] if out.exists() else []
    rows = {r["name"]: r for r in previous if r["name"] in names}
    with tempfile.TemporaryDirectory() as workdir:
        for name in names:
            if args.only is not None and name not in args.only:
                continue
            print(f"{name}: {describe(name)}", flush=True)
            rows[name] = measure(name, workdir)
            print(f"  {report(rows[name])}", flush=True)
            save([rows[n] for n in names if n in rows])
    return [rows[n] for n in names if n in rows]
