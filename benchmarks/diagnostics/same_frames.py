"""Run a case from a given checkout and print its steps, wall time, milliseconds per step by part and a hash of
every stored frame, for A/B comparisons of two versions of the code: equal hashes mean the same frames bit for bit.

Usage: python benchmarks/diagnostics/same_frames.py CHECKOUT CASE.yaml [key.path=value ...]
CHECKOUT is the root of the droplab tree to import (a git worktree of the other version, or this one). A short
run of the case compiles the kernels first, so the wall time is the run's alone. Alternate the two versions
(A B B A ...) on a shared machine and compare the means. The A/B figures of docs/benchmarks/dam_break.md from
2026-12-20 come from this script.
"""
import hashlib
import json
import sys
import tempfile
import time
from pathlib import Path


def main():
    sys.path.insert(0, str(Path(sys.argv[1]).resolve()))
    import h5py

    from engine.runner import run_case
    from engine.spec import load_case
    case_file, overrides = sys.argv[2], sys.argv[3:]
    with tempfile.TemporaryDirectory() as workdir:
        compile_run = load_case(case_file, overrides + ["numerics.end_time=0.004", "numerics.output_interval=0.002"])
        run_case(compile_run, Path(workdir) / "compile.h5")
        case = load_case(case_file, overrides)
        out = Path(workdir) / "run.h5"
        began = time.perf_counter()
        summary = run_case(case, out).summary
        wall = time.perf_counter() - began
        digest = hashlib.sha1()
        with h5py.File(out) as f:
            names = []
            f.visit(lambda name: names.append(name) if isinstance(f[name], h5py.Dataset) else None)
            for name in sorted(names):
                if "frames" in name or "position" in name:
                    digest.update(f[name][()].tobytes())
    steps = summary["steps"]
    print(json.dumps({"case": case_file, "steps": steps, "wall_s": round(wall, 3),
                      "ms_per_step": {part: round(1e3 * s / steps, 3) for part, s in summary["timing_s"].items()},
                      "frames_sha1": digest.hexdigest()[:16]}))


if __name__ == "__main__":
    main()
