"""Cell-list neighbour search with a Verlet skin (PHYSICS 1).

Pairs are found within ``cutoff = re_max + skin`` and stored as a compressed row list
(``start``, ``index``). The list stays valid until some particle has moved more than half the skin
since it was built, so it is rebuilt only as often as the motion needs. Periodic axes use the
minimum-image convention; their length must hold at least three cells (the spec checks this).
"""
import numpy as np
from numba import njit, prange

from engine.kernels.sparse import prefix_sum


@njit(cache=True, inline="always")
def _wrapped(dx, length):
    """A coordinate difference wrapped to the nearest image on a periodic axis (length > 0)."""
    if length > 0.0:
        dx -= length * np.floor(dx / length + 0.5)
    return dx


@njit(cache=True, inline="always")
def pair_offset(pos, i, j, period):
    """(dx, dy, dz, r) of r_j - r_i with periodic wrapping; dz = 0 in 2D.

    Kernels work on these scalars instead of small arrays, so no loop body allocates memory.
    """
    dx = _wrapped(pos[j, 0] - pos[i, 0], period[0])
    dy = _wrapped(pos[j, 1] - pos[i, 1], period[1])
    dz = _wrapped(pos[j, 2] - pos[i, 2], period[2]) if pos.shape[1] == 3 else 0.0
    return dx, dy, dz, np.sqrt(dx * dx + dy * dy + dz * dz)


@njit(cache=True, inline="always")
def distance_squared(pos, i, j, period):
    r2 = 0.0
    for axis in range(pos.shape[1]):
        dx = _wrapped(pos[j, axis] - pos[i, axis], period[axis])
        r2 += dx * dx
    return r2


@njit(cache=True)
def _bin_particles(pos, lower, cell_size, cells_per_axis):
    n, dim = pos.shape
    cell_of = np.empty(n, dtype=np.int64)
    for i in range(n):
        c = 0
        stride = 1
        for axis in range(dim):
            k = int(np.floor((pos[i, axis] - lower[axis]) / cell_size[axis]))
            k = min(max(k, 0), cells_per_axis[axis] - 1)
            c += k * stride
            stride *= cells_per_axis[axis]
        cell_of[i] = c
    total = 1
    for axis in range(dim):
        total *= cells_per_axis[axis]
    cell_start = np.zeros(total + 1, dtype=np.int64)
    for i in range(n):
        cell_start[cell_of[i] + 1] += 1
    for c in range(total):
        cell_start[c + 1] += cell_start[c]
    fill = cell_start[:-1].copy()
    cell_members = np.empty(n, dtype=np.int64)
    for i in range(n):
        cell_members[fill[cell_of[i]]] = i
        fill[cell_of[i]] += 1
    return cell_of, cell_start, cell_members


@njit(cache=True, inline="always")
def _neighbour_cell(home, offset, cells_per_axis, periodic):
    """Linear index of the cell at ``offset`` from the cell with coordinates ``home``, or -1 outside a
    bounded axis."""
    result = 0
    stride = 1
    for axis in range(offset.shape[0]):
        m = cells_per_axis[axis]
        k = home[axis] + offset[axis]
        if k < 0 or k >= m:
            if not periodic[axis]:
                return -1
            k %= m
        result += k * stride
        stride *= m
    return result


@njit(cache=True, inline="always")
def _pair_class(r2, cutoffs):
    """The first of the ascending ``cutoffs`` that a pair at squared distance r2 lies within (len(cutoffs) if none)."""
    k = 0
    while k < cutoffs.shape[0] and r2 >= cutoffs[k] * cutoffs[k]:
        k += 1
    return k


@njit(cache=True, parallel=True)
def _scan_pairs(pos, period, cutoff, cell_of, cell_start, cell_members, cells_per_axis, periodic,
                offsets, capacity, buffer, cutoffs, class_buffer):
    """Neighbours of particle i go to buffer[i * capacity:], and the class of each pair (``_pair_class`` of the
    short lists' ``cutoffs``) to the same place in ``class_buffer``; returns the true counts (may exceed
    capacity)."""
    n = pos.shape[0]
    cutoff2 = cutoff * cutoff
    counts = np.zeros(n, dtype=np.int64)
    dim = offsets.shape[1]
    for i in prange(n):
        found = 0
        base = i * capacity
        home = np.empty(dim, dtype=np.int64)
        rest = cell_of[i]
        for axis in range(dim):
            home[axis] = rest % cells_per_axis[axis]
            rest //= cells_per_axis[axis]
        for o in range(offsets.shape[0]):
            c = _neighbour_cell(home, offsets[o], cells_per_axis, periodic)
            if c < 0:
                continue
            for m in range(cell_start[c], cell_start[c + 1]):
                j = cell_members[m]
                if j == i:
                    continue
                r2 = distance_squared(pos, i, j, period)
                if r2 < cutoff2:
                    if found < capacity:
                        buffer[base + found] = j
                        class_buffer[base + found] = _pair_class(r2, cutoffs)
                    found += 1
        counts[i] = found
    return counts


@njit(cache=True, parallel=True)
def _compact(buffer, class_buffer, capacity, counts, start):
    """The pairs and their classes out of the scan's fixed-capacity rows, packed."""
    index = np.empty(start[-1], dtype=np.int32)
    classes = np.empty(start[-1], dtype=np.int8)
    for i in prange(counts.shape[0]):
        for k in range(counts[i]):
            index[start[i] + k] = buffer[i * capacity + k]
            classes[start[i] + k] = class_buffer[i * capacity + k]
    return index, classes


@njit(cache=True, parallel=True)
def _keep_pairs(start, index, classes, keep):
    """The pairs where ``keep`` holds, with their classes, each particle's in the same order."""
    n = start.shape[0] - 1
    counts = np.zeros(n, dtype=np.int64)
    for i in prange(n):
        c = 0
        for m in range(start[i], start[i + 1]):
            if keep[m]:
                c += 1
        counts[i] = c
    kept_start = prefix_sum(counts)
    kept_index = np.empty(kept_start[n], dtype=index.dtype)
    kept_classes = np.empty(kept_start[n], dtype=classes.dtype)
    for i in prange(n):
        k = kept_start[i]
        for m in range(start[i], start[i + 1]):
            if keep[m]:
                kept_index[k] = index[m]
                kept_classes[k] = classes[m]
                k += 1
    return kept_start, kept_index, kept_classes


@njit(cache=True, parallel=True)
def max_displacement(pos, reference, period):
    n = pos.shape[0]
    worst = np.zeros(n)
    for i in prange(n):
        r2 = 0.0
        for axis in range(pos.shape[1]):
            dx = _wrapped(pos[i, axis] - reference[i, axis], period[axis])
            r2 += dx * dx
        worst[i] = r2
    return np.sqrt(worst.max()) if n > 0 else 0.0


class NeighbourList:
    """Verlet neighbour list over all particles; call :meth:`refresh` before each use.

    Kernels of a smaller radius than the cutoff ask :meth:`within` for their pairs: for each radius named in
    ``radii`` the list keeps the pairs within that radius plus the skin, in the full list's order, so a short
    kernel walks only the pairs it can use and adds them up in the same order (the same sums, bit for bit).
    """

    def __init__(self, dimension, lower, upper, period, cutoff_radius, skin, pair_filter=None, radii=()):
        self.dimension = dimension
        self.period = np.asarray(period, dtype=np.float64)
        self.periodic = self.period > 0
        self.cutoff = cutoff_radius + skin
        self.skin = skin
        self.lower = np.asarray(lower, dtype=np.float64)
        extent = np.asarray(upper, dtype=np.float64) - self.lower
        # cells of at least half a cutoff, searched two cells out: 5^d half-size cells hold 1.7x (3D) fewer
        # candidates than 3^d full-size ones; a whole number of cells per axis keeps periodic images aligned
        span = 2
        self.cells_per_axis = np.maximum(1, np.floor(extent * span / self.cutoff)).astype(np.int64)
        self.cell_size = extent / self.cells_per_axis
        steps = list(range(-span, span + 1))
        self.offsets = np.array(np.meshgrid(*([steps] * dimension), indexing="ij")).reshape(dimension, -1).T
        self.offsets = np.ascontiguousarray(self.offsets, dtype=np.int64)
        self.capacity = 0
        self.start = np.zeros(1, dtype=np.int64)
        self.index = np.zeros(0, dtype=np.int32)
        self.reference = None
        self.builds = 0
        self.pair_filter = pair_filter    # callable(pos, start, index) -> keep (one bool per pair): a thin wall hides
                                          # the pairs it leaves out
        self.radii = sorted(r for r in set(radii) if r < cutoff_radius)
        self._within = {}                 # radius -> (start, index) of the pairs within radius + skin

    def invalidate(self):
        """Force a rebuild at the next refresh (particles were added or removed)."""
        self.reference = None

    def is_stale(self, pos):
        """True when some particle moved more than half the skin since the last build (or none was built)."""
        return (self.reference is None or self.reference.shape != pos.shape
                or 2.0 * max_displacement(pos, self.reference, self.period) >= self.skin)

    def refresh(self, pos):
        """Rebuild the list if it is stale; returns whether it was rebuilt."""
        if not self.is_stale(pos):
            return False
        self.build(pos)
        return True

    def cell_order(self, pos):
        """Particle indices sorted by cell: renumbering particles in this order keeps neighbours close in
        memory, which makes every pair loop (and the sparse solves) far more cache-friendly."""
        return _bin_particles(pos, self.lower, self.cell_size, self.cells_per_axis)[2]

    def build(self, pos):
        """One pass into a fixed-capacity buffer, repeated with a larger capacity if some particle overflows it."""
        cell_of, cell_start, members = _bin_particles(pos, self.lower, self.cell_size, self.cells_per_axis)
        cutoffs = np.array(self.radii, dtype=np.float64) + self.skin
        while True:
            buffer = np.empty(pos.shape[0] * self.capacity, dtype=np.int32)
            class_buffer = np.empty(pos.shape[0] * self.capacity, dtype=np.int8)
            counts = _scan_pairs(pos, self.period, self.cutoff, cell_of, cell_start, members, self.cells_per_axis,
                                 self.periodic, self.offsets, self.capacity, buffer, cutoffs, class_buffer)
            most = int(counts.max()) if counts.size else 0
            if most <= self.capacity:
                break
            self.capacity = int(1.25 * most) + 8
        self.start = np.zeros(pos.shape[0] + 1, dtype=np.int64)
        np.cumsum(counts, out=self.start[1:])
        self.index, classes = _compact(buffer, class_buffer, self.capacity, counts, self.start)
        if self.pair_filter is not None:
            keep = np.asarray(self.pair_filter(pos, self.start, self.index), dtype=np.bool_)
            if keep.shape != self.index.shape:
                raise ValueError(f"pair filter gave {keep.shape} flags for {self.index.shape[0]} pairs")
            self.start, self.index, classes = _keep_pairs(self.start, self.index, classes, keep)
        if self.radii:
            for k, radius in enumerate(self.radii):     # the pairs within radius + skin, in the full list's order
                self._within[radius] = _keep_pairs(self.start, self.index, classes, classes <= k)[:2]
        self.reference = pos.copy()
        self.builds += 1

    def within(self, radius):
        """(start, index) of the smallest kept list that holds every pair closer than ``radius`` (m)."""
        for kept in self.radii:
            if radius <= kept:
                return self._within[kept]
        return self.start, self.index
