"""Force on a particle column sheared past its neighbours in a hydrostatic field, through engine.kernels.gradient.

Shifts one column of a perfect 2D lattice down by delta l0, with the exact hydrostatic pressure at every
particle. It prints the vertical acceleration of a particle of that column per unit shift, in g per l0. A
negative value is anti-restoring: a sheared column keeps sliding. Quoted in docs/validation.md.
"""
import numpy as np

from engine.kernels.neighbours import NeighbourList
from engine.kernels.operators import gradient
from engine.kernels.weight import lattice_reference

L0, RHO, G = 1e-3, 1000.0, 9.81
NX, NY = 20, 40


def acceleration_per_shift(re_l0, corrected, delta=0.01):
    xs, ys = (np.arange(NX) + 0.5) * L0, (np.arange(NY) + 0.5) * L0
    pos = np.stack(np.meshgrid(xs, ys, indexing="ij"), -1).reshape(-1, 2)
    column = np.isclose(pos[:, 0], xs[10])
    pos[column, 1] -= delta * L0
    pressure = RHO * G * (NY * L0 - pos[:, 1])
    re = re_l0 * L0
    nl = NeighbourList(2, np.array([-L0, -L0]), np.array([(NX + 1) * L0, (NY + 1) * L0]), np.array([NX * L0, 0.0]),
                       re, 0.0)
    nl.build(pos)
    i = np.nonzero(column & np.isclose(pos[:, 1], (20.5 - delta) * L0))[0][0]
    rows = np.zeros(len(pos), bool)
    rows[i] = True
    grad = gradient(pos, nl.period, nl.start, nl.index, pressure, rows, np.ones(len(pos), bool), re,
                    lattice_reference(2, re_l0)[0], corrected, np.zeros(len(pos), bool), np.zeros(len(pos), bool),
                    np.full(len(pos), RHO))
    return (-grad[i, 1] / RHO - G) / G / delta


if __name__ == "__main__":
    for re_l0 in (2.1, 3.1):
        for corrected in (False, True):
            print(f"re = {re_l0} l0, {'corrected' if corrected else 'standard'} gradient: "
                  f"{acceleration_per_shift(re_l0, corrected):+.2f} g per l0 of shift")
