"""The liquid around a catheter's tip, frame by frame, from a result file (docs/catheter.md, "A drop grown by
injection"): the volume below the tip, the liquid on the outer wall and how high it climbs, the lowest point,
the liquid inside the tube's solid as the pair filter sees it, and the tube contact angle (engine/observe/detachment.py
``tube_contact_angle_deg``, with the free surface detected again from the stored positions).

Usage: python benchmarks/diagnostics/catheter_collar.py RESULT.h5 [EVERY_NTH_FRAME]
"""
import json
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from engine.io.results import ResultFile  # noqa: E402
from engine.kernels.neighbours import NeighbourList  # noqa: E402
from engine.kernels.weight import lattice_reference  # noqa: E402
from engine.observe.detachment import tube_contact_angle_deg  # noqa: E402
from engine.particles import DUMMY, FLUID  # noqa: E402
from engine.scene import build_scene  # noqa: E402
from engine.spec.loading import validate_stored_case  # noqa: E402
from engine.terms.free_surface import detect_free_surface  # noqa: E402
from engine.terms.number_density import number_density  # noqa: E402


def main(path, every):
    result = ResultFile(path)
    spec = result.spec if isinstance(result.spec, dict) else json.loads(result.spec)
    case = validate_stored_case(spec)
    numerics, tube = case.numerics, build_scene(case).tube
    l0, d = numerics.l0, numerics.dimension
    re = numerics.radius("number_density")
    n0 = lattice_reference(d, re / l0)[0]
    fs = numerics.free_surface
    print("t (s) | below tip (m^3) | outer-wall particles | collar top (mm) | lowest (mm) | inside the solid | "
          "tube contact angle (deg)")
    for k in range(0, result.frame_count, every):
        frame = result.frame(k)
        pos, kind = frame["position"].astype(float), frame["kind"]
        liquid = (kind == FLUID) & (frame["phase"] == 0)        # the injected liquid, not ambient particles
        nl = NeighbourList(d, pos.min(axis=0) - 5 * l0, pos.max(axis=0) + 5 * l0, np.zeros(d), re, 0.0)
        nl.build(pos)
        n = number_density(pos, nl.period, nl.start, nl.index, re)
        surface = detect_free_surface(pos, nl.period, nl.start, nl.index, n, kind != DUMMY, n0, fs.beta, re,
                                      fs.test == "number_density_and_distribution", fs.distribution_threshold * l0)
        rho = np.sqrt((pos[:, :-1] ** 2).sum(axis=1))
        z = pos[:, -1]
        on_wall = liquid & (rho > tube.outer - 0.1 * l0) & (z > tube.tip)
        collar = np.sort(z[on_wall])[-5:].mean() if on_wall.sum() >= 5 else 0.0    # its five highest particles
        view = SimpleNamespace(particles=SimpleNamespace(position=pos), l0=l0, scene=SimpleNamespace(tube=tube),
                               surface=surface)
        inside = liquid & (rho > tube.inner + tube.margin) & (rho < tube.outer - tube.margin) & (z > tube.tip) & \
            (z < tube.top)      # in the solid as the pair filter sees it (shrunk by its margin)
        print(f"{frame['time']:.2f} | {(liquid & (z < tube.tip)).sum() * l0 ** d:.3e} | {on_wall.sum()} | "
              f"{collar * 1e3:.2f} | {-z[liquid].min() * 1e3:.2f} | {inside.sum()} | "
              f"{tube_contact_angle_deg(view, liquid):.1f}")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 10)
