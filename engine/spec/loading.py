"""Reading a case: file -> dict -> library materials -> command-line overrides -> validated model, with clear errors.

Every problem becomes one line naming the field path, the value given, its unit and the allowed
range, collected in :class:`SpecError`; nothing is simulated or written before a spec is valid.
"""
import json
import types
import typing
from pathlib import Path

import annotated_types
import yaml
from pydantic import BaseModel, ValidationError

from engine.spec.cases import CASE_KINDS, CaseSpec


class SpecError(Exception):
    """Invalid input; ``lines`` holds one human-readable line per problem."""

    def __init__(self, lines):
        self.lines = list(lines)
        super().__init__("\n".join(self.lines))


def read_case_file(path) -> dict:
    """Parse a YAML or JSON case file into a dict."""
    path = Path(path)
    if path.suffix.lower() not in (".yaml", ".yml", ".json"):
        raise SpecError([f"{path}: a case file must end in .yaml, .yml or .json"])
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecError([f"{path}: no such file"]) from None
    except (OSError, UnicodeDecodeError) as error:
        raise SpecError([f"{path}: cannot be read ({error})"]) from None
    try:
        data = json.loads(text) if path.suffix.lower() == ".json" else yaml.safe_load(text)
    except (json.JSONDecodeError, yaml.YAMLError) as error:
        raise SpecError([f"{path}: not valid {'JSON' if path.suffix.lower() == '.json' else 'YAML'}: "
                         f"{str(error).splitlines()[0]}"]) from None
    if not isinstance(data, dict):
        raise SpecError([f"{path}: the top level must be a mapping of fields"])
    data.setdefault("name", path.stem)
    return data


def apply_overrides(data: dict, assignments) -> dict:
    """Apply ``key.path=value`` strings; the value is read as YAML (numbers, booleans, lists)."""
    values, problems = {}, []
    for assignment in assignments:
        key, sep, raw = assignment.partition("=")
        if not sep or not key.strip():
            problems.append(f"--set {assignment}: expected key.path=value")
            continue
        try:
            values[key.strip()] = yaml.safe_load(raw)
        except yaml.YAMLError:
            values[key.strip()] = raw
    problems += [f"--set {line}" for line in set_fields(data, values)]
    if problems:
        raise SpecError(problems)
    return data


def set_fields(data: dict, values: dict) -> list[str]:
    """Set ``{"numerics.l0": 2e-4, ...}`` in the nested ``data``; returns one line per key that cannot be set."""
    problems = []
    for key, value in values.items():
        parts = key.split(".")
        if not all(parts):
            problems.append(f"{key}: expected field names separated by dots")
            continue
        node = data
        for part in parts[:-1]:
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                problems.append(f"{key}: {part} is not a group of fields")
                break
            node = child
        else:
            node[parts[-1]] = value
    return problems


def shipped_cases() -> dict:
    """The case files that come with droplab, by name (file stem)."""
    from importlib import resources
    return {Path(f.name).stem: f for f in sorted(resources.files("cases").iterdir(), key=lambda f: f.name)
            if f.name.endswith((".yaml", ".yml", ".json"))}


def validate_case(data: dict):
    """Validate a case dict into its case-kind model, or raise SpecError."""
    if not isinstance(data, dict):
        raise SpecError(["the case must be a mapping of fields"])
    kind = data.get("kind")
    if not isinstance(kind, str) or kind not in CASE_KINDS:
        raise SpecError([f"kind: {kind!r} is not a case kind (allowed: {', '.join(CASE_KINDS)})"])
    try:
        return CaseSpec.model_validate(data).root
    except ValidationError as error:
        raise SpecError([_describe(error_item, CASE_KINDS[kind]) for error_item in error.errors()]) from None


def validate_stored_case(data: dict):
    """Validate a spec that an earlier run stored (a job's spec), as it ran then. Stored sessile_drop specs without
    a ``tension_model`` key were written when the pair potential was that kind's only tension model, and those
    without ``wettability.contact_line_sites`` when the edge particles were the only sites; every spec stored
    since carries the keys (a stored spec holds every field, defaults too)."""
    if isinstance(data, dict) and data.get("kind") == "sessile_drop":
        if "tension_model" not in data:
            data = {**data, "tension_model": "potential"}
        wettability = data.get("wettability")
        if isinstance(wettability, dict) and "contact_line_sites" not in wettability:
            data = {**data, "wettability": {**wettability, "contact_line_sites": "edge_particles"}}
    return validate_case(data)


def load_case(path, overrides=()):
    """Read a case file, replace material keys by library entries, apply overrides and validate."""
    from engine.spec.library import resolve_materials   # here: the library module imports this one
    return validate_case(apply_overrides(resolve_materials(read_case_file(path)), overrides))


def _describe(item, model) -> str:
    names, field, _ = _walk(model, item["loc"])
    where = ".".join(names)
    message = item["msg"].removeprefix("Value error, ")
    if not where:      # a check across fields: its message names the fields itself
        return message
    if item["type"] == "extra_forbidden":
        allowed = sorted({name for cls in _walk(model, item["loc"][:-1])[2] for name in cls.model_fields})
        return f"{where}: unknown field{' (allowed: ' + ', '.join(allowed) + ')' if allowed else ''}"
    details = []
    if item["type"] != "missing" and "input" in item and not isinstance(item["input"], (dict, list)):
        details.append(f"got {item['input']!r}")
    if field is not None:
        unit = (field.json_schema_extra or {}).get("unit") if isinstance(field.json_schema_extra, dict) else None
        if unit:
            details.append("dimensionless" if unit == "1" else f"unit {unit}")
        bounds = _bounds(field)
        if bounds:
            details.append(f"allowed {bounds}")
    return f"{where}: {message}" + (f" ({'; '.join(details)})" if details else "")


def _members(annotation):
    """Model classes inside an annotation (Optional, Union, Annotated)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _members(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        return [m for arg in typing.get_args(annotation) for m in _members(arg)]
    return [annotation] if isinstance(annotation, type) and issubclass(annotation, BaseModel) else []


def _walk(model, loc):
    """Follow an error location through the models.

    Returns the field names along ``loc`` (discriminator tags such as 'adaptive' dropped), the FieldInfo of
    the last field (None if unknown) and the model classes that the location ends in.
    """
    names, field, current = [], None, [model]
    for part in loc:
        found = next((cls.model_fields[part] for cls in current
                      if isinstance(part, str) and part in cls.model_fields), None)
        if found is not None:
            names.append(part)
            field = found
            current = _members(found.annotation)
            continue
        tagged = [cls for cls in current
                  if any(typing.get_args(f.annotation) == (part,) for f in cls.model_fields.values())]
        if tagged:          # a tag selects the members of a union that carry it
            current = tagged
        else:
            names.append(str(part))
            field, current = None, []
    return names, field, current


def _bounds(field) -> str:
    words = []
    for constraint in field.metadata:
        for attr, symbol in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
            if isinstance(constraint, getattr(annotated_types, attr.capitalize())):
                words.append(f"{symbol} {getattr(constraint, attr):g}")
    if typing.get_origin(field.annotation) is typing.Literal:
        words.append("one of " + ", ".join(repr(v) for v in typing.get_args(field.annotation)))
    return " and ".join(words)
