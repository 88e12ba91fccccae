"""Case kinds: what is simulated, in SI units, with the checks that need more than one field.

Geometry convention for every kind: the vertical axis is the last one (y in 2D, z in 3D); wall
surfaces lie on the boundaries given here; fluid particles fill cells of size l0 inside them and
wall particles sit at depths 0.5 l0, 1.5 l0, ... behind the surfaces (see engine/scene).
"""
import math
from typing import Annotated, Literal, Union

from pydantic import BaseModel, Field, RootModel, model_validator

from engine.spec.fields import STRICT, quantity
from engine.spec.materials import Liquid
from engine.spec.numerics import Numerics


def wall_layers(numerics: Numerics) -> int:
    """Wall plus dummy layers needed so a fluid particle at the wall has full kernel support."""
    largest = numerics.largest_radius() / numerics.l0
    return max(1, math.ceil(largest - 1.0))


class CaseBase(BaseModel):
    model_config = STRICT
    name: str = Field("", description="Name of the case, for reports; defaults to the file name.", max_length=100)
    description: str = Field("", description="What the case shows.", max_length=2000)
    liquid: Liquid = Field(description="The liquid.")
    gravity: float = quantity(9.81, unit="m/s^2", description="Gravitational acceleration, along -y (2D) or -z (3D)",
                              ge=0.0, le=100.0)
    numerics: Numerics = Field(description="Resolution, time stepping and solvers.")

    def fluid_extents(self) -> dict[str, float]:
        """Lengths (m) that must each hold at least two kernel radii, by field name."""
        raise NotImplementedError

    def estimate_particles(self) -> int:
        raise NotImplementedError

    @model_validator(mode="after")
    def _check_resolution(self):
        l0 = self.numerics.l0
        needed = 2.0 * self.numerics.largest_radius() / l0
        problems = []
        for field, length in self.fluid_extents().items():
            if length / l0 < needed:
                problems.append(f"numerics.l0 = {l0:g} m is too coarse: {field} = {length:g} m holds "
                                f"{length / l0:.3g} particle spacings, at least {needed:.3g} (two kernel radii) are "
                                f"needed, so l0 must be <= {length / needed:.3g} m")
        estimate = self.estimate_particles()
        if estimate > self.numerics.max_particles:
            problems.append(f"numerics.l0 = {l0:g} m gives about {estimate:,} particles, above numerics.max_particles "
                            f"= {self.numerics.max_particles:,}; use a larger l0 or raise the ceiling")
        if problems:
            raise ValueError("; ".join(problems))
        return self


def _count(lengths, l0):
    return [max(1, round(x / l0)) for x in lengths]


class HydrostaticCase(CaseBase):
    """A liquid at rest in an open tank: pressure against rho g (H - z) (PHYSICS 6)."""
    kind: Literal["hydrostatic"] = "hydrostatic"
    tank_width: float = quantity(unit="m", description="Inner width of the tank (both horizontal sides in 3D)",
                                 gt=0.0, le=10.0)
    liquid_depth: float = quantity(unit="m", description="Depth H of the liquid at rest", gt=0.0, le=10.0)
    wall_height: float = quantity(unit="m", description="Height of the side walls above the floor", gt=0.0, le=20.0)

    def fluid_extents(self):
        return {"tank_width": self.tank_width, "liquid_depth": self.liquid_depth}

    def estimate_particles(self):
        d, l0, layers = self.numerics.dimension, self.numerics.l0, wall_layers(self.numerics)
        nx, nh, nw = _count([self.tank_width, self.liquid_depth, self.wall_height], l0)
        across = nx + 2 * layers
        return nx ** (d - 1) * nh + across ** (d - 1) * (nw + layers) - nx ** (d - 1) * nw

    @model_validator(mode="after")
    def _walls_hold_the_liquid(self):
        if self.wall_height < self.liquid_depth:
            raise ValueError(f"wall_height = {self.wall_height:g} m is below liquid_depth = {self.liquid_depth:g} m")
        return self


class DamBreakCase(CaseBase):
    """A liquid column collapses along the floor of a tank (Koshizuka & Oka 1996; Martin & Moyce 1952)."""
    kind: Literal["dam_break"] = "dam_break"
    column_width: float = quantity(unit="m", description="Width L of the liquid column, against the left wall",
                                   gt=0.0, le=10.0)
    column_height: float = quantity(unit="m", description="Height of the liquid column", gt=0.0, le=10.0)
    tank_width: float = quantity(unit="m", description="Inner width of the tank", gt=0.0, le=40.0)
    tank_height: float = quantity(unit="m", description="Height of the tank walls", gt=0.0, le=40.0)
    tank_depth: float = quantity(0.0, unit="m", description="Inner depth of the tank in 3D (ignored in 2D)",
                                 ge=0.0, le=10.0)

    def fluid_extents(self):
        extents = {"column_width": self.column_width, "column_height": self.column_height}
        if self.numerics.dimension == 3:
            extents["tank_depth"] = self.tank_depth
        return extents

    def estimate_particles(self):
        d, l0, layers = self.numerics.dimension, self.numerics.l0, wall_layers(self.numerics)
        nc, nh, nt, ntop = _count([self.column_width, self.column_height, self.tank_width, self.tank_height], l0)
        ndepth = _count([self.tank_depth], l0)[0] if d == 3 else 1
        fluid = nc * nh * ndepth
        outer = (nt + 2 * layers) * (ntop + layers) * ((ndepth + 2 * layers) if d == 3 else 1)
        inner = nt * ntop * ndepth
        return fluid + outer - inner

    @model_validator(mode="after")
    def _column_fits(self):
        if self.column_width > self.tank_width or self.column_height > self.tank_height:
            raise ValueError(f"the column ({self.column_width:g} x {self.column_height:g} m) does not fit the tank "
                             f"({self.tank_width:g} x {self.tank_height:g} m)")
        return self


class PoiseuilleCase(CaseBase):
    """Plane channel flow driven by a body force along x, periodic along the channel (PHYSICS 6)."""
    kind: Literal["poiseuille"] = "poiseuille"
    gravity: float = quantity(0.0, unit="m/s^2", description="Not used: the flow is driven by body_force",
                              ge=0.0, le=0.0)
    channel_width: float = quantity(unit="m", description="Distance L between the no-slip walls", gt=0.0, le=1.0)
    channel_length: float = quantity(unit="m", description="Periodic length along the flow (and across it in 3D)",
                                     gt=0.0, le=1.0)
    body_force: float = quantity(unit="m/s^2", description="Driving acceleration F along x; u_max = F L^2/(8 nu)",
                                 gt=0.0, le=1.0e4)

    def fluid_extents(self):
        return {"channel_width": self.channel_width}

    @model_validator(mode="after")
    def _periodic_length_holds_three_cells(self):
        numerics = self.numerics
        cell = numerics.largest_radius() + numerics.neighbour_skin * numerics.l0
        if self.channel_length < 3.0 * cell:
            raise ValueError(f"channel_length = {self.channel_length:g} m must be at least three neighbour cells "
                             f"(3 x {cell:.3g} m = {3 * cell:.3g} m) for the periodic images to be found")
        return self

    def estimate_particles(self):
        d, l0, layers = self.numerics.dimension, self.numerics.l0, wall_layers(self.numerics)
        nw, nl = _count([self.channel_width, self.channel_length], l0)
        return nl ** (d - 1) * (nw + 2 * layers)


Case = Annotated[Union[HydrostaticCase, DamBreakCase, PoiseuilleCase], Field(discriminator="kind")]


class CaseSpec(RootModel[Case]):
    """Any case kind; ``kind`` selects the model."""


CASE_KINDS = {"hydrostatic": HydrostaticCase, "dam_break": DamBreakCase, "poiseuille": PoiseuilleCase}
