"""Scenarios from Python: key paths, YAML values, validation and its diagnostics."""

import copy
import math
import pickle

import numpy as np
import pytest

import fleetform as ff


def test_builtins_load_and_describe():
    names = ff.builtins()
    assert "paper-fig5a" in names and "paper-fig6" in names
    assert set(ff.builtin_descriptions()) == set(names)
    sc = ff.load("paper-fig5a")
    assert isinstance(sc, ff.Scenario)
    assert sc.file == "builtin:paper-fig5a"
    assert ff.Scenario.load("paper-fig5a").to_yaml() == sc.to_yaml()


def test_get_returns_python_values():
    sc = ff.load("paper-fig5a")
    assert sc["duration"] == 100.0 and isinstance(sc["duration"], float)
    assert sc["control.dynamic.type"] == "nn_velocity"
    robot = sc["robot"]
    assert isinstance(robot, dict) and isinstance(robot["friction"], dict)
    assert sc.get("robot.mass") is None and sc.get("robot.mass", 10.0) == 10.0
    assert "robot.friction" in sc and "robot.mass" not in sc


@pytest.mark.parametrize(
    "value, expected_yaml",
    [
        (12.0, "12.0"),
        (12, "12"),
        (1e-05, "1e-05"),
        (True, "true"),
        (False, "false"),
        ("pd", "pd"),
        ([1, 2.5, 0], "[1, 2.5, 0]"),
        ((0.0, 1.0), "[0.0, 1.0]"),
        (np.array([1.0, 2.0]), "[1.0, 2.0]"),
        (np.float64(3.5), "3.5"),
        (np.int64(7), "7"),
    ],
)
def test_set_writes_yaml_and_reads_back(value, expected_yaml):
    sc = ff.Scenario()
    sc["robot.mass"] = value
    assert sc.get_yaml("robot.mass") == expected_yaml
    back = sc["robot.mass"]
    if isinstance(value, np.ndarray):
        assert back == value.tolist()
    elif isinstance(value, tuple):
        assert back == list(value)
    else:
        assert back == value and type(back) is type(value.item() if hasattr(value, "item") else value)


def test_strings_with_yaml_syntax_stay_strings():
    sc = ff.Scenario()
    for text in ["null", "~", "a: b", "with \"quotes\"", "", "x, y", "line\nbreak", "[1, 2]",
                 "#hash", "two words"]:
        sc["name"] = text
        assert sc["name"] == text, sc.get_yaml("name")


def test_a_string_that_reads_as_a_number_or_bool_stays_a_string():
    sc = ff.load("track-circle")
    for text in ["12", "1e3", "true", "no", "0x10"]:
        sc["name"] = text
        assert sc["name"] == text, sc.get_yaml("name")
    sc["name"] = "12"
    assert ff.Simulation(sc).name == "12"
    sc["robot.mass"] = 12  # a number stays a number
    assert sc["robot.mass"] == 12


def test_special_floats_and_none():
    sc = ff.Scenario()
    sc["robot.mass"] = math.inf
    assert sc["robot.mass"] == math.inf
    sc["robot.mass"] = -math.inf
    assert sc["robot.mass"] == -math.inf
    sc["robot.mass"] = math.nan
    assert math.isnan(sc["robot.mass"])
    sc["robot.mass"] = None  # erases: back to the default
    assert "robot.mass" not in sc
    sc["robot.friction"] = {"viscous": None, "coulomb": 1.0}
    assert sc["robot.friction"] == {"viscous": None, "coulomb": 1.0}
    with pytest.raises(ff.KeyPathError):
        sc["robot..mass"] = None


def test_dicts_and_nested_values():
    sc = ff.load("paper-fig5a")
    sc["control.dynamic"] = {"type": "pd", "k4": [120.0, 60.0]}
    assert sc["control.dynamic"] == {"type": "pd", "k4": [120.0, 60.0]}
    assert sc["control.dynamic.k4"] == [120.0, 60.0]
    sc["followers[1].start"] = [1.0, -2.0, 0.5]
    assert sc["followers[1].start"] == [1.0, -2.0, 0.5]
    assert sc.validate() == []
    with pytest.raises(TypeError):
        sc["robot.mass"] = object()
    with pytest.raises(TypeError):
        sc["robot"] = {1: 2}


def test_set_changes_the_resolved_scenario():
    sc = ff.load("paper-fig5a")
    sc["robot.mass"] = 12.5
    assert "mass: 12.5" in sc.resolved_yaml()
    sc.update({"seed": 7, "duration": 3.0})
    sc.update(description="edited")
    assert sc["seed"] == 7 and sc["duration"] == 3.0 and sc["description"] == "edited"
    sim = ff.Simulation(sc)
    assert sim.seed == 7 and sim.duration == 3.0


def test_key_path_errors():
    sc = ff.load("paper-fig5a")
    with pytest.raises(ff.KeyPathError) as missing:
        sc["robot.mass"]
    assert missing.value.key_path == "robot.mass"
    assert isinstance(missing.value, KeyError) and isinstance(missing.value, ValueError)
    assert "robot.mass" in str(missing.value) or str(missing.value)
    with pytest.raises(ff.KeyPathError):
        sc["robot..mass"] = 1.0
    with pytest.raises(ff.KeyPathError):
        sc["followers[9].mass"] = 1.0
    with pytest.raises(ff.KeyPathError):
        sc["duration.x"] = 1.0  # through a number
    with pytest.raises(KeyError):
        del sc["robot.mass"]
    sc.erase("robot.mass")  # no-op
    sc["robot.mass"] = 11.0
    del sc["robot.mass"]
    assert "robot.mass" not in sc


def test_yaml_round_trip_copy_and_pickle():
    sc = ff.load("paper-fig6")
    sc["robot.mass"] = 11.0
    again = ff.Scenario.from_yaml(sc.to_yaml(), "again.yaml")
    assert again.to_yaml() == sc.to_yaml() and again.file == "again.yaml"
    other = sc.copy()
    other["robot.mass"] = 99.0
    assert sc["robot.mass"] == 11.0
    assert copy.deepcopy(sc).to_yaml() == sc.to_yaml()
    assert pickle.loads(pickle.dumps(sc)).to_yaml() == sc.to_yaml()


def test_yaml_syntax_error_is_a_scenario_error():
    with pytest.raises(ff.ScenarioError) as err:
        ff.Scenario.from_yaml("duration: [1, 2\nseed: 3\n", "broken.yaml")
    assert isinstance(err.value, ValueError)
    assert err.value.diagnostics and err.value.diagnostics[0].file == "broken.yaml"
    assert err.value.diagnostics[0].line > 0


def test_validate_lists_problems_with_line_and_key():
    text = "name: bad\nduration: 10\nrobot:\n  mass: -1.0\n"
    sc = ff.Scenario.from_yaml(text, "bad.yaml")
    problems = sc.validate()
    assert problems, "a negative mass is a problem"
    by_key = {d.key: d for d in problems}
    assert "robot.mass" in by_key
    d = by_key["robot.mass"]
    assert d.line == 4 and d.column > 0 and d.message
    assert d.file == "bad.yaml"
    assert str(d).startswith("bad.yaml:4:")
    assert d.to_dict()["key"] == "robot.mass"
    assert ff.load("paper-fig5a").validate() == []


def test_simulation_of_an_invalid_scenario_raises_with_diagnostics():
    sc = ff.load("paper-fig5a")
    sc["robot.mass"] = -1.0
    sc["followers[2].control.dynamic.k4"] = "fast"
    with pytest.raises(ff.ScenarioError) as err:
        ff.Simulation(sc)
    keys = {d.key for d in err.value.diagnostics}
    assert "robot.mass" in keys
    assert all(isinstance(d, ff.Diagnostic) for d in err.value.diagnostics)
    # A key set in Python has no line in any file: the message names the assignment instead.
    mass = [d for d in err.value.diagnostics if d.key == "robot.mass"]
    assert all(d.line == 0 and "override robot.mass" in d.message for d in mass)
    assert "robot.mass" in str(err.value)
    with pytest.raises(ValueError):
        ff.run(sc)


def test_missing_file_is_a_scenario_error(tmp_path):
    with pytest.raises(ff.ScenarioError):
        ff.load(tmp_path / "no-such-scenario.yaml")
    path = tmp_path / "mine.yaml"
    path.write_text(ff.load("track-circle").to_yaml())
    sc = ff.load(path)
    assert sc.file == str(path)
    assert ff.Simulation(path).name == ff.Simulation("track-circle").name


def test_load_refuses_a_directory(tmp_path):
    # A directory opens as a stream that reads nothing: it must not become an empty scenario.
    for load in (ff.load, ff.Scenario.load):
        with pytest.raises(ff.ScenarioError, match="is a directory") as err:
            load(tmp_path)
        assert err.value.diagnostics[0].file == str(tmp_path)
        assert str(tmp_path) in str(err.value)
    with pytest.raises(ff.ScenarioError, match="is a directory"):
        ff.Simulation(str(tmp_path))
    with pytest.raises(ff.ScenarioError, match="is a directory"):
        ff.run(tmp_path)


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n", "~\n"])
def test_load_refuses_an_empty_file(tmp_path, text):
    path = tmp_path / "empty.yaml"
    path.write_text(text)
    with pytest.raises(ff.ScenarioError, match="the scenario is empty") as err:
        ff.load(path)
    assert err.value.diagnostics[0].file == str(path)
    with pytest.raises(ff.ScenarioError, match="the scenario is empty"):
        ff.Simulation(path)


def test_load_still_reads_files_and_builtins(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text("duration: 3.0\n")
    sc = ff.load(path)
    assert sc["duration"] == 3.0 and sc.file == str(path)
    with pytest.raises(ff.ScenarioError, match="no such file"):
        ff.load(tmp_path / "missing.yaml")
    with pytest.raises(ff.ScenarioError):  # not YAML: still the reader's own diagnostics
        ff.load(_bad_yaml(tmp_path))


def _bad_yaml(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("duration: [1.0\n")
    return path


@pytest.mark.parametrize("load", [ff.load, ff.Scenario.load])
def test_load_names_a_wrong_argument(load):
    with pytest.raises(TypeError, match=r"name_or_path must be a path .*42 \(int\)"):
        load(42)


def test_key_paths_must_be_str():
    sc = ff.load("paper-fig5a")
    for bad in (0, None, ("robot", "mass")):
        with pytest.raises(TypeError, match="key path must be a str"):
            sc[bad]
        with pytest.raises(TypeError, match="key path must be a str"):
            sc[bad] = 1.0
    with pytest.raises(TypeError, match="key path must be a str"):
        0 in sc
    with pytest.raises(TypeError, match="values must be a dict"):
        sc.update([("seed", 3)])
