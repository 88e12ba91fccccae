"""Connected clusters of particles over the neighbour list: the drops of a catheter run
(engine/observe/detachment.py) and the bodies of liquid whose edges hold a contact line on a plate
(engine/terms/surface_forces.py)."""
import numpy as np
from numba import njit

from engine.kernels.neighbours import distance_squared

LINK = 1.5      # l0: particles closer than this belong to one cluster (the lattice's diagonal neighbours are 1.41 l0
                # apart; a neck thinner than that has broken)


@njit(cache=True)
def _find(parent, i):
    while parent[i] != i:
        parent[i] = parent[parent[i]]
        i = parent[i]
    return i


@njit(cache=True)
def label_clusters(pos, period, start, index, member, link):
    """Cluster label of every member particle (the smallest index in its cluster), -1 for non-members: two members
    closer than ``link`` (m) are in one cluster. Serial (union-find)."""
    n = member.shape[0]
    parent = np.arange(n)
    link2 = link * link
    for i in range(n):
        if not member[i]:
            continue
        for m in range(start[i], start[i + 1]):
            j = index[m]
            if j <= i or not member[j]:
                continue
            if distance_squared(pos, i, j, period) < link2:
                ri, rj = _find(parent, i), _find(parent, j)
                if ri != rj:
                    parent[max(ri, rj)] = min(ri, rj)
    labels = np.full(n, -1)
    for i in range(n):
        if member[i]:
            labels[i] = _find(parent, i)
    return labels


def cluster_sizes(labels):
    """Number of particles in each particle's cluster (0 for non-members)."""
    counts = np.bincount(labels[labels >= 0], minlength=len(labels))
    return np.where(labels >= 0, counts[np.maximum(labels, 0)], 0)
