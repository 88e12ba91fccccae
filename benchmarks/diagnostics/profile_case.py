"""Where a run's time goes, kernel by kernel: cProfile over one run of a case (each numba kernel is one call).

Usage: python benchmarks/diagnostics/profile_case.py CASE.yaml [key.path=value ...]
A short run of the case compiles the kernels first. Prints the run's steps, wall time and timing split, then the
30 functions with the most time of their own, per call and in all. The per-kernel figures of
docs/benchmarks/dam_break.md from 2026-12-20 come from this script.
"""
import cProfile
import pstats
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from engine.runner import run_case  # noqa: E402
from engine.spec import load_case  # noqa: E402


def main():
    case_file, overrides = sys.argv[1], sys.argv[2:]
    with tempfile.TemporaryDirectory() as workdir:
        compile_run = load_case(case_file, overrides + ["numerics.end_time=0.004", "numerics.output_interval=0.002"])
        run_case(compile_run, Path(workdir) / "compile.h5")
        case = load_case(case_file, overrides)
        profile = cProfile.Profile()
        began = time.perf_counter()
        profile.enable()
        summary = run_case(case, Path(workdir) / "run.h5").summary
        profile.disable()
        wall = time.perf_counter() - began
    print(f"{summary['steps']} steps in {wall:.2f} s; timing (s): {summary['timing_s']}")
    pstats.Stats(profile).sort_stats("tottime").print_stats(30)


if __name__ == "__main__":
    main()
