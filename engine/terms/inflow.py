"""Inflow: the liquid enters the bore at a prescribed velocity (PHYSICS 5: the inlet must be velocity-driven,
as the bore's Poiseuille pressure drop, 0.8 kPa per mm, dwarfs the drop's 13 Pa of Laplace pressure).

The top of the bore, two kernel radii deep, holds INFLOW particles. They move down at their column's
prescribed speed and, to every term, are a moving wall: those in the lower half take part in the
pressure equation (so the liquid below is pushed by them, with whatever pressure that needs), those in
the upper half are the wall's dummies, filling the kernel of the lower half so that the zone has no
free surface (a P = 0 top would draw the liquid up through it). All enter the viscous sum with their
own velocity. An inflow particle that passes the inlet plane becomes liquid; a column whose top
particle has moved one spacing down gets a new one at the top. The column speeds follow the chosen
profile and are scaled so that sum_c u_c l0^(d-1) = Q: the injected volume is exact on the lattice,
whatever rounding the bore's diameter needed.
"""
from dataclasses import dataclass, field

import numpy as np

from engine.particles import FLUID, INFLOW


@dataclass
class InflowZone:
    columns: np.ndarray     # (C, d-1) m, horizontal position of each bore column
    speed: np.ndarray       # (C,) m/s, downward speed of each column
    inlet: float            # m, height of the inlet plane: below it inflow particles are liquid
    seal: float             # m, height above which inflow particles are dummies (not in the pressure equation)
    top: float              # m, height at which a column's new particle appears
    l0: float               # m
    flow_rate: float        # m^3/s (2D: m^2/s), the prescribed Q
    highest: np.ndarray = field(default=None)     # (C,) m, height of each column's highest particle
    entered: int = 0        # inflow particles that have become liquid

    def __post_init__(self):
        if self.highest is None:
            self.highest = np.full(len(self.columns), self.top)

    def velocities(self, positions):
        """Prescribed velocity (N, d) of inflow particles at ``positions``, from their column."""
        column = self.column_of(positions)
        velocity = np.zeros_like(positions)
        velocity[:, -1] = -self.speed[column]
        return velocity

    def column_of(self, positions):
        offsets = positions[:, None, :-1] - self.columns[None, :, :]
        return (offsets ** 2).sum(axis=2).argmin(axis=1)

    def advance(self, dt):
        """Move the columns' tops with their particles (the particles move with their velocity)."""
        self.highest -= self.speed * dt

    def update(self, sim):
        """Turn inflow particles past the inlet into liquid and top up the columns."""
        p = sim.particles
        inflow = p.kind == INFLOW
        passed = inflow & (p.position[:, -1] < self.inlet)
        if passed.any():
            p.kind[passed] = FLUID
            sim.is_fluid[passed] = True
            self.entered += int(passed.sum())
        sim.in_equation[inflow] = p.position[inflow, -1] < self.seal
        due = self.highest + self.l0 <= self.top + 1e-9 * self.l0
        if not due.any():
            return
        added = []
        while due.any():
            self.highest[due] += self.l0
            added.append(np.column_stack([self.columns[due], self.highest[due]]))
            due = self.highest + self.l0 <= self.top + 1e-9 * self.l0
        sites = np.concatenate(added)
        sim.add_particles(sites, self.velocities(sites), INFLOW, phase=0)
