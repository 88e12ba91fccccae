"""MPS operators on perfect and perturbed lattices against analytic fields (PHYSICS 1)."""
import numpy as np
import pytest

from engine.kernels.neighbours import NeighbourList
from engine.kernels.operators import divergence, gradient, laplacian
from engine.kernels.weight import lattice_reference, weight
from engine.terms.number_density import number_density

L0 = 1.0e-3


def lattice(dim, size=12, jitter=0.0, seed=1):
    axis = np.arange(size) * L0
    pos = np.stack(np.meshgrid(*([axis] * dim), indexing="ij"), -1).reshape(-1, dim)
    pos += np.random.default_rng(seed).uniform(-jitter, jitter, pos.shape) * L0
    return pos


def neighbours(pos, re):
    dim = pos.shape[1]
    nl = NeighbourList(dim, pos.min(0) - L0, pos.max(0) + L0, np.zeros(dim), re, 0.0)
    nl.build(pos)
    return nl


def interior(pos, re):
    lo, hi = pos.min(0) + re, pos.max(0) - re
    return ((pos > lo) & (pos < hi)).all(axis=1)


def test_weight_and_reference_values():
    assert weight(0.5, 2.0) == pytest.approx(3.0)
    assert weight(2.0, 2.0) == 0.0
    n0, lam, count = lattice_reference(2, 3.1)
    assert (round(n0, 4), round(lam, 4), count) == (18.9764, 2.4485, 28)
    n0, lam, count = lattice_reference(3, 2.1)
    assert (round(n0, 4), round(lam, 4), count) == (14.4186, 1.7017, 32)


@pytest.mark.parametrize("dim", [2, 3])
def test_number_density_of_the_lattice_is_n0(dim):
    re = 2.1 * L0
    pos = lattice(dim, 9)
    nl = neighbours(pos, re)
    n = number_density(pos, nl.period, nl.start, nl.index, re)
    inside = interior(pos, re)
    assert np.allclose(n[inside], lattice_reference(dim, 2.1)[0])
    corner = np.argmin(pos.sum(axis=1))
    assert n[corner] < 0.5 * n[inside].min()


def test_gradient_weighs_each_pair_by_the_pair_density():
    """Between equal densities the pair weight 2 rho_i/(rho_i + rho_j) is exactly 1 (the same bits); a particle
    among neighbours three times as dense gets half the gradient, which -grad/rho_i turns into the PPE's
    2/(rho_i + rho_j) (PHYSICS 2)."""
    re = 2.1 * L0
    pos = lattice(2, 12)
    nl = neighbours(pos, re)
    rows = interior(pos, re)
    n0 = lattice_reference(2, 2.1)[0]
    nowhere = np.zeros(len(pos), bool)
    args = (pos, nl.period, nl.start, nl.index, pos @ np.array([3.0, -2.0]), rows, np.ones(len(pos), bool), re, n0,
            True, nowhere, nowhere)
    uniform = gradient(*args, np.full(len(pos), 1000.0))
    assert np.array_equal(uniform, gradient(*args, np.full(len(pos), 7.3)))
    centre = np.argmin(((pos - pos.mean(axis=0)) ** 2).sum(axis=1))
    density = np.full(len(pos), 3000.0)
    density[centre] = 1000.0
    assert np.allclose(gradient(*args, density)[centre], 0.5 * uniform[centre], rtol=1e-12)


@pytest.mark.parametrize("dim,re_l0", [(2, 2.1), (2, 3.1), (3, 2.1)])
def test_gradient_of_a_linear_field_is_exact_on_the_lattice(dim, re_l0):
    re = re_l0 * L0
    pos = lattice(dim, 12 if dim == 2 else 9)
    slope = np.array([3.0, -2.0, 0.5][:dim])
    field = pos @ slope + 7.0
    nl = neighbours(pos, re)
    rows = interior(pos, re)
    n0 = lattice_reference(dim, re_l0)[0]
    nowhere = np.zeros(len(pos), bool)
    out = gradient(pos, nl.period, nl.start, nl.index, field, rows, np.ones(len(pos), bool), re, n0, False, nowhere,
                   nowhere, np.ones(len(pos)))
    assert np.allclose(out[rows], slope, rtol=1e-10)


@pytest.mark.parametrize("dim", [2, 3])
def test_corrected_gradient_is_exact_on_the_lattice_and_differs_off_it(dim):
    re_l0 = 2.1
    re = re_l0 * L0
    slope = np.array([3.0, -2.0, 0.5][:dim])
    n0 = lattice_reference(dim, re_l0)[0]
    for jitter in (0.0, 0.15):
        pos = lattice(dim, 12 if dim == 2 else 9, jitter=jitter)
        nl = neighbours(pos, re)
        rows = interior(pos, re)
        args = (pos, nl.period, nl.start, nl.index, pos @ slope, rows, np.ones(len(pos), bool), re, n0)
        nowhere = np.zeros(len(pos), bool)
        same = np.ones(len(pos))
        plain, corrected = gradient(*args, False, nowhere, nowhere, same), gradient(*args, True, nowhere, nowhere, same)
        if jitter == 0.0:
            assert np.allclose(corrected[rows], slope, rtol=1e-10) and np.allclose(plain[rows], slope, rtol=1e-10)
        else:
            assert not np.allclose(corrected[rows], plain[rows])


@pytest.mark.parametrize("dim", [2, 3])
def test_a_thin_wall_pushes_with_at_most_the_pressure_of_the_liquid_it_meets(dim):
    """A capped neighbour (a thin wall's particle, whose one pressure stands for both of its faces) enters the
    gradient with min(P_j, P_i): a wall at the bore's higher pressure pushes a particle like a wall at the
    particle's own, while a wall at a lower pressure enters as it is."""
    re = 2.1 * L0
    pos = lattice(dim, 7)
    centre = np.argmin(np.abs(pos - 3 * L0).sum(axis=1))
    beside = np.argmin(np.abs(pos - (pos[centre] + np.r_[np.zeros(dim - 1), L0])).sum(axis=1))
    nl = neighbours(pos, re)
    rows = np.zeros(len(pos), bool)
    rows[centre] = True
    capped = np.zeros(len(pos), bool)
    capped[beside] = True
    n0 = lattice_reference(dim, 2.1)[0]
    nowhere = np.zeros(len(pos), bool)

    def pushed(p_beside, cap):
        pressure = np.full(len(pos), 10.0)
        pressure[beside] = p_beside
        return gradient(pos, nl.period, nl.start, nl.index, pressure, rows, np.ones(len(pos), bool), re, n0, False,
                        nowhere, cap, np.ones(len(pos)))[centre]
    assert pushed(500.0, nowhere)[-1] > 0.0                                          # uncapped: pushed down hard
    assert np.allclose(pushed(500.0, capped), pushed(10.0, nowhere), atol=1e-12)     # capped at the own pressure
    assert np.allclose(pushed(4.0, capped), pushed(4.0, nowhere))                    # a lower one is not capped


@pytest.mark.parametrize("dim,re_l0", [(2, 2.1), (2, 3.1), (3, 2.1), (3, 3.1)])
def test_laplacian_of_a_quadratic_field(dim, re_l0):
    re = re_l0 * L0
    pos = lattice(dim, 14 if dim == 2 else 10)
    field = (pos ** 2).sum(axis=1)             # lap = 2 d
    nl = neighbours(pos, re)
    rows = interior(pos, re)
    n0, lam, _ = lattice_reference(dim, re_l0)
    out = laplacian(pos, nl.period, nl.start, nl.index, field, rows, np.ones(len(pos), bool), re, n0, lam * L0 ** 2)
    assert np.allclose(out[rows], 2.0 * dim, rtol=1e-9)


@pytest.mark.parametrize("dim", [2, 3])
def test_divergence_of_a_linear_velocity(dim):
    re_l0 = 2.1
    re = re_l0 * L0
    pos = lattice(dim, 12 if dim == 2 else 9)
    matrix = np.arange(1.0, dim * dim + 1).reshape(dim, dim)
    vel = pos @ matrix.T                      # div = trace
    nl = neighbours(pos, re)
    rows = interior(pos, re)
    n0 = lattice_reference(dim, re_l0)[0]
    out = divergence(pos, nl.period, nl.start, nl.index, vel, rows, np.ones(len(pos), bool), re, n0)
    assert np.allclose(out[rows], np.trace(matrix), rtol=1e-10)
