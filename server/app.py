"""The REST API (FastAPI): materials, cases, jobs, events, results and comparisons. See docs/service.md.

Every error answers ``{"error": {"status", "title", "detail", "problems": [{"field", "message"}]}}``.
With ``DROPLAB_TOKEN`` set, every POST and DELETE needs ``Authorization: Bearer <token>``. File paths
never come from a request: results and logs are named by job id inside the data folder.
"""
import asyncio
import copy
import csv
import hmac
import io
import json
import os
import sqlite3
from contextlib import asynccontextmanager
from importlib.metadata import PackageNotFoundError, version
from typing import Any

from fastapi import Depends, FastAPI, HTTPException, Query, Request, Response
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, PlainTextResponse, StreamingResponse
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from starlette.concurrency import run_in_threadpool

from engine.spec import SpecError
from engine.spec.cases import CASE_KINDS, CaseSpec
from engine.spec.library import load_library, resolve_materials
from engine.spec.loading import read_case_file, set_fields, shipped_cases, validate_case, validate_stored_case
from jobs.service import JobService, Refused, Settings
from jobs.store import FINAL_STATES
from server.models import (CaseKindOut, CaseOut, ComparisonIn, ComparisonOut, ComparisonRow, ErrorResponse,
                           EventOut, JobDetail, JobList, JobOut, JobState, JobSubmit, MaterialIn, MaterialOut,
                           ServiceInfo)

MAX_BODY_BYTES = 1 << 20
ERRORS = {status: {"model": ErrorResponse} for status in (400, 401, 404, 409, 413, 422, 429, 503)}


class ApiError(Exception):
    def __init__(self, status, title, detail, problems=()):
        self.status, self.title, self.detail, self.problems = status, title, detail, list(problems)


def _error(status, title, detail, problems=()):
    return JSONResponse({"error": {"status": status, "title": title, "detail": detail,
                                   "problems": [dict(p) for p in problems]}}, status_code=status)


def _spec_problems(error: SpecError):
    """SpecError lines ('field: message') as problems."""
    problems = []
    for line in error.lines:
        field, sep, message = line.partition(": ")
        plain = sep and " " not in field
        problems.append({"field": field if plain else None, "message": message if plain else line})
    return problems


class BodyLimit:
    """Refuses request bodies above ``limit`` bytes (413) before they are read whole."""

    def __init__(self, app, limit):
        self.app, self.limit = app, limit

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        length = dict(scope["headers"]).get(b"content-length")
        if length is not None:
            if length.isdigit() and int(length) > self.limit:
                return await self._refuse(scope, receive, send)
            return await self.app(scope, receive, send)
        # no length announced (chunked): read it here, up to the limit, and hand the app what was read
        messages, seen = [], 0
        while True:
            message = await receive()
            messages.append(message)
            seen += len(message.get("body", b""))
            if seen > self.limit:
                return await self._refuse(scope, receive, send)
            if message["type"] != "http.request" or not message.get("more_body"):
                break

        async def replay():
            return messages.pop(0) if messages else await receive()
        await self.app(scope, replay, send)

    async def _refuse(self, scope, receive, send):
        response = _error(413, "request too large", f"request bodies are limited to {self.limit} bytes")
        await response(scope, receive, send)


def create_app(settings: Settings | None = None, start_service=True) -> FastAPI:
    settings = settings or Settings()
    service = JobService(settings)
    store = service.store
    token = os.environ.get("DROPLAB_TOKEN") or None

    @asynccontextmanager
    async def lifespan(app):
        if start_service:
            await run_in_threadpool(service.start)
        yield
        if start_service:
            await run_in_threadpool(service.stop)

    app = FastAPI(title="droplab", version=_version(), lifespan=lifespan,
                  description="MPS simulation of liquids pushed out of catheters: submit runs, follow them, "
                              "download results, compare materials. All quantities are SI.")
    app.state.service = service
    app.add_middleware(BodyLimit, limit=MAX_BODY_BYTES)
    bearer = HTTPBearer(auto_error=False)

    def require_token(credentials: HTTPAuthorizationCredentials | None = Depends(bearer)):
        if token is None:
            return
        if credentials is None or not hmac.compare_digest(credentials.credentials.encode(), token.encode()):
            raise ApiError(401, "unauthorised", "this route needs 'Authorization: Bearer <token>' "
                                                "(the service's DROPLAB_TOKEN)")

    guarded = [Depends(require_token)]

    @app.exception_handler(ApiError)
    async def api_error(request, error: ApiError):
        return _error(error.status, error.title, error.detail, error.problems)

    @app.exception_handler(HTTPException)
    async def http_error(request, error: HTTPException):
        return _error(error.status_code, "error", str(error.detail))

    @app.exception_handler(404)
    async def not_found(request, error):
        return _error(404, "not found", f"no route {request.method} {request.url.path}")

    @app.exception_handler(405)
    async def not_allowed(request, error):
        return _error(405, "method not allowed", f"{request.method} is not allowed on {request.url.path}")

    @app.exception_handler(RequestValidationError)
    async def invalid_request(request, error: RequestValidationError):
        problems = []
        for item in error.errors():
            loc = [str(part) for part in item["loc"] if part not in ("body",)]
            problems.append({"field": ".".join(loc) or None, "message": item["msg"]})
        return _error(422, "invalid request", "the request does not match its schema", problems)

    # ---- helpers --------------------------------------------------------------------------------
    def library():
        lib = load_library()
        problems = []
        for material in store.materials():
            values = material["values"]
            where = f"user material {material['key']}"
            problems += (lib.add_material(material["key"], values, where) if material["kind"] in ("liquid", "solid")
                         else lib.add_pair(values, where))
        return lib

    def case_data(name):
        cases = shipped_cases()
        if name not in cases:
            raise ApiError(404, "unknown case", f"no shipped case {name!r}",
                           [{"field": "case", "message": f"known cases: {', '.join(cases)}"}])
        return read_case_file(cases[name])

    def build_case(data, overrides, lib, where=""):
        """Whole-field overrides first (so that ``liquid: water`` swaps a material before the library is read),
        then the library, then dotted overrides (so that ``liquid.viscosity`` changes a library liquid)."""
        whole = {key: value for key, value in overrides.items() if "." not in key}
        dotted = {key: value for key, value in overrides.items() if "." in key}
        try:
            _override(data, whole)
            resolve_materials(data, lib)
            _override(data, dotted)
            return validate_case(data)
        except SpecError as error:
            raise ApiError(422, "invalid spec", f"the spec{where} is not valid", _spec_problems(error)) from None

    def refused(error: Refused):
        return ApiError(error.status, "refused", error.message, [{"field": error.field, "message": error.message}])

    def check_limits(case, count=1):
        try:
            service.check_limits(case, count)
        except Refused as error:
            raise refused(error) from None

    def submit_case(case, comparison_id=None, variant=None):
        try:
            return service.submit(case, comparison_id, variant)
        except Refused as error:        # the queue filled up since the check, or its server is down
            raise refused(error) from None

    def job_or_404(job_id):
        job = store.get(job_id)
        if job is None:
            raise ApiError(404, "unknown job", f"no job {job_id!r}")
        return job

    def job_out(job, detail=False):
        fields = {**job, "case": job["case_name"]}
        return (JobDetail if detail else JobOut).model_validate(fields)

    # ---- service --------------------------------------------------------------------------------
    @app.get("/", response_model=ServiceInfo, tags=["service"], summary="What this service is running")
    def info():
        return ServiceInfo(version=_version(), backend=service.backend.name,
                           workers=settings.workers if service.backend.name == "local" else 0,
                           data_dir=str(settings.data_dir), queued=store.count("queued"),
                           running=store.count("running"))

    # ---- materials ------------------------------------------------------------------------------
    @app.get("/materials", response_model=list[MaterialOut], tags=["materials"], responses=ERRORS,
             summary="The materials library: shipped entries and those added over the API")
    def list_materials():
        user = {m["key"] for m in store.materials()}
        user_pairs = {_pair_key_of(m) for m in store.materials() if m["kind"] not in ("liquid", "solid")}
        rows = []
        for entry in library().describe():
            mine = entry["key"] in user if entry["kind"] in ("liquid", "solid") else entry["key"] in user_pairs
            rows.append(MaterialOut(key=entry["key"], kind=entry["kind"], name=entry["name"], values=entry["values"],
                                    source=entry["source"], origin="user" if mine else "shipped"))
        return rows

    @app.post("/materials", response_model=MaterialOut, status_code=201, tags=["materials"], responses=ERRORS,
              dependencies=guarded, summary="Add a liquid, a solid or a pair energy to the library")
    def add_material(material: MaterialIn):
        lib = library()
        data = material.model_dump()
        if material.kind in ("liquid", "solid"):
            key = data.pop("key")
            if key in {e["key"] for e in lib.describe()}:
                raise ApiError(409, "exists", f"the library already has a material {key!r}",
                               [{"field": "key", "message": "choose another key (shipped entries cannot be replaced)"}])
            problems = lib.add_material(key, data, f"material {key}")
        else:
            problems = lib.add_pair(data, "pair")
            key = _pair_key_of({"kind": material.kind, "values": data})
            problems += lib.check_pairs()
        if problems:
            raise ApiError(422, "invalid material", "the material is not valid",
                           [{"field": None, "message": line} for line in problems])
        try:
            store.add_material(key, material.kind, data)
        except sqlite3.IntegrityError:
            raise ApiError(409, "exists", f"a user material {key!r} exists; delete it first") from None
        return next(m for m in list_materials() if m.key == key and m.kind == material.kind)

    @app.delete("/materials/{key:path}", status_code=204, tags=["materials"], responses=ERRORS,
                dependencies=guarded, summary="Remove a material that was added over the API")
    def delete_material(key: str):
        users = [_pair_key_of(m) for m in store.materials() if m["kind"] not in ("liquid", "solid")
                 and key in _pair_key_of(m).split("/")]
        if users:
            raise ApiError(409, "in use", f"user pair energies name {key!r}: delete {', '.join(users)} first")
        if not store.delete_material(key):
            raise ApiError(404, "unknown material", f"no user material {key!r} (shipped ones cannot be removed)")
        return Response(status_code=204)

    # ---- cases ----------------------------------------------------------------------------------
    def case_out(name, path):
        data = read_case_file(path)
        return CaseOut(name=name, kind=data["kind"], dimension=data.get("numerics", {}).get("dimension", 2),
                       description=data.get("description", ""), spec=data)

    @app.get("/cases", response_model=dict[str, list[CaseOut]], tags=["cases"],
             summary="The shipped cases, to submit by name")
    def list_cases():
        return {"items": [case_out(name, path) for name, path in shipped_cases().items()]}

    @app.get("/cases/{name}", response_model=CaseOut, tags=["cases"], responses=ERRORS, summary="One shipped case")
    def get_case(name: str):
        case_data(name)
        return case_out(name, shipped_cases()[name])

    @app.get("/case-kinds", response_model=list[CaseKindOut], tags=["cases"],
             summary="Case kinds with their JSON Schemas and the shipped examples of each")
    def list_case_kinds():
        examples = {}
        for name, path in shipped_cases().items():
            examples.setdefault(read_case_file(path)["kind"], []).append(name)
        return [CaseKindOut(kind=kind, description=(model.__doc__ or "").strip(), examples=examples.get(kind, []),
                            json_schema=model.model_json_schema()) for kind, model in CASE_KINDS.items()]

    @app.get("/schema", response_model=dict[str, Any], tags=["cases"], summary="JSON Schema of any spec")
    def spec_schema():
        return CaseSpec.model_json_schema()

    # ---- jobs -----------------------------------------------------------------------------------
    @app.post("/jobs", response_model=JobDetail, status_code=201, tags=["jobs"], responses=ERRORS,
              dependencies=guarded, summary="Submit a shipped case (with overrides) or a full spec")
    def submit(body: JobSubmit):
        if (body.case is None) == (body.spec is None):
            raise ApiError(422, "invalid request", "give exactly one of case and spec",
                           [{"field": "case", "message": "give a shipped case's name, or a spec, not both"}])
        data = case_data(body.case) if body.case is not None else copy.deepcopy(body.spec)
        case = build_case(data, body.overrides, library())
        return job_out(submit_case(case), detail=True)      # the service checks the limits

    @app.get("/jobs", response_model=JobList, tags=["jobs"], responses=ERRORS, summary="Jobs, newest first")
    def list_jobs(state: JobState | None = None, kind: str | None = Query(None, max_length=64),
                  case: str | None = Query(None, max_length=100),
                  comparison: str | None = Query(None, max_length=64),
                  limit: int = Query(50, ge=1, le=500), offset: int = Query(0, ge=0, le=10 ** 9)):
        jobs, total = store.query(state, kind, case, comparison, limit, offset)
        return JobList(items=[job_out(j) for j in jobs], total=total, limit=limit, offset=offset)

    @app.get("/jobs/{job_id}", response_model=JobDetail, tags=["jobs"], responses=ERRORS,
             summary="One job: state, progress, simulated time, ETA, steps/s, drops, and the summary once ended")
    def get_job(job_id: str):
        return job_out(job_or_404(job_id), detail=True)

    @app.post("/jobs/{job_id}/cancel", response_model=JobOut, status_code=202, tags=["jobs"], responses=ERRORS,
              dependencies=guarded, summary="Cancel: a queued job at once, a running one within an output interval")
    def cancel(job_id: str):
        job = job_or_404(job_id)
        if job["state"] in FINAL_STATES:
            raise ApiError(409, "already ended", f"job {job_id} has already ended ({job['state']})")
        return job_out(store.request_cancel(job_id))

    @app.delete("/jobs/{job_id}", status_code=204, tags=["jobs"], responses=ERRORS, dependencies=guarded,
                summary="Delete an ended job with its result and log")
    def delete(job_id: str):
        job = job_or_404(job_id)
        if job["state"] not in FINAL_STATES:
            raise ApiError(409, "still active", f"job {job_id} is {job['state']}: cancel it first")
        store.delete(job_id)
        for path in (store.result_path(job_id), store.log_path(job_id)):
            path.unlink(missing_ok=True)
        return Response(status_code=204)

    @app.get("/jobs/{job_id}/events", response_model=list[EventOut], tags=["jobs"], responses=ERRORS,
             summary="Drop events so far")
    def events(job_id: str, after: int = Query(-1, ge=-1, description="Only events with a larger seq")):
        job_or_404(job_id)
        return store.events(job_id, after)

    @app.get("/jobs/{job_id}/events/stream", tags=["jobs"], responses={**ERRORS, 200: {
        "content": {"text/event-stream": {}}, "description": "Server-sent events: 'event' for each drop event "
                                                             "(JSON data), 'state' at each change, 'end' last"}},
             summary="Drop events and state changes as they happen (server-sent events)")
    async def event_stream(job_id: str, request: Request, after: int = Query(-1, ge=-1)):
        await run_in_threadpool(job_or_404, job_id)

        async def stream():
            seen, last_state = after, None
            while True:
                job = await run_in_threadpool(store.get, job_id)
                for event in await run_in_threadpool(store.events, job_id, seen):
                    seen = event["seq"]
                    yield f"event: event\nid: {seen}\ndata: {json.dumps(event)}\n\n"
                if job is None or job["state"] != last_state:
                    last_state = job and job["state"]
                    yield f"event: state\ndata: {json.dumps({'state': last_state, 'progress': job and job['progress']})}\n\n"
                if job is None or job["state"] in FINAL_STATES:
                    yield "event: end\ndata: {}\n\n"
                    return
                if await request.is_disconnected():
                    return
                await asyncio.sleep(0.5)
        return StreamingResponse(stream(), media_type="text/event-stream", headers={"Cache-Control": "no-cache"})

    @app.get("/jobs/{job_id}/result", tags=["jobs"], responses={**ERRORS, 200: {
        "content": {"application/x-hdf5": {}}, "description": "The HDF5 result (docs/results-format.md)"}},
             summary="Download the HDF5 result of an ended job (range requests supported)")
    def result(job_id: str):
        job = job_or_404(job_id)
        path = store.result_path(job_id)
        if job["state"] not in FINAL_STATES:
            raise ApiError(409, "still being written", f"job {job_id} is {job['state']}; its file is complete "
                                                       "once the job has ended")
        if not path.exists():
            raise ApiError(404, "no result", f"job {job_id} ended before it wrote a result file")
        return FileResponse(path, media_type="application/x-hdf5", filename=f"droplab-{job_id}.h5")

    @app.get("/jobs/{job_id}/summary", response_model=dict[str, Any], tags=["jobs"], responses=ERRORS,
             summary="The CLI's --json summary of an ended job")
    def summary(job_id: str):
        job = job_or_404(job_id)
        if job["summary"] is None:
            raise ApiError(409, "no summary yet", f"job {job_id} is {job['state']}; it has no summary")
        return job["summary"]

    @app.get("/jobs/{job_id}/log", response_class=PlainTextResponse, tags=["jobs"], responses=ERRORS,
             summary="The job's log: attempts, progress lines, drops, the end")
    def log(job_id: str):
        job_or_404(job_id)
        path = store.log_path(job_id)
        return path.read_text(encoding="utf-8", errors="replace") if path.exists() else ""

    # ---- comparisons ----------------------------------------------------------------------------
    @app.post("/comparisons", response_model=ComparisonOut, status_code=201, tags=["comparisons"],
              responses=ERRORS, dependencies=guarded, summary="Run one case for each value of one field")
    def compare(body: ComparisonIn):
        base = case_data(body.case)
        lib = library()
        cases = [build_case({**copy.deepcopy(base)}, {**body.overrides, body.field: value}, lib,
                            f" of variant {number} ({body.field} = {value!r})")
                 for number, value in enumerate(body.values)]
        for case in cases:
            check_limits(case, len(cases))
        comparison_id = store.add_comparison(body.case, body.field)
        for value, case in zip(body.values, cases):
            submit_case(case, comparison_id, str(value))
        return comparison(comparison_id)

    @app.get("/comparisons/{comparison_id}", response_model=ComparisonOut, tags=["comparisons"], responses=ERRORS,
             summary="The comparison table: drop volume, interval, contact angle and Young's angle per variant")
    def comparison(comparison_id: str):
        record = store.comparison(comparison_id)
        if record is None:
            raise ApiError(404, "unknown comparison", f"no comparison {comparison_id!r}")
        jobs, _ = store.query(comparison_id=comparison_id, limit=100)
        rows = [_row(job) for job in sorted(jobs, key=lambda j: (j["created"], j["id"]))]
        return ComparisonOut(id=comparison_id, case=record["case_name"], field=record["field"], rows=rows)

    @app.get("/comparisons/{comparison_id}/table.csv", response_class=PlainTextResponse, tags=["comparisons"],
             responses={**ERRORS, 200: {"content": {"text/csv": {}}}}, summary="The comparison table as CSV")
    def comparison_csv(comparison_id: str):
        rows = comparison(comparison_id).rows
        out = io.StringIO()
        writer = csv.DictWriter(out, fieldnames=list(ComparisonRow.model_fields))
        writer.writeheader()
        for row in rows:
            writer.writerow(row.model_dump())
        return PlainTextResponse(out.getvalue(), media_type="text/csv")

    return app


def _override(data, values):
    problems = set_fields(data, values)
    if problems:
        raise SpecError(problems)


def _row(job) -> ComparisonRow:
    metrics = (job["summary"] or {}).get("metrics", {})
    try:
        young = validate_stored_case(job["spec"]).young_angle_deg()
    except (SpecError, AttributeError):
        young = None
    return ComparisonRow(variant=job["variant"] or "", job_id=job["id"], state=job["state"], drops=job["drops"],
                         drop_volume_m3=metrics.get("mean_drop_volume_m3"),
                         drop_interval_s=metrics.get("mean_drop_interval_s"),
                         contact_angle_deg=metrics.get("tube_contact_angle_deg", metrics.get("contact_angle_deg")),
                         young_angle_deg=young)


def _pair_key_of(material) -> str:
    values = material["values"]
    return "/".join((values["solid"], values["liquid"]) if material["kind"] == "solid_liquid"
                    else sorted(values["liquids"]))


def _version():
    try:
        return version("droplab")
    except PackageNotFoundError:
        return "unknown"
