"""fleetform.sweep: studies from Python, equal to `fleetform sweep`."""

import subprocess

import numpy as np
import pytest

import fleetform as ff
from conftest import _find_cli

STUDY = """name: small
scenario: track-circle
duration: 1.0
seeds: 2
parameters:
  control.dynamic.type: [pd, nn_velocity]
  robot.mass: [10, 14]
"""


def test_sweep_returns_results_csv_as_a_data_frame(tmp_path):
    path = tmp_path / "small.yaml"
    path.write_text(STUDY)
    df = ff.sweep(path, jobs=2, output_dir=tmp_path / "out")
    assert len(df) == 8
    assert list(df.columns[:4]) == ["run", "seed", "control.dynamic.type", "robot.mass"]
    assert set(df["control.dynamic.type"]) == {"pd", "nn_velocity"}
    assert (df["status"] == "ok").all()
    assert df.columns[-1] == "wall_time_s" and "tracking.rms_m" in df.columns
    assert df.attrs["runs"] == 8 and df.attrs["failed"] == 0
    assert (tmp_path / "out" / "summary.json").is_file()

    # The same numbers for any number of jobs, and as the program writes them.
    again = ff.sweep(path, jobs=1)
    assert again.attrs["output_dir"] is None
    cols = [c for c in df.columns if c != "wall_time_s"]
    assert df[cols].equals(again[cols])
    cli = _find_cli()
    if cli is not None:
        subprocess.run([str(cli), "sweep", str(path), "-o", str(tmp_path / "cli"), "--jobs", "2",
                        "-q", "--no-figures"], check=True, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE)
        ours = (tmp_path / "out" / "results.csv").read_text().splitlines()
        theirs = (tmp_path / "cli" / "results.csv").read_text().splitlines()
        strip = lambda lines: [l.rsplit(",", 1)[0] for l in lines]  # noqa: E731 (wall time)
        assert strip(ours) == strip(theirs)


def test_sweep_of_a_dict_without_pandas_frames():
    study = {"name": "d", "scenario": "track-circle", "duration": 0.5, "seeds": [3],
             "parameters": {"robot.mass": [10.0, 12.0]}}
    table = ff.sweep(study, frame=False)
    assert isinstance(table, dict)
    np.testing.assert_array_equal(table["seed"], [3, 3])
    np.testing.assert_array_equal(table["robot.mass"], [10.0, 12.0])
    assert table["tracking.rms_m"].dtype == np.float64


def test_an_invalid_study_is_a_scenario_error_at_its_value(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("name: bad\nscenario: track-circle\nparameters:\n  robot.mass: [10, -1]\n")
    with pytest.raises(ff.ScenarioError) as err:
        ff.sweep(path)
    d = err.value.diagnostics[0]
    assert d.line == 4 and d.key == "robot.mass" and "-1" in d.message
    with pytest.raises(ValueError):
        ff.sweep(path, jobs=-1)


def test_builtin_studies():
    assert "nn-vs-pd" in ff.builtin_studies()
