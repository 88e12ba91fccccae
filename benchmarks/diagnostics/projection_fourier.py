"""Fourier analysis of the MPS projection u' = u - G L^-1 D u on a perfect 2D lattice (bulk only).

For every wavevector the velocity mode along the gradient symbol is scaled by 1 - G.D/|L|; the scheme can
amplify a mode only if |1 - G.D/|L|| > 1. Prints the worst factor for several radius combinations.
Quoted in docs/validation.md (no amplification: the shear instability needs a surface or a wall).
"""
import itertools

import numpy as np

from engine.kernels.weight import lattice_reference


def stencil(re):
    r = np.arange(-5, 6)
    points = np.array(list(itertools.product(r, repeat=2)), float)
    dist = np.linalg.norm(points, axis=1)
    keep = (dist > 0) & (dist < re)
    return points[keep], dist[keep], re / dist[keep] - 1


def worst_factor(re_gradient, re_divergence, re_laplacian, samples=64):
    pg, rg, wg = stencil(re_gradient)
    pd, rd, wd = stencil(re_divergence)
    pl, rl, wl = stencil(re_laplacian)
    n0l, lam, _ = lattice_reference(2, re_laplacian)
    worst = 0.0
    for kx, ky in itertools.product(np.linspace(-np.pi, np.pi, samples), repeat=2):
        k = np.array([kx, ky])
        if np.allclose(k, 0):
            continue
        g = (2 / wg.sum()) * (np.sin(pg @ k)[:, None] * pg * (wg / rg ** 2)[:, None]).sum(0)
        d = (2 / wd.sum()) * (np.sin(pd @ k)[:, None] * pd * (wd / rd ** 2)[:, None]).sum(0)
        lap = (4 / (lam * n0l)) * ((np.cos(pl @ k) - 1) * wl).sum()
        worst = max(worst, abs(1 - (g @ d) / abs(lap)))
    return worst


if __name__ == "__main__":
    for radii in [(2.1, 3.1, 3.1), (3.1, 3.1, 3.1), (2.1, 2.1, 2.1), (2.1, 2.1, 3.1)]:
        print(f"gradient, divergence, Laplacian radii {radii}: largest |amplification| {worst_factor(*radii):.3f}")
