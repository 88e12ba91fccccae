"""Case specs: every bad input becomes one clear line naming the field, unit and range."""
import json

import pytest

from engine.spec import CaseSpec, SpecError, load_case
from tests.conftest import CASES, ROOT

BAD = ROOT / "tests" / "bad_cases"


def lines_for(path, *overrides):
    with pytest.raises(SpecError) as caught:
        load_case(path, overrides)
    return caught.value.lines


def test_negative_spacing_names_field_unit_and_range():
    (line,) = lines_for(BAD / "negative_l0.yaml")
    assert line.startswith("numerics.l0:") and "unit m" in line and "> 1e-07" in line and "got -0.001" in line


def test_wrong_unit_magnitude_of_the_spacing_is_refused():
    (line,) = lines_for(BAD / "centimetre_spacing_in_a_millimetre_channel.yaml")
    assert line.startswith("numerics.l0 = 0.01 m is too coarse") and "channel_width = 0.001 m" in line
    (line,) = lines_for(BAD / "centimetre_spacing_in_a_millimetre_channel.yaml", "numerics.l0=1")
    assert line.startswith("numerics.l0:") and "<= 0.05" in line


def test_unknown_key_is_named():
    (line,) = lines_for(BAD / "unknown_key.yaml")
    assert line.startswith("liquid.colour: unknown field") and "viscosity" in line


def test_particle_ceiling_has_a_clear_message():
    (line,) = lines_for(BAD / "too_many_particles.yaml")
    assert "max_particles" in line and "particles" in line


def test_unreadable_and_misspelt_files():
    assert "no such file" in lines_for(ROOT / "cases" / "no_such_case.yaml")[0]
    assert "not valid YAML" in lines_for(BAD / "broken_yaml.yaml")[0]
    assert "must end in" in lines_for(ROOT / "README.md")[0]


def test_each_problem_gets_its_own_line():
    lines = lines_for(CASES / "hydrostatic_2d.yaml", "numerics.l0=-1", "liquid.density=0", "gravity=abc")
    assert len(lines) == 3
    assert {line.split(":")[0] for line in lines} == {"numerics.l0", "liquid.density", "gravity"}


def test_override_sets_nested_fields_and_time_step_policy():
    case = load_case(CASES / "dam_break_2d.yaml", ["numerics.l0=0.005", "numerics.time_step.cfl=0.1"])
    assert case.numerics.l0 == 0.005 and case.numerics.time_step.cfl == 0.1
    case = load_case(CASES / "dam_break_2d.yaml", ["numerics.time_step.dt=1e-4"])
    assert case.numerics.time_step.policy == "fixed"
    bad = lines_for(CASES / "dam_break_2d.yaml", "numerics.time_step.cfl=2")
    assert bad[0].startswith("numerics.time_step.cfl:") and "<= 1" in bad[0]


def test_unknown_kind():
    from engine.spec import validate_case
    with pytest.raises(SpecError) as caught:
        validate_case({"kind": "volcano"})
    assert "kind" in caught.value.lines[0] and "dam_break" in caught.value.lines[0]


def test_schema_has_units_and_descriptions():
    schema = json.dumps(CaseSpec.model_json_schema())
    assert '"unit": "m"' in schema and "Particle spacing [m]" in schema and "discriminator" in schema


def test_every_number_in_the_schema_has_a_unit_and_a_description():
    def numeric(prop):
        return any(t in ("number", "integer") for t in [prop.get("type")] + [a.get("type") for a in prop.get("anyOf", [])])

    missing = []

    def walk(node, path):
        if isinstance(node, dict):
            for name, prop in node.get("properties", {}).items():
                if isinstance(prop, dict) and numeric(prop) and not ("unit" in prop and prop.get("description")):
                    missing.append(f"{path}.{name}")
            for key, value in node.items():
                walk(value, f"{path}/{key}")
        elif isinstance(node, list):
            for value in node:
                walk(value, path)

    walk(CaseSpec.model_json_schema(), "")
    assert not missing


def test_json_case_files_read_like_yaml(tmp_path):
    import yaml
    data = yaml.safe_load((CASES / "poiseuille_2d.yaml").read_text())
    path = tmp_path / "channel.json"
    path.write_text(json.dumps(data))
    case = load_case(path, ["numerics.l0=1e-4"])
    assert case.kind == "poiseuille" and case.name == "channel" and case.liquid.viscosity == 0.742
    path.write_text("{not json")
    assert "not valid JSON" in lines_for(path)[0]


def test_initial_cap_angle_is_bounded_and_needs_a_thick_enough_cap_and_a_wide_enough_plate():
    (line,) = lines_for(CASES / "sessile_drop_2d.yaml", "initial_angle=5")
    assert line.startswith("initial_angle:") and "unit deg" in line and ">= 10" in line
    (line,) = lines_for(CASES / "sessile_drop_2d.yaml", "initial_angle=12")
    assert "plate_width" in line and "12.0 deg" in line
    # the film must be one kernel radius thick: the potential's 4.0 l0, or the curvature fit's 3.1 l0
    (line,) = lines_for(CASES / "sessile_drop_2d.yaml", "initial_angle=10", "drop_radius=1e-3", "numerics.l0=1e-4",
                        "tension_model=potential")
    assert "initial_angle = 10 deg" in line and "thinner than the largest kernel radius 0.0004 m" in line
    (line,) = lines_for(CASES / "sessile_drop_2d.yaml", "initial_angle=10", "drop_radius=0.8e-3", "numerics.l0=1e-4")
    assert "initial_angle = 10 deg" in line and "thinner than the largest kernel radius 0.00031 m" in line
