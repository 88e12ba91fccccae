"""Lattice sums behind docs/wettability.md, "Young's angle from both sides" (2D, Kondo's potential, C = 1, l0 = 1).

- The long-wave shear modulus of a lattice bound by the pair energy -phi(r): the Born term
  (1/2A) sum (U'' - U'/r) x^2 y^2 / r^2 plus the potential's own stress (1/2A) sum U' x^2 / r, with U = -phi.
  The MPS pressure is uniform under a shear that keeps the volume, so it adds nothing. Printed in units of
  sigma/l0 (C = 2 sigma / (S l0^2)) for the square lattice (shear along the axes and at 45 deg) and the
  triangular lattice of the same number density.
- The Kirkwood-Buff (mechanical) tension of a flat square-lattice surface against its energy S/2.

Usage: python benchmarks/diagnostics/lattice_moduli.py
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from engine.terms.interfacial_tension import split_sum  # noqa: E402


def neighbours(lattice, re):
    """Offsets within re of one site of a lattice with one site per unit area."""
    reach = int(re) + 3
    i, j = np.meshgrid(np.arange(-3 * reach, 3 * reach + 1), np.arange(-3 * reach, 3 * reach + 1), indexing="ij")
    if lattice == "square":
        x, y = i.ravel().astype(float), j.ravel().astype(float)
    else:
        a = np.sqrt(2.0 / np.sqrt(3.0))
        x, y = (i.ravel() + 0.5 * j.ravel()) * a, j.ravel() * a * np.sqrt(3.0) / 2.0
    r = np.hypot(x, y)
    keep = (r > 0) & (r < re)
    return x[keep], y[keep], r[keep]


def shear_modulus(x, y, r, re):
    u1 = -(r - 1.0) * (r - re)          # dU/dr
    u2 = -(2.0 * r - 1.0 - re)          # d2U/dr2
    return 0.5 * ((u2 - u1 / r) * x * x * y * y / r ** 2).sum() + 0.5 * (u1 * x * x / r).sum()


def kirkwood_buff(re):
    """0.5 sum over one column of surface particles, and their neighbours inside the half space, of
    U'(r) (x^2 - z^2) / r."""
    reach = int(np.ceil(re)) + 1
    x, z = np.meshgrid(np.arange(-reach, reach + 1, dtype=float), np.arange(-2 * reach, 2 * reach + 1, dtype=float),
                       indexing="ij")
    x, z = x.ravel(), z.ravel()
    total = 0.0
    for depth in np.arange(reach + 2) + 0.5:
        inside = -depth + z < 0
        r = np.hypot(x, z)
        keep = inside & (r > 0) & (r < re)
        u1 = -(r[keep] - 1.0) * (r[keep] - re)
        total += 0.5 * (u1 * (x[keep] ** 2 - z[keep] ** 2) / r[keep]).sum()
    return total


def main():
    print("re/l0   G/(sigma/l0): square  square 45deg  triangular   KB tension / energy tension")
    for re in np.round(np.arange(3.0, 4.61, 0.1), 2):
        s = split_sum(2, float(re))
        x, y, r = neighbours("square", re)
        square = shear_modulus(x, y, r, re)
        square45 = shear_modulus((x + y) / np.sqrt(2), (y - x) / np.sqrt(2), r, re)
        triangular = shear_modulus(*neighbours("triangular", re), re)
        print(f"{re:5.1f}   {2 * square / s:20.3f}  {2 * square45 / s:12.3f}  {2 * triangular / s:10.3f}   "
              f"{kirkwood_buff(re) / (s / 2):10.3f}")


if __name__ == "__main__":
    main()
