"""Interfacial tension and wettability settings of a case (PHYSICS 3 and 4; engine/terms/wettability.py)."""
from typing import Literal, Optional

from pydantic import BaseModel, Field, model_validator

from engine.spec.fields import STRICT, quantity


class PaperOptions(BaseModel):
    """The ambiguities A1-A7 of the paper's eqs 9-20 (PHYSICS 4), each a named choice; defaults are the
    interpretation PHYSICS 4 recommends."""
    model_config = STRICT
    pair_sums: Literal["split", "all_neighbours"] = Field(
        "split", description="A1: f^l sums over liquid neighbours and f^s, f^sl over solid ones (split), or each "
        "over all neighbours.")
    tension_reference: Literal["flat_lattice", "per_particle"] = Field(
        "flat_lattice", description="A2: T^n and T^t of eqs 12-14 from a flat reference lattice (constant C^k) or "
        "from each particle's own neighbours (falling back to the lattice where T^n is close to T^t).")
    surface_normal: Literal["wall_near_solid", "liquid"] = Field(
        "wall_near_solid", description="A3: n^Surf is the wall normal where the particle touches the wall, else the "
        "liquid's normal (wall_near_solid), or always the liquid's normal.")
    heaviside_input: Literal["magnitude", "signed"] = Field(
        "magnitude", description="A4: x of eq. 20 is |f^d|/f_basis - dx/2 (magnitude) or (f^d . n)/f_basis.")
    curvature_factor: Literal["cos", "sin", "none"] = Field(
        "cos", description="A5: eq. 19's factor 1/<.> - 1 with the cosine or the literal sine of the angle between "
        "normals, or none (Kondo's F/V0).")
    curvature_sign: Literal["divergence", "none"] = Field(
        "divergence", description="A6: S_i from the sign of the divergence of the outward normal, or always +1.")
    dimension_factor: Literal["dimension", "one"] = Field(
        "dimension", description="A7: d in eq. 19 is the number of dimensions, or 1.")
    heaviside_width: float = quantity(0.75, unit="1", description="dx of eq. 20, as a fraction of the flat-surface "
                                      "force", gt=0.0, le=2.0)


class Wettability(BaseModel):
    """How the wall attracts the liquid; only the ``contact_angle`` model takes an angle."""
    model_config = STRICT
    model: Literal["adhesion", "contact_angle", "paper"] = Field(
        "adhesion", description="adhesion: the wall's pull from the three energies, no angle input (with the pair "
        "potential: the adhesional work sets the wall's coefficient, Tier 1; with the surface pressure: "
        "gamma^s - gamma^sl pulls on the contact line); contact_angle: the same from a prescribed angle "
        "(conventional); paper: the paper's eqs 9-20 (Tier 2; pair-potential tension only).")
    contact_angle: Optional[float] = quantity(None, unit="deg", description="Prescribed contact angle, for the "
                                              "contact_angle model only", ge=0.0, le=180.0)
    paper: PaperOptions = Field(default_factory=PaperOptions, description="Options of the paper model.")
    contact_line_sites: Literal["auto", "edge_particles", "one_per_line"] = Field(
        "auto", description="Where the surface pressure's contact-line force acts. auto (the default): one_per_line "
        "on a 2D plate with tension_model surface_pressure, edge_particles elsewhere. one_per_line: the liquid "
        "nearest to the edge of the wetted wall, its angle from the cap's circle near it, with dry walls out of the "
        "pressure equation (the benchmark drop's five Young angles and the Table 2 drop within 3 deg; refused "
        "except on a 2D plate with the surface pressure). edge_particles: the liquid within 1.5 l0 of a dry wall "
        "particle, its angle from the plane of the surface beside it (tubes and 3D plates; on a 2D plate it misses "
        "Young 120 and 150 deg by 4.0 and 3.1 deg). docs/wettability.md, \"One site per contact line is the "
        "default on 2D plates\".")

    @model_validator(mode="after")
    def _angle_only_where_used(self):
        if self.model == "contact_angle" and self.contact_angle is None:
            raise ValueError("wettability.contact_angle is required by wettability.model = 'contact_angle' [deg]")
        if self.model != "contact_angle" and self.contact_angle is not None:
            raise ValueError(f"wettability.contact_angle is only used by the contact_angle model, not by "
                             f"{self.model!r}: the angle must emerge from the surface energies")
        return self
