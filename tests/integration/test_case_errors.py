"""Bad case files are reported with the file, the key and what was expected, before
anything runs."""

from __future__ import annotations

import pytest

from coupled_runs import demo_case, launch, write_case


def run_with(tmp_path, case: dict):
    file = write_case(tmp_path / "bad.toml", case)
    result = launch(file, tmp_path / "run", timeout=60)
    return file, result


@pytest.mark.parametrize("change,expected", [
    ({"colour": {"sky": "blue"}}, "colour: unknown section"),
    ({"structure": {"solver": "fem-bean"}}, 'structure.solver: = "fem-bean": expected one of fake-sdof, fem-beam, or "external"'),
    ({"coupling": {"substep": 5}}, "coupling.substep: unknown key"),
    ({"coupling": {"substeps": 0}}, "coupling.substeps: = 0: expected an integer in [1, 100000]"),
    ({"time": {"dt": 1.5e-10}}, "time.dt: must be a whole number of nanoseconds"),
    ({"time": {"end": "long"}}, "time.end: expected a number, got string"),
    ({"structure": {"sdof": {"mass": -1.0}}}, "structure.sdof.mass: = -1: expected a number > 0"),
])
def test_a_bad_value_names_file_and_key(tmp_path, change, expected):
    case = demo_case()
    for section, values in change.items():
        for key, value in values.items():
            if isinstance(value, dict):
                case.setdefault(section, {}).setdefault(key, {}).update(value)
            else:
                case.setdefault(section, {})[key] = value
    file, result = run_with(tmp_path, case)
    assert result.returncode != 0
    assert f"{file}: {expected}" in result.stderr, result.stderr


def test_a_missing_case_file_is_named(tmp_path):
    result = launch(tmp_path / "nowhere.toml", tmp_path / "run", timeout=30)
    assert result.returncode == 2
    assert f"{tmp_path / 'nowhere.toml'}: no such case file" in result.stderr
