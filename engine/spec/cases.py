"""Case kinds: what is simulated, in SI units, with the checks that need more than one field.

Geometry convention for every kind: the vertical axis is the last one (y in 2D, z in 3D); wall
surfaces lie on the boundaries given here; fluid particles fill cells of size l0 inside them and
wall particles sit at depths 0.5 l0, 1.5 l0, ... behind the surfaces (see engine/scene).
"""
import math
from typing import Annotated, ClassVar, Literal, Optional, Union

from pydantic import BaseModel, Field, RootModel, model_validator

from engine.spec.fields import STRICT, quantity
from engine.spec.materials import Liquid, Solid
from engine.spec.numerics import Numerics
from engine.spec.wettability import Wettability


def wall_layers(numerics: Numerics, tension: bool = False) -> int:
    """Wall plus dummy layers needed so a fluid particle at the wall has full kernel support (and, in scenes
    with tension, the full reach of the potential)."""
    largest = numerics.largest_radius(tension) / numerics.l0
    return max(1, math.ceil(largest - 1.0))


class CaseBase(BaseModel):
    model_config = STRICT
    name: str = Field("", description="Name of the case, for reports; defaults to the file name.", max_length=100)
    description: str = Field("", description="What the case shows.", max_length=2000)
    liquid: Liquid = Field(description="The liquid.")
    gravity: float = quantity(9.81, unit="m/s^2", description="Gravitational acceleration, along -y (2D) or -z (3D)",
                              ge=0.0, le=100.0)
    numerics: Numerics = Field(description="Resolution, time stepping and solvers.")

    has_tension: ClassVar[bool] = False     # kinds with interfacial tension say so: it adds the potential to the scene

    def fluid_extents(self) -> dict[str, float]:
        """Lengths (m) that must each hold at least two kernel radii, by field name."""
        raise NotImplementedError

    def estimate_particles(self) -> int:
        raise NotImplementedError

    def ambient_particles(self) -> Optional[Liquid]:
        """The ambient liquid when the scene holds it as particles, else None."""
        return getattr(self, "ambient", None)

    def tension_method(self) -> str:
        """How the liquid's own tension acts: 'potential' (PHYSICS 3) or 'surface_pressure'
        (engine/terms/surface_curvature.py); drop kinds offer the second."""
        return "potential"

    @model_validator(mode="after")
    def _check_resolution(self):
        l0 = self.numerics.l0
        needed = 2.0 * self.numerics.largest_radius(self.has_tension and self.tension_method()) / l0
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


class TankLattice(BaseModel):
    """The lattice a tank's particles are laid out on (the open-tank kinds)."""
    lattice: Literal["square", "triangular"] = Field(
        "square", description="How the particles are laid out: square, or triangular (2D only: liquid, walls and "
        "dummies on one triangular lattice with the square lattice's n0, which holds still where the square one "
        "lets a column slide; docs/validation.md)")

    @model_validator(mode="after")
    def _triangular_is_2d(self):
        if self.lattice == "triangular" and self.numerics.dimension != 2:
            raise ValueError("lattice = triangular is built in 2D only (numerics.dimension = 2); use square in 3D")
        return self


class HydrostaticCase(TankLattice, CaseBase):
    """A liquid at rest in an open tank: pressure against rho g (H - z) (PHYSICS 6)."""
    kind: Literal["hydrostatic"] = "hydrostatic"
    tank_width: float = quantity(unit="m", description="Inner width of the tank (both horizontal sides in 3D)",
                                 gt=0.0, le=10.0)
    liquid_depth: float = quantity(unit="m", description="Depth H of the liquid at rest", gt=0.0, le=10.0)
    wall_height: float = quantity(unit="m", description="Height of the side walls above the floor", gt=0.0, le=20.0)
    settle_time: float = quantity(0.0, unit="s", description="Before the clock starts, run this long with the "
                                  "velocities damped, then set them to zero: the start is then the discrete "
                                  "equilibrium rather than the lattice (0: start from the lattice)", ge=0.0, le=100.0)
    settle_damping_time: float = quantity(0.01, unit="s", description="Decay time of the velocities while settling "
                                          "(each step multiplies them by exp(-dt / this))", gt=0.0, le=100.0)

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


class DamBreakCase(TankLattice, CaseBase):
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


def young_angle_deg(solid_energy, liquid_energy, solid_liquid_energy):
    """Young's angle (deg) of the three energies (paper eq. 4), 0 for complete wetting; derived, never an input."""
    cos_theta = (solid_energy - solid_liquid_energy) / liquid_energy
    return math.degrees(math.acos(min(1.0, max(-1.0, cos_theta))))


def surface_pressure_checks(case, ambient_particles: bool, without_ambient: str):
    """Refuse what cannot go with tension_model = 'surface_pressure' (a case that uses the potential passes)."""
    if case.tension_method() != "surface_pressure":
        return
    if ambient_particles:
        raise ValueError(f"tension_model = 'surface_pressure' acts on a free surface: {without_ambient}, or use "
                         "tension_model = 'potential' for a drop in an ambient liquid")
    if case.numerics.pressure.negative == "clamp":
        raise ValueError("numerics.pressure.negative = 'clamp' cannot go with tension_model = 'surface_pressure': "
                         "a concave surface holds a negative pressure, and clamping beside it tears the drop "
                         "apart (docs/wettability.md); leave it out or set 'keep'")
    wettability = getattr(case, "wettability", None)
    if wettability is not None and wettability.model == "paper":
        raise ValueError("wettability.model = 'paper' carries the liquid's own tension (eqs 9-20), so it cannot "
                         "go with tension_model = 'surface_pressure': use tension_model = 'potential' or leave "
                         "it out")


class DropCaseBase(CaseBase):
    """A drop of ``liquid`` with interfacial tension, in vacuum (a free surface) or in an ambient liquid."""
    gravity: float = quantity(0.0, unit="m/s^2", description="Gravitational acceleration, along -y (2D) or -z (3D)",
                              ge=0.0, le=100.0)
    ambient: Optional[Liquid] = Field(None, description="The surrounding liquid, as particles filling a closed box; "
                                      "none: the drop has a free surface.")
    interfacial_tension: Optional[float] = quantity(
        None, unit="N/m", description="Tension between liquid and ambient; default: liquid.surface_energy",
        gt=0.0, le=1.0)
    drop_radius: float = quantity(unit="m", description="Radius of the drop (of the circle or sphere of the same "
                                  "area or volume as its initial shape)", gt=0.0, le=1.0)
    initial_disorder: float = quantity(0.0, unit="l0", description="Largest random displacement of the drop's "
                                       "particles from the lattice at the start (a stress test; fixed seed)",
                                       ge=0.0, le=0.4)

    tension_model: Optional[Literal["potential", "surface_pressure"]] = Field(
        None, description="How the tension acts: potential, the inter-particle potential of PHYSICS 3 (it also gives "
        "the liquid a shear stiffness at rest; a wall joins it through the wettability model), or surface_pressure, "
        "the Young-Laplace jump sigma kappa that the free-surface particles hold in the pressure equation, kappa "
        "fitted to the surface (no bulk force; needs a free surface), with a wall acting through the unbalanced "
        "Young force on the contact line. Default: surface_pressure in vacuum, which meets the Laplace, period and "
        "most sessile-angle bars where the potential misses them (docs/wettability.md); potential with an ambient "
        "in particles, with the paper's wettability model, or where numerics.pressure.negative is set to 'clamp' "
        "(as specs stored before this model are).")

    has_tension: ClassVar[bool] = True

    def tension_method(self) -> str:
        if self.tension_model is not None:
            return self.tension_model
        wettability = getattr(self, "wettability", None)
        if self.ambient is not None or self.numerics.pressure.negative == "clamp" or \
                (wettability is not None and wettability.model == "paper"):
            return "potential"      # specs stored before the surface pressure name the clamp: they keep the potential
        return "surface_pressure"

    @model_validator(mode="after")
    def _surface_pressure_needs_a_free_surface(self):
        surface_pressure_checks(self, self.ambient is not None, "leave ambient out")
        return self

    def tension(self) -> float:
        """sigma (N/m) of the drop's surface: against the ambient, or the liquid's surface energy."""
        if self.ambient is not None and self.interfacial_tension is not None:
            return self.interfacial_tension
        return self.liquid.surface_energy

    @model_validator(mode="after")
    def _needs_tension(self):
        if self.tension() <= 0.0:
            raise ValueError("liquid.surface_energy must be > 0 N/m: a drop case needs interfacial tension")
        if self.interfacial_tension is not None and self.ambient is None:
            raise ValueError("interfacial_tension is the tension against the ambient; give ambient, or set "
                             "liquid.surface_energy for a free surface")
        return self


class DropletCase(DropCaseBase):
    """A free drop, released from a square (or an ellipse), relaxing to a circle or sphere (PHYSICS 6):
    the Laplace pressure jump and the period of its shape oscillation."""
    kind: Literal["droplet"] = "droplet"
    initial_shape: Literal["square", "ellipse"] = Field(
        "square", description="square (a cube in 3D; oscillates in mode 4) or ellipse (a prolate spheroid along "
        "x in 3D; mode 2).")
    aspect_ratio: float = quantity(1.3, unit="1", description="Ratio of the long to the short axis of the initial "
                                   "ellipse", ge=1.0, le=3.0)
    box_size: Optional[float] = quantity(None, unit="m", description="Inner side of the closed box that the "
                                         "ambient fills; default 4 drop radii", gt=0.0, le=10.0)
    def box_side(self) -> float:
        return self.box_size if self.box_size is not None else 4.0 * self.drop_radius

    def fluid_extents(self):
        return {"drop_radius (diameter)": 2.0 * self.drop_radius}

    def estimate_particles(self):
        d, l0 = self.numerics.dimension, self.numerics.l0
        drop = (math.pi if d == 2 else 4.0 * math.pi / 3.0) * (self.drop_radius / l0) ** d
        if self.ambient is None:
            return int(drop)
        side = self.box_side() / l0 + 2 * wall_layers(self.numerics, True)
        return int(side ** d)

    def half_extent(self) -> float:
        """Half the largest axis-aligned extent of the initial shape (m)."""
        d = self.numerics.dimension
        if self.initial_shape == "square":
            return 0.5 * self.drop_radius * (math.sqrt(math.pi) if d == 2 else (4.0 * math.pi / 3.0) ** (1.0 / 3.0))
        return self.drop_radius * (math.sqrt(self.aspect_ratio) if d == 2 else self.aspect_ratio ** (2.0 / 3.0))

    @model_validator(mode="after")
    def _box_holds_the_drop(self):
        if self.box_size is not None and self.ambient is None:
            raise ValueError("box_size is the box of the ambient liquid; give ambient, or leave box_size out")
        needed = 2.0 * (self.half_extent() + self.numerics.largest_radius(True))
        if self.ambient is not None and self.box_side() < needed:
            raise ValueError(f"box_size = {self.box_side():g} m cannot hold the drop ({2 * self.half_extent():.3g} m "
                             f"across at the start) with a kernel radius to spare: at least {needed:.3g} m")
        return self


class SessileDropCase(DropCaseBase):
    """A drop set on a flat plate as a circular cap (a half disc or hemisphere by default), spreading or
    retracting until its contact angle is the one the surface energies give (PHYSICS 4 and 6)."""
    kind: Literal["sessile_drop"] = "sessile_drop"
    solid: Solid = Field(description="The plate.")
    initial_angle: float = quantity(90.0, unit="deg", description="Angle of the circular cap the drop starts as, "
                                    "holding the area of the half disc (the volume of the hemisphere in 3D) of "
                                    "drop_radius: 90 is the half disc. Geometry only, never seen by the wettability "
                                    "model; a start below the expected angle lets the drop recede to it, a start "
                                    "above lets it advance. The cap must be at least one kernel radius (the largest) high",
                                    ge=10.0, le=150.0)
    solid_liquid_energy: float = quantity(unit="N/m", description="Interfacial energy gamma^sl between plate and "
                                          "liquid", ge=0.0, le=1.0)
    wettability: Wettability = Field(default_factory=Wettability, description="Wettability model.")
    plate_width: float = quantity(unit="m", description="Width of the plate (a square plate in 3D), centred under "
                                  "the drop", gt=0.0, le=10.0)

    def young_angle_deg(self) -> float:
        return young_angle_deg(self.solid.surface_energy, self.tension(), self.solid_liquid_energy)

    def fluid_extents(self):
        return {"drop_radius": self.drop_radius}

    def estimate_particles(self):
        d, l0, layers = self.numerics.dimension, self.numerics.l0, wall_layers(self.numerics, True)
        drop = (math.pi / 2 if d == 2 else 2.0 * math.pi / 3.0) * (self.drop_radius / l0) ** d
        return int(drop + (self.plate_width / l0) ** (d - 1) * layers)

    def cap_radius(self, angle_deg) -> float:
        """Radius of the circular cap (spherical in 3D) at ``angle_deg`` holding the drop's area or volume (m)."""
        theta = math.radians(max(angle_deg, 5.0))
        if self.numerics.dimension == 2:
            return self.drop_radius * math.sqrt(math.pi / 2.0 / (theta - math.sin(theta) * math.cos(theta)))
        cap = (2.0 + math.cos(theta)) * (1.0 - math.cos(theta)) ** 2
        return self.drop_radius * (2.0 / cap) ** (1.0 / 3.0)

    def cap_height(self, angle_deg) -> float:
        """Height of the cap at ``angle_deg`` (m)."""
        return self.cap_radius(angle_deg) * (1.0 - math.cos(math.radians(max(angle_deg, 5.0))))

    def spread_half_width(self, angle_deg) -> float:
        """Half the base (or the widest half-width above 90 deg) of the cap at ``angle_deg`` (m)."""
        radius = self.cap_radius(angle_deg)
        return radius * math.sin(math.radians(max(angle_deg, 5.0))) if angle_deg < 90.0 else radius

    @model_validator(mode="after")
    def _physical_energies(self):
        gs, gl, gsl = self.solid.surface_energy, self.tension(), self.solid_liquid_energy
        if gsl > gs + gl:
            raise ValueError(f"solid_liquid_energy = {gsl:g} N/m is above solid.surface_energy + the liquid's "
                             f"tension = {gs + gl:g} N/m: the adhesional work would be negative, which no interface "
                             f"can have")
        if self.ambient is not None:
            raise ValueError("sessile_drop with an ambient in particles is not supported yet: leave ambient out "
                             "(the energies are tensions against the ambient)")
        if self.wettability.contact_line_sites == "one_per_line" and \
                (self.numerics.dimension != 2 or self.tension_method() != "surface_pressure"):
            raise ValueError(f"wettability.contact_line_sites = 'one_per_line' needs numerics.dimension = 2 and "
                             f"tension_model = 'surface_pressure' (got dimension {self.numerics.dimension}, "
                             f"{self.tension_method()!r}): use 'auto' (the default) or 'edge_particles'")
        angle = self.young_angle_deg() if self.wettability.model != "contact_angle" else self.wettability.contact_angle
        reach, start_height = self.numerics.largest_radius(self.tension_method()), self.cap_height(self.initial_angle)
        if start_height < reach:
            raise ValueError(f"initial_angle = {self.initial_angle:g} deg starts the drop as a film "
                             f"{start_height:.3g} m high, thinner than the largest kernel "
                             f"radius {reach:.3g} m: raise initial_angle or drop_radius, or refine l0")
        # the plate holds the wider of the starting cap and the equilibrium one (flatter ones sized at 5 deg)
        angle = min(max(angle, 5.0), self.initial_angle)
        needed = 2.0 * (self.spread_half_width(angle) + reach)
        if self.plate_width < needed:
            raise ValueError(f"plate_width = {self.plate_width:g} m is too narrow: a cap at {angle:.1f} deg (where the "
                             f"drop starts or settles) is {2 * self.spread_half_width(angle):.3g} m wide, so the plate "
                             f"must be >= {needed:.3g} m")
        return self


class Tube(BaseModel):
    """The catheter: a straight tube, vertical, its tip at z = 0 and its axis at x = 0 (and y = 0)."""
    model_config = STRICT
    inner_diameter: float = quantity(unit="m", description="Inner diameter of the bore", gt=0.0, le=0.05)
    outer_diameter: float = quantity(unit="m", description="Outer diameter of the tube, rounded to whole spacings "
                                     "on the lattice (exact when it is a whole number of l0: it sets the perimeter "
                                     "a drop hangs from); the wall gets round(thickness/l0) layers and the bore the "
                                     "rest", gt=0.0, le=0.1)
    length: float = quantity(unit="m", description="Length of tube modelled above the tip; the inflow zone sits at "
                             "its top", gt=0.0, le=0.1)

    @model_validator(mode="after")
    def _wall_has_thickness(self):
        if self.outer_diameter <= self.inner_diameter:
            raise ValueError(f"tube.outer_diameter = {self.outer_diameter:g} m must exceed tube.inner_diameter = "
                             f"{self.inner_diameter:g} m")
        return self


class Injection(BaseModel):
    """How fast the liquid is pushed through the bore: a mean speed or a flow rate (give exactly one)."""
    model_config = STRICT
    mean_speed: Optional[float] = quantity(None, unit="m/s", description="Mean speed of the liquid in the bore, "
                                           "over the nominal inner diameter", gt=0.0, le=10.0)
    flow_rate: Optional[float] = quantity(None, unit="m^3/s", description="Volume flow rate (in 2D: m^2/s, per "
                                          "metre of depth)", gt=0.0, le=1.0e-3)
    profile: Literal["parabolic", "uniform"] = Field(
        "parabolic", description="Velocity profile across the bore at the inlet: parabolic (Poiseuille, the "
        "developed flow of a viscous liquid) or uniform (a plug).")

    @model_validator(mode="after")
    def _exactly_one(self):
        if (self.mean_speed is None) == (self.flow_rate is None):
            raise ValueError("give exactly one of injection.mean_speed (m/s) and injection.flow_rate (m^3/s)")
        return self


class CatheterInjectionCase(CaseBase):
    """A liquid pushed out of a vertical catheter into an ambient liquid, drop by drop (PHYSICS 5 and 7).

    The ambient is either particles filling an open tank (true two-phase flow) or, with
    ``reduced_gravity``, only its effect on the drop: buoyancy, g (rho_l - rho_a)/rho_l, and the
    liquid-ambient tension on the drop's free surface (PHYSICS 2, "Cheaper").
    """
    kind: Literal["catheter_injection"] = "catheter_injection"
    ambient: Liquid = Field(description="The liquid the drops form in (water for the paper's experiment).")
    ambient_model: Literal["reduced_gravity", "particles"] = Field(
        "reduced_gravity", description="reduced_gravity: no ambient particles, buoyancy as reduced gravity and the "
        "liquid-ambient tension on the drop's free surface; particles: the ambient fills an open tank.")
    interfacial_tension: Optional[float] = quantity(
        None, unit="N/m", description="Tension between liquid and ambient; default: liquid.surface_energy",
        gt=0.0, le=1.0)
    solid: Solid = Field(description="The tube's material.")
    solid_liquid_energy: float = quantity(unit="N/m", description="Interfacial energy gamma^sl between tube and "
                                          "liquid", ge=0.0, le=1.0)
    wettability: Wettability = Field(default_factory=Wettability, description="Wettability model.")
    tube: Tube = Field(description="The catheter's geometry.")
    injection: Injection = Field(description="The injection rate.")
    prefill_volume: float = quantity(0.0, unit="m^3", description="Liquid already out of the tip at t = 0, as a "
                                     "sphere (disc) hanging from the outer rim, a little less once cut by the tip's "
                                     "plane (in 2D m^2, per metre of depth); the paper starts from the volume of "
                                     "1.03 s of injection", ge=0.0, le=1.0e-4)
    stop_after_drops: Optional[int] = quantity(None, unit="1", description="End the run after this many drops have "
                                               "detached (numerics.end_time still bounds it)", ge=1, le=1000)
    drop_min_particles: int = quantity(20, unit="1", description="Detached clusters with fewer particles are "
                                       "satellites: reported as events, left out of the drop statistics",
                                       ge=1, le=100000)
    domain_width: float = quantity(unit="m", description="Width of the region around the tube (the ambient's tank "
                                   "with particles); liquid leaving it sideways stops the run", gt=0.0, le=1.0)
    depth_below_tip: float = quantity(unit="m", description="Depth of the region below the tip; with "
                                      "reduced_gravity, a detached drop is removed (already counted) once it has "
                                      "fallen clear", gt=0.0, le=1.0)
    ambient_level: Optional[float] = quantity(None, unit="m", description="Height of the ambient's free surface "
                                              "above the tip, with particles; default half the tube length",
                                              gt=0.0, le=0.1)

    tension_model: Literal["potential", "surface_pressure"] = Field(
        "potential", description="How the tension acts (as for the drop kinds): potential, the inter-particle "
        "potential of PHYSICS 3 with the tube joining it through the wettability model, or surface_pressure, the "
        "Young-Laplace jump sigma kappa held by the free surface, with the tube acting through the unbalanced Young "
        "force on the contact line (reduced_gravity only, as it needs a free surface). Measured (docs/catheter.md): "
        "with the surface pressure the paper's drops grow to 1.97-2.16e-8 m^3 (the experiment: 1.80e-8) and a "
        "pre-filled drop falls from 0.91 times Tate's ideal volume (with the potential one hangs at 0.52 times and falls from 0.78); but the "
        "liquid climbs the tube as a collar between drops, water dripping in air (2D) fails with it at 15 ms, and "
        "the slow Tate drop in air climbs the whole modelled tube and fails at 9.3 s. So the default stays "
        "potential, and the paper's case files and the quick preview choose surface_pressure.")

    has_tension: ClassVar[bool] = True

    def tension_method(self) -> str:
        return self.tension_model

    @model_validator(mode="after")
    def _surface_pressure_needs_a_free_surface(self):
        surface_pressure_checks(self, self.ambient_model == "particles", "use ambient_model = 'reduced_gravity'")
        if self.wettability.contact_line_sites == "one_per_line":
            raise ValueError("wettability.contact_line_sites = 'one_per_line' is for a 2D plate, not a tube (its tip "
                             "is an edge of the solid): use 'auto' (the default) or 'edge_particles'")
        return self

    def tension(self) -> float:
        """sigma (N/m) of the drop's surface against the ambient."""
        return self.interfacial_tension if self.interfacial_tension is not None else self.liquid.surface_energy

    def ambient_particles(self) -> Optional[Liquid]:
        return self.ambient if self.ambient_model == "particles" else None

    def body_acceleration(self) -> float:
        """Downward acceleration of the liquid (m/s^2): g, reduced by buoyancy without ambient particles."""
        if self.ambient_model == "particles":
            return self.gravity
        return self.gravity * (self.liquid.density - self.ambient.density) / self.liquid.density

    def young_angle_deg(self) -> float:
        return young_angle_deg(self.solid.surface_energy, self.tension(), self.solid_liquid_energy)

    def bore_area(self) -> float:
        """Nominal cross-section of the bore (m^2; in 2D its width, m)."""
        r = 0.5 * self.tube.inner_diameter
        return math.pi * r * r if self.numerics.dimension == 3 else 2.0 * r

    def flow_rate(self) -> float:
        """Injected volume per second (m^3/s; in 2D m^2/s per metre of depth)."""
        if self.injection.flow_rate is not None:
            return self.injection.flow_rate
        return self.injection.mean_speed * self.bore_area()

    def inflow_depth(self) -> float:
        """Height of the inflow zone at the top of the bore (m): two kernel radii, in whole spacings (the
        upper half seals the lower one, engine/terms/inflow.py)."""
        l0 = self.numerics.l0
        return 2 * math.ceil(self.numerics.largest_radius(True) / l0) * l0

    def tank_top(self) -> float:
        return self.ambient_level if self.ambient_level is not None else 0.5 * self.tube.length

    def drop_weight_density(self) -> float:
        """|rho_l - rho_a| g (N/m^3): the weight per volume of a drop, net of buoyancy."""
        return abs(self.liquid.density - self.ambient.density) * self.gravity

    def tate_volume(self) -> float:
        """Ideal Tate volume (m^3; in 2D m^2 per metre of depth) of a drop hanging from the outer rim (PHYSICS 6):
        2 pi r_out sigma/(drho g) in 3D, 2 sigma/(drho g) in 2D. A reference, not a prediction."""
        weight = self.drop_weight_density()
        if weight == 0.0:
            return math.inf
        if self.numerics.dimension == 2:
            return 2.0 * self.tension() / weight
        return math.pi * self.tube.outer_diameter * self.tension() / weight

    def fluid_extents(self):
        volume = self.tate_volume()
        if not math.isfinite(volume):
            return {"tube.outer_diameter": self.tube.outer_diameter}
        d = self.numerics.dimension
        diameter = (6.0 * volume / math.pi) ** (1.0 / 3.0) if d == 3 else math.sqrt(4.0 * volume / math.pi)
        return {"the drop's size (diameter of Tate's volume)": diameter}

    def estimate_particles(self):
        """The most particles the run can hold: the tube (wall and bore), the pre-fill or the ambient's tank, and
        all the liquid injected by the end time, as if no drop were removed."""
        d, l0 = self.numerics.dimension, self.numerics.l0
        r_out = 0.5 * self.tube.outer_diameter
        tube = (math.pi * r_out ** 2 if d == 3 else 2 * r_out) * self.tube.length / l0 ** d
        injected = self.flow_rate() * self.numerics.end_time / l0 ** d
        if self.ambient_model == "reduced_gravity":
            return int(tube + self.prefill_volume / l0 ** d + injected)
        layers = wall_layers(self.numerics, True)
        across = self.domain_width / l0 + 2 * layers
        height = (self.depth_below_tip + self.tank_top()) / l0 + layers
        return int(across ** (d - 1) * height + tube + injected)

    @model_validator(mode="after")
    def _catheter_checks(self):
        l0 = self.numerics.l0
        problems = []
        gs, gl, gsl = self.solid.surface_energy, self.tension(), self.solid_liquid_energy
        if gsl > gs + gl:
            problems.append(f"solid_liquid_energy = {gsl:g} N/m is above solid.surface_energy + the liquid's "
                            f"tension = {gs + gl:g} N/m: the adhesional work would be negative")
        thickness = 0.5 * (self.tube.outer_diameter - self.tube.inner_diameter)
        if thickness < l0:
            problems.append(f"the tube wall ({thickness:g} m thick) is thinner than numerics.l0 = {l0:g} m: it would "
                            f"hold no particle layer; l0 must be <= {thickness:g} m")
        needed = self.inflow_depth() + 2.0 * self.numerics.largest_radius(True)
        if self.tube.length < needed:
            problems.append(f"tube.length = {self.tube.length:g} m is too short: the inflow zone and two kernel radii "
                            f"of bore below it need at least {needed:.3g} m")
        if self.domain_width < self.tube.outer_diameter + 4.0 * self.numerics.largest_radius(True):
            problems.append(f"domain_width = {self.domain_width:g} m must exceed tube.outer_diameter plus four kernel "
                            f"radii ({self.tube.outer_diameter + 4.0 * self.numerics.largest_radius(True):.3g} m)")
        if self.ambient_model == "particles" and self.tank_top() >= self.tube.length - self.inflow_depth():
            problems.append(f"ambient_level = {self.tank_top():g} m must lie below the inflow zone, which starts "
                            f"{self.tube.length - self.inflow_depth():.3g} m above the tip")
        if problems:
            raise ValueError("; ".join(problems))
        return self


Case = Annotated[Union[HydrostaticCase, DamBreakCase, PoiseuilleCase, DropletCase, SessileDropCase,
                       CatheterInjectionCase], Field(discriminator="kind")]


class CaseSpec(RootModel[Case]):
    """Any case kind; ``kind`` selects the model."""


CASE_KINDS = {"hydrostatic": HydrostaticCase, "dam_break": DamBreakCase, "poiseuille": PoiseuilleCase,
              "droplet": DropletCase, "sessile_drop": SessileDropCase, "catheter_injection": CatheterInjectionCase}
