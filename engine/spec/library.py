"""The materials library: named liquids, solids and pair energies read from YAML files.

The shipped files live in the ``materials`` package; directories listed in ``DROPLAB_MATERIALS``
(separated by ``os.pathsep``) and ``extra_dirs`` are read after it, so their entries override shipped
ones with the same key. A material's key is its file stem; a file holding a list (or named
``pairs.yaml``) holds pair energies. Every value is SI (energies in N/m).
"""
import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import yaml
from pydantic import BaseModel, Field, ValidationError

from engine.spec.fields import STRICT, quantity
from engine.spec.loading import SpecError, _describe
from engine.spec.materials import Liquid, Solid

MATERIAL_KINDS = {"liquid": Liquid, "solid": Solid}


class SolidLiquidPair(BaseModel):
    """The interfacial energy between a solid and a liquid."""
    model_config = STRICT
    solid: str = Field(description="Key of the solid.", min_length=1)
    liquid: str = Field(description="Key of the liquid.", min_length=1)
    energy: float = quantity(unit="N/m", description="Solid-liquid interfacial energy", ge=0.0, le=1.0)
    source: str = Field("", description="Where the value comes from.", max_length=500)


class LiquidLiquidPair(BaseModel):
    """The interfacial tension between two liquids."""
    model_config = STRICT
    liquids: tuple[str, str] = Field(description="Keys of the two liquids, in any order.")
    energy: float = quantity(unit="N/m", description="Liquid-liquid interfacial tension", ge=0.0, le=1.0)
    source: str = Field("", description="Where the value comes from.", max_length=500)


PAIR_KINDS = {"solid_liquid": SolidLiquidPair, "liquid_liquid": LiquidLiquidPair}


@dataclass(frozen=True)
class Entry:
    """One material or pair: its validated values and the file it came from."""
    key: str
    kind: str
    values: dict
    file: str


def _pair_key(kind, values):
    if kind == "solid_liquid":
        return kind, (values["solid"], values["liquid"])
    return kind, tuple(sorted(values["liquids"]))


class MaterialLibrary:
    """Materials by key and pair energies; built by :func:`load_library`."""

    def __init__(self):
        self._materials: dict[str, Entry] = {}
        self._pairs: dict[tuple, Entry] = {}

    def liquid(self, key) -> dict:
        """The fields of a liquid (name, density, viscosity, surface_energy, source)."""
        return self._lookup("liquid", key, "liquid")

    def solid(self, key) -> dict:
        """The fields of a solid (name, surface_energy, source)."""
        return self._lookup("solid", key, "solid")

    def solid_liquid_energy(self, solid_key, liquid_key) -> float | None:
        """The solid-liquid interfacial energy (N/m), or None when the library has no such pair."""
        entry = self._pairs.get(("solid_liquid", (solid_key, liquid_key)))
        return entry.values["energy"] if entry else None

    def liquid_liquid_energy(self, a_key, b_key) -> float | None:
        """The interfacial tension (N/m) between two liquids in either order, or None when unknown."""
        entry = self._pairs.get(("liquid_liquid", tuple(sorted((a_key, b_key)))))
        return entry.values["energy"] if entry else None

    def names(self) -> dict[str, list[str]]:
        """Keys of the liquids and of the solids, sorted."""
        return {f"{kind}s": sorted(k for k, e in self._materials.items() if e.kind == kind) for kind in MATERIAL_KINDS}

    def describe(self) -> list[dict]:
        """Every material (liquids, then solids) and then every pair, for listing."""
        rows = []
        for entry in sorted(self._materials.values(), key=lambda e: (e.kind, e.key)):
            values = {k: v for k, v in entry.values.items() if k not in ("name", "source")}
            rows.append({"key": entry.key, "kind": entry.kind, "name": entry.values["name"], "values": values,
                         "source": entry.values["source"], "file": entry.file})
        for entry in sorted(self._pairs.values(), key=lambda e: (e.kind, e.key)):
            members = entry.key.split("/")
            rows.append({"key": entry.key, "kind": entry.kind,
                         "name": " / ".join(self._materials[m].values["name"] for m in members),
                         "values": {"energy": entry.values["energy"]}, "source": entry.values["source"],
                         "file": entry.file})
        return rows

    def _lookup(self, kind, key, field) -> dict:
        entry = self._materials.get(key)
        if entry is None or entry.kind != kind:
            known = ", ".join(self.names()[f"{kind}s"])
            raise SpecError([f"{field}: {key!r} is not in the materials library (known {kind}s: {known})"])
        return dict(entry.values)

    def _add_file(self, file) -> list[str]:
        """Add the entries of one file; returns its problems."""
        try:
            data = yaml.safe_load(file.read_text(encoding="utf-8"))
        except yaml.YAMLError as error:
            return [f"{file}: not valid YAML: {str(error).splitlines()[0]}"]
        except (OSError, UnicodeDecodeError) as error:
            return [f"{file}: cannot be read ({error})"]
        stem = Path(file.name).stem.lower()
        if isinstance(data, list):
            return self._add_pairs(data, file)
        if stem == "pairs" or not isinstance(data, dict):
            return [f"{file}: the top level must be a mapping (one material) or, for pairs, a list of pair entries"]
        return self.add_material(stem, data, str(file))

    def add_material(self, key, data, where) -> list[str]:
        """Add one liquid or solid (``data`` holds its ``kind`` and fields); returns its problems."""
        kind, values, problems = _validate_kind(MATERIAL_KINDS, "material", data, where)
        if values is not None:
            self._materials[key] = Entry(key, kind, values, where)
        return problems

    def _add_pairs(self, items, file) -> list[str]:
        problems = []
        for number, item in enumerate(items, 1):
            problems += self.add_pair(item, f"{file}: entry {number}", str(file))
        return problems

    def add_pair(self, item, where, source_file=None) -> list[str]:
        """Add one pair energy (a mapping with ``kind`` solid_liquid or liquid_liquid); returns its problems."""
        if not isinstance(item, dict):
            return [f"{where}: must be a mapping of fields (kind, the two keys, energy, source)"]
        kind, values, problems = _validate_kind(PAIR_KINDS, "pair", item, where)
        if values is not None:
            key = _pair_key(kind, values)
            self._pairs[key] = Entry("/".join(key[1]), kind, values, source_file or where)
        return problems

    def check_pairs(self) -> list[str]:
        """Every pair must name materials of the right kind."""
        problems = []
        for entry in self._pairs.values():
            kinds = ("solid", "liquid") if entry.kind == "solid_liquid" else ("liquid", "liquid")
            for kind, key in zip(kinds, entry.key.split("/")):
                if key not in self._materials or self._materials[key].kind != kind:
                    problems.append(f"{entry.file}: {entry.kind} pair {entry.key}: {key!r} is not a {kind} "
                                    f"in the materials library")
        return problems


def _validate_kind(kinds, what, data, where):
    """The ``kind`` of an entry, its validated fields and its problems (fields None when invalid)."""
    kind = data.get("kind")
    if not isinstance(kind, str) or kind not in kinds:
        return kind, None, [f"{where}: kind: {'missing' if kind is None else repr(kind) + f' is not a {what} kind'} "
                            f"(allowed: {', '.join(kinds)})"]
    values, problems = _validate(kinds[kind], {k: v for k, v in data.items() if k != "kind"}, where)
    return kind, values, problems


def _validate(model, data, where):
    """Validated fields and no problems, or None and one line per problem."""
    try:
        return model.model_validate(data).model_dump(), []
    except ValidationError as error:
        return None, [f"{where}: {_describe(item, model)}" for item in error.errors()]


def load_library(extra_dirs=None) -> MaterialLibrary:
    """The shipped materials, then those in ``DROPLAB_MATERIALS`` directories, then ``extra_dirs``."""
    shipped = [f for f in resources.files("materials").iterdir() if f.name.endswith(".yaml")]
    groups, problems = [sorted(shipped, key=lambda f: f.name)], []
    user_dirs = [d for d in os.environ.get("DROPLAB_MATERIALS", "").split(os.pathsep) if d]
    for directory in map(Path, [*user_dirs, *(extra_dirs or [])]):
        if directory.is_dir():
            groups.append(sorted([*directory.glob("*.yaml"), *directory.glob("*.yml")]))
        else:
            problems.append(f"{directory}: materials directory not found (from DROPLAB_MATERIALS or extra_dirs)")
    library = MaterialLibrary()
    for files in groups:
        for file in files:
            problems += library._add_file(file)
    problems += library.check_pairs()
    if problems:
        raise SpecError(problems)
    return library


def resolve_materials(data: dict, library=None) -> dict:
    """Replace library keys given for ``liquid``, ``ambient`` and ``solid`` by the library's fields.

    When ``solid`` and ``liquid`` are both keys, an absent ``solid_liquid_energy`` comes from their pair;
    when ``liquid`` and ``ambient`` are both keys, an absent ``interfacial_tension`` likewise. Inline
    (mapping) materials are left as they are. ``data`` is changed in place and returned.
    """
    named = {field: data[field] for field in ("liquid", "ambient", "solid") if isinstance(data.get(field), str)}
    if not named:
        return data
    library = load_library() if library is None else library
    problems = []
    for field, key in named.items():
        try:
            data[field] = library._lookup("solid" if field == "solid" else "liquid", key, field)
        except SpecError as error:
            problems += error.lines
    if problems:
        raise SpecError(problems)
    pairs = (("solid_liquid_energy", library.solid_liquid_energy, "solid", "liquid"),
             ("interfacial_tension", library.liquid_liquid_energy, "liquid", "ambient"))
    for target, energy_of, a, b in pairs:
        if a in named and b in named and target not in data:
            energy = energy_of(named[a], named[b])
            if energy is not None:
                data[target] = energy
    return data
