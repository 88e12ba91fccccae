"""Every shipped case runs a few steps; bad input exits with 2 naming the field; failures stop cleanly."""
import signal
import subprocess

import h5py
import pytest

from tests.conftest import CASES, ROOT, droplab, droplab_command, summary_of

SHIPPED = sorted(CASES.glob("*.yaml"))
BAD = sorted((ROOT / "tests" / "bad_cases").glob("*.yaml"))


@pytest.mark.parametrize("case", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_case_runs_a_few_steps(case, run_case):
    from engine.spec import load_case
    spec = load_case(case)
    fixed = spec.numerics.time_step.policy == "fixed"
    dt = spec.numerics.time_step.dt if fixed else 1e-3
    end = 3 * dt
    limit = [] if fixed else [f"numerics.time_step.max={dt}"]
    process, summary, out = run_case(case, f"numerics.end_time={end}", f"numerics.output_interval={end}", *limit)
    assert process.returncode == 0, process.stderr
    assert summary["status"] == "completed" and summary["steps"] >= 3
    assert set(summary) >= {"case", "dim", "particles", "steps", "sim_time_s", "wall_time_s", "metrics"}
    assert "t = " in process.stderr and "steps/s" in process.stderr and "ETA" in process.stderr
    report = droplab("report", out, "--json")
    assert report.returncode == 0 and summary_of(report)["steps"] == summary["steps"]


@pytest.mark.parametrize("case", BAD, ids=lambda p: p.stem)
def test_bad_input_exits_2_with_the_field_named(case, tmp_path):
    out = tmp_path / "never.h5"
    process = droplab("run", case, "-o", out)
    assert process.returncode == 2
    assert "Traceback" not in process.stderr and process.stderr.startswith("droplab: ")
    assert not out.exists()
    field = {"negative_l0": "numerics.l0", "centimetre_spacing_in_a_millimetre_channel": "numerics.l0",
             "unknown_key": "liquid.colour", "too_many_particles": "max_particles", "broken_yaml": "not valid YAML",
             "impossible_energies": "solid_liquid_energy", "negative_surface_energy": "solid.surface_energy"}
    assert field[case.stem] in process.stderr


def test_bad_override_and_missing_file_exit_2(tmp_path):
    process = droplab("run", CASES / "hydrostatic_2d.yaml", "--set", "numerics.no_such_field=1")
    assert process.returncode == 2 and "numerics.no_such_field: unknown field" in process.stderr
    process = droplab("run", CASES / "sessile_drop_2d.yaml", "--set", "numerics.surface_forces=after")
    assert process.returncode == 2 and "numerics.surface_forces" in process.stderr and "'projection'" in process.stderr
    process = droplab("run", CASES / "nope.yaml")
    assert process.returncode == 2 and "no such file" in process.stderr and "Traceback" not in process.stderr


def test_schema_command_prints_json_schema():
    import json
    process = droplab("schema")
    schema = json.loads(process.stdout)
    assert process.returncode == 0 and "hydrostatic" in json.dumps(schema)


def _like_a_foreground_process():
    """A shell starts background jobs with SIGINT ignored (so may CI); a user's terminal does not."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_stops_cleanly_and_leaves_a_valid_file(tmp_path):
    out = tmp_path / "interrupted.h5"
    process = subprocess.Popen([*droplab_command(), "run", str(CASES / "dam_break_2d.yaml"), "-o",
                                str(out), "--json"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, preexec_fn=_like_a_foreground_process)
    progress_lines = 0
    while progress_lines < 2:       # the run is stepping once the progress bar has printed twice
        line = process.stderr.readline()
        assert line, "the run ended before it could be interrupted"
        progress_lines += "steps/s" in line
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr
    summary = summary_of(subprocess.CompletedProcess([], 0, stdout, stderr))
    assert summary["status"] == "interrupted"
    with h5py.File(out, "r") as f:
        assert f.attrs["status"] == "interrupted"
        assert f["VTKHDF/Steps/Values"].shape[0] >= 2


def test_a_killed_run_leaves_a_readable_partial_file(tmp_path):
    out = tmp_path / "killed.h5"
    process = subprocess.Popen([*droplab_command(), "run", str(CASES / "dam_break_2d.yaml"), "-o",
                                str(out), "--set", "numerics.output_interval=0.005"], cwd=ROOT,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    progress_lines = 0
    while progress_lines < 3:
        line = process.stderr.readline()
        assert line, "the run ended before it could be killed"
        progress_lines += "steps/s" in line
    process.send_signal(signal.SIGKILL)
    process.communicate(timeout=60)
    report = droplab("report", out, "--json")
    assert report.returncode == 0, report.stderr
    summary = summary_of(report)
    assert summary["status"] == "running" and "did not finish" in summary["reason"]
    assert summary["steps"] > 0 and summary["particles"] > 0
    assert "simulated" in droplab("report", out).stdout
