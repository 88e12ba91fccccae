"""Numerical settings shared by every case kind (PHYSICS 1 and 1.9)."""
from typing import Annotated, Literal, Optional, Union

from pydantic import BaseModel, Field, field_validator, model_validator

from engine.spec.fields import STRICT, quantity

# Effective radii in units of l0 for (number density, gradient, Laplacian of the PPE, viscous Laplacian,
# tension potential). PHYSICS 1 for the first three; the viscous term uses the compact 2.1 l0 stencil, which
# halves the near-wall error of the plane Poiseuille peak speed (1.2 % against 2.2 % at 3.1 l0,
# docs/validation.md). The tension potential uses 4.0 l0 in 2D, wider than the paper's re^p = 3.1 l0
# (eq. 15): measured with the surface forces in the viscous solve, it cut the spurious speeds severalfold
# (docs/wettability.md). 3D keeps 3.1 l0 until it is measured there.
# The last, curvature, is the radius of the surface fit of the surface-pressure tension model
# (engine/terms/surface_curvature.py).
RADII = ("number_density", "gradient", "laplacian", "viscosity", "tension", "curvature")
TENSION_RADII = ("tension", "curvature")
DEFAULT_RADII = {2: (3.1, 2.1, 3.1, 2.1, 4.0, 3.1), 3: (2.1, 2.1, 3.1, 2.1, 3.1, 3.1)}
# default capillary safety factors c1 from the stability map (docs/wettability.md, "Stability"): one liquid, and
# a drop in an ambient liquid of particles
CAPILLARY, TWO_LIQUID_CAPILLARY = 0.25, 0.125


class AdaptiveTimeStep(BaseModel):
    """dt = min(cfl l0/|u|max, acceleration sqrt(l0/|a|max), viscous l0^2/nu (explicit viscosity only),
    the capillary limit (scenes with tension), max), growing by at most ``growth`` per step.

    The capillary limit is Galusinski & Vigneaux's (PHYSICS 1.10),
    dt_cap = 0.5 (c2 tau_mu + sqrt((c2 tau_mu)^2 + 4 (c1 dt_B)^2)), with Brackbill's
    dt_B = sqrt(rho l0^3 / (2 pi sigma)), tau_mu = mu l0 / sigma, c1 = ``capillary`` and
    c2 = ``viscous_capillary``; with c2 = 0 it is c1 dt_B. The default c1 = 0.25 is the largest factor at which
    every free-drop run of benchmarks/stability.py with the pair potential stayed stable (tension x0.1 to x10,
    disorder up to 0.2 l0; docs/wettability.md), the potential being what catheter drops use; with the
    surface-pressure tension model (the drop kinds' default in vacuum) free drops stay stable up to c1 = 2. A drop
    in an ambient liquid of particles kept its volume within 1 % at viscosity ratios 1-1000 only at c1 = 0.125,
    which is the default there. The first step of a scene with
    tension uses c2 = 0: before the flow has started there is no viscous relief (a 3D catheter start at
    c2 tau_mu blew apart)."""
    model_config = STRICT
    policy: Literal["adaptive"] = "adaptive"
    cfl: float = quantity(0.2, unit="1", description="Courant safety factor on l0/|u|max", gt=0.0, le=1.0)
    acceleration: float = quantity(0.25, unit="1", description="Safety factor on sqrt(l0/|a|max)", gt=0.0, le=1.0)
    viscous: float = quantity(0.125, unit="1", description="Safety factor on l0^2/nu, used with explicit viscosity",
                              gt=0.0, le=1.0)
    capillary: Optional[float] = quantity(None, unit="1", description="Safety factor c1 on Brackbill's capillary "
                                          "step sqrt(rho l0^3/(2 pi sigma)); default: 0.25, or 0.125 where an "
                                          "ambient liquid fills the domain as particles (benchmarks/stability.py)",
                                          gt=0.0, le=10.0)
    viscous_capillary: float = quantity(0.0, unit="1", description="Factor c2 on the viscous-capillary time "
                                        "mu l0/sigma (0: inertial limit only)", ge=0.0, le=100.0)
    growth: float = quantity(1.2, unit="1", description="Largest ratio of one step to the previous one",
                             gt=1.0, le=10.0)
    initial: Optional[float] = quantity(None, unit="s", description="First step; default: the limits at rest",
                                        gt=0.0, le=10.0)
    max: float = quantity(1.0e-2, unit="s", description="Largest step", gt=0.0, le=10.0)
    min: float = quantity(1.0e-9, unit="s", description="A step below this stops the run as unstable",
                          gt=0.0, le=1.0)

    def capillary_factor(self, two_liquids: bool) -> float:
        """c1: as given, or the stability map's default (0.125 with two liquids in particles, else 0.25)."""
        if self.capillary is not None:
            return self.capillary
        return TWO_LIQUID_CAPILLARY if two_liquids else CAPILLARY


class FixedTimeStep(BaseModel):
    """A constant time step."""
    model_config = STRICT
    policy: Literal["fixed"] = "fixed"
    dt: float = quantity(unit="s", description="Time step", gt=0.0, le=10.0)


class PressureSolver(BaseModel):
    """Pressure Poisson equation with the mixed source of Tanaka & Masunaga 2010 (PHYSICS 1.8a)."""
    model_config = STRICT
    method: Literal["auto", "jacobi_cg", "deflated_cg"] = Field(
        "auto", description="Linear solver: Jacobi-preconditioned CG (jacobi_cg), the same with a coarse correction "
        "over cells of deflation_cell (deflated_cg: 2-9x fewer iterations on the systems measured), or auto: deflated_cg "
        "for systems of at least deflation_min_unknowns unknowns, jacobi_cg below (docs/pressure-solver.md).")
    deflation_cell: float = quantity(6.0, unit="l0", description="Side of the cells whose particles form one "
                                     "aggregate of the deflated_cg coarse correction", ge=2.0, le=64.0)
    deflation_min_unknowns: int = quantity(1000, unit="1", description="Smallest system that method auto solves "
                                           "by deflated_cg", ge=0, le=100_000_000)
    tolerance: float = quantity(1.0e-8, unit="1", description="Relative residual ||r||/||b|| to reach",
                                ge=1.0e-14, le=1.0e-2)
    max_iterations: int = quantity(5000, unit="1", description="Iterations before the run stops as not converged",
                                   ge=1, le=1_000_000)
    source: Literal["mixed", "number_density"] = Field(
        "mixed", description="Source term: velocity divergence plus a relaxed density deviation (mixed, Tanaka & "
        "Masunaga 2010) or the density deviation alone (number_density, Koshizuka & Oka 1996).")
    relaxation: float = quantity(0.05, unit="1", description="gamma of the density term of the mixed source",
                                 ge=0.0, le=1.0)
    density_relaxation: float = quantity(0.2, unit="1", description="gamma_r of the number_density source",
                                         gt=0.0, le=1.0)
    compressibility: float = quantity(1.0e-9, unit="1/Pa", description="Quasi-compressibility alpha on the diagonal",
                                      ge=0.0, le=1.0e-3)
    negative: Optional[Literal["clamp", "keep"]] = Field(
        None, description="Set negative pressures to zero (clamp), as single-phase free-surface MPS codes do, or "
        "keep them; default: keep with the surface-pressure tension model (a concave surface holds a negative "
        "pressure), clamp otherwise.")


class Viscosity(BaseModel):
    """How the viscous term is integrated (PHYSICS 1.9)."""
    model_config = STRICT
    method: Literal["implicit", "explicit", "none"] = Field(
        "implicit", description="Backward Euler with CG (implicit), forward Euler (explicit), or no viscous term "
        "(none: inviscid, for flows where viscosity does not matter, such as a water dam break at this scale).")
    tolerance: float = quantity(1.0e-10, unit="1", description="Relative residual of the implicit solve",
                                ge=1.0e-14, le=1.0e-2)
    max_iterations: int = quantity(2000, unit="1", description="Iterations before the run stops as not converged",
                                   ge=1, le=1_000_000)


class FreeSurface(BaseModel):
    """Free-surface detection (PHYSICS 1, "Free surface")."""
    model_config = STRICT
    test: Literal["number_density", "number_density_and_distribution"] = Field(
        "number_density_and_distribution", description="n < beta n0 alone, or also a lopsided neighbour distribution.")
    beta: float = quantity(0.97, unit="1", description="Surface if n < beta n0", gt=0.5, lt=1.0)
    distribution_threshold: float = quantity(0.2, unit="l0", description="Surface if |sum w r_ij|/sum w exceeds this",
                                             gt=0.0, le=2.0)


class Collision(BaseModel):
    """Anti-clustering impulse between close particles (PHYSICS 1, "Collision")."""
    model_config = STRICT
    method: Literal["impulse", "none"] = Field("impulse", description="Apply the collision impulse or not.")
    distance: float = quantity(0.5, unit="l0", description="Pairs closer than this collide", gt=0.0, le=1.0)
    restitution: float = quantity(0.2, unit="1", description="Coefficient of restitution", ge=0.0, le=1.0)


class ParticleShifting(BaseModel):
    """Fickian particle shifting (engine/terms/shifting.py): keeps a pure-pressure liquid ordered."""
    model_config = STRICT
    method: Literal["none", "fickian"] = Field("none", description="none, or fickian: move each fluid particle "
                                               "down its neighbours' density gradient after every step (along the "
                                               "surface only, near a free surface).")
    strength: float = quantity(0.1, unit="1", description="Fraction of a particle's displacement from its "
                               "lattice site undone per step", gt=0.0, le=0.5)
    largest: float = quantity(0.05, unit="l0", description="Largest shift in one step", gt=0.0, le=0.5)


class KernelRadii(BaseModel):
    """Effective radii of the operators in units of l0; defaults depend on the dimension (PHYSICS 1)."""
    model_config = STRICT
    number_density: Optional[float] = quantity(None, unit="l0", description="Radius of n (2D 3.1, 3D 2.1)",
                                               ge=1.5, le=4.5)
    gradient: Optional[float] = quantity(None, unit="l0", description="Radius of the gradient (2.1)", ge=1.5, le=4.5)
    laplacian: Optional[float] = quantity(None, unit="l0", description="Radius of the PPE Laplacian (3.1)",
                                          ge=1.5, le=4.5)
    viscosity: Optional[float] = quantity(None, unit="l0", description="Radius of the viscous Laplacian (2.1)",
                                          ge=1.5, le=4.5)
    tension: Optional[float] = quantity(None, unit="l0", description="Radius re^p of the tension potential (2D "
                                        "4.0, 3D 3.1; the paper's is 3.1)", ge=1.5, le=4.5)
    curvature: Optional[float] = quantity(None, unit="l0", description="Radius of the surface fit that gives the "
                                          "curvature of the surface-pressure tension model (3.1)", ge=1.5, le=4.5)


class Numerics(BaseModel):
    """Resolution, time stepping and solver settings."""
    model_config = STRICT
    dimension: Literal[2, 3] = quantity(2, unit="1", description="Space dimension: 2 (planar) or 3")
    l0: float = quantity(unit="m", description="Particle spacing", gt=1.0e-7, le=0.05)
    end_time: float = quantity(unit="s", description="Simulated time to reach", gt=0.0, le=1.0e5)
    output_interval: float = quantity(unit="s", description="Simulated time between stored frames", gt=0.0, le=1.0e5)
    time_step: Annotated[Union[AdaptiveTimeStep, FixedTimeStep], Field(discriminator="policy")] = Field(
        default_factory=AdaptiveTimeStep, description="Time-step policy: adaptive or fixed.")
    pressure: PressureSolver = Field(default_factory=PressureSolver, description="Pressure solver settings.")
    viscosity: Viscosity = Field(default_factory=Viscosity, description="Viscous term settings.")
    gradient: Literal["standard", "corrected"] = Field(
        "corrected", description="Pressure gradient: standard MPS or with the corrective matrix (PHYSICS 1.8e).")
    surface_forces: Literal["projection", "predictor"] = Field(
        "projection", description="Where tension and wettability forces enter a step with implicit viscosity: "
        "after the viscous solve, so that only the pressure projection acts on them (projection, as in "
        "balanced-force schemes), or in the viscous solve's right-hand side with the body force (predictor: "
        "the viscous solve then spreads the surface layer's force into the bulk and onto the walls, and drops "
        "depend strongly on the time step; docs/wettability.md).")
    free_surface: FreeSurface = Field(default_factory=FreeSurface, description="Free-surface detection.")
    collision: Collision = Field(default_factory=Collision, description="Collision settings.")
    shifting: ParticleShifting = Field(default_factory=ParticleShifting, description="Particle shifting.")
    radii: KernelRadii = Field(default_factory=KernelRadii, description="Kernel radii in units of l0.")
    neighbour_skin: float = quantity(0.4, unit="l0", description="Verlet skin: the neighbour list is rebuilt once a "
                                     "particle has moved half of it", ge=0.0, le=2.0)
    max_particles: int = quantity(2_000_000, unit="1", description="Ceiling on the particle count of a run",
                                  ge=10, le=50_000_000)

    @field_validator("time_step", mode="before")
    @classmethod
    def _adaptive_unless_named(cls, value):
        if isinstance(value, dict) and "policy" not in value:
            value = {**value, "policy": "fixed" if "dt" in value else "adaptive"}
        return value

    @model_validator(mode="after")
    def _check(self):
        if self.output_interval > self.end_time:
            raise ValueError(f"output_interval = {self.output_interval:g} s is longer than end_time = "
                             f"{self.end_time:g} s; nothing but the first frame would be stored")
        return self

    def radius(self, which: str) -> float:
        """Kernel radius of an operator (one of RADII) in metres."""
        chosen = getattr(self.radii, which)
        default = dict(zip(RADII, DEFAULT_RADII[self.dimension]))[which]
        return (chosen if chosen is not None else default) * self.l0

    def largest_radius(self, tension: Union[bool, str] = False) -> float:
        """The largest kernel radius in metres: it sets wall thickness and the neighbour cutoff. ``tension`` is
        False in scenes without tension, or the tension method ('potential', which True also means, or
        'surface_pressure'), whose one radius counts: the potential's or the curvature fit's."""
        if tension is True:
            tension = "potential"
        counted = {False: (), "potential": ("tension",), "surface_pressure": ("curvature",)}[tension]
        return max(self.radius(which) for which in RADII if which not in TENSION_RADII or which in counted)
