"""Python gives the numbers of the `fleetform` program for the same scenario and seed."""

import csv
import json

import numpy as np
import pytest

import fleetform as ff
from conftest import short

FLOAT_COLUMNS = ["t", "x", "y", "theta", "v", "omega", "px", "py", "pdx", "pdy", "tau_r", "tau_l"]


def read_robots_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = {c: np.array([float(r[c]) for r in rows]) for c in FLOAT_COLUMNS}
    out["robot"] = np.array([int(r["robot"]) for r in rows])
    out["role"] = [r["role"] for r in rows]
    return out


def without_wall_time(metrics):
    m = dict(metrics)
    m.pop("wall_time_s")
    return m


@pytest.mark.parametrize("name", ["paper-fig5a", "paper-fig6", "track-circle", "virtual-leader"])
def test_metrics_and_rows_equal_the_program(cli, tmp_path, name):
    out = cli(name, tmp_path / "cli", duration=5.0)
    expected_metrics = json.loads((out / "metrics.json").read_text())
    expected = read_robots_csv(out / "robots.csv")

    sim = ff.Simulation(short(name, 5.0))
    sim.run()
    assert without_wall_time(sim.metrics()) == without_wall_time(expected_metrics)

    res = ff.run(short(name, 5.0))
    assert without_wall_time(res.metrics) == without_wall_time(expected_metrics)
    np.testing.assert_array_equal(res.robots["robot"], expected["robot"])
    assert list(res.robots["role"]) == expected["role"]
    for c in FLOAT_COLUMNS:
        # robots.csv keeps 9 significant digits.
        np.testing.assert_allclose(res.robots[c], expected[c], rtol=6e-9, atol=1e-300,
                                   err_msg=c)


def test_run_with_output_dir_writes_the_same_folder(cli, tmp_path):
    out = cli("paper-fig5a", tmp_path / "cli", duration=5.0, seed=3)
    res = ff.run("paper-fig5a", tmp_path / "py", duration=5.0, seed=3)
    assert res.output_dir == str(tmp_path / "py")
    for name in ["robots.csv", "fleet.csv", "formation.csv", "nn.csv", "scenario.yaml"]:
        assert (tmp_path / "py" / name).read_bytes() == (out / name).read_bytes(), name
    py_metrics = json.loads((tmp_path / "py" / "metrics.json").read_text())
    assert without_wall_time(py_metrics) == without_wall_time(
        json.loads((out / "metrics.json").read_text()))
    assert without_wall_time(res.metrics) == without_wall_time(py_metrics)
