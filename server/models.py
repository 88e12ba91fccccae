"""Request and response models of the REST API: the OpenAPI schema is generated from these."""
from typing import Annotated, Any, Literal, Optional, Union

from pydantic import BaseModel, ConfigDict, Field

from engine.spec.library import LiquidLiquidPair, SolidLiquidPair
from engine.spec.materials import Liquid, Solid
from jobs.store import STATES

JobState = Literal[STATES]
MATERIAL_KEY = r"^[a-z][a-z0-9_]{0,39}$"


class Problem(BaseModel):
    field: Optional[str] = Field(None, description="Dotted path of the field at fault (None: the request as a whole)")
    message: str = Field(description="What is wrong and what is allowed, with units")


class ErrorDetail(BaseModel):
    status: int = Field(description="HTTP status code")
    title: str = Field(description="Short name of the error, e.g. 'invalid spec'")
    detail: str = Field(description="One sentence for a person")
    problems: list[Problem] = Field(default_factory=list, description="One entry per problem found")


class ErrorResponse(BaseModel):
    """Every error answer has this shape."""
    error: ErrorDetail


class JobSubmit(BaseModel):
    """A shipped case by name with overrides, or a full spec (the JSON form of a case file)."""
    model_config = ConfigDict(extra="forbid")
    case: Optional[str] = Field(None, description="Name of a shipped case (GET /cases)", max_length=100)
    spec: Optional[dict[str, Any]] = Field(None, description="A whole case spec; material keys are looked up")
    overrides: dict[str, Any] = Field(default_factory=dict, max_length=100,
                                      description="Fields to set, by dotted path: {\"numerics.l0\": 2e-4} (SI units)")


class JobOut(BaseModel):
    id: str
    state: JobState
    case: Optional[str] = Field(description="Case name")
    kind: str = Field(description="Case kind")
    created: float = Field(description="Unix time (s) of the submission")
    started: Optional[float] = Field(description="Unix time (s) when a worker first took it")
    finished: Optional[float] = Field(description="Unix time (s) when it ended")
    progress: float = Field(description="Fraction done, 0 to 1 (simulated time, or drops when the case stops "
                                        "after a number of drops)")
    sim_time_s: float = Field(description="Simulated time reached (s)")
    end_time_s: float = Field(description="Simulated end time (s)")
    steps: int = Field(description="Time steps done")
    steps_per_s: Optional[float] = Field(description="Time steps per second of wall time in the current attempt")
    eta_s: Optional[float] = Field(description="Estimated wall time left (s)")
    drops: int = Field(description="Drops detached so far")
    attempts: int = Field(description="Times a worker has taken the job (a resume counts)")
    worker: Optional[str] = Field(description="host:pid of the worker that runs or ran it")
    reason: str = Field(description="Why it ended as it did, or why it was re-queued")
    particles_estimate: int = Field(description="Particle count estimated from the spec")
    comparison_id: Optional[str] = None
    variant: Optional[str] = Field(None, description="The compared value, for a job of a comparison")
    summary: Optional[dict[str, Any]] = Field(description="The CLI's --json summary, once the job has ended")


class JobDetail(JobOut):
    spec: dict[str, Any] = Field(description="The validated spec the job runs (materials inlined)")


class JobList(BaseModel):
    items: list[JobOut]
    total: int = Field(description="Jobs that match the filter")
    limit: int
    offset: int


class EventOut(BaseModel):
    model_config = ConfigDict(extra="allow")
    seq: int = Field(description="Sequence number within the job, from 0")
    time_s: float = Field(description="Simulated time of the event (s)")
    kind: str = Field(description="'detachment' or 'satellite'")
    volume_m3: float = Field(description="Volume (m^3; m^2 per metre of depth in 2D)")


class CaseOut(BaseModel):
    name: str = Field(description="Name to submit it by")
    kind: str
    dimension: int
    description: str
    spec: dict[str, Any] = Field(description="The case file, materials given by their library keys")


class CaseKindOut(BaseModel):
    kind: str
    description: str
    examples: list[str] = Field(description="Shipped cases of this kind")
    json_schema: dict[str, Any] = Field(description="JSON Schema of a spec of this kind")


class MaterialOut(BaseModel):
    key: str
    kind: Literal["liquid", "solid", "solid_liquid", "liquid_liquid"]
    name: str
    values: dict[str, float] = Field(description="SI values: density kg/m^3, viscosity Pa s, energies N/m")
    source: str
    origin: Literal["shipped", "user"]


class _UserKey(BaseModel):
    key: str = Field(description="Library key to refer to it by (lower case, digits, _)", pattern=MATERIAL_KEY)


class UserLiquid(Liquid, _UserKey):
    kind: Literal["liquid"]


class UserSolid(Solid, _UserKey):
    kind: Literal["solid"]


class UserSolidLiquidPair(SolidLiquidPair):
    kind: Literal["solid_liquid"]


class UserLiquidLiquidPair(LiquidLiquidPair):
    kind: Literal["liquid_liquid"]


MaterialIn = Annotated[Union[UserLiquid, UserSolid, UserSolidLiquidPair, UserLiquidLiquidPair],
                       Field(discriminator="kind")]


class ComparisonIn(BaseModel):
    """One shipped case run once per value of one field: a material key or a number."""
    model_config = ConfigDict(extra="forbid")
    case: str = Field(description="Name of a shipped case (GET /cases)", max_length=100)
    overrides: dict[str, Any] = Field(default_factory=dict, max_length=100,
                                      description="Fields set for every variant, by dotted path (SI units)")
    field: str = Field(description="Dotted path of the field that varies, e.g. 'liquid' or 'injection.mean_speed'",
                       max_length=100)
    values: list[Union[str, float]] = Field(min_length=1, max_length=20,
                                            description="One variant per value (material keys or SI numbers)")


class ComparisonRow(BaseModel):
    variant: str = Field(description="The value of the varied field")
    job_id: str
    state: JobState
    drops: int
    drop_volume_m3: Optional[float] = Field(description="Mean detached drop volume (m^3; m^2 per m in 2D)")
    drop_interval_s: Optional[float] = Field(description="Mean time between drops (s)")
    contact_angle_deg: Optional[float] = Field(description="Measured contact angle (degrees)")
    young_angle_deg: Optional[float] = Field(description="Young's angle from the surface energies, for reference")


class ComparisonOut(BaseModel):
    id: str
    case: str
    field: str
    rows: list[ComparisonRow]


class ServiceInfo(BaseModel):
    version: str
    backend: str
    workers: int
    data_dir: str
    queued: int
    running: int
