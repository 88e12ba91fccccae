"""Surface forces of a scene with tension: the pair potential, with the paper's model eqs 9-20, and with the
surface-pressure tension model the Young-Laplace pressure that the free surface holds and, where the liquid meets
a wall, the unbalanced Young force on the contact line.

Built once per run from the case; a scene without tension has no SurfaceForces at all, so it pays
nothing. Pairs whose coefficient is zero are skipped inside the kernel; the paper's kernel runs only
when the case chooses that model.
"""
import math

import numpy as np

from engine.kernels.clusters import LINK, cluster_sizes, label_clusters
from engine.particles import FLUID, INFLOW, WALL
from engine.spec.cases import wall_layers
from engine.terms.contact_line import (EDGE_REACH, LEAST_BODY, REJOIN, SPREAD, WET_REACH, claimed_contact_line_forces,
                                      contact_line_claims, contact_line_edge, contact_line_forces, dry_faces,
                                      spread_line_force, without_site_nearby)
from engine.terms.interfacial_tension import potential_acceleration
from engine.terms.surface_curvature import fill_unfitted, outward_normals, surface_curvature
from engine.terms.wettability import flat_surface_sums, option_codes, paper_acceleration, pair_coefficients


class SurfaceForces:
    """Tension and wettability accelerations of one run (PHYSICS 3 and 4)."""

    def __init__(self, case, scene):
        numerics = case.numerics
        self.dimension = d = numerics.dimension
        self.l0 = numerics.l0
        self.re = numerics.radius("tension")
        self.sigma = case.tension()
        layers = scene.wall_layers or wall_layers(numerics, True)
        self.coefficients = pair_coefficients(case, len(scene.material_density), layers)
        liquids = scene.material_density[:-1]
        self.mean_density = float(liquids.mean())
        self.least_viscosity = float(scene.material_viscosity[:-1].min())
        wettability = getattr(case, "wettability", None)
        self.paper = None
        if wettability is not None and wettability.model == "paper":
            options = wettability.paper
            t_n, t_t = flat_surface_sums(d, self.re / self.l0)
            # flat-lattice T in SI: units of l0^(3-d); the basis force in units of l0^2
            self.paper = dict(
                gamma_s=case.solid.surface_energy, gamma_l=self.sigma, gamma_sl=case.solid_liquid_energy,
                flat_tn=t_n * self.l0 ** (3 - d), flat_tt=t_t * self.l0 ** (3 - d), basis=abs(t_n) * self.l0 ** 2,
                heaviside_width=options.heaviside_width, codes=option_codes(options))
        self.surface_pressure = case.tension_method() == "surface_pressure"
        # with a surface pressure the wall acts through the contact line alone (no potential): its pull, N/m
        self.adhesion_tension = None
        if self.surface_pressure and wettability is not None:
            if wettability.model == "contact_angle":
                self.adhesion_tension = self.sigma * math.cos(math.radians(wettability.contact_angle))
            else:
                self.adhesion_tension = case.solid.surface_energy - case.solid_liquid_energy
        self.uses_potential = bool(np.any(self.coefficients != 0.0))
        self.has_forces = self.uses_potential or self.paper is not None or self.adhesion_tension is not None
        self.contact_cosine = None      # cos(theta) at the contact-line sites of the last step (NaN elsewhere)
        # one site per piece of line on a 2D plate, unless the case asks for the edge particles
        # (engine/terms/contact_line.py)
        self.one_site_per_line = self.adhesion_tension is not None and d == 2 and scene.tube is None and \
            wettability.contact_line_sites != "edge_particles"
        self.curvature_radius = numerics.radius("curvature")
        self.re_normal = numerics.radius("number_density")

    def capillary_dt(self, c1, c2):
        """Galusinski & Vigneaux's limit with Brackbill's inertial step (PHYSICS 1.9-1.10)."""
        brackbill = math.sqrt(self.mean_density * self.l0 ** 3 / (2.0 * math.pi * self.sigma))
        tau_mu = self.least_viscosity * self.l0 / self.sigma
        viscous = c2 * tau_mu
        return 0.5 * (viscous + math.sqrt(viscous ** 2 + 4.0 * (c1 * brackbill) ** 2))

    def pair_acceleration(self, sim, neighbours):
        """The pair forces' acceleration (N, d) in m/s^2 at the current positions: the potential's or the paper's
        (zero with the surface pressure alone). Where the wall's pull is a contact-line force, the step adds
        :meth:`contact_line_acceleration` to it."""
        p = sim.particles
        out = np.zeros_like(p.position)
        if self.uses_potential:
            out += potential_acceleration(p.position, neighbours.period, neighbours.start, neighbours.index, p.phase,
                                          sim.is_fluid, self.coefficients, sim.density, self.l0, self.re,
                                          self.l0 ** self.dimension)
        if self.paper is not None:
            liquid_kind = np.where(p.kind == INFLOW, FLUID, p.kind).astype(p.kind.dtype)   # inflow is liquid here
            out += paper_acceleration(p.position, neighbours.period, neighbours.start, neighbours.index, liquid_kind,
                                      p.phase, FLUID, 0, sim.surface, _padded(p.wall_normal), sim.density, self.l0,
                                      self.re, **self.paper)
        return out

    def contact_line_acceleration(self, sim, neighbours):
        """The unbalanced Young force on the contact line, shared out over the liquid at it
        (engine/terms/contact_line.py); the sites and their angles are kept in ``contact_cosine``. On a 2D plate the
        site is the liquid nearest to the edge of the wetted wall and the angle the cap's near it
        (:meth:`_plate_line_force`); elsewhere (a tube, whose tip is an edge of the solid; a 3D plate, where a drop
        spreading to 60 deg flung liquid off the plate with it, docs/wettability.md; or where the case asks for
        ``edge_particles``) the sites are the edge particles within reach of a dry wall of their own surface and
        the angle that of the surface beside them (:meth:`_edge_line_force`)."""
        contact = self.contact_faces(sim, neighbours)
        if self.one_site_per_line:
            force = self._plate_line_force(sim, neighbours, contact)
        else:
            force = self._edge_line_force(sim, neighbours, contact)
        p, nl = sim.particles, neighbours
        spread = min(SPREAD * self.l0, self.curvature_radius)
        return spread_line_force(p.position, nl.period, *nl.within(spread), force, sim.is_fluid, sim.density, self.l0,
                                 spread)

    def _plate_line_force(self, sim, neighbours, contact):
        """Line force (N/m) at the sites claimed by the edge of the wetted plate, from the angle of the cap's circle
        near each (docs/wettability.md, "One site per contact line")."""
        p, nl = sim.particles, neighbours
        faces, face_depth, face_dry, _ = contact
        surface = sim.surface & sim.is_fluid
        pairs = nl.within(LINK * self.l0)
        body = label_clusters(p.position, nl.period, *pairs, sim.is_fluid, LINK * self.l0)
        # a fragment (a particle or a few flung off the line) has no cap to measure: it neither wets the plate nor
        # holds a site, so the drop's own edge keeps its site beside it (docs/wettability.md, "The foot was a
        # fragment"); one that was a fragment last step joins a body only within REJOIN l0 of it (sim.in_body
        # carries the membership from step to step)
        in_body = cluster_sizes(body) >= LEAST_BODY
        joining = in_body & ~sim.in_body
        if joining.any():       # the closer labelling only where a fragment would join (most steps none does)
            close = label_clusters(p.position, nl.period, *pairs, sim.is_fluid, REJOIN * self.l0)
            in_body &= sim.in_body | (cluster_sizes(close) >= LEAST_BODY)
        sim.in_body = in_body
        claim_wall, claim_face, claims = contact_line_claims(p.position, nl.period, nl.start, nl.index, in_body,
                                                             p.kind == WALL, faces, face_depth,
                                                             self._standing_dry(sim, nl, contact, in_body), self.l0)
        normals = outward_normals(p.position, nl.period, *nl.within(self.re_normal), surface | (claim_wall >= 0),
                                  sim.in_equation, self.re_normal)
        kappa = surface_curvature(p.position, nl.period, nl.start, nl.index, surface, normals, self.curvature_radius,
                                  (self.dimension - 1) / self.l0)
        # the circle passes through the surface whose curvature is its own, not the contact line's (held_pressure)
        off_line = surface & ~self.contact_line_particles(sim, neighbours, face_dry)
        force, self.contact_cosine = claimed_contact_line_forces(p.position, nl.period, claim_wall, claim_face, claims,
                                                                 faces, face_depth, np.flatnonzero(off_line), body,
                                                                 normals, kappa, self.l0, self.sigma,
                                                                 self.adhesion_tension)
        return force

    def _standing_dry(self, sim, neighbours, contact, liquid):
        """``face_dry`` of ``contact`` with the plate's first wall layer dry where no ``liquid`` stands on it
        (:func:`dry_faces` from the wall's surface): the free-surface flag, a threshold on the number density, flips
        at the line from step to step, and the claim with it (docs/wettability.md, "One site per contact line")."""
        p = sim.particles
        faces, face_depth, face_dry, _ = contact
        first_layer = (p.kind == WALL) & (p.wall_depth < self.l0)
        dry = face_dry.copy()
        standing = dry_faces(p.position, neighbours.period, *neighbours.within((WET_REACH + 1.0) * self.l0),
                             np.repeat(liquid[:, None], 2, axis=1), first_layer, faces, face_depth, self.l0,
                             WET_REACH * self.l0, True)
        dry[first_layer, 0] = standing[first_layer, 0]
        return dry

    def _edge_line_force(self, sim, neighbours, contact):
        """Line force (N/m) at the edge particles of the wetted walls (a dry wall particle of their own surface
        within EDGE_REACH l0), from the plane of the surface beside each."""
        p, nl = sim.particles, neighbours
        surface = sim.surface & sim.is_fluid
        is_wall = p.kind == WALL
        faces, face_depth, face_dry, reaches = contact
        edge = self.contact_line_particles(sim, neighbours, face_dry)
        normals = outward_normals(p.position, nl.period, *nl.within(self.re_normal), surface | edge, sim.in_equation,
                                  self.re_normal)
        kappa = surface_curvature(p.position, nl.period, nl.start, nl.index, surface, normals, self.curvature_radius,
                                  (self.dimension - 1) / self.l0)
        args = (p.position, nl.period, nl.start, nl.index, surface)
        tail = (kappa, self.curvature_radius, self.l0, self.sigma, self.adhesion_tension)
        force, self.contact_cosine = contact_line_forces(*args, edge, is_wall, faces, face_depth, face_dry, reaches,
                                                         normals, np.zeros_like(normals), *tail)
        # an edge particle under an overhang with no site near it: its normal (the dummy layers under the wall are
        # not in the pressure equation) can tilt into the wall so that no fit agrees with it, and a contact line
        # without a site stays pinned (a Table 2 drop stopped at 40 deg); such a particle is fitted about its
        # normal among all particles
        orphans = without_site_nearby(p.position, nl.period, *nl.within(EDGE_REACH * self.l0), edge & ~surface,
                                      np.isfinite(self.contact_cosine), EDGE_REACH * self.l0)
        if orphans.any():
            filled_normals = outward_normals(p.position, nl.period, *nl.within(self.re_normal), orphans,
                                             np.ones(p.count, dtype=np.bool_), self.re_normal)
            extra, cosine = contact_line_forces(*args, orphans, is_wall, faces, face_depth, face_dry, reaches,
                                                normals, filled_normals, *tail)
            rescued = np.isfinite(cosine)
            force[rescued] = extra[rescued]
            self.contact_cosine[rescued] = cosine[rescued]
        return force

    def contact_line_particles(self, sim, neighbours, face_dry=None):
        """The liquid particles at the edge of the wetted wall, those with a dry wall particle within EDGE_REACH l0
        (engine/terms/contact_line.py); ``face_dry`` from :meth:`contact_faces`, found here when not given."""
        if face_dry is None:
            face_dry = self.contact_faces(sim, neighbours)[2]
        # kernels of a short reach walk the short list that holds it (the same pairs, in the same order)
        return contact_line_edge(sim.particles.position, neighbours.period,
                                 *neighbours.within(EDGE_REACH * self.l0), sim.is_fluid, face_dry.any(axis=1),
                                 self.l0)

    def contact_faces(self, sim, neighbours):
        """The wall surfaces a contact line can run on: each wall particle's own (its no-slip normal and depth),
        and for a tube's lowest row also the tip face; whether each is dry; and which liquid particles lie over
        each kind of face. A plate's particle is dry where it is on the free surface; a thin wall is never a free
        surface (engine/simulate.py), so its faces are dry where no liquid lies in front of them."""
        p, d, l0 = sim.particles, self.dimension, self.l0
        n = p.count
        faces, depth = np.zeros((n, 2, 3)), np.zeros((n, 2))
        faces[:, 0, :d] = p.wall_normal
        depth[:, 0] = p.wall_depth
        dry = np.zeros((n, 2), dtype=bool)
        dry[:, 0] = sim.surface & (p.kind == WALL)
        reaches = np.ones((n, 2), dtype=bool)
        tube = sim.scene.tube
        if tube is not None:
            wetting, reaches = tube.contact_faces(p.position, p.wall_normal, sim.thin_wall, sim.is_fluid, faces, depth,
                                                  l0)
            thin = dry_faces(p.position, neighbours.period, neighbours.start, neighbours.index, wetting,
                             sim.thin_wall, faces, depth, l0, EDGE_REACH * l0, False)
            dry[sim.thin_wall] = thin[sim.thin_wall]
        return faces, depth, dry, reaches

    def held_pressure(self, sim, neighbours):
        """The pressure (Pa) that the free-surface liquid particles hold in the PPE: sigma kappa (Young-Laplace),
        kappa taken at the surface, half a spacing out from the particles' own layer
        (engine/terms/surface_curvature.py). The contact line's particles take the curvature of the surface beside
        them, as their own fit is one-sided (docs/wettability.md, "The contact line holds the surface's pressure")."""
        p, d = sim.particles, self.dimension
        surface = sim.surface & sim.is_fluid
        normals = outward_normals(p.position, neighbours.period, *neighbours.within(self.re_normal), surface,
                                  sim.in_equation, self.re_normal)
        kappa = surface_curvature(p.position, neighbours.period, neighbours.start, neighbours.index, surface, normals,
                                  self.curvature_radius, (d - 1) / self.l0)
        if self.adhesion_tension is not None:
            # at the contact line the fit is one-sided and turns with the wall, reading the corner as curvature
            kappa[self.contact_line_particles(sim, neighbours)] = np.nan
        kappa = fill_unfitted(p.position, neighbours.period, neighbours.start, neighbours.index, surface, kappa,
                              self.curvature_radius)
        return self.sigma * kappa / (1.0 + kappa * self.l0 / (2.0 * (d - 1)))


def _padded(normals):
    """Wall normals with a zero third component in 2D, as the paper's kernel reads three."""
    if normals.shape[1] == 3:
        return normals
    return np.concatenate([normals, np.zeros((len(normals), 1))], axis=1)
