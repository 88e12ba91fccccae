"""Helpers that make every spec field self-describing: an SI unit, a description and bounds."""
from pydantic import ConfigDict, Field

STRICT = ConfigDict(extra="forbid", validate_assignment=True, use_attribute_docstrings=False)


def quantity(default=..., *, unit: str, description: str, **bounds):
    """A pydantic Field that records its unit in the JSON Schema (``"unit"``) and its description.

    ``bounds`` are pydantic's gt/ge/lt/le; they appear in the schema and in error messages.
    """
    return Field(default, description=f"{description} [{unit}]", json_schema_extra={"unit": unit}, **bounds)
