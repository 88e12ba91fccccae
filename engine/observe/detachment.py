"""Drop detachment in a catheter run (issue 4): connected clusters of the injected liquid and an event each
time one separates from the liquid attached to the tube.

Two liquid particles are connected when they are closer than ``LINK`` spacings (the lattice's diagonal
neighbours are 1.41 l0 apart; a neck thinner than that has broken). A cluster with liquid within that distance
of the tube (in the bore, on the tip's face or the outer wall) is attached. Any other cluster that stays apart
for ``CONFIRM`` consecutive steps (a neck that breaks for a step and closes again is not a drop) is reported
once, at the time it first came apart, as a ``detachment`` (at least ``drop_min_particles``) or a
``satellite``; liquid that rejoins the attached liquid (a satellite caught again) may be part of a later drop.
Each event carries the simulated time, the volume the particles hold (count x l0^d; in 2D m^2 per metre of
depth), the centroid, the mean velocity, the equivalent diameter and the contact angle of the liquid left on
the tube's outer wall. Events go to every observer as they happen (the result file's /events table, the CLI),
and to the summary's metrics.

With ``reduced_gravity`` nothing but the drop itself is simulated, so a drop that has fallen a neighbour
cutoff clear of the attached liquid, or has come within one of the region's floor or sides (a satellite
flung sideways), is removed: it can no longer act on anything (its particles stay in the mass balance).
"""
import math

import numpy as np

from engine.kernels.clusters import LINK, label_clusters
from engine.observe.references import harkins_brown_volume
from engine.particles import FLUID
from engine.simulate import Observer

CONFIRM = 5     # steps a cluster must stay apart before it counts as detached


def tube_contact_angle_deg(sim, liquid):
    """Contact angle (deg) of the ``liquid`` on the tube's outer wall, from its free-surface particles within 4 l0
    of the wall and 4 l0 below the highest of them (the contact line, for angles below 90 deg; above 90 the
    surface rises away from the wall and the band lies beside the line). The principal axis of those points in
    the (z, rho) plane (azimuths pooled in 3D, both walls in 2D) is the surface; the angle is the one it makes,
    through the liquid, with the wall pointing down. NaN where no meniscus is resolved: fewer than three points, a
    band shorter than two spacings along the surface (a contact line just above the tip), or an angle within
    atan(1/4) = 14 deg of 0 or 180, where the surface moves less than a spacing off the wall across the band's
    4 l0 (a film left on the wall)."""
    p, l0, tube = sim.particles, sim.l0, sim.scene.tube
    rho = np.sqrt((p.position[:, :-1] ** 2).sum(axis=1))
    z = p.position[:, -1]
    near = liquid & sim.surface & (rho > tube.outer) & (rho < tube.outer + 4.0 * l0) & (z > tube.tip)
    if near.sum() < 3:
        return math.nan
    band = near & (z > z[near].max() - 4.0 * l0)
    if band.sum() < 3:
        return math.nan
    points = np.column_stack((z[band], rho[band]))
    points -= points.mean(axis=0)
    axis = np.linalg.svd(points, full_matrices=False)[2][0]
    if axis[1] < 0.0:
        axis = -axis                                   # pointing away from the wall
    if np.ptp(points @ axis) < 2.0 * l0 or abs(axis[1]) < 0.25 * abs(axis[0]):
        return math.nan
    return math.degrees(math.acos(min(1.0, max(-1.0, -axis[0]))))


def equivalent_diameter(volume, dimension):
    """Diameter of the sphere (circle, in 2D) of the same volume (area)."""
    return (6.0 * volume / math.pi) ** (1.0 / 3.0) if dimension == 3 else math.sqrt(4.0 * volume / math.pi)


class DetachmentProbe(Observer):
    """Detects drops as they detach; the probe of ``catheter_injection`` cases."""

    def __init__(self, case):
        self.case = case
        self.events = []
        self.counted = np.zeros(0, dtype=np.int64)     # ids of particles already reported as detached
        self.falling = []                              # ids of detached drops not yet removed
        self.apart = {}                                # smallest id of a cluster apart -> (steps, first time)
        self.removed_particles = 0

    def on_start(self, sim):
        liquid = self._liquid(sim)
        self.liquid_at_start = int(liquid.sum())
        below = liquid & (sim.particles.position[:, -1] < sim.scene.tube.tip)
        # the pre-filled liquid took this long to inject (its particles, not the nominal prefill_volume)
        self.time_offset = below.sum() * sim.l0 ** sim.dimension / sim.inflow.flow_rate

    def _liquid(self, sim):
        p = sim.particles
        return (p.kind == FLUID) & (p.phase == 0)

    def _clusters(self, sim):
        """(liquid, cluster labels, labels of the clusters attached to the tube), or None while the neighbour
        list does not match the particles (they were just added: it is rebuilt at the next step)."""
        nl, p = sim.neighbours, sim.particles
        if nl.reference is None or nl.reference.shape != p.position.shape:
            return None
        liquid = self._liquid(sim)
        # the list was refreshed before the step's last moves (collisions, the corrector): a short list with a skin's
        # room beyond the link still holds every linked pair
        labels = label_clusters(p.position, nl.period, *nl.within(LINK * sim.l0 + nl.skin), liquid, LINK * sim.l0)
        return liquid, labels, np.unique(labels[liquid & self._touching_the_tube(sim)])

    def on_step(self, sim, health):
        clusters = self._clusters(sim)
        if clusters is None:
            return
        p = sim.particles
        liquid, labels, attached = clusters
        on_the_tube = liquid & np.isin(labels, attached)
        if len(self.counted):
            self.counted = np.setdiff1d(self.counted, p.ids[np.isin(labels, attached)])
        apart = {}
        for label in np.unique(labels[liquid]):
            if label in attached:
                continue
            rows = np.nonzero(labels == label)[0]
            ids = p.ids[rows]
            if np.isin(ids, self.counted).any():
                continue
            key = int(ids.min())
            steps, first = self.apart.get(key, (0, sim.t))
            if steps + 1 >= CONFIRM:
                self._report(sim, rows, first, on_the_tube)
            else:
                apart[key] = (steps + 1, first)
        self.apart = apart
        if self.case.ambient_model == "reduced_gravity":
            self._remove_fallen(sim, labels, attached)

    def _touching_the_tube(self, sim):
        """Particles within LINK spacings of the tube: in the bore, or against its tip face or outer wall (liquid
        above the tip's plane away from the tube, a satellite flung upwards, is not attached)."""
        p, tube, reach = sim.particles, sim.scene.tube, LINK * sim.l0
        z = p.position[:, -1]
        rho = np.sqrt((p.position[:, :-1] ** 2).sum(axis=1))
        return (z > tube.tip - reach) & (rho < tube.outer + reach)

    def _report(self, sim, rows, time, on_the_tube):
        p, d = sim.particles, sim.dimension
        volume = len(rows) * sim.l0 ** d
        kind = "detachment" if len(rows) >= self.case.drop_min_particles else "satellite"
        position, velocity = np.zeros(3), np.zeros(3)
        position[:d] = p.position[rows].mean(axis=0)
        velocity[:d] = p.velocity[rows].mean(axis=0)
        event = {"time_s": float(time), "kind": kind, "volume_m3": float(volume), "particles": int(len(rows)),
                 "position_m": position.tolist(), "velocity_m_s": velocity.tolist(),
                 "equivalent_diameter_m": equivalent_diameter(volume, d),
                 "tube_contact_angle_deg": tube_contact_angle_deg(sim, on_the_tube)}
        self.events.append(event)
        ids = p.ids[rows]
        self.counted = np.union1d(self.counted, ids)
        self.falling.append(ids)
        sim.announce(event)
        wanted = self.case.stop_after_drops
        if wanted is not None and sum(e["kind"] == "detachment" for e in self.events) >= wanted:
            sim.request_stop(f"stopped after {wanted} detached drop{'s' if wanted > 1 else ''} (stop_after_drops)")

    def _remove_fallen(self, sim, labels, attached):
        """Remove detached drops a neighbour cutoff below all attached liquid, or within one of the floor or
        the sides."""
        if not self.falling:
            return
        p = sim.particles
        attached_rows = np.isin(labels, attached) & (labels >= 0)
        lowest = p.position[attached_rows, -1].min() if attached_rows.any() else math.inf
        clearance = sim.neighbours.cutoff
        floor = sim.scene.lower[-1] + clearance
        inner_lower, inner_upper = sim.scene.lower[:-1] + clearance, sim.scene.upper[:-1] - clearance
        remove = np.zeros(p.count, dtype=bool)
        still = []
        for ids in self.falling:
            rows = np.isin(p.ids, ids) & ~np.isin(labels, attached)
            if not rows.any():
                continue
            top = p.position[rows, -1].max()
            sideways = (p.position[rows, :-1] < inner_lower).any() or (p.position[rows, :-1] > inner_upper).any()
            if top < lowest - clearance or p.position[rows, -1].min() < floor or sideways:
                remove |= rows
            else:
                still.append(ids)
        self.falling = still
        if remove.any():
            self.removed_particles += int(remove.sum())
            sim.remove_particles(remove)

    def metrics(self, sim):
        case, d = self.case, sim.dimension
        inflow = sim.inflow
        flow_rate = inflow.flow_rate
        offset = self.time_offset
        drops = []
        previous = -offset
        for event in self.events:
            if event["kind"] != "detachment":
                continue
            drops.append({**event, "injection_time_s": event["time_s"] + offset,
                          "interval_s": event["time_s"] - previous})
            previous = event["time_s"]
        present = int(self._liquid(sim).sum())
        clusters = self._clusters(sim)
        on_the_tube = self._liquid(sim) if clusters is None else clusters[0] & np.isin(clusters[1], clusters[2])
        particle_volume = sim.l0 ** d
        injected = self.liquid_at_start * particle_volume + flow_rate * sim.t
        held = (present + self.removed_particles) * particle_volume
        volumes = [drop["volume_m3"] for drop in drops]
        intervals = [drop["interval_s"] for drop in drops]
        return {
            "drops": drops,
            "satellites": sum(e["kind"] == "satellite" for e in self.events),
            "mean_drop_volume_m3": float(np.mean(volumes)) if volumes else None,
            "mean_drop_interval_s": float(np.mean(intervals)) if intervals else None,
            "flow_rate_m3_s": flow_rate,
            "injected_volume_m3": injected,
            "mass_balance_error_rel": held / injected - 1.0 if injected > 0 else 0.0,
            "young_angle_deg": case.young_angle_deg(),
            "tube_contact_angle_deg": tube_contact_angle_deg(sim, on_the_tube),
            "tate_volume_m3": case.tate_volume(),
            "harkins_brown_volume_m3": harkins_brown_volume(0.5 * case.tube.outer_diameter, case.tension(),
                                                            case.drop_weight_density())[0] if d == 3 else None,
            "time_offset_s": offset,
        }
