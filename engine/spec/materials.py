"""Materials of a case: liquids and solids with their SI properties."""
from pydantic import BaseModel, Field

from engine.spec.fields import STRICT, quantity


class Liquid(BaseModel):
    """A Newtonian liquid."""
    model_config = STRICT
    name: str = Field(description="Name of the liquid, for reports.", min_length=1, max_length=64)
    density: float = quantity(unit="kg/m^3", description="Mass density", gt=1.0, le=3.0e4)
    viscosity: float = quantity(unit="Pa s", description="Dynamic viscosity", gt=1.0e-6, le=1.0e4)
    surface_energy: float = quantity(unit="N/m", description="Surface free energy (tension) against the ambient",
                                     ge=0.0, le=1.0)
    source: str = Field("", description="Where the values come from.", max_length=500)


class Solid(BaseModel):
    """A solid wall material."""
    model_config = STRICT
    name: str = Field(description="Name of the solid, for reports.", min_length=1, max_length=64)
    surface_energy: float = quantity(unit="N/m", description="Surface free energy against the ambient",
                                     ge=0.0, le=1.0)
    source: str = Field("", description="Where the values come from.", max_length=500)
