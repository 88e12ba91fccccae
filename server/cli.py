"""The ``droplab`` command line: run a case, report a result file, print the spec's JSON Schema, list materials,
serve (API, workers, viewer), run an RQ worker, view a result file, export an HTML replay.

Exit codes: 0 completed, 1 the simulation failed (reason printed, last good frame kept), 2 bad input,
130 interrupted (Ctrl-C; the file is valid and holds the last completed step).
"""
import argparse
import json
import signal
import sys
import time
from pathlib import Path

from engine.io import json_ready
from engine.spec import CaseSpec, SpecError, load_case
from jobs.progress import ProgressBar

EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 1, 2, 130


class StopOnCtrlC:
    """The first Ctrl-C asks the run to stop after the current step (so no frame is half-written);
    a second one aborts at once."""

    def __init__(self):
        self.requested = False

    def __call__(self, signum, frame):
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        print("\ndroplab: stopping after this step (Ctrl-C again to abort)", file=sys.stderr)


def _default_output(case):
    stamp = time.strftime("%Y%m%d-%H%M%S")
    return Path("results") / f"{case.name or case.kind}-{stamp}.h5"


def _print_summary(summary, as_json, stream=sys.stdout):
    if as_json:
        stream.write(json.dumps(json_ready(summary), allow_nan=False) + "\n")
        return
    stream.write(f"case {summary['case']} ({summary['kind']}, {summary['dim']}D): {summary['status']}"
                 f"{' - ' + summary['reason'] if summary.get('reason') else ''}\n")
    wall = summary.get("wall_time_s")
    stream.write(f"  {summary['particles']} particles, {summary['steps']} steps, {summary['sim_time_s']:.4g} s "
                 f"simulated{f' in {wall:.1f} s of wall time' if wall is not None else ''}\n")
    for name, value in summary.get("metrics", {}).items():
        if isinstance(value, list):
            value = f"[{len(value)} values]"
        stream.write(f"  {name}: {value}\n")


def command_run(args):
    try:
        case = load_case(args.case, args.set or [])
    except SpecError as error:
        for line in error.lines:
            print(f"droplab: {line}", file=sys.stderr)
        return EXIT_BAD_INPUT
    output = Path(args.output) if args.output else _default_output(case)
    if output.exists() and not args.overwrite:
        print(f"droplab: {output} exists; pass --overwrite to replace it", file=sys.stderr)
        return EXIT_BAD_INPUT
    if output.suffix.lower() not in (".h5", ".hdf5"):
        print(f"droplab: -o {output}: the result file must end in .h5 or .hdf5", file=sys.stderr)
        return EXIT_BAD_INPUT
    from engine.runner import run_case   # numba compiles on first use: keep `droplab schema` instant

    print(f"droplab: running {case.name} ({case.kind}, {case.numerics.dimension}D, l0 = {case.numerics.l0:g} m) "
          f"-> {output}", file=sys.stderr)
    stopper = StopOnCtrlC()
    previous = signal.signal(signal.SIGINT, stopper)
    try:
        outcome = run_case(case, output, [ProgressBar()], stop_requested=lambda: stopper.requested)
    except OSError as error:
        print(f"droplab: cannot write {output}: {error}", file=sys.stderr)
        return EXIT_FAILED
    finally:
        signal.signal(signal.SIGINT, previous)
    if outcome.status == "failed":
        print(f"droplab: the simulation failed: {outcome.reason}; the last good frame is in {output}",
              file=sys.stderr)
    elif outcome.status == "interrupted":
        print(f"droplab: {outcome.reason}; {output} holds the run up to t = {outcome.summary['sim_time_s']:.4g} s",
              file=sys.stderr)
    _print_summary(outcome.summary, args.json)
    return {"completed": 0, "failed": EXIT_FAILED, "interrupted": EXIT_INTERRUPTED}[outcome.status]


def _summary_of_unfinished(result):
    """What a file whose writer never finished (killed, power cut) can still tell."""
    health = result.health()
    return {"case": result.attrs.get("case_name"), "kind": result.attrs.get("case_kind"),
            "dim": int(result.attrs["dimension"]),
            "particles": len(result.frame(-1)["id"]) if result.frame_count else 0, "steps": len(health["t"]),
            "sim_time_s": float(health["t"][-1]) if len(health["t"]) else 0.0, "wall_time_s": None,
            "status": result.status, "reason": "the writer did not finish this file; frames up to the last "
            "flush are readable", "metrics": {}}


def command_report(args):
    from engine.io.results import ResultFile
    try:
        with ResultFile(args.result) as result:
            summary = result.summary or _summary_of_unfinished(result)
    except (OSError, ValueError, KeyError) as error:
        print(f"droplab: cannot read {args.result}: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    _print_summary(summary, args.json)
    return 0


def command_schema(args):
    print(json.dumps(CaseSpec.model_json_schema(), indent=1))
    return 0


def _table(header, rows):
    """Left-aligned columns, two spaces apart."""
    widths = [max(len(str(row[i])) for row in [header, *rows]) for i in range(len(header))]
    return ["  ".join(str(cell).ljust(width) for cell, width in zip(row, widths)).rstrip() for row in [header, *rows]]


def command_materials(args):
    from engine.spec.library import load_library
    try:
        entries = load_library().describe()
    except SpecError as error:
        for line in error.lines:
            print(f"droplab: {line}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.json:
        print(json.dumps(entries, indent=1))
        return 0
    rows, pairs = [], []
    for e in entries:
        if e["kind"] in ("liquid", "solid"):
            values = [f"{e['values'][f]:g}" if f in e["values"] else "-"
                      for f in ("density", "viscosity", "surface_energy")]
            rows.append([e["key"], e["kind"], e["name"], *values, e["file"]])
        else:
            pairs.append([e["key"], e["kind"], e["name"], f"{e['values']['energy']:g}", e["file"]])
    print("\n".join(_table(["key", "kind", "name", "density kg/m^3", "viscosity Pa s", "surface energy N/m", "file"],
                           rows)))
    print("\npairs:")
    print("\n".join(_table(["materials", "kind", "names", "energy N/m", "file"], pairs)))
    return 0


def command_serve(args):
    from jobs.service import Settings

    settings = Settings()
    if args.data:
        settings.data_dir = Path(args.data)
    if args.workers is not None:
        settings.workers = args.workers
    if args.queue:
        settings.queue = args.queue
    problems = settings.problems()
    submissions = []
    for name in args.submit or []:
        try:
            submissions.append(_shipped_case(name))
        except SpecError as error:
            problems += error.lines
    if problems:
        for line in problems:
            print(f"droplab: {line}", file=sys.stderr)
        return EXIT_BAD_INPUT
    import uvicorn
    from server.app import create_app

    app = create_app(settings)
    store = app.state.service.store
    from jobs.service import Refused
    for case in submissions:
        try:
            job = app.state.service.submit(case)
        except Refused as error:
            print(f"droplab: --submit {case.name}: {error.message}", file=sys.stderr)
            return EXIT_BAD_INPUT
        print(f"droplab: queued {case.name} as job {job['id']}", file=sys.stderr)
    base = f"http://{args.host}:{args.port}"
    viewer = None
    if args.viewer_port:
        from web.viewer import Runs, Viewer
        viewer = Viewer(Runs(store=store), host=args.host, port=args.viewer_port, api_url=base,
                        library=lambda: _material_names(store))
    workers = settings.workers
    backend = (f"{workers} local worker{'s' if workers != 1 else ''}" if settings.queue == "local"
               else f"RQ workers on {settings.queue}")
    print(f"droplab: serving on {base} ({backend}; data in {settings.data_dir})\n  API docs: {base}/docs\n  jobs:     {base}/jobs"
          + (f"\n  viewer:   http://{args.host}:{viewer.server.get_port()}" if viewer else ""), file=sys.stderr,
          flush=True)
    try:
        uvicorn.run(app, host=args.host, port=args.port, log_level=args.log_level, timeout_graceful_shutdown=5)
    finally:
        if viewer is not None:
            viewer.close()
    return 0


def _material_names(store):
    from engine.spec.library import load_library
    names = load_library().names()
    for material in store.materials():
        if material["kind"] in ("liquid", "solid"):
            names[f"{material['kind']}s"] = sorted({*names[f"{material['kind']}s"], material["key"]})
    return names


def command_view(args):
    from web.viewer import Runs, Viewer
    path = Path(args.result)
    if not path.exists():
        print(f"droplab: {path}: no such file", file=sys.stderr)
        return EXIT_BAD_INPUT
    viewer = Viewer(Runs(single_file=path), host=args.host, port=args.port)
    print(f"droplab: viewing {path} at http://{args.host}:{viewer.server.get_port()} (Ctrl-C to stop)",
          file=sys.stderr, flush=True)
    try:
        while True:
            time.sleep(3600)
    finally:
        viewer.close()


def command_export(args):
    from web.export import replay_html
    try:
        html = replay_html(args.result)
    except (OSError, ValueError, KeyError) as error:
        print(f"droplab: cannot read {args.result}: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    output = Path(args.output or Path(args.result).with_suffix(".html"))
    output.write_text(html, encoding="utf-8")
    print(f"droplab: wrote {output} ({len(html) / 1e6:.2f} MB)", file=sys.stderr)
    return 0


def command_worker(args):
    from jobs.rq_backend import work
    from jobs.service import Settings

    settings = Settings()
    url = args.queue or settings.queue
    if not url.startswith(("redis://", "rediss://", "unix://")):
        print("droplab: a worker needs the Redis URL of the queue: --queue redis://HOST:6379/0 or DROPLAB_QUEUE",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    data = Path(args.data) if args.data else settings.data_dir
    import os
    os.environ["DROPLAB_DATA"] = str(data)
    print(f"droplab: worker on {url}, data in {data}", file=sys.stderr, flush=True)
    work(url, burst=args.burst)
    return 0


def _shipped_case(name):
    from engine.spec.library import resolve_materials
    from engine.spec.loading import read_case_file, shipped_cases, validate_case
    cases = shipped_cases()
    if name not in cases:
        raise SpecError([f"--submit {name}: not a shipped case (known: {', '.join(cases)})"])
    return validate_case(resolve_materials(read_case_file(cases[name])))


def parser():
    top = argparse.ArgumentParser(prog="droplab", description="MPS simulation of liquids pushed out of catheters.")
    commands = top.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run a case file")
    run.add_argument("case", help="case file (.yaml, .yml or .json)")
    run.add_argument("-o", "--output", help="result file (.h5); default results/<case>-<time>.h5")
    run.add_argument("--set", action="append", metavar="KEY=VALUE",
                     help="override a field, e.g. --set numerics.l0=2e-4 (repeatable)")
    run.add_argument("--json", action="store_true", help="print the summary as one JSON line last on stdout")
    run.add_argument("--overwrite", action="store_true", help="replace an existing result file")
    run.set_defaults(handler=command_run)
    report = commands.add_parser("report", help="print the summary stored in a result file")
    report.add_argument("result")
    report.add_argument("--json", action="store_true")
    report.set_defaults(handler=command_report)
    schema = commands.add_parser("schema", help="print the JSON Schema of case files")
    schema.set_defaults(handler=command_schema)
    materials = commands.add_parser("materials", help="list the materials library (shipped and DROPLAB_MATERIALS)")
    materials.add_argument("--json", action="store_true", help="print the entries as JSON")
    materials.set_defaults(handler=command_materials)
    serve = commands.add_parser("serve", help="start the service: REST API, job store and workers (docs/service.md)")
    serve.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    serve.add_argument("--port", type=int, default=8000, help="API port (default 8000)")
    serve.add_argument("--data", help="data folder: job store, results, logs (default DROPLAB_DATA or "
                                      "~/.local/share/droplab)")
    serve.add_argument("--workers", type=int, help="local worker processes (default DROPLAB_WORKERS or half the cores)")
    serve.add_argument("--queue", help="'local' (default) or a redis:// URL for RQ workers (DROPLAB_QUEUE)")
    serve.add_argument("--submit", action="append", metavar="CASE", help="queue a shipped case at start (repeatable)")
    serve.add_argument("--log-level", default="info", choices=["critical", "error", "warning", "info", "debug"])
    serve.add_argument("--viewer-port", type=int, default=8080, help="port of the browser viewer (0: none)")
    serve.set_defaults(handler=command_serve)
    worker = commands.add_parser("worker", help="run an RQ worker for a service started with a redis:// queue")
    worker.add_argument("--queue", help="Redis URL (default DROPLAB_QUEUE)")
    worker.add_argument("--data", help="the service's data folder, shared (default DROPLAB_DATA)")
    worker.add_argument("--burst", action="store_true", help="exit when the queue is empty")
    worker.set_defaults(handler=command_worker)
    view = commands.add_parser("view", help="show one result file in the browser viewer")
    view.add_argument("result")
    view.add_argument("--host", default="127.0.0.1")
    view.add_argument("--port", type=int, default=8080, help="viewer port (default 8080)")
    view.set_defaults(handler=command_view)
    export = commands.add_parser("export", help="write a self-contained HTML replay of a result file")
    export.add_argument("result")
    export.add_argument("-o", "--output", help="HTML file (default: the result's name with .html)")
    export.set_defaults(handler=command_export)
    return top


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        return args.handler(args)
    except KeyboardInterrupt:
        print("droplab: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
