"""Bad input over HTTP: each refused with a 4xx in the one error shape, naming the problem; nothing queued.
Then schemathesis against the OpenAPI schema: no 5xx, no answer that breaks the schema."""
import json
import socket

import pytest

from tests.server.conftest import LiveServer

GOOD_SPEC = {"kind": "hydrostatic", "tank_width": 0.02, "liquid_depth": 0.02, "wall_height": 0.025, "liquid": "water",
             "numerics": {"dimension": 2, "l0": 1e-3, "end_time": 0.1, "output_interval": 0.05}}

BAD = [
    # (what, method, path, body, status, field named, words in the message)
    ("unknown case", "POST", "/jobs", {"case": "no_such_case"}, 404, "case", "known cases"),
    ("case and spec both", "POST", "/jobs", {"case": "hydrostatic_2d", "spec": GOOD_SPEC}, 422, "case", "not both"),
    ("neither case nor spec", "POST", "/jobs", {}, 422, "case", "not both"),
    ("unknown top-level key", "POST", "/jobs", {"case": "hydrostatic_2d", "priority": 1}, 422, "priority", "Extra"),
    ("wrong type", "POST", "/jobs", {"case": "hydrostatic_2d", "overrides": {"numerics.l0": "fine"}}, 422,
     "numerics.l0", "valid number"),
    ("l0 out of range", "POST", "/jobs", {"case": "hydrostatic_2d", "overrides": {"numerics.l0": -1e-3}}, 422,
     "numerics.l0", "unit m"),
    ("a centimetre spacing in a small tank", "POST", "/jobs", {"case": "hydrostatic_2d",
                                                          "overrides": {"numerics.l0": 0.01}}, 422, None, "too coarse"),
    ("unknown field in a spec", "POST", "/jobs", {"spec": {**GOOD_SPEC, "colour": "red"}}, 422, "colour",
     "unknown field"),
    ("unknown kind", "POST", "/jobs", {"spec": {**GOOD_SPEC, "kind": "volcano"}}, 422, "kind", "not a case kind"),
    ("kind not a string", "POST", "/jobs", {"spec": {**GOOD_SPEC, "kind": []}}, 422, "kind", "not a case kind"),
    ("unknown material", "POST", "/jobs", {"spec": {**GOOD_SPEC, "liquid": "mercury"}}, 422, "liquid",
     "not in the materials library"),
    ("negative viscosity inline", "POST", "/jobs",
     {"spec": {**GOOD_SPEC, "liquid": {"name": "x", "density": 1000, "viscosity": -1, "surface_energy": 0.07}}},
     422, "liquid.viscosity", "unit Pa s"),
    ("too many particles for the service", "POST", "/jobs", {"case": "hydrostatic_2d",
                                                              "overrides": {"numerics.l0": 5e-5}}, 422,
     "numerics.l0", "DROPLAB_MAX_PARTICLES"),
    ("override through a number", "POST", "/jobs", {"case": "hydrostatic_2d",
                                                     "overrides": {"gravity.x": 1}}, 422, "gravity.x", "not a group"),
    ("material with a bad key", "POST", "/materials", {"kind": "liquid", "key": "../etc/passwd", "name": "x",
                                                        "density": 1000, "viscosity": 1e-3, "surface_energy": 0.07},
     422, "liquid.key", "pattern"),
    ("material with an impossible density", "POST", "/materials",
     {"kind": "liquid", "key": "heavy", "name": "x", "density": 1e9, "viscosity": 1e-3, "surface_energy": 0.07},
     422, "liquid.density", "less than or equal"),
    ("a shipped material replaced", "POST", "/materials",
     {"kind": "liquid", "key": "water", "name": "x", "density": 1000, "viscosity": 1e-3, "surface_energy": 0.07},
     409, "key", "cannot be replaced"),
    ("pair of unknown materials", "POST", "/materials",
     {"kind": "solid_liquid", "solid": "glass", "liquid": "water", "energy": 0.01}, 422, None, "glass"),
    ("comparison of an unknown field", "POST", "/comparisons",
     {"case": "hydrostatic_2d", "field": "flavour", "values": [1, 2]}, 422, "flavour", "unknown field"),
    ("comparison with no values", "POST", "/comparisons", {"case": "hydrostatic_2d", "field": "gravity",
                                                            "values": []}, 422, "values", "at least 1"),
    ("unknown job", "GET", "/jobs/nothere", None, 404, None, "no job"),
    ("limit out of range", "GET", "/jobs?limit=100000", None, 422, "query.limit", "less than or equal"),
    ("unknown state", "GET", "/jobs?state=sleeping", None, 422, "query.state", "queued"),
    ("delete a shipped material", "DELETE", "/materials/water", None, 404, None, "shipped ones cannot"),
]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """A service that queues but runs nothing (no workers), with a small queue."""
    live = LiveServer(tmp_path_factory.mktemp("bad") / "data", "--workers", "0",
                      env={"DROPLAB_MAX_QUEUED": "3", "DROPLAB_MAX_PARTICLES": "100000"})
    yield live.start()
    live.stop()


@pytest.mark.parametrize("what, method, path, body, status, field, words", BAD, ids=[row[0] for row in BAD])
def test_bad_input_is_refused_naming_the_problem(server, what, method, path, body, status, field, words):
    before = server.call("GET", "/")[1]["queued"]
    got, answer = server.call(method, path, body)
    assert got == status, answer
    error = answer["error"]
    assert error["status"] == status and error["detail"]
    text = error["detail"] + " " + " ".join(p["message"] for p in error["problems"])
    assert words in text, text
    if field is not None:
        assert field in [p["field"] for p in error["problems"]], error["problems"]
    assert server.call("GET", "/")[1]["queued"] == before      # nothing half-submitted


def _raw_post(server, headers, body):
    """POST over a bare socket; the server may answer and close before the body is all sent."""
    with socket.create_connection(("127.0.0.1", server.port), timeout=30) as sock:
        head = f"POST /jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n{headers}\r\n"
        sock.sendall(head.encode())
        try:
            for start in range(0, len(body), 65536):
                sock.sendall(body[start:start + 65536])
        except (BrokenPipeError, ConnectionResetError):
            pass
        answer = b""
        while b"\r\n\r\n" not in answer or not answer.rstrip().endswith(b"}"):
            chunk = sock.recv(65536)
            if not chunk:
                break
            answer += chunk
    status = int(answer.split(b" ", 2)[1])
    return status, answer[answer.index(b"{"):answer.rindex(b"}") + 1]


def test_malformed_json_and_huge_bodies_are_refused(server):
    got, answer = server.call("POST", "/jobs", b"{not json")
    assert got == 422 and answer["error"]["problems"]
    huge = json.dumps({"spec": {**GOOD_SPEC, "description": "x" * (2 << 20)}}).encode()
    status, body = _raw_post(server, f"Content-Length: {len(huge)}\r\n", huge)
    assert status == 413 and b"limited to" in body
    chunked = b"".join(b"%x\r\n%s\r\n" % (len(huge[i:i + 65536]), huge[i:i + 65536])
                       for i in range(0, len(huge), 65536)) + b"0\r\n\r\n"
    status, body = _raw_post(server, "Transfer-Encoding: chunked\r\n", chunked)    # no length announced
    assert status == 413 and b"limited to" in body


def test_the_queue_limit_refuses_with_429(server):
    queued = server.call("GET", "/")[1]["queued"]
    for _ in range(3 - queued):
        assert server.call("POST", "/jobs", {"spec": GOOD_SPEC})[0] == 201
    got, answer = server.call("POST", "/jobs", {"spec": GOOD_SPEC})
    assert got == 429 and "DROPLAB_MAX_QUEUED" in answer["error"]["detail"]
    for job in server.call("GET", "/jobs?state=queued")[1]["items"]:
        assert server.call("POST", f"/jobs/{job['id']}/cancel")[0] == 202


def test_a_token_guards_every_mutating_route(tmp_path):
    live = LiveServer(tmp_path / "data", "--workers", "0", env={"DROPLAB_TOKEN": "s3cret"}).start()
    try:
        for method, path, body in (("POST", "/jobs", {"spec": GOOD_SPEC}), ("POST", "/materials", {}),
                                   ("DELETE", "/jobs/x", None), ("POST", "/jobs/x/cancel", None),
                                   ("POST", "/comparisons", {}), ("DELETE", "/materials/x", None)):
            got, answer = live.call(method, path, body)
            assert got == 401 and "Bearer" in answer["error"]["detail"], (method, path, answer)
            got, _ = live.call(method, path, body, headers={"Authorization": "Bearer wrong"})
            assert got == 401
        assert live.call("GET", "/jobs")[0] == 200       # reading needs no token
        got, job = live.call("POST", "/jobs", {"spec": GOOD_SPEC}, headers={"Authorization": "Bearer s3cret"})
        assert got == 201 and job["state"] == "queued"
    finally:
        live.stop()


def test_schemathesis_finds_no_server_error_and_no_answer_off_the_schema(server):
    import schemathesis
    from hypothesis import HealthCheck, given, settings
    from schemathesis.checks import not_a_server_error
    from schemathesis.specs.openapi.checks import response_schema_conformance

    schema = schemathesis.openapi.from_url(f"{server.url}/openapi.json")
    failures, calls = [], []
    for operation in schema.get_all_operations():
        operation = operation.ok()
        if "stream" in operation.path:
            continue            # an endless stream for a running job: covered by the event tests

        @settings(max_examples=15, deadline=None, database=None, derandomize=True,
                  suppress_health_check=list(HealthCheck))
        @given(case=operation.as_strategy())
        def check(case):
            response = case.call(base_url=server.url, timeout=30)
            calls.append(response.status_code)
            case.validate_response(response, checks=(not_a_server_error, response_schema_conformance))
        try:
            check()
        except Exception as error:      # collect every operation's failure, then report them together
            failures.append(f"{operation.method.upper()} {operation.path}: {str(error)[:600]}")
    assert not failures, "\n".join(failures)
    assert len(calls) > 100 and any(code < 300 for code in calls) and any(code >= 400 for code in calls)


def test_overrides_swap_a_material_or_change_a_library_one(server):
    got, job = server.call("POST", "/jobs", {"case": "catheter_planar_2d",
                                             "overrides": {"liquid": "water", "liquid.viscosity": 2e-3,
                                                           "interfacial_tension": 0.03, "solid_liquid_energy": 0.01}})
    assert got == 201, job
    assert job["spec"]["liquid"]["name"] == "water" and job["spec"]["liquid"]["viscosity"] == 2e-3
    assert server.call("POST", f"/jobs/{job['id']}/cancel")[1]["state"] == "cancelled"


def test_case_routes_give_the_shipped_cases_kinds_and_schemas(server):
    status, case = server.call("GET", "/cases/catheter_planar_2d")
    assert status == 200 and case["kind"] == "catheter_injection" and case["spec"]["liquid"] == "scr780"
    status, kinds = server.call("GET", "/case-kinds")
    catheter = next(k for k in kinds if k["kind"] == "catheter_injection")
    assert "catheter_planar_2d" in catheter["examples"] and "tube" in catheter["json_schema"]["properties"]
    status, schema = server.call("GET", "/schema")
    assert status == 200 and {"catheter_injection", "dam_break"} <= set(schema["discriminator"]["mapping"])


def test_cli_serve_and_worker_refuse_bad_options(tmp_path):
    from tests.conftest import droplab
    process = droplab("serve", "--data", tmp_path / "d", "--submit", "no_such_case", "--viewer-port", "0")
    assert process.returncode == 2 and "not a shipped case" in process.stderr
    process = droplab("serve", "--data", tmp_path / "d", "--workers", "999")
    assert process.returncode == 2 and "the cores of this machine" in process.stderr
    process = droplab("worker", "--queue", "local")
    assert process.returncode == 2 and "Redis URL" in process.stderr
