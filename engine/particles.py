"""Particle arrays shared by every term: positions, velocities, kinds, and wall geometry.

Kinds are small integers inside the arrays only; the spec and the result file name them
(``KIND_NAMES``). Wall particles take part in the pressure equation; dummy particles behind them
only fill the kernel support of the number density (PHYSICS 1, "Walls"). Inflow particles are liquid
that moves at a prescribed velocity: to every term they are a moving wall (engine/terms/inflow.py).
"""
from dataclasses import dataclass

import numpy as np

FLUID, WALL, DUMMY, INFLOW = 0, 1, 2, 3
KIND_NAMES = {FLUID: "fluid", WALL: "wall", DUMMY: "dummy", INFLOW: "inflow"}


@dataclass
class Particles:
    position: np.ndarray            # (N, d) m
    velocity: np.ndarray            # (N, d) m/s
    kind: np.ndarray                # (N,) int8, FLUID / WALL / DUMMY / INFLOW
    wall_normal: np.ndarray         # (N, d) unit normal into the fluid (walls and dummies), else 0
    wall_depth: np.ndarray          # (N,) m, distance behind the wall surface (walls and dummies)
    phase: np.ndarray = None        # (N,) int8 material index, 0 for the first liquid
    ids: np.ndarray = None          # (N,) int64, stable through the run
    pressure: np.ndarray = None     # (N,) Pa

    def __post_init__(self):
        n = len(self.kind)
        if self.phase is None:
            self.phase = np.zeros(n, dtype=np.int8)
        if self.ids is None:
            self.ids = np.arange(n, dtype=np.int64)
        if self.pressure is None:
            self.pressure = np.zeros(n)

    @property
    def count(self):
        return len(self.kind)

    # every per-particle array: renumbering by cell (Simulation.begin_step) reorders all of them together
    PER_PARTICLE = ("position", "velocity", "kind", "wall_normal", "wall_depth", "phase", "ids", "pressure")
