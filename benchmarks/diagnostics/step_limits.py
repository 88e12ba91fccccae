"""Which limit of the adaptive time-step policy sets the step, over a run.

Usage: python benchmarks/diagnostics/step_limits.py CASE.yaml END_TIME [key.path=value ...]
Prints the mean step and, for each named limit of Simulation.step_limits, its mean value over the steps
where it applies and the share of steps where it was the smallest (the growth cap on the step is not counted). The figures of docs/catheter.md on the viscous-capillary relief come from this
script with cases/tate_check_3d.yaml.
"""
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from engine.scene import build_scene  # noqa: E402
from engine.simulate import Simulation  # noqa: E402
from engine.spec import load_case  # noqa: E402


def main():
    end = float(sys.argv[2])
    case = load_case(sys.argv[1], [f"numerics.end_time={end}", *sys.argv[3:]])
    sim = Simulation(case, build_scene(case))
    active, sums, counts, steps = Counter(), Counter(), Counter(), 0
    while sim.t < end * (1 - 1e-9):
        limits = sim.step_limits()
        active[min(limits, key=limits.get)] += 1
        sums.update(limits)
        counts.update(limits.keys())
        sim.begin_step()
        sim.step(sim.dt_towards(end))
        steps += 1
    print(f"{steps} steps to t = {sim.t:.4g} s, mean step {sim.t / steps:.3g} s")
    for name in sums:
        print(f"  {name:12s} mean {sums[name] / counts[name]:.3g} s, smallest on {100 * active[name] / steps:.0f} % of steps")


if __name__ == "__main__":
    main()
