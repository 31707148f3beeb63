"""Stepping a simulation from Python: time line, states, views, SLAM map, metrics."""

import json
import math

import numpy as np
import pytest

import fleetform as ff
from conftest import short


def test_step_advance_to_and_run_keep_one_time_line():
    sim = ff.Simulation(short("paper-fig4a", 3.0))
    assert sim.status == "running" and sim.time == 0.0 and sim.stop_reason == ""
    dt = sim.dt["control"]
    assert sim.step() == "running"
    assert sim.time == pytest.approx(dt)
    assert sim.advance_to(1.0) == "running"
    assert sim.time == pytest.approx(1.0)
    assert sim.advance_to(0.5) == "running"  # the past: nothing to do
    assert sim.time == pytest.approx(1.0)
    with pytest.raises(ValueError):
        sim.advance_to(math.nan)
    assert sim.advance_to(100.0) == "finished"
    assert sim.time == pytest.approx(3.0)
    assert sim.tick == round(3.0 / dt)
    assert sim.step() == "finished"
    assert sim.run() == "finished"
    assert sim.status == "finished"


def test_states_names_and_roles():
    sim = ff.Simulation(short("paper-fig5a", 1.0))
    assert ff.Simulation.state_fields == ("x", "y", "theta", "v", "omega", "px", "py", "pdx",
                                          "pdy", "tau_r", "tau_l")
    assert sim.state_fields == ff.Simulation.state_fields
    assert sim.robot_names == ["leader", "follower1", "follower2", "follower3"]
    assert sim.roles == ["leader", "follower", "follower", "follower"]
    assert sim.groups == [0, 0, 0, 0]
    states = sim.states()
    assert states.dtype == np.float64 and states.shape == (4, 11)
    sim.run()
    after = sim.states()
    views = sim.robots()
    for i, view in enumerate(views):
        assert view["name"] == sim.robot_names[i]
        assert tuple(after[i, :5]) == view["state"]
        assert tuple(after[i, 5:7]) == view["control_point"]
        assert tuple(after[i, 7:9]) == view["desired_point"]
        assert tuple(after[i, 9:11]) == view["torques"]
    # P is d ahead of the axle centre.
    x, y, theta = after[:, 0], after[:, 1], after[:, 2]
    d = np.array([v["lookahead_m"] for v in views])
    np.testing.assert_allclose(after[:, 5], x + d * np.cos(theta), atol=1e-9)
    np.testing.assert_allclose(after[:, 6], y + d * np.sin(theta), atol=1e-9)


def test_metrics_are_exactly_metrics_json():
    sim = ff.Simulation(short("paper-fig6", 2.0))
    sim.run()
    assert sim.metrics() == json.loads(sim.metrics_json())
    m = sim.metrics()
    assert m["scenario"] == "paper-fig6" and m["sim_time_s"] == pytest.approx(2.0)
    assert m["slam"]["association"] == "known"


def test_slam_map():
    sim = ff.Simulation(short("paper-fig6", 4.0))
    sim.run()
    slam = sim.slam_map()
    n = slam["landmarks"].shape[0]
    assert n > 0 and slam["landmarks"].shape == (n, 2)
    assert slam["pose"].shape == (3,) and slam["pose_covariance"].shape == (3, 3)
    assert slam["covariance"].shape == (3 + 2 * n, 3 + 2 * n)
    assert slam["mean"].shape == (3 + 2 * n,)
    np.testing.assert_array_equal(slam["covariance"][:3, :3], slam["pose_covariance"])
    np.testing.assert_array_equal(slam["mean"][:3], slam["pose"])
    np.testing.assert_array_equal(slam["mean"][3:].reshape(n, 2), slam["landmarks"])
    np.testing.assert_array_equal(slam["covariance"][3:5, 3:5], slam["landmark_covariances"][0])
    np.testing.assert_allclose(slam["covariance"], slam["covariance"].T, atol=1e-12)
    assert sim.true_landmarks().shape == (30, 2)
    leader = sim.robots()[0]
    np.testing.assert_array_equal(leader["estimate"], slam["pose"])
    assert ff.Simulation(short("paper-fig5a", 1.0)).slam_map() is None


def test_formation_and_history():
    sim = ff.Simulation(short("paper-fig5a", 2.0), record=True)
    assert sim.recording
    sim.run()
    f = sim.formation()
    assert set(f) == {"radius_error_rms_m", "radius_error_max_m", "spacing_error_max_m",
                      "min_robot_distance_m", "in_formation"}
    h = sim.history()
    robots = h["robots"]
    logs = round(2.0 / sim.dt["log"]) + 1
    assert robots["t"].shape == (4 * logs,)
    assert list(robots["role"][:4]) == sim.roles
    np.testing.assert_array_equal(robots["x"][-4:], sim.states()[:, 0])
    assert h["formation"]["t"].shape == (logs,)
    assert h["slam"] is None
    with pytest.raises(RuntimeError):
        ff.Simulation(short("paper-fig5a", 1.0)).history()


def test_run_result():
    res = ff.run("paper-fig5a", duration=2.0)
    assert res.status == "finished" and res.stop_reason == "" and res.output_dir is None
    assert res.time == pytest.approx(2.0)
    assert res.robot_names == ["leader", "follower1", "follower2", "follower3"]
    assert set(res.robots) == {"t", "robot", "role", "x", "y", "theta", "v", "omega", "px",
                               "py", "pdx", "pdy", "tau_r", "tau_l"}
    assert res.robots["robot"].dtype == np.int64
    assert res.metrics["sim_time_s"] == pytest.approx(2.0)
    frame = res.robots_frame()
    assert len(frame) == res.robots["t"].shape[0]
    same = ff.Simulation(short("paper-fig5a", 2.0))
    same.run()
    a, b = dict(res.metrics), same.metrics()
    a.pop("wall_time_s"), b.pop("wall_time_s")
    assert a == b


def test_threads_do_not_change_a_run(tmp_path):
    a = ff.run("paper-fig5a", duration=1.0, threads=1)
    b = ff.run("paper-fig5a", tmp_path / "run", duration=1.0, threads=2)
    for key in a.robots:
        assert np.array_equal(a.robots[key], b.robots[key]), key
    with pytest.raises(ValueError):
        ff.run("paper-fig5a", threads=-1)


def test_seed_override_changes_the_run():
    a = ff.run("paper-fig5b", duration=1.0, seed=1)
    b = ff.run("paper-fig5b", duration=1.0, seed=2)
    assert a.metrics["seed"] == 1 and b.metrics["seed"] == 2


def test_request_stop():
    sim = ff.Simulation("square")
    sim.advance_to(1.0)
    sim.request_stop("user asked")
    assert sim.step() == "stopped"
    assert sim.stop_reason == "user asked"
    assert sim.time == pytest.approx(1.0)
    assert sim.metrics()["sim_time_s"] == pytest.approx(1.0)


def test_simulation_writes_a_run_folder(tmp_path):
    out = tmp_path / "run"
    sim = ff.Simulation(short("track-circle", 1.0), output_dir=out)
    sim.run()
    assert (out / "metrics.json").read_text() == sim.metrics_json()
    assert (out / "robots.csv").is_file()


def test_repr_and_help_texts():
    sim = ff.Simulation(short("track-circle", 1.0))
    assert "track-circle" in repr(sim)
    for obj in [ff.Simulation, ff.Simulation.run, ff.Simulation.set_controller, ff.Scenario,
                ff.Scenario.__getitem__, ff.load, ff.run, ff.builtins, ff.RunResult,
                ff.Diagnostic, ff.ScenarioError, ff.KeyPathError, ff.ControllerState,
                ff.Command, ff.sweep, ff.tracking_errors]:
        assert obj.__doc__ and len(obj.__doc__) > 20, obj
