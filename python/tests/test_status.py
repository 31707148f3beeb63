"""Statuses are enums: fleetform.Status (a simulation) and fleetform.RunStatus (a study's run)."""

import enum
import json
import pickle

import pytest

import fleetform as ff
from conftest import short


def test_status_is_an_enum_with_the_library_spellings():
    assert issubclass(ff.Status, enum.Enum)
    assert [s.name for s in ff.Status] == ["running", "finished", "diverged", "stopped", "stuck"]
    for s in ff.Status:
        assert s.value == s.name and str(s) == s.name and f"{s}" == s.name
        assert ff.Status(s.name) is s
    assert ff.Status.finished != ff.Status.stopped
    with pytest.raises(ValueError):
        ff.Status("done")
    assert ff.Status.__module__ == "fleetform" and ff.Status.__doc__
    # It pickles as the member and is written into JSON as its name, as the string was.
    assert pickle.loads(pickle.dumps(ff.Status.diverged)) is ff.Status.diverged
    assert json.dumps([ff.Status.stopped, ff.RunStatus.ok]) == '["stopped", "ok"]'


def test_every_status_returned_is_a_status_member(tmp_path):
    sim = ff.Simulation(short("paper-fig5a", 1.0))
    assert sim.status is ff.Status.running
    assert sim.step() is ff.Status.running
    assert sim.advance_to(0.5) is ff.Status.running
    assert sim.run() is ff.Status.finished and sim.status is ff.Status.finished
    # What code written against the plain strings does still holds.
    assert sim.status == "finished" and sim.status.name == "finished"
    assert {"finished": 1}[sim.status] == 1
    assert "status=finished" in repr(sim)

    sim = ff.Simulation(short("paper-fig5a", 1.0))
    sim.request_stop("enough")
    assert sim.step() is ff.Status.stopped

    res = ff.run(short("track-circle", 0.5))
    assert res.status is ff.Status.finished and "status=finished" in repr(res)


def test_study_results_hold_run_statuses():
    # A stiff gain at a coarse control step makes the second run diverge (as the C++ study test).
    study = {
        "name": "statuses",
        "scenario": "track-circle",
        "duration": 3.0,
        "overrides": {"dt": {"physics": 0.05, "control": 0.05, "log": 0.05},
                      "control.dynamic.type": "pd", "robot.max_wheel_torque": 1e12},
        "parameters": {"control.dynamic.k4": [[100, 50], [5000, 5000]]},
    }
    assert [s.name for s in ff.RunStatus] == ["ok", "diverged", "failed", "stopped"]
    for frame in (True, False):
        table = ff.sweep(study, jobs=1, frame=frame)
        statuses = list(table["status"])
        assert statuses == [ff.RunStatus.ok, ff.RunStatus.diverged]
        assert all(isinstance(s, ff.RunStatus) for s in statuses)
        assert statuses[0] == "ok"  # a str enum: the old comparisons work
    df = ff.sweep(study, jobs=1)
    assert len(df[df.status == "ok"]) == 1 and len(df[df.status == ff.RunStatus.diverged]) == 1
