"""Steady plane Poiseuille flow of the MPS viscous operator on a lattice, solved directly (no time stepping).

It shows where the plain MPS Laplacian puts the no-slip plane: on the first wall layer. It also shows how the
Morris mirror (engine/terms/walls.py) moves it to the wall surface. Prints the peak speed over the analytic
F L^2/(8 nu) for 10 particles across the channel, radii 2.1 and 3.1 l0. Figures quoted in docs/validation.md.
"""
import numpy as np

from engine.kernels.weight import lattice_reference

LAYERS = 10          # fluid rows across the channel, at y = 0.5 .. 9.5 l0; walls at -0.5, -1.5, -2.5 and mirrored


def peak_ratio(re, mirrored):
    n0, lam, _ = lattice_reference(2, re)
    a = 4.0 / (lam * n0)
    ys = np.arange(LAYERS) + 0.5
    width = float(LAYERS)
    matrix = np.zeros((LAYERS, LAYERS))
    for i in range(LAYERS):
        for dy in range(-4, 5):
            for dx in range(-4, 5):
                r = np.hypot(dx, dy)
                if r == 0 or r >= re:
                    continue
                w = re / r - 1
                j = i + dy
                if 0 <= j < LAYERS:
                    matrix[i, i] += a * w
                    matrix[i, j] -= a * w
                else:
                    y_wall = ys[i] + dy
                    depth = -y_wall if y_wall < 0 else y_wall - width
                    gap = ys[i] if y_wall < 0 else width - ys[i]
                    matrix[i, i] += a * w * ((1 + depth / gap) if mirrored else 1.0)
    speed = np.linalg.solve(matrix, np.ones(LAYERS))      # -nu lap u = F with nu = F = l0 = 1
    return speed.max() / (width ** 2 / 8)


if __name__ == "__main__":
    for re in (2.1, 3.1):
        print(f"re = {re} l0: peak / analytic = {peak_ratio(re, False):.4f} with wall particles at u = 0, "
              f"{peak_ratio(re, True):.4f} with the mirrored no-slip")
