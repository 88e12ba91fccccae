import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# pytest-xdist runs the suite in one process per core (pyproject's addopts): each then gets its share of the cores
# for numba's threads, and so do the CLI runs and servers it starts, which inherit the environment (two processes
# that each spin a thread per core slow each other down many times over). Set before numba is first imported.
if "PYTEST_XDIST_WORKER_COUNT" in os.environ:
    os.environ.setdefault("NUMBA_NUM_THREADS",       # the cores this process may use, as xdist's -n auto counts
                          str(max(1, len(os.sched_getaffinity(0)) // int(os.environ["PYTEST_XDIST_WORKER_COUNT"]))))

CASES = ROOT / "cases"


def droplab_command():
    """The installed ``droplab`` entry point beside this interpreter (the module if it is not installed)."""
    script = Path(sys.executable).with_name("droplab")
    return [str(script)] if script.exists() else [sys.executable, "-m", "server.cli"]


def droplab(*args, timeout=900, **kwargs):
    """Run the CLI in a subprocess; returns CompletedProcess (text)."""
    return subprocess.run([*droplab_command(), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, cwd=kwargs.pop("cwd", ROOT), env={**os.environ, **kwargs.pop("env", {})})


def summary_of(process):
    return json.loads(process.stdout.strip().splitlines()[-1])


@pytest.fixture
def run_case(tmp_path):
    """Run a case file through the CLI with --json; returns (process, summary or None, result path)."""
    def run(case, *overrides):
        out = tmp_path / f"{Path(case).stem}.h5"
        args = [a for o in overrides for a in ("--set", o)]
        process = droplab("run", case, "-o", out, "--json", "--overwrite", *args)
        summary = summary_of(process) if process.stdout.strip() else None
        return process, summary, out
    return run
