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
    ({"structure": {"solver": "fem-bean"}}, 'structure.solver: = "fem-bean": expected one of fake-sdof, fem-beam, opensees, or "external"'),
    ({"coupling": {"substep": 5}}, "coupling.substep: unknown key"),
    ({"coupling": {"substeps": 0}}, "coupling.substeps: = 0: expected an integer in [1, 100000]"),
    ({"time": {"dt": 1.5e-10}}, "time.dt: must be a whole number of nanoseconds"),
    ({"time": {"end": "long"}}, "time.end: expected a number, got string"),
    ({"structure": {"sdof": {"mass": -1.0}}}, "structure.sdof.mass: = -1: expected a number > 0"),
    # An external structure program: the launcher checks [structure]'s plain keys (a misspelt one would be lost).
    ({"structure": {"solver": "external", "command": ["python3", "solver.py"], "comand": ["python3", "x.py"]}},
     'structure.comand: unknown key (with solver = "external", [structure] reads "solver", "command" and sub-tables'),
    ({"structure": {"solver": "external", "command": ["python3", "solver.py"], "newmark_beta": 0.3}},
     'structure.newmark_beta: unknown key (with solver = "external"'),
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


def test_an_external_structure_keeps_its_sub_tables(tmp_path):
    """`[structure] solver = "external"` with the program's own options in sub-tables ([structure.sdof] here) is
    accepted: the launcher leaves them to the program."""
    from mpsfem_launch.scene import load_scene

    case = demo_case(structure={"solver": "external", "command": ["python3", "solver.py"], "options": {"any": 1}})
    scene = load_scene(write_case(tmp_path / "external.toml", case), tmp_path / "run")
    assert scene.structure == ["python3", "solver.py"] and scene.structure_solver is None
